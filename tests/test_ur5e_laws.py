"""Every registered law on the UR5e with its default gains of ``models/ur5e/robot.yaml``.

One second of the robot's joint-space sines (its 0.5 ms law and plant step) per law, no
disturbance: the run must not diverge and its MRSE must stay under about three times the value
measured when the gains were chosen (the comment beside each bound). At a 1 ms step RISE rings
wrist_3: its derivative gain ``ks + 1`` is at least 1 N m s/rad, above the joint's sampling
limit ``2 A / T = 0.91`` (``A = 1 / (M^-1)_66 = 4.56e-4 kg m^2``); a test pins it.
"""

import pytest

from smclab.analysis.metrics import mrse
from smclab.diagrams import run
from smclab.diagrams.divergence import SimulationDiverged
from smclab.systems.controllers.registry import laws

DURATION = 1.0
#: MRSE bound (rad) per law over the whole 1 s run (the start-up transient included: the
#: arm starts at rest on a moving reference), about 3x the value measured with the defaults.
BOUNDS = {
    "pd": 4.0e-2,        # measured 1.35e-2
    "smc": 2.6e-2,       # measured 8.54e-3
    "astsmc": 1.4e-2,    # measured 4.62e-3
    "tde": 5.5e-3,       # measured 1.81e-3
    "twisting": 5.4e-2,  # measured 1.79e-2
    "rise": 8.4e-2,      # measured 2.80e-2
    "smc_implicit": 2.6e-2,       # measured 8.72e-3
    "twisting_implicit": 5.4e-2,  # measured 1.80e-2
    "super_twisting_implicit": 1.5e-2,  # measured 4.91e-3
}
#: The 1 ms law and plant step at which RISE rings (s).
SLOW_STEP = 1e-3


def test_every_registered_law_has_a_bound():
    assert set(laws()) == set(BOUNDS)


@pytest.mark.parametrize("law", sorted(BOUNDS))
def test_law_tracks_the_ur5e(law):
    result = run("ur5e", law, duration=DURATION, progress=False)
    assert mrse(result) < BOUNDS[law]


def test_rise_rings_wrist_3_at_1ms():
    with pytest.raises(SimulationDiverged) as raised:
        run("ur5e", "rise", duration=0.2, period=SLOW_STEP, plant_time_step=SLOW_STEP,
            progress=False)
    assert "wrist_3" in raised.value.joints
