"""TDE sliding mode on the exo: its gains by a stated rule, not a search.

The NAO paper's law needs no model, but its class defaults (``beta = 7``, ``Abar = 0.001``,
eq. 7's pairing) make the exo fall at 2.0 s of the flat walk. With the alternative pairing the
law telescopes into a PD, ``Kd = Abar / delta`` and ``Kp = beta Abar / delta``
(:func:`~smclab.experiments.nao_tde_limits.equivalent_pd`), plus the summed switching term.
The exo's TDE gains follow the NAO variant's rules with the exo's own numbers:

- ``Abar_i = 0.5 A_i`` (``abar_model = 0.5``), ``A_i`` the joint's apparent inertia at the
  initial pose, every other coordinate (the floating base too) free: the arm's and NAO's
  choice, half way to the single-joint estimation bound.
- ``beta_i = Kp_i delta / Abar_i``: the PD baseline's stiffness ``Kp_i`` (900, 900, 700 N m/rad)
  per joint.
- ``K2_i = |Delta tau_i| / Abar_i``: eq. 12's ``K2 Abar > |Delta H|`` met at the 95th
  percentile of the PD baseline's torque change per tick (its 10 s flat walk, exact model),
  capped at the class's search box (``TdeSmcGains.BOUNDS["k2"]``, 50): the light ankles'
  rule value (80-90) is above it.

:func:`derived_gains` applies the rules; ``Exo.default_gains["tde"]`` holds their values to
three significant figures (``tests/test_exo_walk.py`` checks the two agree).
"""

import functools

import numpy as np

from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run
from smclab.experiments.nao_tde_limits import torque_steps
from smclab.systems.controllers import TdeSmcGains

__all__ = ["ABAR_SCALE", "derived_gains", "joint_inertia", "pd_torque_steps"]

#: ``abar_model`` of the rule (``Abar_i = 0.5 A_i``).
ABAR_SCALE = 0.5


def joint_inertia():
    """The exo's ``A_i`` (kg m^2): each joint's apparent inertia ``1 / (M^-1)_ii`` at the
    walk's initial pose, as the TDE law's ``abar_model`` reads it."""
    exo = get_robot("exo")
    loop = build_closed_loop(make_scenario("exo", "tde", duration=1.0))
    return exo.joint_inertia(loop.plant, loop.plan, loop.terrain)


@functools.cache
def pd_torque_steps(duration=10.0):
    """95th percentile of the PD baseline's ``|u(t) - u(t - delta)|`` per joint (N m per 1 ms
    tick, after the first second) on its ``duration`` s flat walk with the exact model."""
    return torque_steps(run("exo", "pd", duration=duration, progress=False))[1]


def derived_gains(steps=None, inertia=None):
    """The exo's TDE gains from the module's rules.

    Parameters
    ----------
    steps : array_like, optional
        Per-joint torque change per tick that eq. 12 must cover (default
        :func:`pd_torque_steps`).
    inertia : array_like, optional
        The joints' ``A_i`` (default :func:`joint_inertia`).

    Returns
    -------
    TdeSmcGains
        ``abar_model = 0.5``, the alternative pairing, per-joint ``beta`` and ``k2``.
    """
    exo = get_robot("exo")
    inertia = joint_inertia() if inertia is None else np.asarray(inertia, dtype=float)
    steps = pd_torque_steps() if steps is None else np.asarray(steps, dtype=float)
    abar = ABAR_SCALE * inertia
    beta = np.asarray(exo.gains("pd").kp, dtype=float) * exo.period / abar
    k2 = np.minimum(steps / abar, TdeSmcGains.BOUNDS["k2"][1])
    return TdeSmcGains(beta=beta, k2=k2, abar_model=ABAR_SCALE, current_acceleration=1.0)
