"""The tracking cost of a run: the arm paper's eq. 12 (MRSE) with candidate gains, for the
robots whose ``robot.yaml`` names ``mrse`` (the arm, the UR5e) or ``walk`` (the NAO).

A cost is a small frozen dataclass (controller name, gain names, horizon), so it pickles by
value to a process pool or a Dask worker, which rebuilds the diagram there. Gain names and their
search box come from the gains dataclass (``BOUNDS``, ``TUNABLE``), the box from the robot's
``robot.yaml`` where it states one (:func:`search_bounds`: the gains classes' boxes are their
papers', the arm paper's Table 2; a robot whose defaults lie outside them, the exo's twisting
near its 250-300 N m effort limits, states its own, so a search from its defaults starts
inside it).
"""

import dataclasses

import numpy as np

from smclab.analysis.metrics import mrse
from smclab.diagrams import build_closed_loop, get_robot, make_scenario, simulate
from smclab.systems.controllers.registry import get_law, laws
from smclab.tuning.gain_profiles import scaled_gain
from smclab.tuning.neighbourhood import check_figures

DEFAULT_DURATION = 10.0

#: How many times a run of a robot that cannot fall is checked for divergence while it runs.
#: ``simulate`` checks every logged sample once the run ends, so a check only stops a diverging
#: candidate early, and each one is Python between two ``AdvanceTo`` calls.
RUN_CHECKS = 10

__all__ = ["DEFAULT_DURATION", "RUN_CHECKS", "TrackingCost", "check_robot_bounds",
           "search_bounds", "tracking_cost"]


def check_robot_bounds(robot):
    """``ValueError`` naming the robot, law and gain of a box in ``robot.yaml``'s
    ``tuning.bounds`` that names an unregistered law or a gain its gains class has no box
    for (its shape is checked when the file is read)."""
    for law, gains in robot.data.tuning.bounds.items():
        if law not in laws():
            raise ValueError(f"{robot.name} robot.yaml: tuning.bounds names unknown law "
                             f"{law!r}; valid: {', '.join(laws())}")
        valid = robot.gains_class(get_law(law).name).BOUNDS
        unknown = [g for g in gains if g not in valid]
        if unknown:
            raise ValueError(f"{robot.name} robot.yaml: tuning.bounds.{law} names unknown "
                             f"gain(s) {', '.join(unknown)}; valid: {', '.join(valid)}")


def search_bounds(robot, controller, names):
    """``(lower, upper)`` arrays of the search box of gains ``names`` of law ``controller``
    on ``robot`` (a :class:`~smclab.diagrams.robots.base.Robot`): the robot's box where its
    ``robot.yaml`` states one, else the gains class's ``BOUNDS``.

    Raises
    ------
    ValueError
        For a gain without a box, or a robot box that :func:`check_robot_bounds` refuses.
    """
    check_robot_bounds(robot)
    lower, upper = robot.gains_class(controller).bounds(names)
    own = robot.data.tuning.bounds.get(controller, {})
    for i, name in enumerate(names):
        if name in own:
            lower[i], upper[i] = own[name]
    return np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)


