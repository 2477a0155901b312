"""Plant factories: our URDFs parsed into ``MultibodyPlant`` s set up by ``MultibodyPlantConfig``.

Each ``make_*_plant`` returns a finalized plant. Given a ``builder`` it adds the plant and a
scene graph through Drake's ``AddMultibodyPlant`` (what the simulated diagrams use: contact
needs the scene graph); without one it returns a bare plant with the same configuration
applied (``ApplyMultibodyPlantConfig``), for nominal models and offline kinematics. Discrete
plants use Drake's SAP solver through its lagged contact approximation, which is also what
supports the NAO's hip yaw-pitch coupler constraint.
"""

import math

from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    ApplyMultibodyPlantConfig,
    MultibodyPlant,
    MultibodyPlantConfig,
)
from pydrake.systems.framework import DiagramBuilder

from smclab.models import configure_parser, model_url
from smclab.models.terrain import add_carpet, add_flat_ground

__all__ = ["SAP_APPROXIMATIONS", "check_time_step", "make_arm_plant", "make_exo_plant",
           "make_fixed_base_plant", "make_nao_plant", "plant_config"]


#: The discrete contact approximations of Drake's SAP solver (``MultibodyPlantConfig``'s
#: ``discrete_contact_approximation``); TAMSI, Drake's other one, takes no constraints.
SAP_APPROXIMATIONS = ("lagged", "similar", "sap")


def plant_config(time_step, sampled_outputs=True, approximation="lagged",
                 near_rigid_threshold=1.0):
    """The ``MultibodyPlantConfig`` of every smclab plant: ``time_step`` s, SAP (``approximation``,
    one of :data:`SAP_APPROXIMATIONS`; every robot's: lagged), point contact (every contact of
    ours is a sphere on a half space or a box; Drake's default hydroelastic-with-fallback gives
    the same forces here and costs more), SAP's near-rigid threshold ``near_rigid_threshold``
    (Drake's default, 1, every robot's).

    ``sampled_outputs`` is Drake's ``use_sampled_output_ports``. True (Drake's default, every
    smclab robot's): the step is an unrestricted update that also stores the step's reaction
    forces and contact results for the output ports, and Drake's simulator applies it before
    the discrete updates of the same instant, so a hold sampling then reads the state the step
    produced. False: the step is a discrete update applied together with the others from the
    state before it, and the outputs are computed from the state when read
    (``benchmarks/bench_contact.py`` times both, and the approximations and thresholds).

    Raises
    ------
    ValueError
        For a ``sampled_outputs`` that is not a bool, an approximation not of
        :data:`SAP_APPROXIMATIONS` (TAMSI among them: the NAO's coupler constraint needs SAP)
        or a threshold that is not finite and >= 0.
    """
    if not isinstance(sampled_outputs, bool):
        raise ValueError(f"sampled_outputs must be True or False, got {sampled_outputs!r}")
    if approximation not in SAP_APPROXIMATIONS:
        raise ValueError(f"approximation must be one of {', '.join(SAP_APPROXIMATIONS)} (SAP's; "
                         f"constraints need SAP), got {approximation!r}")
    if isinstance(near_rigid_threshold, bool) or not isinstance(near_rigid_threshold,
                                                                (int, float)) \
            or not (math.isfinite(near_rigid_threshold) and near_rigid_threshold >= 0):
        raise ValueError(f"near_rigid_threshold must be finite and >= 0, got "
                         f"{near_rigid_threshold!r}")
    return MultibodyPlantConfig(time_step=float(time_step),
                                discrete_contact_approximation=approximation,
                                contact_model="point", use_sampled_output_ports=sampled_outputs,
                                sap_near_rigid_threshold=float(near_rigid_threshold))


def check_time_step(time_step, name="time_step", *, discrete=False):
    """``time_step`` as a float: finite and >= 0 (0: a continuous plant), or > 0 if
    ``discrete``; else ``ValueError`` naming ``name`` (Drake would abort the process)."""
    try:
        value = float(time_step)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number of seconds, got {time_step!r}") from None
    if not math.isfinite(value) or value < 0 or (discrete and value == 0):
        raise ValueError(f"{name} must be finite and {'> 0' if discrete else '>= 0'} s, got "
                         f"{time_step!r}")
    return value


def _check_builder(builder):
    if builder is not None and not isinstance(builder, DiagramBuilder):
        raise ValueError(f"builder must be a DiagramBuilder or None, got "
                         f"{type(builder).__name__}")


