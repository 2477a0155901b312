# The exo paper, rendered by report_exo.render_exo. The nominal-model PD walk
# at each disturbance level (seeded multi-sines, a percentage of each joint's peak nominal
# torque along the plan), then the SMC vs ASTSMC (vs PD) comparison with the controllers' model
# 20 % heavier than the plant: on the default flat-footed gait with the default trunk pitch,
# and on the Huang gait, SMC and ASTSMC with the gains and trunk pitch of their Harmony Search
# there (experiments/exo_tuned_huang.json, written out below), PD with the defaults. Tiers: PD
# under the heavier model is `full: true` (smclab reproduce --full); quick: 30 % and PD at 0 %.
name: exo
title: "exo: the 7-link exoskeleton walker (seed 000)"
measures: exo
quick_duration: 2.0
runs:
  - id: pd-d0
    scenario: {robot: exo, law: pd, disturbance: !Percent {percent: 0}, seed: 0,
               duration: 10.0}
    files: true
    quick_duration: 4.0
  - id: pd-d10
    scenario: {robot: exo, law: pd, disturbance: !Percent {percent: 10}, seed: 0,
               duration: 10.0}
    quick: false
  - id: pd-d20
    scenario: {robot: exo, law: pd, disturbance: !Percent {percent: 20}, seed: 0,
               duration: 10.0}
    quick: false
  - id: pd-d30
    scenario: {robot: exo, law: pd, disturbance: !Percent {percent: 30}, seed: 0,
               duration: 10.0}
    quick: false
  - id: flat-smc-d0
    scenario:
      {robot: exo, law: smc, disturbance: !Percent {percent: 0},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    quick: false
  - id: flat-smc-d10
    scenario:
      {robot: exo, law: smc, disturbance: !Percent {percent: 10},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    quick: false
  - id: flat-smc-d20
    scenario:
      {robot: exo, law: smc, disturbance: !Percent {percent: 20},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    quick: false
  - id: flat-smc-d30
    scenario:
      {robot: exo, law: smc, disturbance: !Percent {percent: 30},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    files: true
  - id: flat-astsmc-d0
    scenario:
      {robot: exo, law: astsmc, disturbance: !Percent {percent: 0},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    quick: false
  - id: flat-astsmc-d10
    scenario:
      {robot: exo, law: astsmc, disturbance: !Percent {percent: 10},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    quick: false
  - id: flat-astsmc-d20
    scenario:
      {robot: exo, law: astsmc, disturbance: !Percent {percent: 20},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    quick: false
  - id: flat-astsmc-d30
    scenario:
      {robot: exo, law: astsmc, disturbance: !Percent {percent: 30},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    files: true
  - id: flat-pd-d0
    scenario:
      {robot: exo, law: pd, disturbance: !Percent {percent: 0},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    full: true
  - id: flat-pd-d10
    scenario:
      {robot: exo, law: pd, disturbance: !Percent {percent: 10},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    full: true
  - id: flat-pd-d20
    scenario:
      {robot: exo, law: pd, disturbance: !Percent {percent: 20},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    full: true
  - id: flat-pd-d30
    scenario:
      {robot: exo, law: pd, disturbance: !Percent {percent: 30},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    full: true
  - id: huang-smc-d0
    scenario:
      {robot: exo, law: smc, plan: huang, disturbance: !Percent {percent: 0},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: &smc_huang_torso {offset: 0.05, amplitude: 0.01876819419693181, phase: -2.265305445275289, period: 0.9}},
       gains: &smc_huang_gains {lam: [28.560325775504918], k: [312.7394643976345, 312.7394643976345, 182.43135423195343, 312.7394643976345, 312.7394643976345, 182.43135423195343], phi: [2.480575054569954], model_damping: [0.0]}}
    quick: false
  - id: huang-smc-d10
    scenario:
      {robot: exo, law: smc, plan: huang, disturbance: !Percent {percent: 10},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: *smc_huang_torso}, gains: *smc_huang_gains}
    quick: false
  - id: huang-smc-d20
    scenario:
      {robot: exo, law: smc, plan: huang, disturbance: !Percent {percent: 20},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: *smc_huang_torso}, gains: *smc_huang_gains}
    quick: false
  - id: huang-smc-d30
    scenario:
      {robot: exo, law: smc, plan: huang, disturbance: !Percent {percent: 30},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: *smc_huang_torso}, gains: *smc_huang_gains}
  - id: huang-astsmc-d0
    scenario:
      {robot: exo, law: astsmc, plan: huang, disturbance: !Percent {percent: 0},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: &astsmc_huang_torso {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}},
       gains: &astsmc_huang_gains {lam: [15.0], a0: [60.0], eps: [1.0], w1: [10.0], gamma1: [2.0], mu: [0.5, 0.5, 1.0, 0.5, 0.5, 1.0], a_m: [50.0], eta: [50.0], model_damping: [0.0]}}
    quick: false
  - id: huang-astsmc-d10
    scenario:
      {robot: exo, law: astsmc, plan: huang, disturbance: !Percent {percent: 10},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: *astsmc_huang_torso}, gains: *astsmc_huang_gains}
    quick: false
  - id: huang-astsmc-d20
    scenario:
      {robot: exo, law: astsmc, plan: huang, disturbance: !Percent {percent: 20},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: *astsmc_huang_torso}, gains: *astsmc_huang_gains}
    quick: false
  - id: huang-astsmc-d30
    scenario:
      {robot: exo, law: astsmc, plan: huang, disturbance: !Percent {percent: 30},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: *astsmc_huang_torso}, gains: *astsmc_huang_gains}
  - id: huang-pd-d0
    scenario:
      {robot: exo, law: pd, plan: huang, disturbance: !Percent {percent: 0},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    full: true
  - id: huang-pd-d10
    scenario:
      {robot: exo, law: pd, plan: huang, disturbance: !Percent {percent: 10},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    full: true
  - id: huang-pd-d20
    scenario:
      {robot: exo, law: pd, plan: huang, disturbance: !Percent {percent: 20},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    full: true
  - id: huang-pd-d30
    scenario:
      {robot: exo, law: pd, plan: huang, disturbance: !Percent {percent: 30},
       seed: 0, duration: 10.0, model_mass_error: 0.2,
       options: {torso: {offset: 0.05, amplitude: 0.0, phase: 0.0, period: 0.9}}}
    full: true
