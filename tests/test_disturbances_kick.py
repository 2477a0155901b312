"""The ball kick delivers the configured impulse ``J = m (1 + e) v`` to the struck body."""

import numpy as np
import pytest
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import SpatialInertia, UnitInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from smclab.systems.ball_kick import BallKick

MASS, SPEED, RESTITUTION, DURATION = 0.45, 1.5, 0.5, 0.01
IMPULSE = MASS * (1 + RESTITUTION) * SPEED  # 1.0125 N s


def _kick(sample_period=None, times=(0.1, 0.3), body_index=None, direction=(1.0, 1.0, 0.0)):
    from pydrake.multibody.tree import BodyIndex

    return BallKick(BodyIndex(1) if body_index is None else body_index, [0.0, 0.0, 0.05],
                    direction, times, ball_mass=MASS, speed=SPEED, restitution=RESTITUTION,
                    duration=DURATION, sample_period=sample_period)


def _force_at(kick, t):
    context = kick.CreateDefaultContext()
    context.SetTime(t)
    return kick.GetOutputPort("force").Eval(context)


def test_impulse_formula():
    assert _kick().impulse == pytest.approx(IMPULSE)


def test_integral_of_the_force_over_each_contact_equals_the_impulse():
    kick = _kick()
    for start in kick.times:
        t = np.linspace(start - 0.005, start + DURATION + 0.005, 20001)
        force = np.array([_force_at(kick, s) for s in t])
        integral = np.trapezoid(force, t, axis=0)
        np.testing.assert_allclose(integral, IMPULSE * np.array([1, 1, 0]) / np.sqrt(2),
                                   rtol=1e-6)
    assert np.all(_force_at(kick, 0.2) == 0.0)  # nothing between the hits
    peak = np.linalg.norm(_force_at(kick, 0.1 + DURATION / 2))
    assert peak == pytest.approx(np.pi * IMPULSE / (2 * DURATION))


def test_sampled_pulse_sums_to_the_impulse_at_the_plant_step():
    kick = _kick(sample_period=1e-3)
    steps = np.arange(0.0, 0.2, 1e-3)
    total = sum(np.linalg.norm(_force_at(kick, t)) for t in steps) * 1e-3
    assert total == pytest.approx(IMPULSE, rel=1e-9)


def test_window_edges_and_idle_output():
    """The fast path outside the hits agrees with the pulse at the window edges, and the plant
    always receives one force on the struck body (zero between the hits)."""
    h = 1e-3
    kick = _kick(sample_period=h)

    def mean_over_step(t, start=0.1):
        def cumulative(s):
            s = min(max(s, 0.0), DURATION)
            return 0.5 * IMPULSE * (1 - np.cos(np.pi * s / DURATION))
        return (cumulative(t - start + h) - cumulative(t - start)) / h

    for t in (0.1 - h, 0.1 - h / 2, 0.1, 0.1 + DURATION - h / 2, 0.1 + DURATION,
              0.1 + DURATION + 1e-9, 0.2, 0.0, 1.0):
        assert kick.magnitude(t) == pytest.approx(mean_over_step(t), rel=1e-12, abs=1e-12), t
    assert kick.magnitude(0.1 - h) == 0.0 and kick.magnitude(0.1 - h / 2) > 0.0
    point = _kick()
    assert point.magnitude(0.1) == 0.0 and point.magnitude(0.1 - 1e-9) == 0.0
    assert point.magnitude(0.1 + DURATION / 2) == pytest.approx(np.pi * IMPULSE / (2 * DURATION))
    context = kick.CreateDefaultContext()
    for t, loaded in ((0.05, False), (0.1 + DURATION / 2, True), (0.2, False)):
        context.SetTime(t)
        (force,) = kick.GetOutputPort("spatial_forces").Eval(context)
        assert int(force.body_index) == 1
        np.testing.assert_array_equal(force.p_BoBq_B, [0.0, 0.0, 0.05])
        np.testing.assert_array_equal(force.F_Bq_W.rotational(), np.zeros(3))
        expected = kick.magnitude(t) * np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
        np.testing.assert_array_equal(force.F_Bq_W.translational(), expected)
        np.testing.assert_array_equal(kick.GetOutputPort("force").Eval(context), expected)
        assert np.any(expected != 0) == loaded


