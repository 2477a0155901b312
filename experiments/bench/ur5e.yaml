# The UR5e's robustness ladders: the 6-DOF arm tracking its joint-space sines from q_d(0),
# every law at the robot's default gains, a 0.5 ms law and plant step. Read by
# smclab.experiments.bench.
robot: ur5e
title: "Robustness benchmark: the UR5e"
criterion:
  description: >-
    Every joint's RMS tracking error over t >= 1 s is at most 0.005 rad, and the run does not
    diverge.
  # The run starts on the reference; 1 s lets the disturbance's and a perturbation's onset
  # transients pass.
  settling_time: 1.0
  # 0.005 rad (0.29 deg) is about 4 mm at the tool at the UR5e's 0.85 m reach; every law
  # tracks at 1-4e-4 rad unperturbed, so the threshold leaves a factor of 10 for the ladders.
  rms_threshold: 0.005
# 3 s: two seconds scored after the settling second, the torque step and the push inside
# them; a run is 1.01 CPU s (bench/exo.yaml's time budget).
duration: 3.0
# --quick: long enough that the torque step (at 2 s) falls inside the scored window.
quick_duration: 2.5
# A law passes a level when at least this share of the held-out seeds succeed.
pass_share: 0.9
# Seeds: tuning_seeds are for tuning gains against the ladder, heldout_seeds score it; each
# seed draws the disturbance below and every noise sample. Six held-out seeds (a level
# passed with 6 of 6) keep all four robots' full ladders within the time budget
# (bench/exo.yaml): 8 laws x 40 levels x 6 seeds = 1920 runs, 1.9e3 CPU s.
tuning_seeds: [1, 2, 3, 4, 5]
heldout_seeds: [101, 102, 103, 104, 105, 106]
# On every level: per joint, the torque that accelerates its apparent inertia at q_d(0) by
# 1 rad/s^2 (A_i = 1 / (M^-1)_ii = 1.53, 1.31, 0.242, 0.0127, 0.00526, 0.000456 kg m^2, see
# robot.yaml), as three sines whose weights, frequencies (0.5-3 Hz) and phases the seed draws.
# A share of the effort limits instead would swamp the wrists: 0.28 N m moves wrist_3 by
# 0.24 rad under its PD gain of 0.41 N m/rad.
base:
  disturbance: !MultiSineTorque {amplitude: [1.53, 1.31, 0.242, 0.0127, 0.00526, 0.000456], terms: 3}
