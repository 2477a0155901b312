# The arm's robustness ladders: the 3-DOF planar arm tracking the arm paper's reference from
# rest, every law at the robot's default gains. Read by smclab.experiments.bench.
robot: arm
title: "Robustness benchmark: the 3-DOF arm"
criterion:
  description: >-
    Every joint's RMS tracking error over t >= 2 s is at most 0.02 rad, and the run does not
    diverge.
  # The paper's reference starts 1 rad (joint 2) off q(0) = 0; every law that tracks at all
  # has worked that off within 2 s at the default gains (RISE, the slowest, is at 0.011 rad
  # RMS over 2-5 s unperturbed).
  settling_time: 2.0
  # 0.02 rad (1.1 deg): about twice RISE's unperturbed RMS over 2-5 s, ten to twenty times
  # PD's, SMC's and TDE's; twisting at the paper's gains (0.46 rad on joint 1, gravity above
  # c1 - c2) fails unperturbed.
  rms_threshold: 0.02
# 5 s: the transient and three seconds of tracking (a 1 rad/s reference: half a period).
duration: 5.0
# --quick: long enough that the torque step (at 2.5 s) falls inside the scored window.
quick_duration: 3.0
# A law passes a level when at least this share of the held-out seeds succeed.
pass_share: 0.9
# Seeds: tuning_seeds are for tuning gains against the ladder, heldout_seeds score it; each
# seed draws the disturbance below and every noise sample.
tuning_seeds: [1, 2, 3, 4, 5]
heldout_seeds: [101, 102, 103, 104, 105, 106, 107, 108, 109, 110]
# The quick ladder smclab reproduce runs (at quick_duration, within 60 s on two workers):
# six laws on every category at levels 0 and 3 on the first two held-out seeds, 6 x (1 + 8)
# x 2 = 108 runs (level 0 is one scenario in every category) of ~0.4 CPU s each. RISE and
# twisting fail level 0 on every seed at the 3 s horizon (RISE has not settled, twisting does
# not track at the paper's gains) and so score 0 throughout; they run for the arm paper's
# chattering claim (experiments/bench_claims.yaml), which compares their control.
quick: {laws: [pd, smc, astsmc, tde, rise, twisting], levels: [0, 3], seeds: 2}
# On every level: the paper's tau_d sizes (0.2, 0.1, 0.1 N m) as three sines per joint whose
# weights, frequencies (0.5-3 Hz) and phases the seed draws, so that every category's runs
# differ from seed to seed.
base:
  disturbance: !MultiSineTorque {amplitude: [0.2, 0.1, 0.1], terms: 3}
