"""One closed loop for every robot: a law written here runs on all three robots, unchanged."""

import dataclasses

import numpy as np
import pytest

from smclab.analysis.walk import walk_measures, zmp_cop_gap
from smclab.diagrams import build_closed_loop, make_scenario, run
from smclab.diagrams.result import RunResult
from smclab.systems.controllers import Gains, JointController
from smclab.systems.controllers.registry import LAWS, get_law, register_law, unregister_law


@dataclasses.dataclass(frozen=True)
class DampingGains(Gains):
    """Gains of the test's law: a pure joint damper ``u = -kd v``."""

    kd: float = 0.5
    BOUNDS = {"kd": (0.0, 10.0)}
    TUNABLE = ("kd",)


class Damping(JointController):
    """A law written inside a test: a few lines, no other file touched."""

    def __init__(self, num_joints, gains=None, period=1e-3):
        super().__init__(num_joints, period)
        self._kd = self._set_gains(gains, DampingGains).kd

    def _update(self, context, x, x_desired, control_out, internal):
        control_out[:] = -self._kd * x[self._n:]


@pytest.fixture
def damping_law():
    register_law("damping", Damping, DampingGains, description="test damper")
    yield "damping"
    unregister_law("damping")


@pytest.mark.parametrize("robot", ["arm", "exo", "nao"])
def test_a_law_registered_in_a_test_runs_on_every_robot(damping_law, robot):
    result = run(robot, damping_law, {"kd": 0.25}, duration=0.1, progress=False)
    assert result.metadata["controller"] == "damping"
    assert result.metadata["gains"] == {"kd": 0.25}
    assert np.all(np.isfinite(result.q))
    if robot == "nao":
        # Through the torque-to-position transformer: the servo's torque at each 10 ms sample
        # differs from the law's only by the within-hold drift, bounded by the servo's limits.
        assert result.metadata["transmission"] == "servo via torque-to-position"
        assert np.all(np.abs(result.control) <= 3.6)
    else:
        # Direct torque, by hand: row k holds the law's output from the state of row k (row 0
        # is logged at initialisation, before the first update).
        np.testing.assert_allclose(result.control[1:], -0.25 * result.v[1:], atol=1e-15)


def test_ports_are_connected_only_when_the_law_declares_them():
    exo_pd = build_closed_loop(make_scenario("exo", "pd", duration=1.0))
    assert exo_pd.controller.HasInputPort("plant_state")
    assert exo_pd.controller.HasInputPort("stance")
    exo_rise = build_closed_loop(make_scenario("exo", "rise", duration=1.0))
    assert not exo_rise.controller.HasInputPort("plant_state")
    nao_pd = build_closed_loop(make_scenario("nao", "pd"))
    assert nao_pd.controller is None  # the stock servo is the PD law on a servo robot
    assert nao_pd.metadata["transmission"] == "servo"


def test_every_registered_law_builds_on_every_robot():
    for law in LAWS:
        for robot in ("arm", "exo", "nao"):
            loop = build_closed_loop(make_scenario(robot, law, duration=1.0))
            assert loop.metadata["controller"] == law


def test_bad_names_and_needs_are_refused_with_the_culprit():
    with pytest.raises(ValueError, match="unknown controller 'nope'"):
        build_closed_loop(make_scenario("arm", "nope"))
    with pytest.raises(ValueError, match="unknown setup 'moon'"):
        build_closed_loop(make_scenario("moon", "pd"))
    with pytest.raises(ValueError, match="unknown nao scenario 'jump'"):
        build_closed_loop(make_scenario("nao", "pd", scenario="jump"))
    with pytest.raises(ValueError, match="'kp'"):
        build_closed_loop(make_scenario("exo", "pd", {"kp": -1.0}))
    register_law("needs_model", Damping, DampingGains, model="required")
    try:
        assert get_law("needs_model").model == "required"
        with pytest.raises(ValueError, match="needs a nominal model"):
            build_closed_loop(make_scenario("nao", "needs_model"))
    finally:
        unregister_law("needs_model")
    with pytest.raises(ValueError, match="already registered"):
        register_law("pd", Damping, DampingGains)


def test_a_walk_is_remeasured_from_its_file_alone(tmp_path):
    result = run("exo", "pd", duration=1.5, progress=False)
    result.save(tmp_path / "run.npz")
    loaded = RunResult.load(tmp_path / "run.npz")
    with np.load(tmp_path / "run.npz") as data:
        for key in ("plant_q", "plant_v", "plant_position_names", "plant_velocity_names",
                    "zmp_desired", "stance", "feet"):
            assert key in data.files, key
        assert data["plant_q"].shape == (result.time.size, 9)
        assert tuple(data["feet"]) == ("left_foot", "right_foot")
        assert set(np.unique(data["stance"])) <= {0.0, 1.0}
    assert loaded.plant_position_names[:3] == ("base_x", "base_z", "base_pitch") or \
        len(loaded.plant_position_names) == 9
    assert walk_measures(loaded) == walk_measures(result)
    assert zmp_cop_gap(loaded) == zmp_cop_gap(result)
    # The logged base position is the plant's own first positions.
    np.testing.assert_array_equal(loaded.base_position[:, 0], loaded.plant_q[:, 0])


def test_row_k_control_is_the_torque_the_plant_applies_over_the_next_step(damping_law):
    """The log's alignment, checked against the arm's own dynamics: with row k's state and
    control, one explicit step of ``M vdot = u - C v + tau_g`` gives row k + 1's velocity."""
    result = run("arm", damping_law, {"kd": 2.0}, duration=0.05, disturbance=0.0,
                 progress=False)
    from smclab.models.plants import make_arm_plant

    plant = make_arm_plant(0.0)
    context = plant.CreateDefaultContext()
    h = result.metadata["plant_time_step"]
    for k in range(1, result.time.size - 1):
        plant.SetPositions(context, result.q[k])
        plant.SetVelocities(context, result.v[k])
        vdot = np.linalg.solve(plant.CalcMassMatrix(context),
                               result.control[k] - plant.CalcBiasTerm(context)
                               + plant.CalcGravityGeneralizedForces(context))
        # SAP's step is implicit in v but not in q: allow its O(h^2) difference.
        np.testing.assert_allclose(result.v[k + 1], result.v[k] + h * vdot, atol=2e-5)


def test_a_fixed_base_model_with_changed_masses_runs_where_its_masses_count():
    # Drake's C++ InverseDynamics evaluates its plant at the default masses, so a law whose
    # model is 20 % heavier runs in Python (chosen automatically; C++ refused by name).
    exact = run("arm", "pd", duration=0.2, progress=False)
    heavy = run("arm", "pd", duration=0.2, progress=False, model_mass_error=0.2)
    assert exact.metadata["backend"] == "cpp" and heavy.metadata["backend"] == "python"
    assert not np.array_equal(exact.control, heavy.control)
    with pytest.raises(ValueError, match="changed masses"):
        build_closed_loop(make_scenario("arm", "smc", model_mass_error=0.2, backend="cpp"))