categories:
  model_error:
    description: >-
      The plant has every mass and inertia scaled by 1 + error; the law's model and the robot
      data a law reads (TDE's joint inertias and holding torques) keep the published ones.
    axis: "plant mass and inertia error (share)"
    # The rule: a level changes the plant, not the law, so that every law meets the error,
    # model-free ones (RISE, twisting, TDE) included; a model-based law's model is then
    # 1 / (1 + error) of the plant. The published mass table is a few percent off a real
    # arm's (cables, a tool); 0.5 and 1.0 (an unmodelled payload as heavy as the arm) are
    # beyond any paper's model error.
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
      rad/s on the velocity), drawn at every 0.5 ms tick.
    axis: "position noise std (rad)"
    # The UR5e's encoders resolve about 1e-5 rad; 1e-2 rad is a bad sensor, 0.1 rad beyond any.
    values: [0.0, 1.0e-4, 1.0e-3, 1.0e-2, 3.0e-2, 1.0e-1]
    levels:
      - {}
      - {sensors: [{position_std: 1.0e-4, velocity_std: 1.0e-3}]}
      - {sensors: [{position_std: 1.0e-3, velocity_std: 1.0e-2}]}
      - {sensors: [{position_std: 1.0e-2, velocity_std: 1.0e-1}]}
      - {sensors: [{position_std: 3.0e-2, velocity_std: 3.0e-1}]}
      - {sensors: [{position_std: 1.0e-1, velocity_std: 1.0}]}
  quantisation:
    description: >-
      Incremental encoders of N counts per turn; the velocity is the quantised positions'
      backward difference over the 0.5 ms period.
    axis: "encoder resolution (rad per count)"
    # 2 pi / N: 16 bits (65536) down to 256 counts; the UR5e's own are finer than 16 bits.
    values: [0.0, 9.59e-5, 3.83e-4, 1.53e-3, 6.14e-3, 2.45e-2]
    levels:
      - {}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 65536}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 16384}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 4096}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 1024}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 256}]}
  torque_noise:
    description: "Gaussian torque noise on every joint's command, drawn at every 0.5 ms tick."
    axis: "torque noise std (N m)"
    # The same std on every joint: 30 N m is the wrists' whole effort limit.
    values: [0.0, 0.1, 1.0, 3.0, 10.0, 30.0]
    levels:
      - {}
      - {actuators: [!TorqueNoise {std: 0.1}]}
      - {actuators: [!TorqueNoise {std: 1.0}]}
      - {actuators: [!TorqueNoise {std: 3.0}]}
      - {actuators: [!TorqueNoise {std: 10.0}]}
      - {actuators: [!TorqueNoise {std: 30.0}]}
  torque_step:
    description: >-
      A torque step from t = 2 s to the end (inside the scored window) of a rad/s^2 times
      each joint's apparent inertia A_i: the same acceleration on every joint.
    axis: "step as an acceleration a (rad/s^2)"
    # 100 rad/s^2 is 153 N m on the shoulder (its effort limit) and 0.046 N m on wrist_3.
    values: [0.0, 1.0, 3.0, 10.0, 30.0, 100.0]
    levels:
      - {}
      - {actuators: [!TorqueStep {times: [2.0], durations: [10.0], magnitudes: [1.53, 1.31, 0.242, 0.0127, 0.00526, 0.000456]}]}
      - {actuators: [!TorqueStep {times: [2.0], durations: [10.0], magnitudes: [4.59, 3.93, 0.726, 0.0381, 0.01578, 0.001368]}]}
      - {actuators: [!TorqueStep {times: [2.0], durations: [10.0], magnitudes: [15.3, 13.1, 2.42, 0.127, 0.0526, 0.00456]}]}
      - {actuators: [!TorqueStep {times: [2.0], durations: [10.0], magnitudes: [45.9, 39.3, 7.26, 0.381, 0.1578, 0.01368]}]}
      - {actuators: [!TorqueStep {times: [2.0], durations: [10.0], magnitudes: [153, 131, 24.2, 1.27, 0.526, 0.0456]}]}
  delay:
    description: "The plant receives the command of N law periods (0.5 ms each) before."
    axis: "actuation delay (ms)"
    # The UR5e's own loop runs at 500 Hz (2 ms); 10 ms is a slow fieldbus round trip.
    values: [0.0, 0.5, 1.0, 2.0, 5.0, 10.0]
    levels:
      - {}
      - {actuators: [!ActuationDelay {periods: 1}]}
      - {actuators: [!ActuationDelay {periods: 2}]}
      - {actuators: [!ActuationDelay {periods: 4}]}
      - {actuators: [!ActuationDelay {periods: 10}]}
      - {actuators: [!ActuationDelay {periods: 20}]}
  friction:
    description: >-
      Coulomb friction in every joint of the plant, -F_i tanh(v / 0.1 rad/s), F_i = a A_i:
      the friction that alone decelerates each joint's apparent inertia by a; the laws'
      models know none of it.
    axis: "friction as a deceleration a (rad/s^2)"
    # 30 rad/s^2 is 46 N m on the shoulder (a third of its effort limit) and 0.014 N m on
    # wrist_3, beyond any paper's model error. Scaled by A_i ~ 1 / (M^-1)_ii, the friction's
    # slope at rest times the 0.5 ms step and (M^-1)_ii is a h / 0.1 rad/s, 0.15 at 30.
    values: [0.0, 1.0, 3.0, 10.0, 30.0]
    levels:
      - {}
      - {joint_friction: {torque: [1.53, 1.31, 0.242, 0.0127, 0.00526, 0.000456], speed: 0.1}}
      - {joint_friction: {torque: [4.59, 3.93, 0.726, 0.0381, 0.01578, 0.001368], speed: 0.1}}
      - {joint_friction: {torque: [15.3, 13.1, 2.42, 0.127, 0.0526, 0.00456], speed: 0.1}}
      - {joint_friction: {torque: [45.9, 39.3, 7.26, 0.381, 0.1578, 0.01368], speed: 0.1}}
  pushes:
    description: >-
      One push on the wrist (wrist_3_link's origin), an impulse of the given size as a 50 ms
      half-sine horizontal force, at a time (1.2-2.2 s, inside the scored window) and in a
      direction drawn from the seed.
    axis: "impulse (N s)"
    # 1 N s on the wrist is a firm tap; 10 N s (a shove at 1 m/s by a 10 kg mass) is beyond
    # any paper's disturbance.
    values: [0.0, 0.1, 0.3, 1.0, 3.0, 10.0]
    levels:
      - {}
      - {pushes: {impulse: 0.1, duration: 0.05, start: 1.2, end: 2.2}}
      - {pushes: {impulse: 0.3, duration: 0.05, start: 1.2, end: 2.2}}
      - {pushes: {impulse: 1.0, duration: 0.05, start: 1.2, end: 2.2}}
      - {pushes: {impulse: 3.0, duration: 0.05, start: 1.2, end: 2.2}}
      - {pushes: {impulse: 10.0, duration: 0.05, start: 1.2, end: 2.2}}
# The categories whose chattering against level the report draws: the noise-like ones.
chattering_categories: [noise, quantisation, torque_noise]
