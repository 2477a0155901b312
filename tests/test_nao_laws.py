"""The NAO's re-gained laws hold the walk where their old gains fell, and the matrix says what
it measured up to a fall."""

import dataclasses

import numpy as np
import pytest

from smclab.analysis.walk_quality import torso_roll_pitch
from smclab.diagrams import run
from smclab.experiments.matrix import DIVERGED, FINAL, fall_limit
from smclab.experiments.report import Links, render_matrix
from smclab.systems.controllers import SuperTwistingGains


@pytest.fixture(scope="module")
def old_astsmc():
    """ASTSMC at its class defaults (its NAO defaults before it had its own): it falls."""
    return run("nao", "astsmc", SuperTwistingGains(), scenario="straight", duration=2.0,
               progress=False)


def test_astsmc_at_its_nao_defaults_stays_upright_where_its_class_defaults_fall(old_astsmc):
    assert old_astsmc.fell and old_astsmc.fall_time < 2.0
    result = run("nao", "astsmc", scenario="straight", duration=2.5, progress=False)
    assert not result.fell
    roll, pitch = torso_roll_pitch(result.plant_q)
    assert np.degrees(np.max(np.abs(roll))) < 3.0 and np.degrees(np.max(np.abs(pitch))) < 3.0


def test_the_fall_limit_names_the_joint_longest_at_its_limit_and_the_first_off(old_astsmc):
    before = old_astsmc.time <= old_astsmc.fall_time
    count = int(before.sum())
    control = np.zeros_like(old_astsmc.control)
    control[:count * 2 // 5, 3] = -3.1  # LKneePitch at its 3.02 N m limit, 40 % of samples
    control[:count // 5, 8] = 3.05  # RKneePitch at it, 20 %
    q = old_astsmc.q_desired.copy()
    q[count // 2:, 5] += 2 * DIVERGED  # LAnkleRoll leaves its reference at the middle sample
    q[count - 1:, 1] += 2 * DIVERGED  # LHipRoll only at the last one
    made = dataclasses.replace(old_astsmc, control=control, q=q)
    expected = (f"LKneePitch at its 3.0 N m limit 40 % of 0-{made.fall_time:.2f} s; LAnkleRoll "
                f"first off its reference by 0.1 rad at {made.time[count // 2]:.2f} s")
    assert fall_limit(made) == expected


def test_the_fall_limit_names_the_joint_whose_saturation_rose_before_the_fall(old_astsmc):
    before = old_astsmc.time <= old_astsmc.fall_time
    count = int(before.sum())
    final = np.flatnonzero(before & (old_astsmc.time > old_astsmc.fall_time - FINAL))
    control = np.zeros_like(old_astsmc.control)
    control[:count // 2, 3] = 3.1  # LKneePitch at its limit over the first half only
    control[final[: final.size * 3 // 4], 4] = -3.05  # LAnklePitch over 3/4 of the last second
    control[: (count - final.size) // 10, 4] = 3.05  # ... and over 1/10 of the time before it
    made = dataclasses.replace(old_astsmc, control=control, q=old_astsmc.q_desired.copy())
    late = 100 * (final.size * 3 // 4) / final.size
    early = 100 * ((count - final.size) // 10) / (count - final.size)
    assert fall_limit(made) == (f"LKneePitch at its 3.0 N m limit 50 % of 0-{made.fall_time:.2f}"
                                f" s; LAnklePitch at its limit {late:.0f} % of its last 1 s, "
                                f"{early:.0f} % before")


def test_the_matrix_prints_the_limit_beside_a_fall(tmp_path):
    measures = {"duration": 14.0, "rms": 0.1, "chattering": 900.0, "fell": True,
                "fall_time": 2.47, "distance": 0.1, "limit": "LKneePitch at its 3.0 N m limit"}
    walks = dict(measures, fell=False, fall_time=None)
    rows = [{"id": "nao-tde", "measures": walks, "diverged": None, "failure": None},
            {"id": "arm-pd", "measures": walks, "diverged": None, "failure": None},
            {"id": "nao-tde_paper", "measures": measures, "diverged": None, "failure": None}]
    text = render_matrix(rows, Links(tmp_path))
    # The preset's row sits with its robot's rows.
    assert [line.split("|")[2].strip() for line in text.splitlines()
            if line.startswith("| nao") or line.startswith("| arm")] == ["tde", "tde_paper", "pd"]
    assert "| nao | tde_paper | 14 | 0.1000 | 900 | yes, at 2.47 s: LKneePitch at its 3.0 N m " \
           "limit | 0.100 |" in text
    assert "| nao | tde | 14 | 0.1000 | 900 | no | 0.100 |" in text
