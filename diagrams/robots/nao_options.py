"""The NAO's scenario options: what a scenario may change in its description (its walk and
walking engine, the sensors the engine reads), and :func:`sensed_options`, the engine on the
NAO's sensors with its gains for their delay."""

import dataclasses

from smclab.diagrams.robots.nao_sensor_options import Fsr, Imu, Observer
from smclab.diagrams.sensors import EncoderQuantisation
from smclab.diagrams.transmission import TransformerOptions
from smclab.planning.nao.balance import BalanceGains
from smclab.planning.nao.step_adjustment import StepAdjustment
from smclab.planning.nao.walk import WalkParameters

__all__ = ["SENSED_BALANCE", "NaoOptions", "sensed_options"]


@dataclasses.dataclass(frozen=True)
class NaoOptions:
    """What a scenario may change in the NAO's description: its walk and walking engine.

    Attributes
    ----------
    walk : WalkParameters
        The walk's plan.
    balance : BalanceGains
        The walking engine's feedback (torso attitude, CoM, footholds, swing-foot levelling).
    feedback_period : float or None
        The engine runs on its own cycle (s; the DCM's 10 ms), or at every read of the law
        (``None``).
    feedback_hold : str
        Between the engine's instants (:data:`~smclab.systems.sampled.HOLDS`).
    live_attitude : bool
        With a ``feedback_period``: the torso-attitude terms at every read nonetheless.
    average_rates : bool
        The engine reads the plant's velocities (the gyro, the CoM's rate) as their mean over
        the latest two DCM cycles (:func:`~smclab.planning.nao.balance.averaged_rates`, on the
        ``feedback_period`` or the robot's 10 ms ``period``), its positions as they are.
    fsr, imu, encoders : Fsr, Imu, EncoderQuantisation or None
        The engine reads the soles' FSRs, the torso's inertial unit, the joint encoders
        (:mod:`~smclab.diagrams.robots.nao_sensing`; NAO V5: 4096 counts per turn); ``None``
        (all three by default): the plant's own state, exactly.
    sensor_delay : int
        With a sensor: the engine's cycles between a sample and its reading (0: the sample
        of the engine's own cycle, as the engine reads the plant without sensors). The whole
        engine state is of that one sample (the unsensed base's too), and the engine's CoM,
        foothold and CoP terms compare it with the plan of the sample's instant.
    observer : Observer or None
        With sensors: the engine reads estimates of its state now from them (Kalman
        predictors over ``sensor_delay``, :mod:`~smclab.diagrams.robots.nao_observer`);
        ``None`` (the default): the readings as they arrive.
    step_adjustment : StepAdjustment or None
        The engine moves the swing foot's landing by the measured capture point's error
        (:mod:`~smclab.planning.nao.step_adjustment`; needs a ``feedback_period``, and
        ``fsr`` for a ``blend`` > 0); ``None`` (the default): the plan's footholds.
    transformer : TransformerOptions
        How a torque law drives the servos: the held command's ramp and the law's torque
        clamp (:class:`~smclab.diagrams.transmission.TransformerOptions`; default: no ramp,
        the clamp at the effort limits).
    """

    walk: WalkParameters = WalkParameters()
    balance: BalanceGains = BalanceGains(k_ankle=1.0, d_ankle=0.05, d_com=0.05, k_foot=0.5,
                                         k_yaw=0.5, k_level=1.0)
    feedback_period: float | None = 0.01
    feedback_hold: str = "extrapolate"
    live_attitude: bool = True
    average_rates: bool = False
    fsr: Fsr | None = None
    imu: Imu | None = None
    encoders: EncoderQuantisation | None = None
    sensor_delay: int = 0
    observer: Observer | None = None
    step_adjustment: StepAdjustment | None = None
    transformer: TransformerOptions = TransformerOptions()


#: The engine's feedback on the NAO's sensors, per ``sensor_delay`` (cycles). A cycle of delay
#: takes phase from the engine's loops, most from its rate terms: the gyro term ``d_ankle``
#: goes down from 0.05 to 0.035, the FSRs' CoP and foot-force terms close a loop on the
#: measured ZMP itself, and the foothold term ``k_foot`` goes up to 1.2, so that in double
#: support the legs follow where the feet are measured. Chosen on the ZMP's RMS error over
#: the straight and right walks on carpet seed 0.
SENSED_BALANCE = {
    1: BalanceGains(k_ankle=1.0, d_ankle=0.035, d_com=0.05, k_foot=1.2, k_yaw=0.5,
                    k_level=1.0, k_cop_pitch=0.4, k_cop_roll=0.15, k_force=0.0005),
}


def sensed_options(delay=1, options=None):
    """``options`` (default: :class:`NaoOptions`'s) with the engine on the NAO's sensors.

    The soles' FSRs and the inertial unit (noise-free), the joint encoders of 12 bits (4096
    counts per turn, velocity by differencing), ``sensor_delay`` ``delay`` cycles, and
    ``balance`` :data:`SENSED_BALANCE`'s gains for that delay.

    Raises
    ------
    ValueError
        For a ``delay`` without gains in :data:`SENSED_BALANCE` (named, with those that have).
    """
    if isinstance(delay, bool) or delay not in SENSED_BALANCE:
        raise ValueError(f"sensed_options has no engine gains for sensor_delay {delay!r}; "
                         f"it has them for {', '.join(map(str, SENSED_BALANCE))}")
    return dataclasses.replace(
        NaoOptions() if options is None else options, fsr=Fsr(), imu=Imu(),
        encoders=EncoderQuantisation(4096, velocity="difference"), sensor_delay=delay,
        balance=SENSED_BALANCE[delay])
