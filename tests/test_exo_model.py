"""exo7.urdf against Winter's table (shared/reference/anthropometrics.md) and its own contract."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder

from smclab.models.plants import make_exo_plant

M, H = 70.0, 1.75  # the body mass and height stated in exo7.urdf
FRAME = {"torso": 8.0, "thigh": 3.0, "shank": 2.0, "foot": 0.8}  # exo7.urdf frame masses
WINTER = {"torso": 0.678, "thigh": 0.100, "shank": 0.0465, "foot": 0.0145}  # Table 4.1


@pytest.fixture(scope="module")
def plant():
    return make_exo_plant(1e-3, DiagramBuilder())


def test_segment_masses(plant):
    context = plant.CreateDefaultContext()
    for segment, fraction in WINTER.items():
        names = ["torso"] if segment == "torso" else [f"left_{segment}", f"right_{segment}"]
        for name in names:
            mass = plant.GetBodyByName(name).get_mass(context)
            assert mass == pytest.approx(fraction * M + FRAME[segment], abs=1e-3)
    assert plant.CalcTotalMass(context) == pytest.approx(89.6, abs=1e-3)


def test_joints_actuators_and_limits(plant):
    names = [plant.get_joint_actuator(a).joint().name() for a in plant.GetJointActuatorIndices()]
    assert names == ["left_hip", "left_knee", "left_ankle", "right_hip", "right_knee",
                     "right_ankle"]
    assert plant.num_positions() == 9 and plant.num_actuated_dofs() == 6
    for name in names:
        joint = plant.GetJointByName(name)
        assert np.all(np.isfinite(joint.position_lower_limits()))
        assert joint.position_lower_limits()[0] < joint.position_upper_limits()[0]
    # Segment lengths: thigh 0.245 H, shank 0.246 H (Winter Fig. 4.1).
    knee = plant.GetJointByName("left_knee").frame_on_parent().GetFixedPoseInBodyFrame()
    ankle = plant.GetJointByName("left_ankle").frame_on_parent().GetFixedPoseInBodyFrame()
    assert -knee.translation()[2] == pytest.approx(0.245 * H)
    assert -ankle.translation()[2] == pytest.approx(0.246 * H)


def test_heel_and_toe_contact_geometry(plant):
    for side in ("left", "right"):
        ids = plant.GetCollisionGeometriesForBody(plant.GetBodyByName(f"{side}_foot"))
        assert len(ids) == 2
    ground = plant.GetCollisionGeometriesForBody(plant.world_body())
    assert len(ground) == 1
