"""The arm paper's 3-DOF planar manipulator (seed 002) as a robot description."""

import numpy as np

from smclab.diagrams.robots.base import Plan, Robot
from smclab.diagrams.scenario import SineTorque
from smclab.models.plants import make_arm_plant
from smclab.systems.controllers import (
    PdGains,
    RiseGains,
    SlidingModeGains,
    SuperTwistingGains,
    TdeSmcGains,
    TwistingGains,
)
from smclab.systems.disturbances import arm_paper_disturbance
from smclab.systems.inverse_dynamics import NominalModel
from smclab.systems.references import arm_paper_reference

__all__ = ["Arm"]


class Arm(Robot):
    """``arm3.urdf``, base welded, direct joint torque; ``q(0) = v(0) = 0``.

    Sampling: the controller and the log run at 1 ms, and the discrete plant steps at 1 ms
    (one plant step per control tick, each integrating the held torque). Disturbance sizing:
    a percentage of the paper's ``tau_d = [0.2 sin 2t, 0.1 cos 2t, 0.1 sin t]`` (100 % by
    default, as in the paper).

    Default gains: RISE and twisting are the paper's (Tables 3-4; RISE's ``alpha1 = 4``, see
    ``RiseGains``). The PD (on top of the fixed-base nominal model's feed-forward at the
    desired acceleration) has ``kp = 100 N m/rad, kd = 20 N m s/rad``: damping ratios 0.5 to
    3 over the joints' inertias (0.1 to 4.2 kg m^2), and ``kd T / M <= 0.2`` keeps the 1 ms
    sampled derivative well inside its stability limit of 2.

    The exo and NAO papers' laws get arm defaults from the arm's own numbers, not from a
    search (``lambda_max(M^-1) = 75.6 kg^-1 m^-2`` at ``q = 0``, ``T = 1 ms``); the class
    defaults were sized for the exo and the NAO and fail here:

    - SMC: the class's ``K = 30 N m`` with ``phi = 2 rad/s``. Inside the boundary layer the
      sampled loop is ``S+ = (I - T M^-1 K / phi) S``: with ``phi = 2`` its extreme
      eigenvalue is ``1 - 1.13``, stable; the class's ``phi = 0.5`` gives ``1 - 4.5``, and
      round-off doubled every tick (the 10 s back-end check parted at 1e-3 rad).
    - ASTSMC: ``a0 = 5``, ``mu = 0.2 rad/s``. A sampled super-twisting settles into a
      2-cycle of ``|S| ~ (T A lambda_max / 2)^2``: 0.036 at ``A = 5``, inside ``mu``, so
      ``A`` stops growing; the class's ``a0 = 20, mu = 0.05`` gives 0.57 > ``mu``, ``A``
      grows without bound and joint 3 passes 100 rad/s at 2.3 s.
    - TDE: the model ``Abar`` (``abar_model = 0.5``) with the acceleration that the held
      torque itself produced (``current_acceleration = 1``). With eq. 7's stale pairing the
      coupled arm diverges at 1.4 s at ``c = 0.5`` and tracks at 11-54 mrad at ``c = 0.25``;
      the paper's ``Abar = 0.001`` diverges at 3.1 s.
    """

    name = "arm"
    description = "3-DOF planar arm (arm paper, seed 002)"
    paper_laws = ("rise", "twisting")
    period = 1e-3
    plant_time_step = 1e-3
    default_duration = 10.0
    default_disturbance = 100.0
    default_gains = {"rise": RiseGains(), "twisting": TwistingGains(),
                     "pd": PdGains(kp=100.0, kd=20.0),
                     "smc": SlidingModeGains(phi=2.0),
                     "astsmc": SuperTwistingGains(a0=5.0, mu=0.2),
                     "tde": TdeSmcGains(abar_model=0.5, current_acceleration=1.0)}

    def add_plant(self, builder, scenario, seed, time_step):
        return make_arm_plant(time_step, builder), None

    def kinematics_plant(self):
        return make_arm_plant(0.0)

    def nominal_model(self):
        return NominalModel(make_arm_plant(0.0))

    def plan(self, scenario, duration, terrain):
        return Plan(make_reference=arm_paper_reference)

    def set_initial_state(self, plant, plant_context, plan, terrain):
        plant.SetPositionsAndVelocities(plant_context, np.zeros(plant.num_multibody_states()))

    def disturbance_at(self, percent, plan_name, plan, model):
        if not percent:
            return None
        paper = arm_paper_disturbance(percent / 100.0)
        return SineTorque(amplitude=paper.amplitudes[0].tolist(),
                          frequency=paper.frequencies[0].tolist(), phase=paper.phases[0].tolist())