def _new_plant(time_step, builder, sampled_outputs=True, **solver):
    _check_builder(builder)
    config = plant_config(check_time_step(time_step), sampled_outputs, **solver)
    if builder is not None:
        return AddMultibodyPlant(config, builder)[0]
    plant = MultibodyPlant(config.time_step)
    ApplyMultibodyPlantConfig(config, plant)
    return plant


def make_arm_plant(time_step=1e-3, builder=None):
    """``arm3.urdf`` with its base welded to the world (the arm paper's 3R arm)."""
    plant = _new_plant(time_step, builder)
    configure_parser(Parser(plant)).AddModels(url=model_url("arm/arm3.urdf"))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base"))
    plant.Finalize()
    return plant


def make_fixed_base_plant(urdf, time_step=1e-3, builder=None):
    """The URDF file ``urdf`` with its root link welded to the world (a fixed-base arm)."""
    plant = _new_plant(time_step, builder)
    (model,) = configure_parser(Parser(plant)).AddModels(str(urdf))
    root = plant.get_body(plant.GetBodyIndices(model)[0])
    plant.WeldFrames(plant.world_frame(), root.body_frame())
    plant.Finalize()
    return plant


def make_exo_plant(time_step=1e-3, builder=None, ground=True, slope=None):
    """``exo7.urdf`` (planar floating base: x, z, pitch), on flat ground at z = 0 if ``ground``
    (along ``slope``, a :class:`~smclab.models.terrain.Slope`, if given).

    Raises
    ------
    ValueError
        For a bad ``time_step`` or ``builder``, or ``ground`` without a ``builder`` (the scene
        graph holds the ground's geometry).
    """
    if not isinstance(ground, bool):
        raise ValueError(f"ground must be True or False, got {ground!r}")
    _check_builder(builder)
    if ground and builder is None:
        raise ValueError("ground needs a builder (the scene graph holds its geometry); pass "
                         "builder= or ground=False")
    plant = _new_plant(time_step, builder)
    configure_parser(Parser(plant)).AddModels(url=model_url("exo/exo7.urdf"))
    if ground:
        add_flat_ground(plant, slope=slope)
    plant.Finalize()
    return plant


def make_nao_plant(builder=None, time_step=1e-3, carpet=None, sampled_outputs=True,
                   carpet_tiles=None, carpet_visual=True, approximation="lagged",
                   near_rigid_threshold=1.0):
    """NAO V5 (``nao_v5.urdf``): floating torso, coupled hip yaw-pitch joints, optional carpet.

    Parameters
    ----------
    builder : DiagramBuilder, optional
        Needed for contact (the scene graph holds the carpet's geometry).
    time_step : float
        Discrete step (s); the coupler constraint needs a discrete SAP plant.
    carpet : Carpet, optional
        Ground tiles to register (requires ``builder``).
    sampled_outputs : bool
        :func:`plant_config`'s.
    carpet_tiles : ndarray of bool, optional
        The carpet's tiles to register (:func:`~smclab.models.terrain.add_carpet`'s ``tiles``;
        ``None``: all).
    carpet_visual : bool
        Register the tiles' visual geometry too (:func:`~smclab.models.terrain.add_carpet`'s
        ``visual``): what a visualizer draws; contact does not read it.
    approximation, near_rigid_threshold : str, float
        :func:`plant_config`'s.

    Raises
    ------
    ValueError
        For a carpet without a builder, a bad ``carpet_tiles``, a bad ``builder``, a
        ``time_step`` that is not finite and > 0, a ``sampled_outputs`` or ``carpet_visual``
        that is not a bool, or a bad ``approximation`` or ``near_rigid_threshold``.
    """
    _check_builder(builder)
    check_time_step(time_step, discrete=True)  # the coupler constraint needs a discrete plant
    if not isinstance(carpet_visual, bool):
        raise ValueError(f"carpet_visual must be True or False, got {carpet_visual!r}")
    if builder is None and carpet is not None:
        raise ValueError("a carpet needs a builder (the scene graph holds its geometry)")
    plant = _new_plant(time_step, builder, sampled_outputs, approximation=approximation,
                       near_rigid_threshold=near_rigid_threshold)
    configure_parser(Parser(plant)).AddModels(url=model_url("nao/nao_v5.urdf"))
    if carpet is not None:
        add_carpet(plant, carpet, carpet_tiles, visual=carpet_visual)
    # One motor drives both hip yaw-pitch joints (Aldebaran's NAO V5 documentation): q_R = q_L.
    plant.AddCouplerConstraint(plant.GetJointByName("RHipYawPitch"),
                               plant.GetJointByName("LHipYawPitch"), 1.0, 0.0)
    plant.Finalize()
    return plant
