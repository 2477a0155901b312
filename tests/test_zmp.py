"""ZMP (multibody formula) and CoP: closed forms, two independent computations, helpers."""

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialAcceleration, SpatialVelocity
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable, RotationalInertia, SpatialInertia
from pydrake.systems.framework import LeafSystem

from smclab.models.plants import make_arm_plant, make_exo_plant
from smclab.systems.support import planar_margin, stability_margin, support_polygon
from smclab.systems.zmp import (
    BodyMassData,
    CenterOfPressure,
    center_of_pressure,
    zmp_from_accelerations,
)


@pytest.fixture(scope="module")
def exo():
    plant = make_exo_plant(0.0, ground=False)
    return plant, plant.CreateDefaultContext()


def random_exo_state(rng):
    q = np.concatenate([[rng.uniform(-1, 1), rng.uniform(0.7, 1.0), rng.uniform(-0.3, 0.3)],
                        rng.uniform(-0.5, 0.5, 6)])
    return q, rng.normal(0, 1, 9), rng.normal(0, 3, 9)


@pytest.mark.parametrize("planar", [False, True])
def test_static_zmp_is_com_ground_projection(exo, planar):
    plant, context = exo
    rng = np.random.default_rng(3)
    for _ in range(10):
        q, _, _ = random_exo_state(rng)
        plant.SetPositions(context, q)
        plant.SetVelocities(context, np.zeros(9))
        zmp = zmp_from_accelerations(plant, context, np.zeros(9), planar=planar)
        com = plant.CalcCenterOfMassPositionInWorld(context)
        np.testing.assert_allclose(zmp, com[:2], atol=1e-12)


def test_planar_and_3d_forms_agree_for_planar_motion(exo):
    plant, context = exo
    rng = np.random.default_rng(4)
    for _ in range(10):
        q, v, vdot = random_exo_state(rng)
        plant.SetPositions(context, q)
        plant.SetVelocities(context, v)
        np.testing.assert_allclose(zmp_from_accelerations(plant, context, vdot, planar=True),
                                   zmp_from_accelerations(plant, context, vdot), atol=1e-12)


def tumbling_plant(welded):
    """A free box (2.5 kg); with ``welded`` a 0.8 kg rod welded to it off-centre and tilted."""
    from pydrake.math import RigidTransform, RollPitchYaw

    plant = MultibodyPlant(0.0)
    inertia = SpatialInertia.MakeFromCentralInertia(2.5, [0.05, -0.02, 0.1],
                                                    RotationalInertia(0.04, 0.02, 0.03))
    box = plant.AddRigidBody("box", inertia)
    if welded:
        rod = plant.AddRigidBody("rod", SpatialInertia.MakeFromCentralInertia(
            0.8, [0.0, 0.1, -0.05], RotationalInertia(0.01, 0.003, 0.008)))
        plant.WeldFrames(box.body_frame(), rod.body_frame(),
                         RigidTransform(RollPitchYaw(0.3, -0.4, 0.7), [0.2, -0.1, 0.15]))
    plant.Finalize()
    return plant


def momentum_closed_form(plant, q, v, vdot):
    """``x = (m g x_c - Hdot_Oy) / (m (g + zdd_c))``, ``Hdot_O`` by central differences."""
    context = plant.CreateDefaultContext()

    def momentum(dt):
        ctx = plant.CreateDefaultContext()
        plant.SetPositions(context, q)
        qdot = plant.MapVelocityToQDot(context, v)
        qq = q + dt * qdot
        qq[:4] /= np.linalg.norm(qq[:4])
        plant.SetPositions(ctx, qq)
        plant.SetVelocities(ctx, v + dt * vdot)
        return plant.CalcSpatialMomentumInWorldAboutPoint(ctx, np.zeros(3)).rotational()

    dt = 1e-6
    hdot = (momentum(dt) - momentum(-dt)) / (2 * dt)
    plant.SetPositions(context, q)
    plant.SetVelocities(context, v)
    com = plant.CalcCenterOfMassPositionInWorld(context)
    world, kv = plant.world_frame(), JacobianWrtVariable.kV
    zdd = (plant.CalcBiasCenterOfMassTranslationalAcceleration(context, kv, world, world)
           + plant.CalcJacobianCenterOfMassTranslationalVelocity(context, kv, world, world)
           @ vdot)[2]
    m, g = plant.CalcTotalMass(context), 9.81
    return np.array([(m * g * com[0] - hdot[1]) / (m * (g + zdd)),
                     (m * g * com[1] + hdot[0]) / (m * (g + zdd))])


