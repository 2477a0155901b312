"""Validated, frozen gain sets shared by every control law.

A gain set is a frozen dataclass whose fields are scalars or per-joint arrays. It is checked once,
at construction, so a control law never sees a negative, NaN or wrongly sized gain, and it maps
to and from the flat vectors the optimisers work on.
"""

import dataclasses

import numpy as np

__all__ = ["Gains", "as_joint_vector"]


class Gains:
    """Base for frozen gain dataclasses.

    Subclasses are ``@dataclasses.dataclass(frozen=True)`` and declare, per field, its bounds in
    ``BOUNDS`` (``{name: (low, high)}``, the optimisers' search box) and whether it must be
    strictly positive in ``POSITIVE`` (all others must be non-negative). ``TUNABLE`` names the
    fields the optimisers search by default. ``check`` adds cross-field rules.
    """

    BOUNDS: dict = {}
    POSITIVE: tuple = ()
    TUNABLE: tuple = ()

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            try:
                array = np.asarray(value, dtype=float)
            except (TypeError, ValueError):
                raise ValueError(f"gain {field.name!r} must be a number or an array of numbers, "
                                 f"got {value!r}") from None
            if array.ndim > 1:
                raise ValueError(f"gain {field.name!r} must be a scalar or a 1-D per-joint "
                                 f"array, got shape {array.shape}")
            if array.size == 0:
                raise ValueError(f"gain {field.name!r} is empty")
            if not np.all(np.isfinite(array)):
                raise ValueError(f"gain {field.name!r} must be finite, got {value!r}")
            if field.name in self.POSITIVE and np.any(array <= 0):
                raise ValueError(f"gain {field.name!r} must be > 0, got {value!r}")
            if np.any(array < 0):
                raise ValueError(f"gain {field.name!r} must be >= 0, got {value!r}")
            # Store an immutable copy so a caller's array cannot change a frozen gain set.
            if array.ndim == 1:
                array = array.copy()
                array.flags.writeable = False
                object.__setattr__(self, field.name, array)
            else:
                object.__setattr__(self, field.name, float(array))
        self.check()

    def check(self):
        """Cross-field validation; raise ``ValueError`` naming the field."""

    @classmethod
    def names(cls):
        """All field names, in declaration order."""
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    def bounds(cls, names=None):
        """``(lower, upper)`` arrays of the search box for ``names`` (default ``TUNABLE``)."""
        names = cls.TUNABLE if names is None else tuple(names)
        unknown = [n for n in names if n not in cls.BOUNDS]
        if unknown:
            raise ValueError(f"unknown gain(s) {', '.join(unknown)} for {cls.__name__}; "
                             f"valid: {', '.join(cls.BOUNDS)}")
        lower = np.array([cls.BOUNDS[n][0] for n in names], dtype=float)
        upper = np.array([cls.BOUNDS[n][1] for n in names], dtype=float)
        return lower, upper

    def to_vector(self, names=None):
        """Flat vector of the scalar gains ``names`` (default ``TUNABLE``)."""
        names = self.TUNABLE if names is None else tuple(names)
        return np.array([float(np.mean(getattr(self, n))) for n in names])

    @classmethod
    def from_vector(cls, x, names=None, base=None):
        """Gain set with the fields ``names`` (default ``TUNABLE``) taken from vector ``x``.

        Fields not in ``names`` come from ``base`` (default: the class defaults).
        """
        names = cls.TUNABLE if names is None else tuple(names)
        x = np.asarray(x, dtype=float).ravel()
        if x.size != len(names):
            raise ValueError(f"{cls.__name__}.from_vector: expected {len(names)} values for "
                             f"{', '.join(names)}, got {x.size}")
        base = cls() if base is None else base
        return base.replace(**{n: float(v) for n, v in zip(names, x)})

    @classmethod
    def coerce(cls, gains=None, base=None):
        """A gain set from ``None`` (``base``, default the class defaults), an instance of
        this class, or a ``{name: value}`` dict of overrides applied to ``base``.

        Raises
        ------
        ValueError
            For any other type, an unknown name or a bad value.
        """
        base = cls() if base is None else base
        if gains is None:
            return base
        if isinstance(gains, cls):
            return gains
        if isinstance(gains, dict):
            return base.replace(**gains)
        raise ValueError(f"gains must be {cls.__name__} or a dict, got {type(gains).__name__}")

    def replace(self, **changes):
        """A copy with ``changes`` applied (validated); unknown names raise ``ValueError``."""
        unknown = [n for n in changes if n not in self.names()]
        if unknown:
            raise ValueError(f"unknown gain(s) {', '.join(unknown)} for "
                             f"{type(self).__name__}; valid: {', '.join(self.names())}")
        return dataclasses.replace(self, **changes)

    def as_dict(self):
        """JSON-friendly ``{name: float or list}``."""
        out = {}
        for n in self.names():
            value = getattr(self, n)
            out[n] = value.tolist() if isinstance(value, np.ndarray) else float(value)
        return out

    def per_joint(self, name, n):
        """Gain ``name`` broadcast to ``n`` joints, raising ``ValueError`` on a size mismatch."""
        return as_joint_vector(getattr(self, name), n, name)


def as_joint_vector(value, n, name):
    """Broadcast a scalar or length-``n`` array to a float array of length ``n``."""
    array = np.asarray(value, dtype=float)
    if array.ndim == 0:
        return np.full(n, float(array))
    if array.shape != (n,):
        raise ValueError(f"gain {name!r} has {array.size} entries but the controller has "
                         f"{n} joints")
    return array.astype(float)
