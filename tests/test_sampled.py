"""GridSampled: live at the grid instants, held between them, no one-cycle delay."""

import dataclasses

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import BasicVector, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Sine, ZeroOrderHold

from smclab.diagrams import get_robot, run
from smclab.diagrams.robots.nao import NaoOptions
from smclab.models.terrain import Carpet
from smclab.planning.nao.balance import WalkFeedback
from smclab.systems.sampled import GridSampled


class _Feedthrough(LeafSystem):
    """``y = u + t^2`` (depends on time and input, like the walking engine's feedback)."""

    def __init__(self):
        super().__init__()
        self.DeclareVectorInputPort("u", 2)
        self.DeclareVectorOutputPort("y", BasicVector(2), self._calc)

    def _calc(self, context, output):
        output.SetFromVector(self.get_input_port().Eval(context) + context.get_time() ** 2)


class _Reader(LeafSystem):
    """A law's view: what its discrete update at each ``period`` tick reads."""

    def __init__(self, period):
        super().__init__()
        self.seen = []
        self.DeclareVectorInputPort("y", 2)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._tick)
        self.DeclareDiscreteState(1)

    def _tick(self, context, state):
        self.seen.append((context.get_time(), self.get_input_port().Eval(context).copy()))


def _readings(make, reader_period, duration=0.1):
    """``(times, values)`` a reader at ``reader_period`` sees of ``make()`` fed by a sine."""
    builder = DiagramBuilder()
    source = builder.AddSystem(Sine(np.array([1.0, 2.0]), np.array([7.0, 3.0]),
                                    np.array([0.1, 0.2]), 2))
    system = builder.AddSystem(make())
    reader = builder.AddSystem(_Reader(reader_period))
    builder.Connect(source.get_output_port(0), system.get_input_port())
    builder.Connect(system.get_output_port(), reader.get_input_port())
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(duration)
    times = np.array([t for t, _ in reader.seen])
    return times, np.array([v for _, v in reader.seen])


def _live(t):
    return np.array([np.sin(7.0 * t + 0.1), 2.0 * np.sin(3.0 * t + 0.2)]) + t ** 2


def test_live_at_the_grid_instants_and_held_between_them():
    times, values = _readings(lambda: GridSampled(_Feedthrough(), 0.01), 0.002)
    direct = _readings(_Feedthrough, 0.002)[1]
    grid = np.round(times / 0.002).astype(int) % 5 == 0
    assert grid.sum() >= 10 and (~grid).sum() >= 40
    np.testing.assert_array_equal(values[grid], direct[grid])  # the very same evaluation
    for t, value in zip(times, values):
        t_k = np.floor(t / 0.01 + 1e-6) * 0.01  # the latest grid instant
        np.testing.assert_allclose(value, _live(t_k), rtol=0, atol=1e-12)
    # Between instants the value does not move; at each instant it does.
    changes = np.flatnonzero(np.any(np.diff(values, axis=0) != 0, axis=1)) + 1
    np.testing.assert_array_equal(changes, np.flatnonzero(grid)[1:])


def test_a_reader_on_the_grid_gets_exactly_the_direct_value_not_last_cycles():
    direct = _readings(_Feedthrough, 0.01)
    sampled = _readings(lambda: GridSampled(_Feedthrough(), 0.01), 0.01)
    np.testing.assert_array_equal(sampled[0], direct[0])
    np.testing.assert_array_equal(sampled[1], direct[1])

    def delayed():  # what a ZeroOrderHold after the system would give: the previous cycle's
        builder = DiagramBuilder()
        inner = builder.AddSystem(_Feedthrough())
        hold = builder.AddSystem(ZeroOrderHold(0.01, 2))
        builder.Connect(inner.get_output_port(), hold.get_input_port())
        builder.ExportInput(inner.get_input_port())
        builder.ExportOutput(hold.get_output_port())
        return builder.Build()

    held = _readings(delayed, 0.01)
    assert not np.allclose(held[1][1:], direct[1][1:])
    np.testing.assert_array_equal(held[1][2:], direct[1][1:-1])


def test_bad_period_or_system_is_a_value_error():
    with pytest.raises(ValueError, match="period"):
        GridSampled(_Feedthrough(), 0.0)
    with pytest.raises(ValueError, match="period"):
        GridSampled(_Feedthrough(), float("nan"))
    with pytest.raises(ValueError, match="system"):
        GridSampled(_Reader(0.01), 0.01)  # stateful, no output
    assert GridSampled(_Feedthrough(), 0.01).period == 0.01


def _hand(t, hold, period=0.01):
    """What ``hold`` gives at ``t``, from the live values at the grid instants by hand."""
    k = int(np.floor(t / period + 1e-6))
    f = t / period - k
    latest, before = _live(k * period), _live(max(k - 1, 0) * period)
    if hold == "ramp":
        return before + f * (latest - before)
    return latest + f * (latest - before)  # extrapolate


@pytest.mark.parametrize("hold", ["ramp", "extrapolate"])
def test_between_instants_the_value_moves_on_a_line_through_the_last_two_samples(hold):
    times, values = _readings(lambda: GridSampled(_Feedthrough(), 0.01, hold), 0.002)
    direct = _readings(_Feedthrough, 0.002)[1]
    grid = np.round(times / 0.002).astype(int) % 5 == 0
    for t, value in zip(times, values):
        np.testing.assert_allclose(value, _hand(t, hold), rtol=0, atol=1e-12, err_msg=f"{t}")
    if hold == "extrapolate":  # live at the instants, the very same evaluation
        np.testing.assert_array_equal(values[grid], direct[grid])
    else:  # one period late there: the previous instant's sample, exactly
        np.testing.assert_array_equal(values[grid][1:], direct[grid][:-1])
    assert np.all(np.any(np.diff(values, axis=0) != 0, axis=1)[5:])  # it moves every read


