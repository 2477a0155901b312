# The NAO's robustness ladders: the humanoid walking straight ahead on its servos, the
# paper's laws at the robot's default gains. Read by smclab.experiments.bench.
#
# Budget: see bench/exo.yaml (all four robots' full default ladders within 7200 CPU s). A 4 s
# walk is 3.0-3.5 s CPU (measured, PD and TDE at the paper's gains, which fell and stopped the
# run early; TDE at its NAO defaults walks the whole 4 s, so it costs about the PD's): 2 laws x
# (1 shared level 0 + 7 categories x 4 levels) x 5 held-out seeds = 290 runs, ~1.0e3 CPU s.
robot: nao
title: "Robustness benchmark: the NAO"
criterion:
  description: >-
    The NAO does not fall over the 4 s horizon, and over t >= 1 s its walk meets the
    walk-quality targets: CoP at least 1 cm inside the stance sole on 90 % of single support,
    torso roll and pitch within 3 deg, stance-foot tilt (95th percentile) within 2 deg,
    heading drift within 3 deg per metre, swing clearance at least 1 cm and ZMP tracking RMS
    within 3 cm; the run does not diverge.
  settling_time: 1.0
  rms_threshold: null
  no_fall: true
  # analysis/walk_quality.py's TARGETS, but for the ZMP's RMS: the stock walk is at 2.2 cm
  # unperturbed over 5 s (measured), so 3 cm; the others it meets with margin
  # (CoP inside 93 %, roll 0.9 deg, pitch 1.2 deg, tilt 1.4 deg, clearance 1.7 cm).
  targets:
    cop_inside_share: [0.9, min]
    torso_roll_max: [0.05236, max]
    torso_pitch_max: [0.05236, max]
    stance_tilt_p95: [0.03491, max]
    heading_drift_per_metre: [0.05236, max]
    clearance_min: [0.01, min]
    zmp_rms: [0.03, max]
# 4 s: the standing start and about six steps.
duration: 4.0
quick_duration: 3.0
pass_share: 0.9
laws: [pd, tde]
# Ten seeds: five for tuning, five held out; a law passes a level with 5 of 5 (90 %).
tuning_seeds: [1, 2, 3, 4, 5]
heldout_seeds: [101, 102, 103, 104, 105]
# The straight walk has no disturbance of its own: the seed draws the noise and the pushes
# (the model-error and delay levels are the same on every seed).
base:
  plan: straight
categories:
  model_error:
    description: >-
      The plant has every mass and inertia scaled by 1 + error; the law's model and the robot
      data a law reads keep the URDF's.
    axis: "plant mass and inertia error (share)"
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
      rad/s on the velocity), drawn at every 10 ms law tick.
    axis: "position noise std (rad)"
    # The NAO's 12-bit encoders resolve 1.5e-3 rad.
    values: [0.0, 1.0e-3, 3.0e-3, 1.0e-2, 3.0e-2]
    levels:
      - {}
      - {sensors: [{position_std: 1.0e-3, velocity_std: 1.0e-2}]}
      - {sensors: [{position_std: 3.0e-3, velocity_std: 3.0e-2}]}
      - {sensors: [{position_std: 1.0e-2, velocity_std: 1.0e-1}]}
      - {sensors: [{position_std: 3.0e-2, velocity_std: 3.0e-1}]}
  quantisation:
    description: >-
      Encoders of N counts per turn (the NAO's are 4096); the velocity is the quantised
      positions' backward difference over the 10 ms period.
    axis: "encoder resolution (rad per count)"
    values: [0.0, 3.83e-4, 1.53e-3, 6.14e-3, 2.45e-2]
    levels:
      - {}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 16384}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 4096}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 1024}]}
      - {sensors: [!EncoderQuantisation {counts_per_turn: 256}]}
  delay:
    description: "The servos receive the command of N law periods (10 ms each) before."
    axis: "actuation delay (ms)"
    values: [0.0, 10.0, 20.0, 30.0, 50.0]
    levels:
      - {}
      - {actuators: [!ActuationDelay {periods: 1}]}
      - {actuators: [!ActuationDelay {periods: 2}]}
      - {actuators: [!ActuationDelay {periods: 3}]}
      - {actuators: [!ActuationDelay {periods: 5}]}
  ground:
    description: >-
      The carpet's tallest tile (m): every tile's top is drawn from the seed in [0, that]; the
      walk is planned on the carpet's mean height.
    axis: "tallest tile beyond the paper's 3 mm (m)"
    # Level 0 is the NAO paper's carpet (3 mm tiles); the others' tallest tiles are 6, 10, 15
    # and 20 mm: 2 cm, seven times the paper's, is beyond it.
    values: [0.0, 0.003, 0.007, 0.012, 0.017]
    levels:
      - {}
      - {ground: {roughness: 0.006}}
      - {ground: {roughness: 0.01}}
      - {ground: {roughness: 0.015}}
      - {ground: {roughness: 0.02}}
  friction:
    description: >-
      Coulomb friction in every joint of the plant, -F tanh(v / 0.1 rad/s), behind the
      servos; the laws' models know none of it.
    axis: "Coulomb friction per joint (N m)"
    # The NAO's joints exert a few N m at most; 0.2 N m per joint is beyond any paper's model
    # error. The friction's slope at rest, F / 0.1 rad/s, times the 1 ms plant step and
    # lambda_max(M^-1) = 510 (the joints, standing) stays below 2 up to 0.39 N m.
    values: [0.0, 0.02, 0.05, 0.1, 0.2]
    levels:
      - {}
      - {joint_friction: {torque: [0.02], speed: 0.1}}
      - {joint_friction: {torque: [0.05], speed: 0.1}}
      - {joint_friction: {torque: [0.1], speed: 0.1}}
      - {joint_friction: {torque: [0.2], speed: 0.1}}
  pushes:
    description: >-
      Two pushes on the torso, each an impulse of the given size as a 50 ms half-sine
      horizontal force, at times (1.5-3.5 s) and in directions drawn from the seed.
    axis: "impulse per push (N s)"
    # The NAO is 5.3 kg: 0.5 N s changes its centre of mass's speed by 0.1 m/s; the paper's
    # ball kick is 1.0 N s (0.45 kg at 1.5 m/s, restitution 0.5), 2 N s beyond it.
    values: [0.0, 0.25, 0.5, 1.0, 2.0]
    levels:
      - {}
      - {pushes: {count: 2, impulse: 0.25, duration: 0.05, start: 1.5, end: 3.5}}
      - {pushes: {count: 2, impulse: 0.5, duration: 0.05, start: 1.5, end: 3.5}}
      - {pushes: {count: 2, impulse: 1.0, duration: 0.05, start: 1.5, end: 3.5}}
      - {pushes: {count: 2, impulse: 2.0, duration: 0.05, start: 1.5, end: 3.5}}
chattering_categories: [noise, quantisation]
