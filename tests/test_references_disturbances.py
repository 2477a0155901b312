"""Reference sources and joint-torque disturbances against their closed forms."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.trajectories import PiecewisePolynomial

from smclab.systems.disturbances import SineDisturbance, arm_paper_disturbance
from smclab.systems.references import (
    SinusoidReference,
    TrajectoryReference,
    arm_paper_reference,
)


def outputs(system, t):
    context = system.CreateDefaultContext()
    context.SetTime(t)
    return {system.get_output_port(i).get_name(): system.get_output_port(i).Eval(context)
            for i in range(system.num_output_ports())}


@pytest.mark.parametrize("t", [0.0, 0.3, 1.7, 6.2])
def test_arm_paper_reference_closed_form(t):
    out = outputs(arm_paper_reference(), t)
    q = [np.sin(t), np.cos(t), np.sin(t + np.pi / 3)]
    v = [np.cos(t), -np.sin(t), np.cos(t + np.pi / 3)]
    np.testing.assert_allclose(out["desired_state"], q + v, atol=1e-14)
    np.testing.assert_allclose(out["desired_acceleration"], -np.array(q), atol=1e-14)


def test_sinusoid_reference_with_offset():
    reference = SinusoidReference([0.5, 2.0], [3.0, 1.0], [0.0, 1.0], offsets=[1.0, -1.0])
    t = 0.4
    out = outputs(reference, t)
    np.testing.assert_allclose(out["desired_state"][:2],
                               [1.0 + 0.5 * np.sin(1.2), -1.0 + 2.0 * np.sin(1.4)], atol=1e-14)
    np.testing.assert_allclose(out["desired_state"][2:],
                               [1.5 * np.cos(1.2), 2.0 * np.cos(1.4)], atol=1e-14)


def test_trajectory_reference_matches_polynomial():
    times = np.linspace(0.0, 2.0, 9)
    values = np.vstack([np.sin(times), times**2])
    trajectory = PiecewisePolynomial.CubicShapePreserving(times, values, True)
    reference = TrajectoryReference(trajectory)
    for t in (0.1, 0.77, 1.9):
        out = outputs(reference, t)
        np.testing.assert_allclose(out["desired_state"][:2], trajectory.value(t).ravel())
        np.testing.assert_allclose(out["desired_state"][2:],
                                   trajectory.EvalDerivative(t, 1).ravel())
        np.testing.assert_allclose(out["desired_acceleration"],
                                   trajectory.EvalDerivative(t, 2).ravel())


def test_bad_reference_input():
    with pytest.raises(ValueError, match="frequencies"):
        SinusoidReference([1.0, 1.0], [1.0], [0.0, 0.0])
    with pytest.raises(ValueError, match="PiecewisePolynomial"):
        TrajectoryReference(np.zeros(3))


@pytest.mark.parametrize("t", [0.0, 0.9, 3.3])
def test_arm_paper_disturbance_and_its_sign(t):
    out = outputs(arm_paper_disturbance(), t)
    tau_d = [0.2 * np.sin(2 * t), 0.1 * np.cos(2 * t), 0.1 * np.sin(t)]
    np.testing.assert_allclose(out["disturbance"], tau_d, atol=1e-15)
    # M qdd + C v + G + tau_d = tau: the plant receives -tau_d.
    np.testing.assert_allclose(out["generalized_force"], -np.array(tau_d), atol=1e-15)


def test_sum_of_sines_matches_closed_form():
    amplitudes = [[1.0, 0.5], [0.2, 0.3]]
    frequencies = [[1.0, 2.0], [5.0, 7.0]]
    phases = [[0.0, 0.1], [0.2, 0.3]]
    source = SineDisturbance(amplitudes, frequencies, phases)
    for t in (0.0, 0.5, 2.25):
        np.testing.assert_allclose(outputs(source, t)["disturbance"], source.value(t),
                                   atol=1e-14)
    np.testing.assert_allclose(source.value(0.5), [
        np.sin(0.5) + 0.2 * np.sin(2.7), 0.5 * np.sin(1.1) + 0.3 * np.sin(3.8)])


def test_bad_disturbance_input():
    with pytest.raises(ValueError, match="one shape"):
        SineDisturbance([1.0, 2.0], [1.0], [0.0, 0.0])
    with pytest.raises(ValueError, match="scale"):
        arm_paper_disturbance(-1.0)


@pytest.mark.parametrize("terms", [1, 3])
def test_force_added_flat_is_the_negated_disturbance_bitwise(terms):
    # The plant's -tau_d, added to a builder as its own sines, against the closed form and
    # against the negation of the Diagram's tau_d, bit for bit.
    rng = np.random.default_rng(terms)
    source = SineDisturbance(rng.uniform(-1, 1, (terms, 3)), rng.uniform(0, 20, (terms, 3)),
                             rng.uniform(-np.pi, np.pi, (terms, 3)))
    builder = DiagramBuilder()
    port = source.add_force_to(builder, "disturbance_force")
    builder.ExportOutput(port, "force")
    flat = builder.Build()
    assert flat.GetSubsystemByName("disturbance_force") is not None
    for t in (0.0, 0.123, 2.5, 7.77):
        context = flat.CreateDefaultContext()
        context.SetTime(t)
        force = flat.get_output_port(0).Eval(context)
        np.testing.assert_array_equal(force, -outputs(source, t)["disturbance"])
        np.testing.assert_array_equal(force, outputs(source, t)["generalized_force"])
        np.testing.assert_allclose(force, -source.value(t), atol=1e-14)
