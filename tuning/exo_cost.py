"""The exo paper's eq. 6 as a tuning cost: an exo walk with candidate gains and trunk pitch.

Like :class:`~smclab.tuning.tracking_cost.TrackingCost`, :class:`ExoCost` is a small frozen
dataclass that pickles by value to a worker, which rebuilds the walk there.
"""

import dataclasses
import functools

import numpy as np

from smclab.analysis.walk import plant_weight
from smclab.diagrams import get_robot, make_scenario, run
from smclab.systems.controllers.registry import get_law
from smclab.tuning import eq6
from smclab.tuning.eq6 import FALL_COST_PER_SECOND, ZMP_MIN_NORMAL_FORCE
from smclab.tuning.gain_profiles import scaled_gain
from smclab.tuning.neighbourhood import check_figures, round_figures
from smclab.tuning.rules import project_sum_limits, sum_limits
from smclab.tuning.tracking_cost import DEFAULT_DURATION, TrackingCost, search_bounds

__all__ = ["FALL_COST_PER_SECOND", "TORSO_NAMES", "ZMP_MIN_NORMAL_FORCE", "ExoCost",
           "body_weight", "default_torso", "eq6_cost", "eq6_terms", "exo_cost"]


TORSO_NAMES = ("offset", "amplitude", "phase")

@functools.cache
def body_weight(setup="exo"):
    """The robot's weight ``m g`` (N), from its kinematics plant (computed once per process)."""
    return plant_weight(get_robot(setup).kinematics_plant())


def eq6_terms(result, theta_desired, duration, min_normal=ZMP_MIN_NORMAL_FORCE):
    """:func:`smclab.tuning.eq6.eq6_terms` of an exo walk at the exo's :func:`body_weight`:
    eq. 6, its parts, and the ZMP samples it skipped (normal force under ``min_normal`` of the
    weight, or no ZMP)."""
    return eq6.eq6_terms(result, theta_desired, duration, body_weight("exo"), min_normal)


def eq6_cost(result, theta_desired, duration, min_normal=ZMP_MIN_NORMAL_FORCE):
    """The exo paper's eq. 6 on a walk (the ``cost`` of :func:`eq6_terms`)."""
    return eq6_terms(result, theta_desired, duration, min_normal)["cost"]


