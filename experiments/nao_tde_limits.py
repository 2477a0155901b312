"""What limits TDE on the NAO, in numbers: the report lines of :mod:`smclab.experiments.nao_tde`.

Three views of the same walk: what eq. 12 asks of the switching term per tick; what the servo's
pull over a hold costs; and the stiffness the law has at all. With the alternative pairing the
estimate telescopes (``tests/test_tde_sliding_mode.py``): ``tau_k = tau(-delta) + Abar
sum_j u_j - (Abar / delta)(v_k - v_0)``, a PD with ``Kd = Abar / delta`` and ``Kp = beta Abar /
delta`` on the summed error rate, plus the summed switching term (eq. 7's pairing, the same with
the velocity one tick older). Eq. 4 bounds ``Abar`` by about twice the lightest inertia the
joint sees, so that stiffness is bounded too, whatever the period.
"""

import functools

import numpy as np

from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run
from smclab.systems.controllers import TdeSmcGains

__all__ = ["TRANSIENT", "abar_ratios", "body_stiffness", "eq12_k2", "equivalent_pd",
           "servo_matched_beta", "stock_torque_steps", "torque_steps", "why_lines"]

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


def why_lines(pd, limits, inertia, fast_inertia, scales=(0.5, 1.0), fast_period=1e-3):
    """Report lines from the stock-PD run ``pd`` (10 ms), the effort ``limits`` and the TDE
    law's joint inertias at 10 ms (``inertia``) and at ``fast_period`` (``fast_inertia``);
    ``scales``: the ``abar_model`` values compared (at 10 ms and at ``fast_period``)."""
    median, p95 = torque_steps(pd)
    nao = get_robot("nao")
    kp = nao.servo.kp_vector(pd.joint_names)
    speed = np.percentile(np.abs(pd.v[pd.time > TRANSIENT]), 95, axis=0)
    pull = kp * speed * nao.period / 2
    paper = TdeSmcGains()
    model = scales[0] * inertia
    slow_kp, slow_kd = equivalent_pd(model, nao.period)
    fast_kp, fast_kd = equivalent_pd(scales[1] * fast_inertia, fast_period)
    paper_kp, _ = equivalent_pd(paper.abar, nao.period)
    matched = kp * fast_period / (scales[1] * fast_inertia)
    stiffest = max(float(np.max(slow_kp)), float(np.max(fast_kp)), float(paper_kp))
    softer = (f"at the paper's beta the law is softer than the stock servo on every joint at "
              f"both periods (stiffest {stiffest:.0f} N m/rad against the servo's "
              f"{kp.min():g}-{kp.max():g})." if stiffest < kp.min() else
              f"at the paper's beta the law is as stiff as {stiffest:.0f} N m/rad, against the "
              f"stock servo's {kp.min():g}-{kp.max():g}.")
    return [
        "Eq. 12 asks `K2 Abar > |Delta H|`. Under the stock servo the joint torques of this "
        f"walk change by {median.min():.2f} to {median.max():.2f} N m per 10 ms (median over "
        f"joints' ticks; 95th percentile {p95.min():.2f} to {p95.max():.2f}), and `Delta H` "
        "changes alike. The switching term gives `K2 Abar` per tick at small sigma: "
        f"{paper.k2 * paper.abar:.3f} N m with the paper's Abar, {paper.k2 * model.min():.3f} "
        f"to {paper.k2 * model.max():.3f} N m with the model's; it only grows (up to `1/d` = "
        "100 times) once |sigma| is of order 1 rad/s, i.e. once the error is already large.",
        "",
        "Behind the transformer the servo returns the law's torque at each sample, then pulls "
        "the joint back to the sampled position over the hold: moving at `v` costs about "
        "`Kp |v| delta / 2` of torque on average over a hold. At the walk's joint speeds (95th "
        f"percentile {speed.min():.2f} to {speed.max():.2f} rad/s) that is "
        f"{pull.min():.2f} to {pull.max():.2f} N m against effort limits of "
        f"{limits.min():.2f}-{limits.max():.2f} N m; at a 1 ms period the hold is one plant "
        "step and there is no pull (the period study below has both).",
        "",
        "The law's stiffness: with the alternative pairing TDE is a PD, `Kp = beta Abar / "
        "delta`, `Kd = Abar / delta` (plus the summed switching term). The paper's Abar at "
        f"10 ms gives Kp = {paper_kp:.2f} N m/rad; the model Abar ({scales[0]:g} A_i) at 10 ms "
        f"Kp = {slow_kp.min():.0f}-{slow_kp.max():.0f} N m/rad, Kd = {slow_kd.min():.1f}-"
        f"{slow_kd.max():.1f} N m s/rad; {scales[1]:g} A_i at {1e3 * fast_period:g} ms Kp = "
        f"{fast_kp.min():.0f}-{fast_kp.max():.0f}, Kd = {fast_kd.min():.1f}-"
        f"{fast_kd.max():.1f}. The stock servo has Kp = {kp.min():g}-{kp.max():g} and Kd = "
        f"{nao.servo.kd:g}. Leaning over its ankles, the whole robot's gravity gives "
        f"{body_stiffness():.1f} N m/rad; the law's `Kd / Kp = 1 / beta` = "
        f"{1e3 / paper.beta:.0f} ms makes every joint error decay that slowly. Eq. 4 caps "
        "Abar near twice the lightest inertia the joint sees; "
        + softer +
        " The non-paper variant below sets beta "
        "per joint so that Kp is the stock servo's, `beta_i = Kp_i delta / Abar_i`: "
        f"{matched.min():.0f}-{matched.max():.0f} with {scales[1]:g} A_i at "
        f"{1e3 * fast_period:g} ms; and K2 per joint so that eq. 12 holds at the 95th "
        "percentile above (`K2_i Abar_i` = that step, scaled to the law's period)."]