def test_free_body_gains_the_impulse_as_momentum():
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, 1e-3)
    body = plant.AddRigidBody("ball_target", SpatialInertia(
        2.0, np.zeros(3), UnitInertia.SolidBox(0.1, 0.1, 0.1)))
    plant.mutable_gravity_field().set_gravity_vector(np.zeros(3))
    plant.Finalize()
    kick = builder.AddSystem(_kick(sample_period=1e-3, times=(0.05,), body_index=body.index(),
                                   direction=(0.0, -1.0, 0.0)))
    builder.Connect(kick.GetOutputPort("spatial_forces"),
                    plant.get_applied_spatial_force_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    Simulator(diagram, context).AdvanceTo(0.1)
    velocity = plant.EvalBodySpatialVelocityInWorld(plant.GetMyContextFromRoot(context), body)
    np.testing.assert_allclose(2.0 * velocity.translational(), [0.0, -IMPULSE, 0.0], atol=1e-9)


@pytest.mark.parametrize("kwargs,culprit", [
    ({"restitution": 1.5}, "restitution"),
    ({"speed": 0.0}, "speed"),
    ({"direction": (0.0, 0.0, 0.0)}, "direction"),
    ({"duration": -1.0}, "duration"),
])
def test_bad_kick_parameters_raise(kwargs, culprit):
    from pydrake.multibody.tree import BodyIndex

    args = dict(body_index=BodyIndex(1), point=[0, 0, 0], direction=(1.0, 0.0, 0.0),
                times=(1.0,))
    args.update({k: v for k, v in kwargs.items() if k in args})
    options = {k: v for k, v in kwargs.items() if k not in args}
    with pytest.raises(ValueError, match=culprit):
        BallKick(**args, **options)


def test_floating_base_kick_is_the_plants_own_jacobian_transpose():
    """The C++ kick's generalized force equals J^T F of the struck point (Drake's Jacobian)
    at a random pose, and its force profile is BallKick's per-step mean at every step."""
    from pydrake.multibody.tree import JacobianWrtVariable
    from pydrake.systems.framework import DiagramBuilder

    from smclab.diagrams.robots.nao import KICK
    from smclab.models.plants import make_nao_plant
    from smclab.systems.kick_forces import FloatingBaseKick

    plant = make_nao_plant(DiagramBuilder(), time_step=1e-3)
    torso = plant.GetBodyByName("torso")
    hits = BallKick(torso.index(), KICK["point"], KICK["direction"], KICK["times"],
                    sample_period=1e-3)
    kick = FloatingBaseKick(plant, hits)
    context, plant_context = kick.CreateDefaultContext(), plant.CreateDefaultContext()
    rng = np.random.default_rng(3)
    q = plant.GetPositions(plant_context)
    q[:4], q[4:7] = rng.normal(size=4), rng.normal(size=3)
    q[:4] /= np.linalg.norm(q[:4])
    plant.SetPositions(plant_context, q)
    kick.GetInputPort("state").FixValue(context, plant.GetPositionsAndVelocities(plant_context))
    J = plant.CalcJacobianSpatialVelocity(plant_context, JacobianWrtVariable.kV,
                                          torso.body_frame(), np.array(KICK["point"]),
                                          plant.world_frame(), plant.world_frame())
    for t in (0.0, 3.9995, 4.0, 4.004, 4.009, 4.0105, 10.002):
        context.SetTime(t)
        k = round(t / 1e-3)
        force = hits.magnitude(k * 1e-3) * hits.direction
        np.testing.assert_array_equal(kick.GetOutputPort("force").Eval(context), force)
        np.testing.assert_allclose(kick.GetOutputPort("generalized_force").Eval(context),
                                   J.T @ np.concatenate([np.zeros(3), force]), rtol=1e-12,
                                   atol=1e-12)
    other = next(plant.get_body(i) for i in plant.GetBodyIndices(torso.model_instance())
                 if not plant.get_body(i).is_floating_base_body())
    with pytest.raises(ValueError, match="floating base"):
        FloatingBaseKick(plant, BallKick(other.index(), [0, 0, 0], [1, 0, 0], [1.0],
                                         sample_period=1e-3))