@dataclasses.dataclass(frozen=True)
class ExoCost:
    """Eq. 6 of the exo paper (:func:`eq6_cost`) for an exo walk with candidate gains and
    trunk pitch parameters.

    ``x`` holds the gains ``names`` then the torso parameters ``torso_names`` (their other
    values and the gains not named are the exo's defaults). A gain the exo's defaults set per
    joint (SMC's ``k``, ASTSMC's ``mu``) is searched as its mean over the joints: ``x`` scales
    the default profile, ``gain_j = default_j * x / mean(default)``, so the per-joint ratios
    the defaults were chosen with (lighter ankles) are kept, and ``x`` at :meth:`default_x`
    is exactly the defaults; the gains class's search box bounds that mean. The walk lasts
    ``duration`` s under ``disturbance`` percent with the controller's model
    ``model_mass_error`` off, the law on ``backend`` (``None``: its default), on the exo's
    ``scenario`` (``None``: the flat-footed gait; ``"huang"``: the paper's Fig. 1 gait, whose
    law's model follows the contacts). ``figures`` (``None``: full precision) rounds every
    searched gain and torso parameter to that many significant figures before the walk
    (:func:`~smclab.tuning.neighbourhood.round_figures`). Picklable (plain fields), like
    :class:`TrackingCost`.
    """

    controller: str
    names: tuple
    torso_names: tuple = TORSO_NAMES
    duration: float = DEFAULT_DURATION
    disturbance: float = 0.0
    model_mass_error: float = 0.2
    seed: int = 0
    backend: str | None = None
    scenario: str | None = None
    figures: int | None = None

    @property
    def gains_class(self):
        """The controller's gains dataclass."""
        return get_robot("exo").gains_class(self.controller)

    @property
    def all_names(self):
        """Names of the entries of ``x``, in order."""
        return tuple(self.names) + tuple(f"torso_{n}" for n in self.torso_names)

    def bounds(self):
        """``(lower, upper)``: the gains' box (the exo's own where its ``robot.yaml`` states
        one, else the gains class's ``BOUNDS``) then the torso's."""
        from smclab.planning.exo.torso import TorsoTrajectory

        lower, upper = search_bounds(get_robot("exo"), self.controller, self.names)
        box = np.array([TorsoTrajectory.BOUNDS[n] for n in self.torso_names]).reshape(-1, 2)
        return np.concatenate([lower, box[:, 0]]), np.concatenate([upper, box[:, 1]])

    def split(self, x):
        """``(gains, torso)`` for vector ``x`` (``ValueError`` for an invalid candidate), the
        gains projected onto the exo's ``tuning.sum_limits`` rules
        (:func:`~smclab.tuning.rules.project_sum_limits`)."""
        x = np.asarray(x, dtype=float).ravel()
        k = len(self.names)
        if x.size != k + len(self.torso_names):
            raise ValueError(f"expected {k + len(self.torso_names)} values for "
                             f"{', '.join(self.all_names)}, got {x.size}")
        base = get_robot("exo").gains(self.controller)
        gains = base.replace(**{n: scaled_gain(getattr(base, n), v, self.figures)
                                for n, v in zip(self.names, x[:k])})
        gains = project_sum_limits(sum_limits(get_robot("exo"), self.controller), gains)
        torso = dataclasses.replace(default_torso(), **{
            n: round_figures(float(v), self.figures) for n, v in zip(self.torso_names, x[k:])})
        return gains, torso

    def gains(self, x):
        """The gain set for vector ``x``."""
        return self.split(x)[0]

    def default_x(self):
        """``x`` at the exo's default gains (a per-joint gain as its mean) and the gait's
        default torso."""
        torso = default_torso()
        base = get_robot("exo").gains(self.controller)
        return np.concatenate([base.to_vector(self.names),
                               [getattr(torso, n) for n in self.torso_names]])

    def evaluate_terms(self, gains=None, torso=None):
        """:func:`eq6_terms` of one walk with ``gains`` (default: the exo's, per joint as they
        are) and ``torso`` (default: the gait's)."""
        torso = default_torso() if torso is None else torso
        result = run(self.walk(gains, torso), progress=False)
        return eq6_terms(result, torso, self.duration)

    def run_scenario(self, x):
        """The :class:`~smclab.diagrams.scenario.Scenario` the cost walks at vector ``x``."""
        return self.walk(*self.split(x))

    def walk(self, gains=None, torso=None):
        """The :class:`~smclab.diagrams.scenario.Scenario` of :meth:`evaluate_terms`' walk."""
        from smclab.diagrams.robots.exo import ExoOptions

        torso = default_torso() if torso is None else torso
        return make_scenario("exo", self.controller, gains, options=ExoOptions(torso=torso),
                             duration=self.duration, disturbance=self.disturbance,
                             seed=self.seed, model_mass_error=self.model_mass_error,
                             backend=self.backend, scenario=self.scenario)

    def evaluate(self, gains=None, torso=None):
        """Eq. 6 of one walk (the ``cost`` of :meth:`evaluate_terms`)."""
        return self.evaluate_terms(gains, torso)["cost"]

    def details(self, x):
        """:func:`eq6_terms` of the walk at vector ``x`` (the cost, its parts, the skipped ZMP
        samples, whether and when it fell)."""
        return self.evaluate_terms(*self.split(x))

    def outcome(self, x):
        """``(eq. 6, fell)`` of the walk at vector ``x``: its cost and whether it fell (what
        a falls-first robust aggregate ranks by, :mod:`smclab.tuning.robust`)."""
        terms = self.details(x)
        return terms["cost"], terms["fell"]

    def __call__(self, x):
        return self.evaluate(*self.split(x))

    safe = TrackingCost.safe

    def safe_default(self):
        """:meth:`evaluate` at the defaults, ``inf`` where it raises or diverges."""
        try:
            value = float(self.evaluate())
        except Exception:  # noqa: BLE001 - a diverging walk just costs inf
            return float("inf")
        return value if np.isfinite(value) else float("inf")

    def describe(self):
        """JSON-friendly description (stored in checkpoints and ``result.json``)."""
        described = {"setup": "exo", "controller": self.controller, "gains": list(self.names),
                     "torso": list(self.torso_names), "duration": self.duration,
                     "disturbance": self.disturbance,
                     "model_mass_error": self.model_mass_error, "seed": self.seed,
                     "backend": self.backend, "cost": "exo paper eq. 6",
                     "zmp_min_normal_force": ZMP_MIN_NORMAL_FORCE,
                     "per_joint": "default profile scaled to the searched mean"}
        # Named only off the flat gait: a flat-gait description (a checkpoint's identity)
        # carries no scenario, so checkpoints written without one still resume.
        if self.scenario is not None:
            described["scenario"] = self.scenario
        if self.figures is not None:  # likewise: named only when the gains are rounded
            described["figures"] = self.figures
        return described