class ZmpCalculator(LeafSystem):
    """LeafSystem: the multibody ZMP (DESIGN section 5) of ``plant``, on its per-body ports.

    Only these tests use it (the closed loop logs ``InverseDynamicsZmp``): it checks that
    :class:`BodyMassData`'s kernel, fed by the plant's own output ports in a diagram, gives
    :func:`zmp_from_accelerations`.

    Input ports ``body_poses``, ``body_spatial_velocities`` and ``body_spatial_accelerations``
    (abstract: connect the plant's output ports of those names); output ``zmp`` (2: world x,
    y). The kinematics are the plant's own C++ outputs, cached in its context, so the system
    keeps no plant context of its own and costs one vectorised numpy pass per evaluation.

    With a discrete plant, ``body_spatial_accelerations`` is sampled like ``contact_results``:
    the accelerations of the last step, computed at that step's starting state, while the
    poses and velocities are those of the current state (one step later). On the exo walk this
    ZMP sits on average 0.27 mm from the contact CoP (0.25 mm when the accelerations were
    recomputed from ``generalized_acceleration`` at the current state; 95th percentile 0.53
    against 0.56 mm, worst case 0.66 against 0.99 mm).

    Parameters
    ----------
    plant : MultibodyPlant
        A finalized plant with gravity along -z.
    bodies : list of str or Body, optional
        Bodies to sum over (default every body with mass).
    planar : bool
        Use the planar (x-z) form; see :func:`zmp_from_accelerations`.
    """

    def __init__(self, plant, bodies=None, planar=False):
        super().__init__()
        self._data = BodyMassData(plant, bodies)
        self._planar = bool(planar)
        self._g = -plant.gravity_field().gravity_vector()[2]
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._velocities = self.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()]))
        self._accelerations = self.DeclareAbstractInputPort(
            "body_spatial_accelerations", AbstractValue.Make([SpatialAcceleration()]))
        self.DeclareVectorOutputPort("zmp", 2, self._calc)

    def _calc(self, context, output):
        output.SetFromVector(self._data.zmp(
            self._g, self._planar, self._poses.Eval(context), self._velocities.Eval(context),
            self._accelerations.Eval(context)))


def fix_zmp_inputs(system, plant, plant_context, vdot):
    """A context of ``system`` with its three inputs fixed to the plant's kinematics."""
    ctx = system.CreateDefaultContext()
    system.GetInputPort("body_poses").FixValue(
        ctx, AbstractValue.Make(plant.get_body_poses_output_port().Eval(plant_context)))
    system.GetInputPort("body_spatial_velocities").FixValue(ctx, AbstractValue.Make(
        plant.get_body_spatial_velocities_output_port().Eval(plant_context)))
    system.GetInputPort("body_spatial_accelerations").FixValue(ctx, AbstractValue.Make(
        plant.CalcSpatialAccelerationsFromVdot(plant_context, vdot)))
    return ctx


@pytest.mark.parametrize("welded", [False, True])
def test_zmp_matches_momentum_rate_of_a_tumbling_body(welded):
    """3-D, function and system; welded: the rod is merged into the box's composite."""
    plant = tumbling_plant(welded)
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(5)
    q = np.concatenate([rng.normal(size=4), [0.3, -0.2, 1.1]])
    q[:4] /= np.linalg.norm(q[:4])
    v, vdot = rng.normal(0, 2, 6), rng.normal(0, 2, 6)
    plant.SetPositions(context, q)
    plant.SetVelocities(context, v)
    expected = momentum_closed_form(plant, q, v, vdot)
    np.testing.assert_allclose(zmp_from_accelerations(plant, context, vdot), expected,
                               rtol=1e-6, atol=1e-7)
    system = ZmpCalculator(plant)
    assert len(BodyMassData(plant).bodies) == 1  # one rigid composite either way
    np.testing.assert_allclose(
        system.GetOutputPort("zmp").Eval(fix_zmp_inputs(system, plant, context, vdot)),
        expected, rtol=1e-6, atol=1e-7)


