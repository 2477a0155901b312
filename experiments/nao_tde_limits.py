"""What limits TDE on the NAO, in numbers: the rules and measures behind the NAO study's TDE.

Three views of the same walk: what eq. 12 asks of the switching term per tick; what the servo's
pull over a hold costs; and the stiffness the law has at all. With the alternative pairing the
estimate telescopes (``tests/test_tde_sliding_mode.py``): ``tau_k = tau(-delta) + Abar
sum_j u_j - (Abar / delta)(v_k - v_0)``, a PD with ``Kd = Abar / delta`` and ``Kp = beta Abar /
delta`` on the summed error rate, plus the summed switching term (eq. 7's pairing, the same with
the velocity one tick older). Eq. 4 bounds ``Abar`` by about twice the lightest inertia the
joint sees, so that stiffness is bounded too, whatever the period. The report's sentences on
these limits are :func:`smclab.experiments.report_nao.limits_verdict`, evaluated on the rows.
"""

import functools

import numpy as np

from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run
from smclab.systems.controllers import TdeSmcGains

__all__ = ["TRANSIENT", "abar_ratios", "body_stiffness", "eq12_k2", "equivalent_pd",
           "servo_matched_beta", "stock_torque_steps", "torque_steps"]

#: RMS windows start after the first second (standing, the ZMP moving onto a foot).
TRANSIENT = 1.0


def abar_ratios(period=None):
    """``(A_i, 0.001 / A_i)``: the NAO's joint inertias as the TDE law sees them behind the
    servos (kg m^2), and the paper's ``Abar`` over them (the estimate's gain per tick)."""
    nao = get_robot("nao")
    loop = build_closed_loop(make_scenario("nao", "tde", duration=1.0))
    inertia = nao.joint_inertia(loop.plant, loop.plan, loop.terrain, period or nao.period)
    return inertia, TdeSmcGains().abar / inertia


def torque_steps(result, t_start=TRANSIENT):
    """Per joint, the median and 95th percentile of ``|u(t) - u(t - delta)|`` (N m) after
    ``t_start``: how fast the walk's joint torques change from one tick to the next. Eq. 12
    asks ``K2 Abar > |Delta H|``, and ``Delta H``, the lumped dynamics' change over one tick,
    is of that size."""
    steps = np.abs(np.diff(result.control[result.time > t_start], axis=0))
    return np.percentile(steps, 50, axis=0), np.percentile(steps, 95, axis=0)


def equivalent_pd(abar, period, beta=TdeSmcGains.beta):
    """``(Kp, Kd) = (beta Abar / delta, Abar / delta)``: the TDE law as the PD it telescopes
    into (N m/rad, N m s/rad), per joint."""
    abar = np.asarray(abar, dtype=float)
    return beta * abar / period, abar / period


def servo_matched_beta(period, scale=1.0):
    """Per-joint ``beta_i = Kp_i delta / (scale A_i)``: the sliding slope with which the TDE
    law (``abar_model = scale``, alternative pairing) telescopes into a PD of the stock servo's
    stiffness ``Kp_i`` (:func:`equivalent_pd`), ``A_i`` the joint inertia the law sees at the
    controller period ``period`` (s). Not the paper's (``beta = 7`` on every joint): a rule
    that sets the law's bandwidth ``Kp / Kd`` to what the stock walk is known to stand on."""
    inertia, _ = abar_ratios(period)
    nao = get_robot("nao")
    names = build_closed_loop(make_scenario("nao", "pd", duration=1.0)).joint_names
    return nao.servo.kp_vector(names) * period / (scale * inertia)


@functools.cache
def stock_torque_steps():
    """:func:`torque_steps` of the stock-PD ``straight`` walk on carpet seed 0, per 10 ms log
    sample (simulated once per process)."""
    return torque_steps(run("nao", "pd", scenario="straight", seed=0, progress=False))


def eq12_k2(period, abar):
    """Per-joint ``K2_i = |Delta H_i| / Abar_i``: eq. 12's ``K2 Abar > |Delta H|`` met at the
    95th percentile of the stock walk's torque change per tick (:func:`stock_torque_steps`),
    scaled from its 10 ms samples to the law's ``period`` (s) as for a torque that changes
    smoothly. Eq. 12 is a bound that must hold at every tick, so the tail sets it, not the
    median (which gives about the paper's ``K2 = 3``)."""
    return stock_torque_steps()[1] * (period / get_robot("nao").period) / np.asarray(abar)


def body_stiffness():
    """``m g h`` (N m/rad): the gravity torque per radian of the whole NAO leaning over its
    ankles at the initial pose (``h`` the CoM's height above the ankle axes), which the
    stance ankles' stiffness must exceed."""
    nao = get_robot("nao")
    loop = build_closed_loop(make_scenario("nao", "pd", duration=1.0))
    plant, context = loop.plant, loop.plant.CreateDefaultContext()
    nao.set_initial_state(plant, context, loop.plan, loop.terrain)
    ankle = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName("l_ankle")).translation()
    com = plant.CalcCenterOfMassPositionInWorld(context)
    return float(plant.CalcTotalMass(context) * 9.81 * (com[2] - ankle[2]))
