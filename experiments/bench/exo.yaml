# The exo's robustness ladders: the 7-link exoskeleton walking the paper's gait from its
# standing start, every law at the robot's default gains. Read by smclab.experiments.bench.
#
# Budget: the full default ladders of all four robots finish within 60 minutes on two cores
# with two workers, 7200 CPU s in all. Measured CPU per run (build, simulate, measure, the
# bench process's start spread over its runs; one worker): arm 0.69 s (8 laws on the
# friction levels, 5 s; 0.37 s on the 3 s quick ladder), UR5e 1.01 s (8 laws, friction, 3 s),
# exo 4.0 s (5 s walk: SMC and ASTSMC on ground and friction, 3.9 s on noise; a fall stops
# the run early), NAO 3.5 s (4 s walk: PD and TDE on ground and friction, 3.0 s on noise).
# Level 0 is one scenario in every category, simulated once per law and seed; a law is one
# of the 8 registered where a ladder names none. Arm: 8 laws x (1 + 7 x 5 + 4 levels) x 10
# seeds = 3200 runs, 2.2e3 s; UR5e: 8 x 40 x 6 seeds = 1920 runs, 1.9e3 s; exo: 3 laws x
# (1 + 7 x 4) x 5 seeds = 435 runs, 1.7e3 s; NAO: 2 x 29 x 5 = 290 runs, 1.0e3 s. In all
# 6.9e3 CPU s, 58 minutes on two workers.
robot: exo
title: "Robustness benchmark: the exo"
criterion:
  description: >-
    The exo does not fall over the 5 s horizon (torso above its fall height and pitch within
    its fall bound), the measured ZMP lies inside the measured support polygon on at least
    90 % of the samples with a foot on the ground, and the run does not diverge.
  # The standing start and the first step (t < 1 s) are left out of the chattering measures.
  settling_time: 1.0
  rms_threshold: null
  no_fall: true
  # Over 6 s at the base disturbance (seeds 101, 102, measured): the PD's ZMP is inside on
  # 99.3 % of the samples, the SMC's on 99.5 % and 94.5 %; the impacts put it outside for a
  # few samples per step. 90 % inside fails a walk that rocks on a foot's edge.
  targets:
    zmp_inside_share: [0.9, min]
# 5 s: the standing start and the first steps of the paper's gait.
duration: 5.0
quick_duration: 3.0
pass_share: 0.9
# The paper laws only, to keep the ladder within its budget: every law costs 105 runs
# (0.54e3 CPU s); `--laws` adds the others, whose exo defaults walk the gait unperturbed.
laws: [pd, smc, astsmc]
# Ten seeds: five for tuning, five held out; a law passes a level with 5 of 5 (90 %).
tuning_seeds: [1, 2, 3, 4, 5]
heldout_seeds: [101, 102, 103, 104, 105]
# On every level: 10 % of each joint's peak nominal torque along the gait (the paper's
# sizing, a third of its 30 %), as three sines per joint drawn from the seed.
base:
  disturbance: !Percent {percent: 10.0}
