"""3-D LIPM ZMP preview control (Kajita et al., ICRA 2003, "Biped walking pattern generation by
using preview control of zero-moment point").

The cart-table model per horizontal axis: state ``x = (c, c_dot, c_ddot)`` (CoM position,
velocity, acceleration), input the CoM jerk ``u``, output the ZMP ``p = c - (z_c / g) c_ddot``.
The servo form with integral action (Kajita 2003, eqs. 13-16, after Katayama 1985) minimises
``sum Qe (p - p_ref)^2 + R u^2`` on an augmented system ``(sum of ZMP error, x)``; its gains come
from the discrete algebraic Riccati equation (Drake's ``DiscreteAlgebraicRiccatiEquation``):

``u_k = -Gi sum_{i<=k} (p_i - p_ref,i) - Gx x_k - sum_{j=1..N} Gd(j) p_ref,k+j``.
"""

import dataclasses

import numpy as np
from pydrake.math import DiscreteAlgebraicRiccatiEquation

__all__ = ["GRAVITY", "PreviewController", "cart_table_matrices"]

GRAVITY = 9.81


def cart_table_matrices(dt, com_height, gravity=GRAVITY):
    """Discrete cart-table ``A, B, C`` (Kajita 2003, eq. 9) for sample time ``dt``."""
    A = np.array([[1.0, dt, dt**2 / 2], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    B = np.array([[dt**3 / 6], [dt**2 / 2], [dt]])
    C = np.array([[1.0, 0.0, -com_height / gravity]])
    return A, B, C


@dataclasses.dataclass
class PreviewController:
    """Preview gains for one CoM height, and the CoM plan for a sampled ZMP reference.

    Parameters
    ----------
    dt : float
        Sample time (s).
    com_height : float
        Constant CoM height ``z_c`` above the ZMP plane (m).
    preview_time : float
        Length of the preview window (s); Kajita uses about 1.6 s.
    qe, r : float
        Weights of the ZMP error and of the jerk.
    """

    dt: float = 0.01
    com_height: float = 0.26
    preview_time: float = 1.6
    qe: float = 1.0
    r: float = 1e-6

    def __post_init__(self):
        for name in ("dt", "com_height", "preview_time", "qe", "r"):
            value = float(getattr(self, name))
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        A, B, C = cart_table_matrices(self.dt, self.com_height)
        self.A, self.B, self.C = A, B, C
        # Augmented system of Kajita 2003 eq. 13: (sum of ZMP error, CoM state).
        At = np.block([[np.eye(1), C @ A], [np.zeros((3, 1)), A]])
        Bt = np.vstack([C @ B, B])
        It = np.vstack([np.eye(1), np.zeros((3, 1))])
        Qt = np.zeros((4, 4))
        Qt[0, 0] = self.qe
        Rm = np.array([[self.r]])
        P = DiscreteAlgebraicRiccatiEquation(At, Bt, Qt, Rm)
        S = np.linalg.inv(Rm + Bt.T @ P @ Bt)
        K = S @ Bt.T @ P @ At
        self.Gi = float(K[0, 0])
        self.Gx = K[0, 1:].copy()
        n = int(round(self.preview_time / self.dt))
        Ac = At - Bt @ K
        X = -Ac.T @ P @ It
        gd = np.empty(n)
        gd[0] = -self.Gi
        for j in range(1, n):
            gd[j] = (S @ Bt.T @ X)[0, 0]
            X = Ac.T @ X
        self.Gd = gd

    @property
    def num_preview(self):
        """Number of previewed samples ``N``."""
        return self.Gd.size

    def plan(self, zmp_ref, x0=None):
        """CoM trajectory for a sampled ZMP reference (one axis or several).

        Parameters
        ----------
        zmp_ref : array_like, shape (K,) or (K, d)
            ZMP reference at ``t_k = k dt``; it is held at its last value beyond its end for the
            preview.
        x0 : array_like, shape (3,) or (3, d), optional
            Initial ``(c, c_dot, c_ddot)``; default: at rest above ``zmp_ref[0]``.

        Returns
        -------
        com, com_velocity, com_acceleration, zmp : ndarray, shape like ``zmp_ref``
            The planned CoM state and the cart-table ZMP it produces, at each ``t_k``.
        """
        ref = np.asarray(zmp_ref, dtype=float)
        squeeze = ref.ndim == 1
        ref = ref.reshape(ref.shape[0], -1)
        count, dims = ref.shape
        if count < 1 or not np.all(np.isfinite(ref)):
            raise ValueError("zmp_ref must be a non-empty finite array")
        n = self.num_preview
        padded = np.vstack([ref, np.repeat(ref[-1:], n, axis=0)])
        if x0 is None:
            x = np.vstack([ref[0], np.zeros((2, dims))])
        else:
            x = np.asarray(x0, dtype=float).reshape(3, dims).copy()
        out = np.empty((count, 3, dims))
        zmp = np.empty((count, dims))
        error_sum = np.zeros(dims)
        for k in range(count):
            out[k] = x
            p = (self.C @ x)[0]
            zmp[k] = p
            error_sum += p - ref[k]
            u = -self.Gi * error_sum - self.Gx @ x - self.Gd @ padded[k + 1:k + 1 + n]
            x = self.A @ x + self.B @ u[np.newaxis, :]
        result = [out[:, 0], out[:, 1], out[:, 2], zmp]
        if squeeze:
            result = [r[:, 0] for r in result]
        return tuple(result)