def default_torso():
    """The gait's default trunk pitch reference (``plan_gait``'s, at the step period)."""
    from smclab.planning.exo.gait import GaitParameters
    from smclab.planning.exo.torso import TorsoTrajectory

    return TorsoTrajectory(period=GaitParameters().step_period)


def exo_cost(controller, names=None, *, duration=DEFAULT_DURATION, torso=TORSO_NAMES,
             disturbance=0.0, model_mass_error=0.2, seed=0, backend=None, scenario=None,
             figures=None):
    """A validated :class:`ExoCost` (``names`` default: the gains class's ``TUNABLE``;
    ``scenario``: one of the exo's, ``None`` for the flat-footed gait; ``figures``: the
    significant figures every searched value is rounded to, ``None`` for none).

    Raises
    ------
    ValueError
        For an unknown controller, gain or torso name, a repeated name, a bad
        ``tuning.sum_limits`` rule, a bad horizon, a negative or non-finite disturbance, an
        unknown backend, an unknown scenario or a ``figures`` under 1.
    """
    from smclab.planning.exo.torso import TorsoTrajectory
    from smclab.systems.controllers.registry import BACKENDS

    gains_class = get_robot("exo").gains_class(get_law(controller).name)
    names = tuple(gains_class.TUNABLE if names is None else names)
    torso = tuple(torso)
    if not names and not torso:
        raise ValueError("nothing to tune")
    if len(set(names)) != len(names) or len(set(torso)) != len(torso):
        raise ValueError(f"names repeat: {', '.join(names + torso)}")
    search_bounds(get_robot("exo"), get_law(controller).name, names)
    sum_limits(get_robot("exo"), get_law(controller).name)  # a bad rule: ValueError naming it
    unknown = [n for n in torso if n not in TorsoTrajectory.BOUNDS]
    if unknown:
        raise ValueError(f"unknown torso parameter(s) {', '.join(unknown)}; valid: "
                         f"{', '.join(TorsoTrajectory.BOUNDS)}")
    duration = float(duration)
    if not (np.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be finite and > 0, got {duration!r}")
    if backend is not None and backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; valid: {', '.join(BACKENDS)}")
    try:
        disturbance = float(disturbance)
    except (TypeError, ValueError):
        raise ValueError(f"disturbance must be a number, got {disturbance!r}") from None
    if not (np.isfinite(disturbance) and disturbance >= 0):
        raise ValueError(f"disturbance must be finite and >= 0 (percent), got {disturbance!r}")
    scenario = get_robot("exo").check_scenario(scenario)  # ValueError naming the valid ones
    return ExoCost(controller, names, torso, duration, disturbance,
                   float(model_mass_error), int(seed), backend, scenario,
                   check_figures(figures))
