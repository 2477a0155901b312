"""The C++ flat-ground CoP against the Python contact-results CoP, sample by sample."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from smclab.diagrams import build_closed_loop, make_scenario
from smclab.diagrams.collect import collect
from smclab.diagrams.ground import Ground
from smclab.diagrams.robots import register_robot, unregister_robot
from smclab.diagrams.robots.exo import Exo
from smclab.models.plants import make_exo_plant, make_nao_plant
from smclab.systems.contact_cop import FlatGroundCenterOfPressure, foot_spheres
from smclab.systems.ground_reaction import center_of_pressure


class _PythonCopExo(Exo):
    """The exo with its contact CoP and counts from the contact results (Python)."""

    flat_ground = False


@pytest.fixture
def python_cop_exo():
    """The name of the exo whose CoP is the Python one, registered for the test only."""
    register_robot("exo_python_cop", _PythonCopExo)
    yield "exo_python_cop"
    unregister_robot("exo_python_cop")


def _walk(robot, duration=1.5, **fields):
    loop = build_closed_loop(make_scenario(robot, "pd", duration=duration, log_balance=True,
                                           **fields))
    context = loop.diagram.CreateDefaultContext()
    loop.robot.set_initial_state(loop.plant, loop.plant.GetMyContextFromRoot(context), loop.plan,
                                 loop.terrain)
    simulator = Simulator(loop.diagram, context)
    simulator.Initialize()
    simulator.AdvanceTo(duration)
    logs = loop.logs.read(context)[1]["ground_contact"]
    return collect(loop, context), logs


def test_flat_ground_cop_equals_the_contact_results_cop(python_cop_exo):
    python, python_logs = _walk(python_cop_exo)
    cpp, cpp_logs = _walk("exo")
    np.testing.assert_array_equal(cpp.plant_q, python.plant_q)  # the CoP feeds nothing back
    loaded = np.isfinite(python.cop[:, 0])
    assert loaded.sum() > 1000  # the walk stands on the ground
    np.testing.assert_array_equal(np.isfinite(cpp.cop[:, 0]), loaded)
    np.testing.assert_allclose(cpp.cop[loaded, 0], python.cop[loaded, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(cpp_logs[:, 2], python_logs[:, 2], rtol=1e-9, atol=1e-9)
    # From the first step on: at t = 0 the C++ counts the spheres that touch the ground in the
    # initial pose, while the contact results report no contact before a step has loaded them.
    np.testing.assert_array_equal(cpp.foot_contacts[1:], python.foot_contacts[1:])
    assert {0.0, 1.0, 2.0} <= set(np.unique(cpp.foot_contacts))  # heel- or toe-only samples too
    np.testing.assert_array_equal(cpp.cop[loaded, 1], 0.0)  # a planar walker's lateral CoP


def _exo(time_step):
    builder = DiagramBuilder()
    plant = make_exo_plant(time_step, builder)
    scene_graph = builder.GetSubsystemByName("scene_graph")
    return plant, foot_spheres(plant, scene_graph, ("left_foot", "right_foot"))


def test_foot_spheres_reads_the_urdf():
    _, spheres = _exo(1e-3)
    centers = sorted(c[0] for c, _ in spheres["left_foot"])
    assert centers == pytest.approx([-0.040, 0.196])
    assert all(r == pytest.approx(0.015) for _, r in spheres["right_foot"])


def test_refuses_what_the_closed_form_does_not_cover():
    plant, spheres = _exo(0.0)
    with pytest.raises(ValueError, match="discrete plant"):
        FlatGroundCenterOfPressure(plant, spheres)
    builder = DiagramBuilder()
    nao = make_nao_plant(builder, time_step=1e-3)
    with pytest.raises(ValueError, match="q' = v"):
        FlatGroundCenterOfPressure(nao, spheres)
    with pytest.raises(ValueError, match="no collision geometry"):
        foot_spheres(nao, builder.GetSubsystemByName("scene_graph"), ["torso"])


def test_the_cop_of_contacts_on_a_slope_is_their_point_of_the_slope():
    rise = np.tan(np.radians(4.0))
    # One contact on the plane z = rise x, pushed along any direction: its own point.
    point, force = [0.3, 0.02, 0.3 * rise], [5.0, -1.0, 40.0]
    np.testing.assert_allclose(center_of_pressure([point], [force], rise), point[:2],
                               rtol=0, atol=1e-15)
    # The flat-ground formula puts it off by z f_x / f_z, the slip the slope's CoP removes.
    flat = center_of_pressure([point], [force])
    assert flat[0] == pytest.approx(0.3 - 0.3 * rise * 5.0 / 40.0, abs=1e-15)
    # Two contacts with equal forces across the plane: the midpoint of the two.
    points = [[0.1, 0.0, 0.1 * rise], [0.3, 0.0, 0.3 * rise]]
    np.testing.assert_allclose(center_of_pressure(points, [force, force], rise), [0.2, 0.0],
                               atol=1e-15)
    # Nothing across the plane: no CoP.
    assert np.isnan(center_of_pressure([point], [[40.0 / rise, 0.0, 40.0]], rise)).all()


def test_on_a_slope_the_cpp_cop_and_counts_equal_the_contact_results(python_cop_exo):
    ground = Ground(slope=3.0)
    python, python_logs = _walk(python_cop_exo, ground=ground)
    cpp, cpp_logs = _walk("exo", ground=ground)
    np.testing.assert_array_equal(cpp.plant_q, python.plant_q)
    loaded = np.isfinite(python.cop[:, 0])
    assert loaded.sum() > 1000
    np.testing.assert_array_equal(np.isfinite(cpp.cop[:, 0]), loaded)
    np.testing.assert_allclose(cpp.cop[loaded, 0], python.cop[loaded, 0], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(cpp.foot_contacts[1:], python.foot_contacts[1:])
    # A loaded walk on the slope has a foot on it: the counts see it.
    assert np.all(cpp.foot_contacts[1:][loaded[1:]].sum(axis=1) >= 1)


def test_the_quick_heights_count_as_the_kinematics_at_and_off_the_threshold():
    # The planar chain's heights equal the symbolic kinematics' to round-off; the count they
    # give is the kinematics' own, also where a sphere sits exactly at its radius (the settled
    # initial pose), where the two heights round apart.
    from pydrake.symbolic import Variable

    from smclab.diagrams.robots import get_robot
    from smclab.systems.contact_cop import _planar_heights, _sphere_heights, contact_count

    plant, spheres = _exo(1e-3)
    q = [Variable(f"q{k}") for k in range(plant.num_positions())]
    exact, quick = _sphere_heights(plant, spheres, q), _planar_heights(plant, spheres, q)
    exo = get_robot("exo")
    settled = plant.CreateDefaultContext()
    exo.set_initial_state(plant, settled, exo.plan("", 10.0, None), None)
    rng = np.random.default_rng(2)
    poses = [plant.GetPositions(settled)]
    for _ in range(150):
        pose = rng.normal(scale=0.4, size=len(q))
        pose[1] = 0.0
        env = dict(zip(q, pose))
        low = np.mean([z.Evaluate(env) for foot in exact for z, _ in foot])
        pose[1] = 0.015 - low + rng.normal(scale=0.03)  # spheres above and below
        poses.append(pose)
    for pose in poses:
        env = dict(zip(q, pose))
        for heights, fast in zip(exact, quick):
            z, z_fast = (np.array([e.Evaluate(env) for e in h])
                         for h in ([z for z, _ in heights], fast))
            np.testing.assert_allclose(z_fast, z, rtol=0, atol=1e-14)
            for margin in (0.0, 5e-5):
                assert (contact_count(heights, margin, quick=fast).Evaluate(env)
                        == np.sum(z < np.array([r for _, r in heights]) - margin))
    at_radius = [e.Evaluate(dict(zip(q, poses[0]))) - r
                 for heights in exact for e, r in heights]
    assert min(abs(d) for d in at_radius) < 1e-15  # the settled pose: a sphere on the ground
    with pytest.raises(ValueError, match="quick has 1 heights for 2 spheres"):
        contact_count(exact[0], quick=quick[0][:1])