@dataclasses.dataclass(frozen=True)
class TrackingCost:
    """MRSE (the arm paper's eq. 12) of a run of ``setup`` with the candidate gains.

    The tuning cost of a robot whose ``robot.yaml`` names ``mrse`` (the arm, the UR5e) or
    ``walk`` (the NAO: the same tracking error, ``inf`` when the walk falls).

    Calling it with a vector ``x`` sets the gains ``names`` to ``x`` (the others keep their
    defaults, the paper's), simulates ``duration`` seconds and returns the MRSE over the
    samples at ``t >= t_start``. A candidate the gains class rejects (e.g. twisting's
    ``c1 <= c2``) raises ``ValueError`` and a run that blows up raises ``SimulationDiverged``;
    :func:`smclab.tuning.pso.minimize` and :func:`smclab.tuning.harmony.minimize` count either
    as ``inf`` and record its type. Use :meth:`safe` for a cost that returns ``inf`` itself.

    Attributes
    ----------
    controller : str
        Any registered law.
    names : tuple of str
        The tuned gains, in vector order.
    duration : float
        Simulated seconds per evaluation.
    t_start : float
        MRSE window start (0: every sample, as eq. 12).
    setup : str
        The robot.
    plan : str
        The robot's plan (``""``: its default).
    seed : int
        The scenario's seed (its noise, disturbance and terrain draws).
    figures : int or None
        The significant figures each searched gain is rounded to before the run (``None``:
        full precision).
    """

    controller: str
    names: tuple
    duration: float = DEFAULT_DURATION
    t_start: float = 0.0
    setup: str = "arm"
    plan: str = ""
    seed: int = 0
    figures: int | None = None

    @property
    def gains_class(self):
        """The controller's gains dataclass."""
        return get_robot(self.setup).gains_class(self.controller)

    def bounds(self):
        """``(lower, upper)`` of the tuned gains (the robot's box, else the gains class's
        ``BOUNDS``: :func:`search_bounds`)."""
        return search_bounds(get_robot(self.setup), self.controller, self.names)

    def gains(self, x):
        """The gain set for vector ``x`` (raises ``ValueError`` for an invalid one): each
        searched value scales the robot's default per-joint profile to that mean (a scalar
        default is replaced)."""
        x = np.asarray(x, dtype=float).ravel()
        if x.size != len(self.names):
            raise ValueError(f"expected {len(self.names)} values for {', '.join(self.names)}, "
                             f"got {x.size}")
        base = get_robot(self.setup).gains(self.controller)
        return base.replace(**{n: scaled_gain(getattr(base, n), v, self.figures)
                                for n, v in zip(self.names, x)})

    def run_scenario(self, x):
        """The :class:`~smclab.diagrams.scenario.Scenario` the cost runs at vector ``x``."""
        return make_scenario(self.setup, self.controller, self.gains(x),
                             duration=self.duration, scenario=self.plan or None, seed=self.seed)

    def run(self, x):
        """The :class:`~smclab.diagrams.result.RunResult` of the run at vector ``x`` (checked
        :data:`RUN_CHECKS` times while it runs, a walker at its fall test's period)."""
        loop = build_closed_loop(self.run_scenario(x))
        checks = None if loop.robot.is_walker else self.duration / RUN_CHECKS
        return simulate(loop, progress=False, check_period=checks)

    def __call__(self, x):
        result = self.run(x)
        if result.fell:
            return float("inf")
        return mrse(result, self.t_start)

    def details(self, x):
        """``{"cost", "fell", "fall_time"}`` of the run at vector ``x``."""
        result = self.run(x)
        return {"cost": float("inf") if result.fell else float(mrse(result, self.t_start)),
                "fell": bool(result.fell),
                "fall_time": float(result.fall_time) if result.fell else None}

    def safe(self, x):
        """Like calling it, but ``inf`` for a candidate that raises or diverges."""
        try:
            value = float(self(x))
        except Exception:  # noqa: BLE001 - an invalid or diverging candidate just costs inf
            return float("inf")
        return value if np.isfinite(value) else float("inf")

    def describe(self):
        """JSON-friendly description (stored in checkpoints and ``result.json``)."""
        described = {"setup": self.setup, "controller": self.controller,
                     "gains": list(self.names), "duration": self.duration,
                     "t_start": self.t_start}
        if self.plan:
            described["plan"] = self.plan
        if self.seed:  # named only off seed 0, so checkpoints written without one resume
            described["seed"] = self.seed
        if self.figures is not None:
            described["figures"] = self.figures
        return described


def tracking_cost(setup, controller, names=None, *, duration=DEFAULT_DURATION, t_start=0.0,
                  plan=None, figures=None):
    """A validated :class:`TrackingCost`.

    Parameters
    ----------
    setup : str
        The robot.
    controller : str
        Any registered law.
    names : sequence of str, optional
        Gains to tune (default: the gains class's ``TUNABLE``, the paper's).
    duration : float
        Seconds simulated per evaluation, finite and > 0.
    t_start : float
        MRSE window start, in ``[0, duration)``.
    plan : str, optional
        The robot's plan (default: its own).
    figures : int, optional
        Significant figures each searched gain is rounded to (default: full precision).

    Raises
    ------
    ValueError
        For an unknown controller or gain name, a repeated name, a bad horizon or a
        ``figures`` under 1.
    """
    robot = get_robot(setup)
    gains_class = robot.gains_class(get_law(controller).name)
    names = tuple(gains_class.TUNABLE if names is None else names)
    if not names:
        raise ValueError(f"no gains to tune for {controller} on {setup}; name them (--gains)")
    if len(set(names)) != len(names):
        raise ValueError(f"gain names repeat: {', '.join(names)}")
    search_bounds(robot, get_law(controller).name, names)  # unknown names: ValueError
    duration, t_start = float(duration), float(t_start)
    if not (np.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be finite and > 0, got {duration!r}")
    ceiling = robot.max_duration
    if duration > ceiling:  # else every candidate would be refused, one by one
        raise ValueError(f"--duration must be at most {ceiling:g} s per run, got {duration:g}")
    if not (np.isfinite(t_start) and 0 <= t_start < duration):
        raise ValueError(f"t_start must be in [0, duration), got {t_start!r}")
    plan = robot.check_scenario(plan) or ""
    return TrackingCost(controller, names, duration, t_start, setup, plan,
                        figures=check_figures(figures))


#: Torso (trunk pitch) parameters ``ExoCost`` can tune, with their search box
#: (``planning.exo.torso.TorsoTrajectory.BOUNDS``).
