"""The Kalman predictor over a sensor delay, and the NAO engine's observer on its sensors."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from smclab.diagrams import build_closed_loop, make_scenario
from smclab.diagrams.robots.nao_observer import kinematic_model, servo_model
from smclab.diagrams.robots.nao_options import NaoOptions, sensed_options
from smclab.diagrams.robots.nao_sensor_options import Fsr, Imu, Observer, check_sensing
from smclab.diagrams.scenario_files import dump_scenario, scenario_from_text
from smclab.diagrams.sensors import EncoderQuantisation
from smclab.systems.delay_predictor import DelayedKalmanPredictor, kalman_gain

PERIOD = 0.01


def test_kalman_gain_of_a_random_walk_is_the_closed_form():
    # x+ = x + w, y = x + v: P = (q + sqrt(q^2 + 4 q r)) / 2, L = P / (P + r).
    for q, r in ((1.0, 1.0), (0.01, 4.0), (9.0, 1e-4)):
        prior = (q + math.sqrt(q * q + 4 * q * r)) / 2
        assert kalman_gain([[1.0]], [[1.0]], [[q]], [[r]])[0, 0] == pytest.approx(
            prior / (prior + r), rel=1e-9)


def test_servo_model_holds_the_command_against_a_constant_load():
    kp, kd, inertia, load = 300.0, 1.5, 0.01, 20.0
    A, B = servo_model(kp, kd, inertia, PERIOD, 1e-3)
    # At rest under a load acceleration d the servo sags to q = u + J d / Kp.
    rest = np.array([0.1 + inertia * load / kp, 0.0, load])
    assert A @ rest + B * 0.1 == pytest.approx(rest, abs=1e-12)
    # Ten plant steps of the semi-implicit servo, written out.
    q, v, u = 0.02, -0.3, 0.1
    for _ in range(10):
        v += 1e-3 * (kp * (u - q) - kd * v) / inertia + 1e-3 * load
        q += 1e-3 * v
    assert A @ [0.02, -0.3, load] + B * u == pytest.approx([q, v, load], abs=1e-12)


def _run_predictor(predictor, measurements, commands):
    """The predictor's estimate at each tick ``k`` as a reader at that tick sees it (after the
    updates of the ticks before, with tick ``k``'s inputs), fed ``measurements`` and
    ``commands`` (row ``k`` held over half a cycle either side of tick ``k``)."""
    builder = DiagramBuilder()
    system = builder.AddSystem(predictor)
    breaks = (np.arange(len(measurements) + 1) - 0.5) * PERIOD
    for name, rows in (("measurement", measurements), ("command", commands)):
        if rows is None:
            continue
        rows = np.atleast_2d(np.asarray(rows, float).T).T
        source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(
            breaks, np.vstack([rows, rows[-1:]]).T)))
        builder.Connect(source.get_output_port(), system.GetInputPort(name))
    simulator = Simulator(builder.Build())
    out = []
    for k in range(len(measurements)):
        if k:  # the inputs of tick k, the updates of ticks before it
            simulator.AdvanceTo((k - 0.25) * PERIOD)
        out.append(system.GetOutputPort("estimate").Eval(
            system.GetMyContextFromRoot(simulator.get_context())).copy())
    return np.array(out)


@pytest.mark.parametrize("delay", [0, 1, 3])
def test_predictor_recovers_the_state_now_from_delayed_measurements(delay):
    """A joint behind its servo, exactly modelled and measured without noise: the estimate
    converges to the state now (and, with ``horizon`` 0, to the measured instant's)."""
    A, B = servo_model(300.0, 1.5, 0.01, PERIOD, 1e-3)
    C = np.array([[1.0, 0.0, 0.0]])
    L = kalman_gain(A, C, np.diag([0.0, 0.0, 100.0]), [[1e-8]])
    ticks = 80
    commands = 0.1 * np.sin(0.3 * np.arange(ticks))
    states = np.zeros((ticks, 3))
    states[0] = [0.05, 0.0, 3.0]
    for k in range(ticks - 1):
        states[k + 1] = A @ states[k] + B * commands[k]
    measured = states[np.maximum(np.arange(ticks) - delay, 0), 0]
    start = np.array([[1.0], [0.0], [0.0]])
    now = _run_predictor(DelayedKalmanPredictor(A, B, C, L, start, delay, PERIOD), measured,
                         commands)
    assert now[0] == pytest.approx([measured[0], 0.0, 0.0])
    assert np.abs(now[60:] - states[60:]).max() < 1e-6
    sampled = _run_predictor(DelayedKalmanPredictor(A, B, C, L, start, delay, PERIOD,
                                                    horizon=0), measured, commands)
    lagged = states[np.maximum(np.arange(ticks) - delay, 0)]
    assert np.abs(sampled[60:] - lagged[60:]).max() < 1e-6


def test_kinematic_predictor_carries_a_parabola_over_the_delay_exactly():
    A = kinematic_model(PERIOD)
    C = np.array([[1.0, 0.0, 0.0]])
    L = kalman_gain(A, C, np.diag([0.0, 0.0, 1.0]), [[1e-8]])
    t = np.arange(60) * PERIOD
    angle = 0.01 + 0.2 * t - 1.5 * t * t
    delay = 2
    measured = angle[np.maximum(np.arange(t.size) - delay, 0)]
    estimate = _run_predictor(DelayedKalmanPredictor(A, np.zeros((3, 0)), C, L,
                                                     [[1.0], [0.0], [0.0]], delay, PERIOD),
                              measured, None)
    assert np.abs(estimate[40:, 0] - angle[40:]).max() < 1e-9
    assert np.abs(estimate[40:, 1] - (0.2 - 3.0 * t[40:])).max() < 1e-6


def test_bad_predictor_arguments_are_refused_by_name():
    A, C = np.eye(1), np.eye(1)
    with pytest.raises(ValueError, match="delay"):
        DelayedKalmanPredictor(A, np.zeros((1, 0)), C, C, C, -1, PERIOD)
    with pytest.raises(ValueError, match="horizon"):
        DelayedKalmanPredictor(A, np.zeros((1, 0)), C, C, C, 1, PERIOD, horizon=2)


@pytest.mark.parametrize("observer, sensors, match", [
    (Observer(load_change=0.0), {}, "observer.load_change"),
    (Observer(gyro_std=math.inf), {}, "observer.gyro_std"),
    (Observer(fsr_cutoff=-1.0), {}, "observer.fsr_cutoff"),
    (Observer(predict=2), {}, "observer.predict"),
    (Observer(joints="yes"), {}, "observer.joints"),
    (Observer(predict=None), {}, "observer.predict"),
    (Observer(), {"encoders": None}, "observer.joints .* set encoders"),
    (Observer(joints=False, attitude=True), {"imu": None}, "observer.attitude .* set imu"),
    (Observer(joints=False, attitude=False, fsr_cutoff=20.0), {"fsr": None},
     "observer.fsr_cutoff .* set fsr")])
def test_bad_observer_options_are_refused_by_name(observer, sensors, match):
    args = dict(fsr=Fsr(), imu=Imu(), encoders=EncoderQuantisation(4096), delay=1) | sensors
    with pytest.raises(ValueError, match=match):
        check_sensing(**args, observer=observer)


def test_observer_round_trips_through_a_scenario_file():
    options = dataclasses.replace(sensed_options(1), observer=Observer(predict=1,
                                                                       fsr_cutoff=25.0))
    scenario = make_scenario("nao", "pd", scenario="stand", duration=0.5, options=options)
    assert scenario_from_text(dump_scenario(scenario)).options.observer == options.observer
    assert NaoOptions().observer is None


def _roll_pitch(x):
    w, qx, qy, qz = x[:, :4].T
    return np.column_stack([np.arctan2(2 * (w * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy)),
                            np.arcsin(2 * (w * qy - qz * qx))])


def test_estimates_against_the_plant_at_the_sampled_instant():
    """A straight walk's first 1.5 s (the standing start and the first weight shift), the
    sensors noise free and one cycle late, every estimate filtered at its sample's instant
    (``predict`` 0). Against the plant's true state of that instant: the joints' positions
    within 6 counts and their rates within 0.25 rad/s RMS (the walk's own: 0.55), the torso's
    roll and pitch within 5 mrad and the gyro's rates within 0.1 rad/s RMS; the FSRs are their
    readings' first-order low-pass, recomputed here."""
    observer = Observer(attitude=True, fsr_cutoff=30.0)
    loop = build_closed_loop(make_scenario(
        "nao", "pd", scenario="straight", seed=0, duration=1.6,
        options=dataclasses.replace(sensed_options(1), observer=observer)))
    simulator = Simulator(loop.diagram, loop.initial_context())
    reference = loop.diagram.GetSubsystemByName("reference")
    readings = reference.GetSubsystemByName("fsr_delay").get_output_port()
    plant, engine, raw, fsr = [], [], [], []
    for k in range(151):
        simulator.AdvanceTo(k * PERIOD)
        root = simulator.get_context()
        context = reference.GetMyContextFromRoot(root)
        plant.append(loop.plant.get_state_output_port().Eval(
            loop.plant.GetMyContextFromRoot(root)).copy())
        engine.append(reference.GetOutputPort("engine_state").Eval(context).copy())
        fsr.append(reference.GetOutputPort("fsr").Eval(context).copy())
        raw.append(readings.Eval(readings.get_system().GetMyContextFromRoot(root)).copy())
    plant, engine = np.array(plant), np.array(engine)
    nq = loop.plant.num_positions()
    now, back = engine[21:], plant[20:-1]
    count = 2 * math.pi / 4096
    assert np.abs(now[:, 7:nq] - back[:, 7:nq]).max() < 6 * count
    assert np.sqrt(np.mean((now[:, nq + 6:] - back[:, nq + 6:]) ** 2)) < 0.25
    assert np.sqrt(np.mean(back[:, nq + 6:] ** 2)) > 0.4
    assert np.abs(_roll_pitch(now) - _roll_pitch(back)).max() < 5e-3
    assert np.sqrt(np.mean((now[:, nq:nq + 3] - back[:, nq:nq + 3]) ** 2)) < 0.1
    gain = 1.0 - math.exp(-2 * math.pi * 30.0 * PERIOD)
    filtered = [raw[0]]
    for reading in raw[1:]:
        filtered.append(filtered[-1] + gain * (reading - filtered[-1]))
    assert np.abs(np.array(fsr) - np.array(filtered)).max() < 1e-9
    assert np.abs(np.array(fsr) - np.array(raw)).max() > 1.0  # the filter acts


def test_the_walk_table_reads_an_observer_flag(monkeypatch, capsys):
    from smclab.experiments import nao_walk
    seen = []
    monkeypatch.setattr(nao_walk, "quality_rows", lambda *args, **kwargs: seen.append(
        kwargs["options"]) or [])
    monkeypatch.setattr(nao_walk, "quality_table", lambda rows: [])
    nao_walk.main(["--sensed", "1", "--observer", "{fsr_cutoff: 30.0}"])
    assert seen == [dataclasses.replace(sensed_options(1), observer=Observer(fsr_cutoff=30.0))]
    for argv, message in ((["--observer", "{}"], "set --sensed"),
                          (["--sensed", "1", "--observer", "{gain: 1}"], "gain")):
        with pytest.raises(SystemExit) as stop:
            nao_walk.main(argv)
        assert stop.value.code == 2
        assert message in capsys.readouterr().err.splitlines()[-1]
