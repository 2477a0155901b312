"""Support-polygon geometry shared by the ZMP systems, the walking planners and the analysis.

One convex hull (:func:`support_polygon`) and one signed margin (:func:`stability_margin`, > 0
inside), plus the sagittal interval margin of a planar walker (:func:`planar_margin`). Plain
numpy: no Drake, no state.
"""

import numpy as np

__all__ = ["planar_margin", "stability_margin", "support_polygon"]


def support_polygon(points):
    """Convex hull of 2-D ``points`` (Andrew's monotone chain), counter-clockwise, shape (k, 2).

    Fewer than three non-collinear points give a segment (2 rows) or a point (1 row).
    """
    pts = np.unique(np.reshape(np.asarray(points, float), (-1, 2)), axis=0)
    if pts.shape[0] <= 2:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 1e-15:
            lower.pop()
        lower.append(p)
    for p in pts[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 1e-15:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def _segment_distance(p, a, b):
    ab = b - a
    length2 = float(ab @ ab)
    s = 0.0 if length2 == 0 else np.clip((p - a) @ ab / length2, 0.0, 1.0)
    return float(np.linalg.norm(p - (a + s * ab)))


def stability_margin(point, polygon):
    """Signed distance (m) from ``point`` to the polygon's boundary: > 0 inside, < 0 outside.

    A degenerate polygon (a segment or a point, as :func:`support_polygon` returns) has no
    inside: the result is minus the distance to it.
    """
    p = np.asarray(point, float)[:2]
    poly = np.reshape(np.asarray(polygon, float), (-1, 2))
    if poly.shape[0] == 0:
        return -np.inf
    if poly.shape[0] < 3:
        return -_segment_distance(p, poly[0], poly[-1])
    edges = [(poly[i], poly[(i + 1) % len(poly)]) for i in range(len(poly))]
    distance = min(_segment_distance(p, a, b) for a, b in edges)
    inside = all((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0
                 for a, b in edges)
    return distance if inside else -distance


def planar_margin(x, support_x):
    """Sagittal margin: ``min(x - min(support_x), max(support_x) - x)`` (> 0 inside)."""
    support_x = np.asarray(support_x, float)
    if support_x.size == 0:
        return -np.inf
    return float(min(x - support_x.min(), support_x.max() - x))