categories:
  model_error:
    description: >-
      The plant has every mass and inertia scaled by 1 + error; the law's model and the robot
      data a law reads (TDE's joint inertias and holding torques) keep the URDF's.
    axis: "plant mass and inertia error (share)"
    # The rule: a level changes the plant, not the law, so that every law meets the error,
    # model-free ones (RISE, twisting, TDE) included; a model-based law's model is then
    # 1 / (1 + error) of the plant. Identified link masses are a few percent off; 0.5 and 1.0
    # (twice the mass: a payload as heavy as the arm) are beyond any paper's model error.
    values: [0.0, 0.05, 0.1, 0.2, 0.5, 1.0]
    levels:
      - {}
      - {plant_mass_error: 0.05}
      - {plant_mass_error: 0.1}
      - {plant_mass_error: 0.2}
      - {plant_mass_error: 0.5}
      - {plant_mass_error: 1.0}
  noise:
    description: >-
      Gaussian noise on the measured joint positions and velocities (std position, 10 x in
      rad/s on the velocity), drawn at every 1 ms tick.
    axis: "position noise std (rad)"
    # A 14-bit absolute encoder's resolution is 4e-4 rad; 1e-2 rad (0.6 deg) is a bad sensor,
    # 0.1 and 0.3 rad are beyond any. White noise at the 1 kHz tick is mostly filtered by the
    # links' inertia: every law but twisting holds 0.1 rad at the default gains.
    values: [0.0, 1.0e-3, 1.0e-2, 3.0e-2, 1.0e-1, 3.0e-1]
    levels:
      - {}
      - {sensors: [{position_std: 1.0e-3, velocity_std: 1.0e-2}]}
      - {sensors: [{position_std: 1.0e-2, velocity_std: 1.0e-1}]}
      - {sensors: [{position_std: 3.0e-2, velocity_std: 3.0e-1}]}
      - {sensors: [{position_std: 1.0e-1, velocity_std: 1.0}]}
      - {sensors: [{position_std: 3.0e-1, velocity_std: 3.0}]}
  quantisation:
    description: >-
      Incremental encoders of N counts per turn; the velocity is the quantised positions'
      backward difference over the 1 ms period.
    axis: "encoder resolution (rad per count)"
    # 2 pi / N: 16 bits (65536) down to 256 counts, below any robot's joint encoder. The
    # NAO's 12-bit encoders are 4096 counts.
    values: [0.0, 9.59e-5, 3.83e-4, 1.53e-3, 6.14e-3, 2.45e-2]
    levels:
      - {}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 65536}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 16384}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 4096}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 1024}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 256}]}
  torque_noise:
    description: "Gaussian torque noise on every joint's command, drawn at every 1 ms tick."
    axis: "torque noise std (N m)"
    # The arm's gravity torques are tens of N m at joint 1; white noise at 1 kHz is mostly
    # filtered by the links' inertia, so the ladder goes to ten times them.
    values: [0.0, 1.0, 10.0, 30.0, 100.0, 300.0]
    levels:
      - {}
      - {actuators: [!TorqueNoise {std: 1.0}]}
      - {actuators: [!TorqueNoise {std: 10.0}]}
      - {actuators: [!TorqueNoise {std: 30.0}]}
      - {actuators: [!TorqueNoise {std: 100.0}]}
      - {actuators: [!TorqueNoise {std: 300.0}]}
  torque_step:
    description: >-
      A torque step on every joint from t = 2.5 s to the end (inside the scored window), of
      the size given on joint 1 and half of it on joints 2 and 3.
    axis: "step on joint 1 (N m)"
    values: [0.0, 1.0, 3.0, 10.0, 30.0, 100.0]
    levels:
      - {}
      - {actuators: [!TorqueStep {times: [2.5], durations: [10.0], magnitudes: [1.0, 0.5, 0.5]}]}
      - {actuators: [!TorqueStep {times: [2.5], durations: [10.0], magnitudes: [3.0, 1.5, 1.5]}]}
      - {actuators: [!TorqueStep {times: [2.5], durations: [10.0], magnitudes: [10.0, 5.0, 5.0]}]}
      - {actuators: [!TorqueStep {times: [2.5], durations: [10.0], magnitudes: [30.0, 15.0, 15.0]}]}
      - {actuators: [!TorqueStep {times: [2.5], durations: [10.0], magnitudes: [100.0, 50.0, 50.0]}]}
  delay:
    description: "The plant receives the command of N law periods (1 ms each) before."
    axis: "actuation delay (ms)"
    # One period is every digital loop's; 20 ms is a slow fieldbus round trip. At the default
    # gains, tuned for the undelayed 1 ms loop of an arm whose lightest mode is 0.013 kg m^2
    # (lambda_max(M^-1) = 75.6), one period already destabilises PD (kd T lambda = 1.5).
    values: [0.0, 1.0, 2.0, 5.0, 10.0, 20.0]
    levels:
      - {}
      - {actuators: [!ActuationDelay {periods: 1}]}
      - {actuators: [!ActuationDelay {periods: 2}]}
      - {actuators: [!ActuationDelay {periods: 5}]}
      - {actuators: [!ActuationDelay {periods: 10}]}
      - {actuators: [!ActuationDelay {periods: 20}]}
  friction:
    description: >-
      Coulomb friction in every joint of the plant, -F tanh(v / 0.1 rad/s); the laws' models
      know none of it.
    axis: "Coulomb friction per joint (N m)"
    # The paper's disturbance is 0.2 N m on joint 1; 2 N m is ten times it. The friction's
    # slope at rest, F / 0.1 rad/s, times the 1 ms step and lambda_max(M^-1) = 75.6 stays
    # below 2 up to 2.6 N m, so the plant's explicit step is stable on every level.
    values: [0.0, 0.1, 0.3, 1.0, 2.0]
    levels:
      - {}
      - {joint_friction: {torque: [0.1], speed: 0.1}}
      - {joint_friction: {torque: [0.3], speed: 0.1}}
      - {joint_friction: {torque: [1.0], speed: 0.1}}
      - {joint_friction: {torque: [2.0], speed: 0.1}}
  pushes:
    description: >-
      One push on the tip of link 3, an impulse of the given size as a 50 ms half-sine force
      in the arm's x-z plane, at a time (2.2-2.8 s, inside the scored window) and in a
      direction drawn from the seed.
    axis: "impulse (N s)"
    # The tip's apparent mass is 1-11 kg with the pose and the direction (computed, J M^-1
    # J^T), so 0.1 N s moves it at 0.01-0.1 m/s; 10 N s (a hard shove) is beyond any paper's
    # disturbance.
    values: [0.0, 0.1, 0.3, 1.0, 3.0, 10.0]
    levels:
      - {}
      - {pushes: {impulse: 0.1, duration: 0.05, start: 2.2, end: 2.8, point: [0.3, 0, 0], normal: [0, 1, 0]}}
      - {pushes: {impulse: 0.3, duration: 0.05, start: 2.2, end: 2.8, point: [0.3, 0, 0], normal: [0, 1, 0]}}
      - {pushes: {impulse: 1.0, duration: 0.05, start: 2.2, end: 2.8, point: [0.3, 0, 0], normal: [0, 1, 0]}}
      - {pushes: {impulse: 3.0, duration: 0.05, start: 2.2, end: 2.8, point: [0.3, 0, 0], normal: [0, 1, 0]}}
      - {pushes: {impulse: 10.0, duration: 0.05, start: 2.2, end: 2.8, point: [0.3, 0, 0], normal: [0, 1, 0]}}
# The categories whose chattering against level the report draws: the noise-like ones.
chattering_categories: [noise, quantisation, torque_noise]
