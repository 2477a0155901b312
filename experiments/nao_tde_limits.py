"""What limits TDE on the NAO, in numbers: the rules and measures behind the NAO study's TDE.

Three views of the same walk: what eq. 12 asks of the switching term per tick; what the servo's
pull over a hold costs; and the stiffness the law has at all. With the alternative pairing the
estimate telescopes (``tests/test_tde_sliding_mode.py``): ``tau_k = tau(-delta) + Abar
sum_j u_j - (Abar / delta)(v_k - v_0)``, a PD with ``Kd = Abar / delta`` and ``Kp = beta Abar /
delta`` on the summed error rate, plus the summed switching term (eq. 7's pairing, the same with
the velocity one tick older). Eq. 4 bounds ``Abar`` by about twice the lightest inertia the
joint sees, so that stiffness is bounded too, whatever the period. And the speed the law can
give a joint at all: its torque clamped at the effort limit, the transformer's command leads the
sampled joint by at most ``(tau_max + Kd v_k) / Kp``, which caps the joint's speed
(:func:`clamped_speed`) whatever the gains; :func:`transformer_walks` walks every law with
another clamp and the ramped command (:class:`~smclab.diagrams.transmission.TransformerOptions`).
The report's sentences on these limits are :func:`smclab.experiments.report_nao.limits_verdict`,
evaluated on the rows.
"""

import functools

import numpy as np

from smclab.analysis.metrics import chattering_index, mrse
from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run
from smclab.diagrams.robots.nao import NaoOptions
from smclab.systems.controllers import TdeSmcGains
from smclab.systems.controllers.registry import laws

__all__ = ["TRANSIENT", "abar_ratios", "body_stiffness", "clamped_speed", "eq12_k2",
           "equivalent_pd", "nao_clamped_speeds", "servo_matched_beta", "stock_torque_steps",
           "torque_steps", "transformer_walks"]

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


def _expm(matrix):
    """``exp(matrix)`` of a small square matrix: Taylor series after scaling, then squaring."""
    squarings = max(0, int(np.ceil(np.log2(max(np.abs(matrix).sum(axis=1).max(), 1e-300))) + 1))
    scaled = matrix / 2.0 ** squarings
    term, out = np.eye(len(matrix)), np.eye(len(matrix))
    for k in range(1, 20):
        term = term @ scaled / k
        out = out + term
    for _ in range(squarings):
        out = out @ out
    return out


def clamped_speed(inertia, kp, kd, torque, period):
    """The steady mean speed (rad/s) of a free joint driven through the torque-to-position
    transformer by a law whose torque stays at ``torque`` (its clamp), per joint.

    Over each hold the servo gives ``torque + Kd v_k - Kp x - Kd x'`` for ``x = q - q_k``
    (unsaturated), so ``J x'' + Kd x' + Kp x = torque + Kd v_k`` from ``x = 0, x' = v_k``.
    The hold's exact map ``(x, x')(T) = Phi (0, v_k) + Gamma (torque + Kd v_k)`` has the
    fixed point ``v_k = Gamma_v torque / (1 - Phi_vv - Gamma_v Kd)``, and the joint moves
    ``x(T)`` per hold: the speed is ``x(T) / T``. Whatever the law's gains, a joint asked to
    move faster lags its reference.

    Parameters
    ----------
    inertia : array_like
        The joints' inertias ``J`` (kg m^2, > 0).
    kp, kd, torque : float or array_like
        The servo's gains (N m/rad > 0, N m s/rad >= 0) and the held torque (N m).
    period : float
        The hold ``T`` (s, > 0).
    """
    inertia = np.asarray(inertia, dtype=float)
    kp, kd, torque = (np.broadcast_to(np.asarray(g, dtype=float), inertia.shape)
                      for g in (kp, kd, torque))
    out = np.empty(inertia.shape)
    for i, (J, p, d, u) in enumerate(zip(inertia, kp, kd, torque)):
        a = np.array([[0.0, 1.0], [-p / J, -d / J]])
        phi = _expm(a * period)
        gamma = np.linalg.solve(a, (phi - np.eye(2)) @ np.array([0.0, 1.0 / J]))
        v = gamma[1] * u / (1.0 - phi[1, 1] - gamma[1] * d)
        out[i] = (phi[0, 1] * v + gamma[0] * (u + d * v)) / period
    return out


def nao_clamped_speeds(period=None):
    """:func:`clamped_speed` of the NAO's joints (their inertias as a law sees them, without
    the servo's load, and the stock servo's gains) at their effort limits, the TDE law's clamp,
    at the controller ``period`` (default the NAO's 10 ms)."""
    nao = get_robot("nao")
    loop = build_closed_loop(make_scenario("nao", "tde", duration=1.0))
    inertia = nao.joint_inertia(loop.plant, loop.plan, loop.terrain)
    servo = nao.servo
    return clamped_speed(inertia, servo.kp_vector(loop.joint_names), servo.kd,
                         nao.effort_limits(loop.plant), period or nao.period)


def transformer_walks(transformer, names=None, plans=("straight", "right", "kicks"), seed=0,
                      duration=14.0):
    """Per law (``names``, default every registered one) and plan: each at its NAO defaults
    with the :class:`~smclab.diagrams.transmission.TransformerOptions` ``transformer``, on
    carpet ``seed``. Rows ``{law, plan, fall_time (s, None: walked), mrse (rad), chattering
    (N m/s)}``, both measures after :data:`TRANSIENT` (to the fall where it falls)."""
    options = NaoOptions(transformer=transformer)
    rows = []
    for law in names or list(laws()):
        for plan in plans:
            result = run("nao", law, scenario=plan, seed=seed, duration=duration,
                         options=options, progress=False)
            rows.append({"law": law, "plan": plan,
                         "fall_time": result.fall_time if result.fell else None,
                         "mrse": mrse(result, TRANSIENT),
                         "chattering": chattering_index(result, TRANSIENT)})
    return rows