@pytest.mark.parametrize("planar", [False, True])
def test_zmp_system_output(exo, planar):
    """The port-based system equals the function to round-off, and the static closed form."""
    plant, context = exo
    system = ZmpCalculator(plant, planar=planar)
    rng = np.random.default_rng(6)
    for _ in range(10):
        q, v, vdot = random_exo_state(rng)
        plant.SetPositions(context, q)
        plant.SetVelocities(context, v)
        np.testing.assert_allclose(
            system.GetOutputPort("zmp").Eval(fix_zmp_inputs(system, plant, context, vdot)),
            zmp_from_accelerations(plant, context, vdot), atol=1e-13)
        plant.SetVelocities(context, np.zeros(9))
        np.testing.assert_allclose(
            system.GetOutputPort("zmp").Eval(fix_zmp_inputs(system, plant, context,
                                                              np.zeros(9))),
            plant.CalcCenterOfMassPositionInWorld(context)[:2], atol=1e-12)


def test_zmp_system_wired_to_a_plant_in_a_diagram():
    """The plant's own output ports connect; a continuous plant's ``body_spatial_accelerations``
    (its forward dynamics: the fixed-base arm, gravity-compensated plus random torques) gives
    the ZMP of
    ``zmp_from_accelerations`` at the plant's ``generalized_acceleration``."""
    from pydrake.systems.framework import DiagramBuilder

    builder = DiagramBuilder()
    plant = builder.AddSystem(make_arm_plant(0.0))
    system = builder.AddSystem(ZmpCalculator(plant))
    builder.Connect(plant.get_body_poses_output_port(), system.GetInputPort("body_poses"))
    builder.Connect(plant.get_body_spatial_velocities_output_port(),
                    system.GetInputPort("body_spatial_velocities"))
    builder.Connect(plant.get_body_spatial_accelerations_output_port(),
                    system.GetInputPort("body_spatial_accelerations"))
    diagram = builder.Build()
    root = diagram.CreateDefaultContext()
    context = plant.GetMyContextFromRoot(root)
    rng = np.random.default_rng(9)
    for _ in range(5):
        plant.SetPositions(context, rng.uniform(-np.pi, np.pi, 3))
        plant.SetVelocities(context, rng.normal(0, 1, 3))
        plant.get_actuation_input_port().FixValue(
            context, rng.normal(0, 2, 3) - plant.CalcGravityGeneralizedForces(context))
        vdot = plant.get_generalized_acceleration_output_port().Eval(context)
        expected = zmp_from_accelerations(plant, context, vdot)
        assert np.all(np.isfinite(expected))
        np.testing.assert_allclose(
            system.GetOutputPort("zmp").Eval(system.GetMyContextFromRoot(root)), expected,
            rtol=1e-12, atol=1e-12)


def test_free_fall_has_no_zmp(exo):
    plant, context = exo
    plant.SetPositions(context, random_exo_state(np.random.default_rng(2))[0])
    plant.SetVelocities(context, np.zeros(9))
    falling = np.zeros(9)
    falling[1] = -9.81  # the base accelerating at g: no support force
    for planar in (False, True):
        assert np.all(np.isnan(zmp_from_accelerations(plant, context, falling, planar=planar)))


