# Implicit against explicit sliding-mode laws on the 3-DOF arm (issue 21, item 6): the same
# run at a 1 ms and a 10 ms law period, with perfect sensors, 4096-count encoders (velocity by
# difference), and those encoders plus 0.1 rad/s velocity noise (three noise seeds). Measured and
# rendered by smclab.experiments.implicit (study_measures, render_implicit). A run id is SENSORS-PERIOD-LAW[-GAINS].
name: implicit
title: "Implicit against explicit sliding modes on the arm"
measures: implicit
quick_duration: 3.0
# The twisting pair at "load" gains, c1 = 3 G_i and c2 = 1.5 G_i (the UR5e's rule) with G_i
# joint i's largest gravity torque over the workspace, [43.7, 19.1, 4.41] N m: at the paper's
# c1 - c2 = 13.8 N m gravity holds joint 1 off the reference (the "paper" runs show it). The
# SMC pair at the arm's defaults. Super-twisting: the adaptive astsmc at the arm's defaults
# ("defaults"), and with A fixed at super_twisting_implicit's k1 = 20 (w1 = 0, eps = 2:
# beta / 2 = k2 = 40, "a20"), beside super_twisting_implicit at its defaults (k1 = 20, k2 = 40).
runs:
  - id: clean-1ms-twisting-load
    scenario: {robot: arm, law: twisting, duration: 5.0, period: 0.001, sensors: [], gains: {c1: [131.0, 57.4, 13.2], c2: [65.6, 28.7, 6.62]}}
    quick: false
  - id: clean-1ms-twisting_implicit-load
    scenario: {robot: arm, law: twisting_implicit, duration: 5.0, period: 0.001, sensors: [], gains: {c1: [131.0, 57.4, 13.2], c2: [65.6, 28.7, 6.62]}}
    quick: false
  - id: clean-1ms-smc
    scenario: {robot: arm, law: smc, duration: 5.0, period: 0.001, sensors: []}
    quick: false
  - id: clean-1ms-smc_implicit
    scenario: {robot: arm, law: smc_implicit, duration: 5.0, period: 0.001, sensors: []}
    quick: false
  - id: clean-10ms-twisting-load
    scenario: {robot: arm, law: twisting, duration: 5.0, period: 0.01, sensors: [], gains: {c1: [131.0, 57.4, 13.2], c2: [65.6, 28.7, 6.62]}}
    quick: false
  - id: clean-10ms-twisting_implicit-load
    scenario: {robot: arm, law: twisting_implicit, duration: 5.0, period: 0.01, sensors: [], gains: {c1: [131.0, 57.4, 13.2], c2: [65.6, 28.7, 6.62]}}
    quick: false
  - id: clean-10ms-smc
    scenario: {robot: arm, law: smc, duration: 5.0, period: 0.01, sensors: []}
    quick: false
  - id: clean-10ms-smc_implicit
    scenario: {robot: arm, law: smc_implicit, duration: 5.0, period: 0.01, sensors: []}
    quick: false
  - id: quantised-1ms-twisting-load
    scenario: {robot: arm, law: twisting, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}], gains: {c1: [131.0, 57.4, 13.2], c2: [65.6, 28.7, 6.62]}}
    quick: false
  - id: quantised-1ms-twisting_implicit-load
    scenario: {robot: arm, law: twisting_implicit, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}], gains: {c1: [131.0, 57.4, 13.2], c2: [65.6, 28.7, 6.62]}}
    quick: false
  - id: quantised-1ms-smc
    scenario: {robot: arm, law: smc, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}]}
    quick: false
  - id: quantised-1ms-smc_implicit
    scenario: {robot: arm, law: smc_implicit, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}]}
    quick: false
  - id: quantised-10ms-twisting-load
    scenario: {robot: arm, law: twisting, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}], gains: {c1: [131.0, 57.4, 13.2], c2: [65.6, 28.7, 6.62]}}
    quick: false
  - id: quantised-10ms-twisting_implicit-load
    scenario: {robot: arm, law: twisting_implicit, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}], gains: {c1: [131.0, 57.4, 13.2], c2: [65.6, 28.7, 6.62]}}
    quick: false
  - id: quantised-10ms-smc
    scenario: {robot: arm, law: smc, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}]}
    quick: false
  - id: quantised-10ms-smc_implicit
    scenario: {robot: arm, law: smc_implicit, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}]}
    quick: false
  - id: noisy-1ms-twisting-load
    scenario: {robot: arm, law: twisting, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}], gains: {c1: [131.0, 57.4, 13.2], c2: [65.6, 28.7, 6.62]}}
    seeds: [1, 2, 3]
  - id: noisy-1ms-twisting_implicit-load
    scenario: {robot: arm, law: twisting_implicit, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}], gains: {c1: [131.0, 57.4, 13.2], c2: [65.6, 28.7, 6.62]}}
    seeds: [1, 2, 3]
  - id: noisy-1ms-smc
    scenario: {robot: arm, law: smc, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}]}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-1ms-smc_implicit
    scenario: {robot: arm, law: smc_implicit, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}]}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-1ms-twisting-paper
    scenario: {robot: arm, law: twisting, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}]}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-1ms-twisting_implicit-paper
    scenario: {robot: arm, law: twisting_implicit, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}]}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-10ms-twisting-load
    scenario: {robot: arm, law: twisting, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}], gains: {c1: [131.0, 57.4, 13.2], c2: [65.6, 28.7, 6.62]}}
    seeds: [1, 2, 3]
  - id: noisy-10ms-twisting_implicit-load
    scenario: {robot: arm, law: twisting_implicit, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}], gains: {c1: [131.0, 57.4, 13.2], c2: [65.6, 28.7, 6.62]}}
    seeds: [1, 2, 3]
  - id: noisy-10ms-smc
    scenario: {robot: arm, law: smc, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}]}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-10ms-smc_implicit
    scenario: {robot: arm, law: smc_implicit, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}]}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-10ms-twisting-paper
    scenario: {robot: arm, law: twisting, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}]}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-10ms-twisting_implicit-paper
    scenario: {robot: arm, law: twisting_implicit, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}]}
    seeds: [1, 2, 3]
    quick: false
  - id: clean-1ms-astsmc
    scenario: {robot: arm, law: astsmc, duration: 5.0, period: 0.001, sensors: []}
    quick: false
  - id: clean-1ms-super_twisting_implicit
    scenario: {robot: arm, law: super_twisting_implicit, duration: 5.0, period: 0.001, sensors: []}
    quick: false
  - id: clean-1ms-astsmc-a20
    scenario: {robot: arm, law: astsmc, duration: 5.0, period: 0.001, sensors: [], gains: {a0: [20.0], w1: [0.0]}}
    quick: false
  - id: clean-1ms-super_twisting_implicit-a20
    scenario: {robot: arm, law: super_twisting_implicit, duration: 5.0, period: 0.001, sensors: [], gains: {k1: [20.0], k2: [40.0]}}
    quick: false
  - id: clean-10ms-astsmc
    scenario: {robot: arm, law: astsmc, duration: 5.0, period: 0.01, sensors: []}
    quick: false
  - id: clean-10ms-super_twisting_implicit
    scenario: {robot: arm, law: super_twisting_implicit, duration: 5.0, period: 0.01, sensors: []}
    quick: false
  - id: clean-10ms-astsmc-a20
    scenario: {robot: arm, law: astsmc, duration: 5.0, period: 0.01, sensors: [], gains: {a0: [20.0], w1: [0.0]}}
    quick: false
  - id: clean-10ms-super_twisting_implicit-a20
    scenario: {robot: arm, law: super_twisting_implicit, duration: 5.0, period: 0.01, sensors: [], gains: {k1: [20.0], k2: [40.0]}}
    quick: false
  - id: quantised-1ms-astsmc
    scenario: {robot: arm, law: astsmc, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}]}
    quick: false
  - id: quantised-1ms-super_twisting_implicit
    scenario: {robot: arm, law: super_twisting_implicit, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}]}
    quick: false
  - id: quantised-1ms-astsmc-a20
    scenario: {robot: arm, law: astsmc, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}], gains: {a0: [20.0], w1: [0.0]}}
    quick: false
  - id: quantised-1ms-super_twisting_implicit-a20
    scenario: {robot: arm, law: super_twisting_implicit, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}], gains: {k1: [20.0], k2: [40.0]}}
    quick: false
  - id: quantised-10ms-astsmc
    scenario: {robot: arm, law: astsmc, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}]}
    quick: false
  - id: quantised-10ms-super_twisting_implicit
    scenario: {robot: arm, law: super_twisting_implicit, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}]}
    quick: false
  - id: quantised-10ms-astsmc-a20
    scenario: {robot: arm, law: astsmc, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}], gains: {a0: [20.0], w1: [0.0]}}
    quick: false
  - id: quantised-10ms-super_twisting_implicit-a20
    scenario: {robot: arm, law: super_twisting_implicit, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}], gains: {k1: [20.0], k2: [40.0]}}
    quick: false
  - id: noisy-1ms-astsmc
    scenario: {robot: arm, law: astsmc, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}]}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-1ms-super_twisting_implicit
    scenario: {robot: arm, law: super_twisting_implicit, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}]}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-1ms-astsmc-a20
    scenario: {robot: arm, law: astsmc, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}], gains: {a0: [20.0], w1: [0.0]}}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-1ms-super_twisting_implicit-a20
    scenario: {robot: arm, law: super_twisting_implicit, duration: 5.0, period: 0.001, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}], gains: {k1: [20.0], k2: [40.0]}}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-10ms-astsmc
    scenario: {robot: arm, law: astsmc, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}]}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-10ms-super_twisting_implicit
    scenario: {robot: arm, law: super_twisting_implicit, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}]}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-10ms-astsmc-a20
    scenario: {robot: arm, law: astsmc, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}], gains: {a0: [20.0], w1: [0.0]}}
    seeds: [1, 2, 3]
    quick: false
  - id: noisy-10ms-super_twisting_implicit-a20
    scenario: {robot: arm, law: super_twisting_implicit, duration: 5.0, period: 0.01, sensors: [!EncoderQuantisation {counts_per_turn: 4096}, !JointNoise {velocity_std: 0.1}], gains: {k1: [20.0], k2: [40.0]}}
    seeds: [1, 2, 3]
    quick: false