categories:
  model_error:
    description: >-
      The plant has every mass and inertia scaled by 1 + error; the law's model and the robot
      data a law reads keep the URDF's.
    axis: "plant mass and inertia error (share)"
    # The rule: a level changes the plant, not the law, so that every law meets it. The
    # paper's model error is 20 %; 50 % is beyond it.
    values: [0.0, 0.1, 0.2, 0.3, 0.5]
    levels:
      - {}
      - {plant_mass_error: 0.1}
      - {plant_mass_error: 0.2}
      - {plant_mass_error: 0.3}
      - {plant_mass_error: 0.5}
  noise:
    description: >-
      Gaussian noise on the measured joint positions and velocities (std position, 10 x in
      rad/s on the velocity), drawn at every 1 ms tick.
    axis: "position noise std (rad)"
    values: [0.0, 1.0e-3, 3.0e-3, 1.0e-2, 3.0e-2]
    levels:
      - {}
      - {sensors: [{position_std: 1.0e-3, velocity_std: 1.0e-2}]}
      - {sensors: [{position_std: 3.0e-3, velocity_std: 3.0e-2}]}
      - {sensors: [{position_std: 1.0e-2, velocity_std: 1.0e-1}]}
      - {sensors: [{position_std: 3.0e-2, velocity_std: 3.0e-1}]}
  quantisation:
    description: >-
      Incremental encoders of N counts per turn; the velocity is the quantised positions'
      backward difference over the 1 ms period.
    axis: "encoder resolution (rad per count)"
    values: [0.0, 3.83e-4, 1.53e-3, 6.14e-3, 2.45e-2]
    levels:
      - {}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 16384}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 4096}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 1024}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 256}]}
  delay:
    description: "The plant receives the command of N law periods (1 ms each) before."
    axis: "actuation delay (ms)"
    values: [0.0, 1.0, 2.0, 5.0, 10.0]
    levels:
      - {}
      - {actuators: [!ActuationDelay {periods: 1}]}
      - {actuators: [!ActuationDelay {periods: 2}]}
      - {actuators: [!ActuationDelay {periods: 5}]}
      - {actuators: [!ActuationDelay {periods: 10}]}
  ground:
    description: >-
      The floor rises along the walking direction by the given slope (the gait is planned on
      the flat); the exo starts with its lowest sole point on it.
    axis: "slope (deg)"
    # The paper walks on the flat; 4 deg is near the steepest ramp accessibility codes allow
    # (4.8 deg). At the base disturbance the SMC falls at 4.6 s on 2 deg and at 1.1 s on 8 deg
    # (seed 101), so the ladder's steps are fine ones.
    values: [0.0, 0.5, 1.0, 2.0, 4.0]
    levels:
      - {}
      - {ground: {slope: 0.5}}
      - {ground: {slope: 1.0}}
      - {ground: {slope: 2.0}}
      - {ground: {slope: 4.0}}
  friction:
    description: >-
      Coulomb friction in every joint of the plant, -F tanh(v / 0.5 rad/s); the laws' models
      know none of it.
    axis: "Coulomb friction per joint (N m)"
    # The exo's peak nominal joint torques are tens to a hundred N m; 10 N m per joint is
    # beyond any paper's model error. The friction's slope at rest, F / 0.5 rad/s, times the
    # 1 ms step and lambda_max(M^-1) = 40 (the joints, standing) stays below 2 up to 25 N m.
    values: [0.0, 1.0, 2.0, 5.0, 10.0]
    levels:
      - {}
      - {joint_friction: {torque: [1.0], speed: 0.5}}
      - {joint_friction: {torque: [2.0], speed: 0.5}}
      - {joint_friction: {torque: [5.0], speed: 0.5}}
      - {joint_friction: {torque: [10.0], speed: 0.5}}
  pushes:
    description: >-
      Two pushes on the torso, each an impulse of the given size as a 100 ms half-sine force
      in the sagittal plane, at times (1.5-4.5 s) and in directions drawn from the seed.
    axis: "impulse per push (N s)"
    # The exo and its wearer are 90 kg: 9 N s changes the centre of mass's speed by 0.1 m/s,
    # 36 N s by 0.4 m/s (a stumble), beyond any paper's disturbance.
    values: [0.0, 4.5, 9.0, 18.0, 36.0]
    levels:
      - {}
      - {pushes: {count: 2, impulse: 4.5, duration: 0.1, start: 1.5, end: 4.5, normal: [0, 1, 0]}}
      - {pushes: {count: 2, impulse: 9.0, duration: 0.1, start: 1.5, end: 4.5, normal: [0, 1, 0]}}
      - {pushes: {count: 2, impulse: 18.0, duration: 0.1, start: 1.5, end: 4.5, normal: [0, 1, 0]}}
      - {pushes: {count: 2, impulse: 36.0, duration: 0.1, start: 1.5, end: 4.5, normal: [0, 1, 0]}}
chattering_categories: [noise, quantisation]