def test_center_of_pressure_closed_form():
    points = [[0.0, 0.0, 0.0], [0.2, 0.1, 0.0]]
    forces = [[0.0, 0.0, 300.0], [0.0, 0.0, 100.0]]
    np.testing.assert_allclose(center_of_pressure(points, forces), [0.05, 0.025])
    # A tangential force applied below the plane shifts the CoP by z f_x / f_z.
    cop = center_of_pressure([[0.1, 0.0, -0.01]], [[50.0, 0.0, 500.0]])
    np.testing.assert_allclose(cop, [0.1 + 0.01 * 50 / 500, 0.0])
    assert np.all(np.isnan(center_of_pressure([], [])))


def test_support_polygon_and_margins():
    square = support_polygon([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5], [0.2, 0.7]])
    assert len(square) == 4
    assert stability_margin([0.5, 0.5], square) == pytest.approx(0.5)
    assert stability_margin([0.9, 0.5], square) == pytest.approx(0.1)
    assert stability_margin([1.5, 0.5], square) == pytest.approx(-0.5)
    segment = support_polygon([[0, 0], [1, 0]])
    assert stability_margin([0.5, 0.2], segment) == pytest.approx(-0.2)
    assert planar_margin(0.3, [0.0, 1.0, 0.4]) == pytest.approx(0.3)
    assert planar_margin(-0.1, [0.0, 1.0]) == pytest.approx(-0.1)


@pytest.fixture(scope="module")
def standing_contacts():
    """Contact results of the exo standing on flat ground (both feet, heel and toe)."""
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder

    builder = DiagramBuilder()
    plant = make_exo_plant(1e-3, builder)
    diagram = builder.Build()
    root = diagram.CreateDefaultContext()
    context = plant.GetMyContextFromRoot(root)
    q = np.zeros(9)
    q[1] = 0.924  # soles about 1 mm into the ground
    plant.SetPositions(context, q)
    Simulator(diagram, root).AdvanceTo(0.005)  # the discrete plant's outputs are sampled
    results = plant.get_contact_results_output_port().Eval(context)
    assert results.num_point_pair_contacts() == 4
    return plant, results


def test_center_of_pressure_outputs_from_contact_results(standing_contacts):
    plant, results = standing_contacts
    calls = []

    class Counting(CenterOfPressure):
        def _calc_summary(self, context, value):
            calls.append(context.get_time())
            super()._calc_summary(context, value)

    feet = ("left_foot", "right_foot")
    system = Counting(plant, feet=feet)
    context = system.CreateDefaultContext()
    system.GetInputPort("contact_results").FixValue(context, results)
    points, forces, per_foot = [], [], {plant.GetBodyByName(f).index(): 0 for f in feet}
    for i in range(results.num_point_pair_contacts()):
        info = results.point_pair_contact_info(i)
        # contact_force() is the force on body B: on the foot when B is the foot.
        foot_is_b = info.bodyA_index() == plant.world_body().index()
        points.append(info.contact_point())
        forces.append(info.contact_force() * (1.0 if foot_is_b else -1.0))
        per_foot[info.bodyB_index() if foot_is_b else info.bodyA_index()] += 1
    forces = np.array(forces)
    np.testing.assert_allclose(system.GetOutputPort("cop").Eval(context),
                               center_of_pressure(points, forces), rtol=1e-14)
    np.testing.assert_allclose(system.GetOutputPort("normal_force").Eval(context),
                               [forces[:, 2].sum()], rtol=1e-14)
    assert np.all(forces[:, 2] > 0)  # all four loaded
    np.testing.assert_array_equal(system.GetOutputPort("contact_count").Eval(context),
                                  list(per_foot.values()))
    assert len(calls) == 1  # one parse shared by the three outputs
    system.GetInputPort("contact_results").FixValue(context, results)
    system.GetOutputPort("contact_count").Eval(context)
    system.GetOutputPort("cop").Eval(context)
    assert len(calls) == 2  # a new input invalidates the parse, once
    from pydrake.multibody.plant import ContactResults

    system.GetInputPort("contact_results").FixValue(context, ContactResults())
    assert np.all(np.isnan(system.GetOutputPort("cop").Eval(context)))
    assert system.GetOutputPort("normal_force").Eval(context)[0] == 0.0
    np.testing.assert_array_equal(system.GetOutputPort("contact_count").Eval(context), [0, 0])
