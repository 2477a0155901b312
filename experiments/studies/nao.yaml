# The NAO paper (seed 001): the stock PD servo and the TDE sliding-mode variants on the three
# plans, rendered by report_nao.render_nao. A run id is VARIANT-PLAN[-PERIOD][-carpets]: VARIANT
# one of nao_tde.VARIANTS; no PERIOD: the variant's own (10 ms; tde_stiff 2 ms); -carpets:
# carpet seeds 1-4 beside the carpet-0 run of the same id (the walk-quality tables).
# tde_stiff's beta and k2 are nao_tde.variant_gains("tde_stiff", period) at the run's period.
# Every TDE variant is its overrides over the paper's gains (gains_preset: paper), not over the
# NAO's default TDE.
# Tiers: the default tier is the paper's comparison, the stock PD, TDE at the paper's gains and
# TDE at the model-derived Abar (eq. 7's pairing) on the three plans at carpet seed 0, and the
# PD standing with the engine's shared and whole gyro terms; quick, PD and the model-derived
# TDE on straight; the other TDE variants, the other laws' standing, the speed plans, the
# carpet seeds, the 1 ms variant and the period study are `full: true` (smclab reproduce --full).
# Figures: the report shows the stock PD's own and, of the others, the cross-run figures drawn
# from their run.npz (nao/tde/), so those save run.npz only (figures: false).
name: nao
title: "nao: NAO V5 walking, the stock PD servo and TDE sliding mode (seed 001)"
measures: nao
quick_duration: 3.0
runs:
  # The stock servo (q_cmd = q_d); carpet seeds 1-4 for its walk quality.
  - id: pd-straight
    scenario: {robot: nao, law: pd, plan: straight}
    files: true
  - id: pd-straight-carpets
    scenario: {robot: nao, law: pd, plan: straight}
    seeds: [1, 2, 3, 4]
    full: true
  - id: pd-right
    scenario: {robot: nao, law: pd, plan: right}
    files: true
    quick: false
  - id: pd-right-carpets
    scenario: {robot: nao, law: pd, plan: right}
    seeds: [1, 2, 3, 4]
    full: true
  - id: pd-kicks
    scenario: {robot: nao, law: pd, plan: kicks}
    files: true
    quick: false
  - id: pd-kicks-carpets
    scenario: {robot: nao, law: pd, plan: kicks}
    seeds: [1, 2, 3, 4]
    full: true
  # The speed plans (planning/nao/speed.py), 8 s each, and carpet seeds 1-4: the speed table.
  - id: pd-forward_10
    scenario: {robot: nao, law: pd, plan: forward_10, duration: 8.0}
    full: true
  - id: pd-forward_10-carpets
    scenario: {robot: nao, law: pd, plan: forward_10, duration: 8.0}
    seeds: [1, 2, 3, 4]
    full: true
  - id: pd-forward_15
    scenario: {robot: nao, law: pd, plan: forward_15, duration: 8.0}
    full: true
  - id: pd-forward_15-carpets
    scenario: {robot: nao, law: pd, plan: forward_15, duration: 8.0}
    seeds: [1, 2, 3, 4]
    full: true
  - id: pd-forward_20
    scenario: {robot: nao, law: pd, plan: forward_20, duration: 8.0}
    full: true
  - id: pd-forward_20-carpets
    scenario: {robot: nao, law: pd, plan: forward_20, duration: 8.0}
    seeds: [1, 2, 3, 4]
    full: true
  - id: pd-forward_25
    scenario: {robot: nao, law: pd, plan: forward_25, duration: 8.0}
    full: true
  - id: pd-forward_25-carpets
    scenario: {robot: nao, law: pd, plan: forward_25, duration: 8.0}
    seeds: [1, 2, 3, 4]
    full: true
  - id: pd-side_10
    scenario: {robot: nao, law: pd, plan: side_10, duration: 8.0}
    full: true
  - id: pd-side_10-carpets
    scenario: {robot: nao, law: pd, plan: side_10, duration: 8.0}
    seeds: [1, 2, 3, 4]
    full: true
  - id: pd-turn_45
    scenario: {robot: nao, law: pd, plan: turn_45, duration: 8.0}
    full: true
  - id: pd-turn_45-carpets
    scenario: {robot: nao, law: pd, plan: turn_45, duration: 8.0}
    seeds: [1, 2, 3, 4]
    full: true
  # TDE at the paper's gains (Abar = 0.001).
  - id: tde_paper-straight
    scenario: {robot: nao, law: tde, gains_preset: paper, plan: straight}
    files: true
    figures: false
    quick: false
  - id: tde_paper-right
    scenario: {robot: nao, law: tde, gains_preset: paper, plan: right}
    files: true
    figures: false
    quick: false
  - id: tde_paper-kicks
    scenario: {robot: nao, law: tde, gains_preset: paper, plan: kicks}
    files: true
    figures: false
    quick: false
  # TDE at the model-derived Abar (abar_model 0.5), eq. 7's pairing; seeds 1-4: walk quality.
  - id: tde_model-straight
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: straight
      gains: {abar_model: [0.5]}
    files: true
    figures: false
  - id: tde_model-straight-carpets
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: straight
      gains: {abar_model: [0.5]}
    seeds: [1, 2, 3, 4]
    full: true
  - id: tde_model-right
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: right
      gains: {abar_model: [0.5]}
    files: true
    figures: false
    quick: false
  - id: tde_model-right-carpets
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: right
      gains: {abar_model: [0.5]}
    seeds: [1, 2, 3, 4]
    full: true
  - id: tde_model-kicks
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: kicks
      gains: {abar_model: [0.5]}
    files: true
    figures: false
    quick: false
  - id: tde_model-kicks-carpets
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: kicks
      gains: {abar_model: [0.5]}
    seeds: [1, 2, 3, 4]
    full: true
  # The same with the pairing (v(t) - v(t - delta)) / delta.
  - id: tde_model_alt-straight
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: straight
      gains: {abar_model: [0.5], current_acceleration: [1.0]}
    files: true
    figures: false
    full: true
  - id: tde_model_alt-right
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: right
      gains: {abar_model: [0.5], current_acceleration: [1.0]}
    files: true
    figures: false
    full: true
  - id: tde_model_alt-kicks
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: kicks
      gains: {abar_model: [0.5], current_acceleration: [1.0]}
    files: true
    figures: false
    full: true
  # That pairing at abar_model 1.
  - id: tde_model_c1_alt-straight
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: straight
      gains: {abar_model: [1.0], current_acceleration: [1.0]}
    files: true
    figures: false
    full: true
  - id: tde_model_c1_alt-right
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: right
      gains: {abar_model: [1.0], current_acceleration: [1.0]}
    files: true
    figures: false
    full: true
  - id: tde_model_c1_alt-kicks
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: kicks
      gains: {abar_model: [1.0], current_acceleration: [1.0]}
    files: true
    figures: false
    full: true
  # Not the paper's: servo-stiffness beta and eq. 12 K2, at 2 ms; seeds 1-4: walk quality.
  - id: tde_stiff-straight
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: straight
      period: 0.002
      gains: {abar_model: [1.0], current_acceleration: [1.0],
        beta: [81.59945077674452, 38.240630647023096, 89.55151963590508, 115.06709492226027,
          47.30865161723679, 96.58344756482968, 38.29980974616382, 121.4357860748979,
          117.3469171335217, 47.32242373160315, 96.58564459629541],
        k2: [9.480144272270929, 54.458850530382726, 18.5208871027612, 22.785147005370792,
          42.31259368157584, 31.40412351138045, 57.15570862115386, 23.747015814826412,
          30.147110268599352, 62.035796711941835, 35.120181448080906]}
    files: true
    figures: false
    full: true
  - id: tde_stiff-straight-carpets
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: straight
      period: 0.002
      gains: {abar_model: [1.0], current_acceleration: [1.0],
        beta: [81.59945077674452, 38.240630647023096, 89.55151963590508, 115.06709492226027,
          47.30865161723679, 96.58344756482968, 38.29980974616382, 121.4357860748979,
          117.3469171335217, 47.32242373160315, 96.58564459629541],
        k2: [9.480144272270929, 54.458850530382726, 18.5208871027612, 22.785147005370792,
          42.31259368157584, 31.40412351138045, 57.15570862115386, 23.747015814826412,
          30.147110268599352, 62.035796711941835, 35.120181448080906]}
    seeds: [1, 2, 3, 4]
    full: true
  - id: tde_stiff-right
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: right
      period: 0.002
      gains: {abar_model: [1.0], current_acceleration: [1.0],
        beta: [81.59945077674452, 38.240630647023096, 89.55151963590508, 115.06709492226027,
          47.30865161723679, 96.58344756482968, 38.29980974616382, 121.4357860748979,
          117.3469171335217, 47.32242373160315, 96.58564459629541],
        k2: [9.480144272270929, 54.458850530382726, 18.5208871027612, 22.785147005370792,
          42.31259368157584, 31.40412351138045, 57.15570862115386, 23.747015814826412,
          30.147110268599352, 62.035796711941835, 35.120181448080906]}
    files: true
    figures: false
    full: true
  - id: tde_stiff-right-carpets
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: right
      period: 0.002
      gains: {abar_model: [1.0], current_acceleration: [1.0],
        beta: [81.59945077674452, 38.240630647023096, 89.55151963590508, 115.06709492226027,
          47.30865161723679, 96.58344756482968, 38.29980974616382, 121.4357860748979,
          117.3469171335217, 47.32242373160315, 96.58564459629541],
        k2: [9.480144272270929, 54.458850530382726, 18.5208871027612, 22.785147005370792,
          42.31259368157584, 31.40412351138045, 57.15570862115386, 23.747015814826412,
          30.147110268599352, 62.035796711941835, 35.120181448080906]}
    seeds: [1, 2, 3, 4]
    full: true
  - id: tde_stiff-kicks
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: kicks
      period: 0.002
      gains: {abar_model: [1.0], current_acceleration: [1.0],
        beta: [81.59945077674452, 38.240630647023096, 89.55151963590508, 115.06709492226027,
          47.30865161723679, 96.58344756482968, 38.29980974616382, 121.4357860748979,
          117.3469171335217, 47.32242373160315, 96.58564459629541],
        k2: [9.480144272270929, 54.458850530382726, 18.5208871027612, 22.785147005370792,
          42.31259368157584, 31.40412351138045, 57.15570862115386, 23.747015814826412,
          30.147110268599352, 62.035796711941835, 35.120181448080906]}
    files: true
    figures: false
    full: true
  - id: tde_stiff-kicks-carpets
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: kicks
      period: 0.002
      gains: {abar_model: [1.0], current_acceleration: [1.0],
        beta: [81.59945077674452, 38.240630647023096, 89.55151963590508, 115.06709492226027,
          47.30865161723679, 96.58344756482968, 38.29980974616382, 121.4357860748979,
          117.3469171335217, 47.32242373160315, 96.58564459629541],
        k2: [9.480144272270929, 54.458850530382726, 18.5208871027612, 22.785147005370792,
          42.31259368157584, 31.40412351138045, 57.15570862115386, 23.747015814826412,
          30.147110268599352, 62.035796711941835, 35.120181448080906]}
    seeds: [1, 2, 3, 4]
    full: true
  # abar_model 1, alternative pairing, at 1 ms; seeds 1-4: walk quality.
  - id: tde_model_c1_alt-straight-1ms
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: straight
      period: 0.001
      gains: {abar_model: [1.0], current_acceleration: [1.0]}
    files: true
    figures: false
    full: true
  - id: tde_model_c1_alt-straight-1ms-carpets
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: straight
      period: 0.001
      gains: {abar_model: [1.0], current_acceleration: [1.0]}
    seeds: [1, 2, 3, 4]
    full: true
  - id: tde_model_c1_alt-right-1ms
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: right
      period: 0.001
      gains: {abar_model: [1.0], current_acceleration: [1.0]}
    files: true
    figures: false
    full: true
  - id: tde_model_c1_alt-right-1ms-carpets
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: right
      period: 0.001
      gains: {abar_model: [1.0], current_acceleration: [1.0]}
    seeds: [1, 2, 3, 4]
    full: true
  - id: tde_model_c1_alt-kicks-1ms
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: kicks
      period: 0.001
      gains: {abar_model: [1.0], current_acceleration: [1.0]}
    files: true
    figures: false
    full: true
  - id: tde_model_c1_alt-kicks-1ms-carpets
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: kicks
      period: 0.001
      gains: {abar_model: [1.0], current_acceleration: [1.0]}
    seeds: [1, 2, 3, 4]
    full: true
  # The period study: every variant at 1 ms (tde_stiff's rules at 1 ms), tde_stiff at 10 ms.
  - id: pd-straight-1ms
    scenario: {robot: nao, law: pd, plan: straight, period: 0.001}
    files: true
    figures: false
    full: true
  - id: tde_paper-straight-1ms
    scenario: {robot: nao, law: tde, gains_preset: paper, plan: straight, period: 0.001}
    files: true
    figures: false
    full: true
  - id: tde_model-straight-1ms
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: straight
      period: 0.001
      gains: {abar_model: [0.5]}
    files: true
    figures: false
    full: true
  - id: tde_model_alt-straight-1ms
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: straight
      period: 0.001
      gains: {abar_model: [0.5], current_acceleration: [1.0]}
    files: true
    figures: false
    full: true
  - id: tde_stiff-straight-1ms
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: straight
      period: 0.001
      gains: {abar_model: [1.0], current_acceleration: [1.0],
        beta: [47.67650741265472, 20.369129832667856, 53.419416841781, 74.3672736905661,
          31.8023689874106, 58.763546456612886, 20.402866839478108, 80.4485233854848,
          76.49297807415066, 31.816568936705337, 58.765259529696195],
        k2: [5.539009936556749, 29.007874039273254, 11.048109428455561, 14.72592372800392,
          28.44386113481138, 19.106976582623176, 30.447678979142083, 15.731872941772336,
          19.651494058008115, 41.708899227636195, 21.368046837114093]}
    files: true
    figures: false
    full: true
  - id: tde_stiff-straight-10ms
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: straight
      gains: {abar_model: [1.0], current_acceleration: [1.0],
        beta: [69.23109837010458, 90.15612284096703, 61.95458345442454, 41.585703441956426,
          40.5018432655202, 55.70437404126393, 90.18109746497596, 37.79106485773323,
          40.15745486982557, 40.497023891573825, 55.70247410607891],
        k2: [8.04320120330296, 128.39220313897354, 12.813337510332207, 8.234642291846248,
          36.22462232308538, 18.11228617969734, 134.57937686910608, 7.390119863696664,
          10.31668534324964, 53.08826014121861, 20.254366017737937]}
    full: true
  - id: pd-kicks-1ms
    scenario: {robot: nao, law: pd, plan: kicks, period: 0.001}
    files: true
    figures: false
    full: true
  - id: tde_paper-kicks-1ms
    scenario: {robot: nao, law: tde, gains_preset: paper, plan: kicks, period: 0.001}
    files: true
    figures: false
    full: true
  - id: tde_model-kicks-1ms
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: kicks
      period: 0.001
      gains: {abar_model: [0.5]}
    files: true
    figures: false
    full: true
  - id: tde_model_alt-kicks-1ms
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: kicks
      period: 0.001
      gains: {abar_model: [0.5], current_acceleration: [1.0]}
    files: true
    figures: false
    full: true
  - id: tde_stiff-kicks-1ms
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: kicks
      period: 0.001
      gains: {abar_model: [1.0], current_acceleration: [1.0],
        beta: [47.67650741265472, 20.369129832667856, 53.419416841781, 74.3672736905661,
          31.8023689874106, 58.763546456612886, 20.402866839478108, 80.4485233854848,
          76.49297807415066, 31.816568936705337, 58.765259529696195],
        k2: [5.539009936556749, 29.007874039273254, 11.048109428455561, 14.72592372800392,
          28.44386113481138, 19.106976582623176, 30.447678979142083, 15.731872941772336,
          19.651494058008115, 41.708899227636195, 21.368046837114093]}
    files: true
    figures: false
    full: true
  - id: tde_stiff-kicks-10ms
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: kicks
      gains: {abar_model: [1.0], current_acceleration: [1.0],
        beta: [69.23109837010458, 90.15612284096703, 61.95458345442454, 41.585703441956426,
          40.5018432655202, 55.70437404126393, 90.18109746497596, 37.79106485773323,
          40.15745486982557, 40.497023891573825, 55.70247410607891],
        k2: [8.04320120330296, 128.39220313897354, 12.813337510332207, 8.234642291846248,
          36.22462232308538, 18.11228617969734, 134.57937686910608, 7.390119863696664,
          10.31668534324964, 53.08826014121861, 20.254366017737937]}
    full: true
  # Standing still: the 4 s stand of the stock PD, and with each stance leg taking the whole
  # gyro term (d_ankle twice the default 0.05: the engine before the legs shared it), in the
  # default tier; the TDE variants' stands and the implicit SMC's stand and walk (its start and
  # end double support) in the full tier. About 2-3 CPU s per stand, 10 s for the walk.
  - id: pd-stand
    scenario: {robot: nao, law: pd, plan: stand, duration: 4.0}
    files: true
    figures: false
    quick: false
  - id: pd-stand-whole_gyro
    scenario:
      robot: nao
      law: pd
      plan: stand
      duration: 4.0
      options: {balance: {d_ankle: 0.1}}
    files: true
    figures: false
    quick: false
  # The standing start up to just after the first lift-off (the plan's 1 s start + 0.05 s),
  # logged on the 10 ms cycle and every 1 ms, with the legs lengthening as they tilt (the
  # default) and keeping their length (the torso lowering): the start's torso rate and its
  # cause in one figure (nao/start_stillness.png). About 1.5 CPU s each.
  - id: pd-start
    scenario: {robot: nao, law: pd, plan: straight, duration: 1.05}
    files: true
    figures: false
    quick: false
  - id: pd-start-1ms
    scenario: {robot: nao, law: pd, plan: straight, duration: 1.05, log_period: 0.001}
    files: true
    figures: false
    quick: false
  - id: pd-start-keep
    scenario:
      robot: nao
      law: pd
      plan: straight
      duration: 1.05
      options: {walk: {keep_leg_length: true}}
    files: true
    figures: false
    quick: false
  - id: pd-start-keep-1ms
    scenario:
      robot: nao
      law: pd
      plan: straight
      duration: 1.05
      log_period: 0.001
      options: {walk: {keep_leg_length: true}}
    files: true
    figures: false
    quick: false
  # The still start (planning.nao.standing_start.still_start, off by default): the legs keep
  # their length and the first weight shift lasts 1.7 s after 0.3 s at rest, so the joints
  # move at under half the speed; up to just after its first lift-off (2.0 s + 0.05 s).
  - id: pd-start-still
    scenario:
      robot: nao
      law: pd
      plan: straight
      duration: 2.05
      options: {walk: {keep_leg_length: true, timing: {initial: 2.0, shift: 1.7}}}
    files: true
    figures: false
    quick: false
  - id: pd-start-still-1ms
    scenario:
      robot: nao
      law: pd
      plan: straight
      duration: 2.05
      log_period: 0.001
      options: {walk: {keep_leg_length: true, timing: {initial: 2.0, shift: 1.7}}}
    files: true
    figures: false
    quick: false
  - id: tde_paper-stand
    scenario: {robot: nao, law: tde, gains_preset: paper, plan: stand, duration: 4.0}
    full: true
  - id: tde_model-stand
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: stand
      duration: 4.0
      gains: {abar_model: [0.5]}
    full: true
  - id: tde_model_alt-stand
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: stand
      duration: 4.0
      gains: {abar_model: [0.5], current_acceleration: [1.0]}
    full: true
  - id: tde_model_c1_alt-stand
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: stand
      duration: 4.0
      gains: {abar_model: [1.0], current_acceleration: [1.0]}
    full: true
  - id: tde_stiff-stand
    scenario:
      robot: nao
      law: tde
      gains_preset: paper
      plan: stand
      duration: 4.0
      period: 0.002
      gains: {abar_model: [1.0], current_acceleration: [1.0],
        beta: [81.59945077674452, 38.240630647023096, 89.55151963590508, 115.06709492226027,
          47.30865161723679, 96.58344756482968, 38.29980974616382, 121.4357860748979,
          117.3469171335217, 47.32242373160315, 96.58564459629541],
        k2: [9.480144272270929, 54.458850530382726, 18.5208871027612, 22.785147005370792,
          42.31259368157584, 31.40412351138045, 57.15570862115386, 23.747015814826412,
          30.147110268599352, 62.035796711941835, 35.120181448080906]}
    full: true
  - id: smc_implicit-stand
    scenario: {robot: nao, law: smc_implicit, plan: stand, duration: 4.0}
    full: true
  - id: smc_implicit-straight
    scenario: {robot: nao, law: smc_implicit, plan: straight}
    full: true
