"""systems/ground_reaction.py: the Python CoP from contact forces (re-exported by zmp.py)."""

import numpy as np

from smclab.systems import ground_reaction, zmp
from smclab.systems.ground_reaction import center_of_pressure


def test_center_of_pressure_is_the_point_of_zero_horizontal_moment():
    points = [[0.1, 0.0, 0.0], [0.3, 0.2, 0.0], [0.0, 0.0, 0.01]]
    forces = [[0.0, 0.0, 10.0], [0.0, 0.0, 30.0], [2.0, -1.0, 0.0]]
    # x = (0.1*10 + 0.3*30 - 0.01*2) / 40, y = (0.2*30 + 0.01*1) / 40, by hand.
    np.testing.assert_allclose(center_of_pressure(points, forces),
                               [(1.0 + 9.0 - 0.02) / 40.0, (6.0 + 0.01) / 40.0], rtol=1e-15)


def test_an_unloaded_or_empty_contact_has_no_center_of_pressure():
    assert np.isnan(center_of_pressure([[0.0, 0.0, 0.0]], [[1.0, 0.0, 0.0]])).all()
    assert np.isnan(center_of_pressure(np.zeros((0, 3)), np.zeros((0, 3)))).all()


def test_zmp_re_exports_the_same_objects():
    for name in ("CenterOfPressure", "center_of_pressure", "ground_contact_points"):
        assert getattr(zmp, name) is getattr(ground_reaction, name)
