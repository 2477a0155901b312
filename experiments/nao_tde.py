"""The NAO paper's TDE variants (its section 5): what is compared with the stock servo.

:data:`VARIANTS` (keyed by stable ids; :data:`LABELS` are what the report prints): the stock
servo (``pd``: ``q_cmd = q_d``) and the TDE law through the torque-to-position transformer at
the paper's gains (``Abar = 0.001``), at the model-derived ``Abar`` (``abar_model = 0.5``, see
:class:`~smclab.systems.controllers.tde_sliding_mode.TdeSmcGains`) with eq. 7's pairing, the
same with the alternative pairing ``(v(t) - v(t - delta)) / delta``, that pairing with
``abar_model = 1``, and :data:`STIFF`, not the paper's: its ``beta`` makes the law the PD of
the stock servo's stiffness it telescopes into and its ``K2`` meets eq. 12 at the tail of the
stock walk's torque steps (rules, not a search: :func:`variant_gains`). The runs are
``experiments/studies/nao.yaml``, whose ``tde_stiff`` gains are :func:`variant_gains` at each
run's period, every variant's gains over the paper's (``gains_preset: paper``: the NAO's
default TDE is not the paper's); :func:`kick_recovery` is one of the study's measures.
"""

import numpy as np

from smclab.diagrams.robots.nao import KICK
from smclab.experiments import nao_tde_limits as tde_limits
from smclab.experiments.nao_tde_limits import abar_ratios

__all__ = ["FIGURE_JOINTS", "LABELS", "STIFF", "STIFF_PERIOD", "VARIANTS", "VARIANT_PERIODS",
           "kick_recovery", "variant_gains"]

#: Variant id -> (law, gains overrides over the paper's gains, the NAO's ``gains_preset:
#: paper``): what is compared. The ids are stable keys (the study's run ids start with them);
#: :data:`LABELS` holds what the report prints.
VARIANTS = {
    "pd": ("pd", None),
    "tde_paper": ("tde", {}),
    "tde_model": ("tde", {"abar_model": 0.5}),
    "tde_model_alt": ("tde", {"abar_model": 0.5, "current_acceleration": 1.0}),
    # The largest model Abar the alternative pairing's estimate loop bears (r < 2 on the
    # lightest joints).
    "tde_model_c1_alt": ("tde", {"abar_model": 1.0, "current_acceleration": 1.0}),
    # Not the paper's: the c=1 alternative-pairing variant with, per joint, the sliding slope
    # at which the law telescopes into a PD of the stock servo's stiffness
    # (:func:`~smclab.experiments.nao_tde_limits.servo_matched_beta`) and the reaching gain
    # that meets eq. 12 at the 95th percentile of the stock walk's torque change per tick
    # (``eq12_k2``), both derived for the run's period (:func:`variant_gains`).
    "tde_stiff": ("tde", {"abar_model": 1.0, "current_acceleration": 1.0}),
}
#: Variant id -> its label in the report.
LABELS = {
    "pd": "PD (stock servo)",
    "tde_paper": "TDE, paper Abar",
    "tde_model": "TDE, model Abar",
    "tde_model_alt": "TDE, model Abar, v(t)-v(t-d)",
    "tde_model_c1_alt": "TDE, model Abar c=1, v(t)-v(t-d)",
    "tde_stiff": "TDE, servo-stiffness beta, eq. 12 K2, c=1, v(t)-v(t-d) (not the paper's)",
}
#: The id of the non-paper stiff variant.
STIFF = "tde_stiff"
#: The controller period of :data:`STIFF` (s).
STIFF_PERIOD = 0.002
#: Variant id -> controller period (s), where a variant does not run at the NAO's 10 ms.
VARIANT_PERIODS = {STIFF: STIFF_PERIOD}
#: The joints of the NAO paper's figs. 4-15.
FIGURE_JOINTS = ("LHipPitch", "LKneePitch", "RKneePitch", "RAnklePitch", "RHipRoll")


def variant_gains(label, period=None):
    """``(law, gains overrides)`` of variant ``label`` at the controller ``period`` (s; default
    the variant's own, :data:`VARIANT_PERIODS`, else 10 ms): :data:`STIFF`'s ``beta`` is
    derived for the period."""
    law, gains = VARIANTS[label]
    if label == STIFF:
        period = period or VARIANT_PERIODS[label]
        abar = gains["abar_model"] * abar_ratios(period)[0]
        gains = dict(gains, beta=tde_limits.servo_matched_beta(period, gains["abar_model"]),
                     k2=tde_limits.eq12_k2(period, abar))
    return law, gains


def kick_recovery(result, kick_times=KICK["times"], before=1.0, hold=0.5):
    """Seconds after each kick until the joint error settles back, per kick.

    ``r(t) = ||q(t) - q_d(t)||`` over the joints; the band is the largest ``r`` over the
    ``before`` seconds preceding the kick. The recovery time is 0 if ``r`` stays inside the
    band for the second after the kick; otherwise the first instant after ``r``'s peak (in
    that second) from which ``r`` stays inside the band for ``hold`` seconds. ``None`` where
    the run ended (or fell) first.
    """
    t = result.time
    r = np.linalg.norm(result.error, axis=1)
    out = []
    for kick in kick_times:
        ahead, response = (t >= kick - before) & (t < kick), (t >= kick) & (t <= kick + 1.0)
        if not ahead.any() or t[-1] < kick + 1.0:
            out.append(None)
            continue
        band = float(r[ahead].max())
        if np.all(r[response] <= band):
            out.append(0.0)
            continue
        peak = np.flatnonzero(response)[np.argmax(r[response])]
        settle = None
        for k in range(peak, t.size):
            if t[k] + hold > t[-1]:
                break
            if np.all(r[(t >= t[k]) & (t <= t[k] + hold)] <= band):
                settle = float(t[k] - kick)
                break
        out.append(settle)
    return out