def test_a_ramp_read_on_the_grid_is_last_cycles_sample():
    direct = _readings(_Feedthrough, 0.01)[1]
    ramp = _readings(lambda: GridSampled(_Feedthrough(), 0.01, "ramp"), 0.01)[1]
    np.testing.assert_array_equal(ramp[0], direct[0])  # nothing earlier to ramp from
    np.testing.assert_array_equal(ramp[1:], direct[:-1])


def test_bad_hold_is_a_value_error_naming_it():
    with pytest.raises(ValueError, match="hold"):
        GridSampled(_Feedthrough(), 0.01, "linear")
    assert GridSampled(_Feedthrough(), 0.01).hold == "zero"
    assert GridSampled(_Feedthrough(), 0.01, "ramp").hold == "ramp"


def _nao(feedback_period=0.01, hold="zero", live_attitude=False):
    """The NAO's options with its walking engine on ``feedback_period`` (``None``: at every
    read of the law), held by ``hold``, the attitude terms live or not."""
    return NaoOptions(feedback_period=feedback_period, feedback_hold=hold,
                      live_attitude=live_attitude)


def test_the_nao_10ms_pd_walk_is_bitwise_the_one_with_the_engine_at_every_read():
    sampled = run("nao", "pd", duration=0.6, options=_nao(), progress=False)
    live = run("nao", "pd", duration=0.6, options=_nao(feedback_period=None), progress=False)
    for field in ("time", "q_desired", "control", "plant_q", "plant_v", "zmp", "cop"):
        np.testing.assert_array_equal(getattr(sampled, field), getattr(live, field),
                                      err_msg=field)


def test_a_2ms_law_gets_the_engine_of_the_10ms_cycle_held_and_the_plan_at_its_own_rate(
        monkeypatch):
    calls = []
    original = WalkFeedback.correction

    def spy(self, t, plant_state):
        out = original(self, t, plant_state)
        calls.append((t, out))
        return out

    monkeypatch.setattr(WalkFeedback, "correction", spy)
    # Logged at the law's 2 ms (the NAO's own log period is its 10 ms cycle).
    result = run("nao", "pd", duration=0.2, period=0.002, log_period=0.002, options=_nao(),
                 progress=False)
    grid = np.array([t for t, _ in calls])
    np.testing.assert_allclose(grid, 0.01 * np.arange(grid.size), atol=1e-12)  # 10 ms only
    walk = get_robot("nao").plan("straight", 0.2, Carpet(seed=0)).source
    planned = np.array([walk.trajectory.value(t).ravel() for t in result.time])
    ticks = result.time[:-1]  # the logged final instant is never sampled by the law
    assert ticks.size == 100
    latest = np.searchsorted(grid, ticks + 1e-9) - 1
    held = np.array([calls[k][1] for k in latest])
    n = held.shape[1]
    # What the servo was given: the plan at 2 ms plus the correction of the latest 10 ms instant.
    np.testing.assert_allclose(result.q_desired[:-1] - planned[:-1, :n], held, atol=1e-12)
    assert np.ptp(planned[1:5, :n], axis=0).max() > 0  # the plan itself moved in between


def test_with_the_attitude_live_a_2ms_law_gets_it_every_tick_and_the_rest_extrapolated(
        monkeypatch):
    calls = []
    original = WalkFeedback.correction

    def spy(self, t, plant_state):
        out = original(self, t, plant_state)
        calls.append((t, out, np.array(plant_state)))
        return out

    monkeypatch.setattr(WalkFeedback, "correction", spy)
    options = _nao(hold="extrapolate", live_attitude=True)
    result = run("nao", "pd", duration=0.2, period=0.002, log_period=0.002, options=options,
                 progress=False)
    robot = get_robot("nao").with_options(options)
    grid = np.array([t for t, _, _ in calls])
    np.testing.assert_allclose(grid, 0.01 * np.arange(grid.size), atol=1e-12)  # 10 ms only
    walk = robot.plan("straight", 0.2, Carpet(seed=0)).source
    n = walk.trajectory.rows()
    attitude = WalkFeedback(walk, dataclasses.replace(robot.options.balance, k_com=0.0,
                                                      d_com=0.0, k_foot=0.0, k_yaw=0.0),
                            robot.kinematics_plant())
    ticks = result.time[:-1]
    correction = result.q_desired[:-1, :n] - np.array(
        [walk.trajectory.value(t).ravel() for t in ticks])
    samples = np.array([out for _, out, _ in calls])
    live = []  # what is left of the correction once the extrapolated CoM/foot part is off
    for t, value in zip(ticks, correction):
        k = int(np.floor(t / 0.01 + 1e-6))
        f = t / 0.01 - k
        live.append(value - (samples[k] + f * (samples[k] - samples[max(k - 1, 0)])))
    live = np.array(live)
    on_grid = np.round(ticks / 0.002).astype(int) % 5 == 0
    # At the grid instants: the attitude terms of the very state the engine read there.
    expected = [original(attitude, t, x) for t, _, x in calls[:on_grid.sum()]]
    np.testing.assert_allclose(live[on_grid], expected, rtol=0, atol=1e-12)
    # Between them it is not held: it moves at every 2 ms tick.
    assert np.all(np.abs(np.diff(live, axis=0)).max(axis=1)[1:] > 0)
