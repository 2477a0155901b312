"""References added flat into a loop give their Diagrams' bits; logged ports split in parts."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource
from pydrake.trajectories import PiecewisePolynomial

from smclab.diagrams.logs import LogLayout
from smclab.systems.references import (
    FlatReference,
    SinusoidReference,
    TrajectoryReference,
    add_reference,
)


def _references():
    times = np.array([0.0, 0.4, 1.0, 1.7])
    knots = np.array([[0.0, 0.3, -0.2, 0.1], [1.0, 0.5, 0.7, 0.2]])
    return [SinusoidReference([1.0, 0.5], [1.0, 2.0], [0.0, 0.3]),
            SinusoidReference([1.0, 0.5], [1.0, 2.0], [0.0, 0.3], offsets=[0.2, -0.1]),
            TrajectoryReference(PiecewisePolynomial.CubicShapePreserving(times, knots, True))]


@pytest.mark.parametrize("index", range(3))
def test_flat_reference_gives_its_diagrams_bits(index):
    nested, flat_copy = _references()[index], _references()[index]
    builder = DiagramBuilder()
    whole = builder.AddSystem(nested)
    flat = add_reference(builder, flat_copy, name="ref")
    assert isinstance(flat, FlatReference) and not flat.HasInputPort("plant_state")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    for t in (0.0, 0.37, 1.2, 2.5):  # 2.5: past the trajectory's end
        context.SetTime(t)
        for name in ("desired_state", "desired_acceleration"):
            port = flat.GetOutputPort(name)
            np.testing.assert_array_equal(
                port.Eval(port.get_system().GetMyContextFromRoot(context)),
                whole.GetOutputPort(name).Eval(whole.GetMyContextFromRoot(context)))
    with pytest.raises(ValueError, match="no output port 'torque'"):
        flat.GetOutputPort("torque")


def test_another_reference_is_added_whole():
    builder = DiagramBuilder()
    source = ConstantVectorSource(np.zeros(2))
    assert add_reference(builder, source) is source and source.get_name() == "reference"


def test_a_port_logged_in_parts_reads_as_its_slices():
    builder = DiagramBuilder()
    first = builder.AddSystem(ConstantVectorSource(np.array([1.0, 2.0, 3.0])))
    second = builder.AddSystem(ConstantVectorSource(np.array([-4.0, 5.0])))
    logs = LogLayout(builder, 0.1)
    logs.add_parts(first.get_output_port(), [("a", 1), ("b", 2)]).add(
        "c", second.get_output_port(), negated=True)
    assert "b" in logs and "first" not in logs
    with pytest.raises(ValueError, match="already logged"):
        logs.add_parts(second.get_output_port(), [("c", 1), ("d", 1)])
    with pytest.raises(ValueError, match="do not sum"):
        logs.add_parts(second.get_output_port(), [("d", 1)])
    logs.finish()
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    diagram.ForcedPublish(context)
    _, out = logs.read(context)
    np.testing.assert_array_equal(out["a"], [[1.0]])
    np.testing.assert_array_equal(out["b"], [[2.0, 3.0]])
    np.testing.assert_array_equal(out["c"], [[4.0, -5.0]])
