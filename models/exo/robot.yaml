# The exo paper's 7-link lower-limb exoskeleton walker: exo7.urdf on flat ground.
description: smclab.diagrams.robots.exo:Exo
summary: 7-link exoskeleton walker, Huang gait, ZMP/CoP (exo paper)
paper_laws: [pd, smc, astsmc]
# Default gains per law, over each gains class's defaults; joints hip, knee, ankle, both legs.
gains:
  # With the nominal model's feed-forward. The ankles' gains are lower: a swinging foot has
  # about 0.034 kg m^2 about the ankle, and with a 1 ms hold kd near 2 I / T rings.
  pd:
    kp: [900.0, 900.0, 700.0, 900.0, 900.0, 700.0]
    kd: [60.0, 60.0, 35.0, 60.0, 60.0, 35.0]
  # Model-free laws scaled to the walker's torques (peak nominal hip and knee torques near
  # 100 N m).
  rise: {ks: 50.0, beta1: 5.0, alpha1: 20.0, alpha2: 5.0}
  twisting: {c1: 60.0, c2: 30.0}
  # Inside the layer the PD's kd and kp (K / phi = kd, lam K / phi = kp); the model at a_d
  # (model_damping 0): the printed M lam de/dt through the stance-constrained model falls.
  smc:
    k: [300.0, 300.0, 175.0, 300.0, 300.0, 175.0]
    phi: 5.0
    model_damping: 0.0
  # mu above the 1 ms sampling chatter of the light ankles, so A does not climb; the floor
  # a_m keeps the hips' gain up.
  astsmc:
    a0: 60.0
    eps: 1.0
    w1: 10.0
    mu: [0.5, 0.5, 1.0, 0.5, 0.5, 1.0]
    a_m: 50.0
    model_damping: 0.0
  # The rules of smclab.experiments.exo_tde to three significant figures: Abar = 0.5 A_i, the
  # alternative pairing, beta telescoping into the PD's kp, K2 meeting eq. 12 at the PD walk's
  # 95th-percentile torque step per tick (the ankles' capped at the class's bound, 50).
  tde:
    beta: [2.99, 11.1, 50.1, 2.98, 10.1, 43.8]
    k2: [3.82, 12.9, 50.0, 4.23, 13.9, 50.0]
    abar_model: 0.5
    current_acceleration: 1.0
  # The implicit laws: the explicit smc's and twisting's gains above. smc_implicit predicts
  # with rho = 0.05 of the joints' apparent inertias, the largest of 0.5, 0.2 and 0.05 that
  # walks the 10 s gait at the default disturbance (0.5 falls at 3.58 s, 0.2 at 4.08 s);
  # twisting_implicit at rho = 0.5 (as tde's Abar = 0.5 A_i) falls at 1.18 s, and at 0.05 too.
  smc_implicit:
    k: [300.0, 300.0, 175.0, 300.0, 300.0, 175.0]
    model_damping: 0.0
    inertia_share: 0.05
  twisting_implicit: {c1: 60.0, c2: 30.0, inertia_share: 0.5}
  # super_twisting_implicit: the astsmc's A and beta / 2 = eps A at its start, held fixed
  # (k1 = a0 = 60, k2 = eps a0 = 60), and its model_damping; rho by smc_implicit's rule, the
  # largest of 0.5, 0.2 and 0.05 that walks the 10 s gait at the default disturbance (0.5
  # diverges at 6.07 s, 0.05 falls at 3.22 s; 0.2 walks it at 0 % too).
  super_twisting_implicit: {k1: 60.0, k2: 60.0, model_damping: 0.0, inertia_share: 0.2}
# smclab tune: eq. 6 over a 10 s walk (gains and trunk pitch); a memory of 10 harmonies then
# 10 batches of 10, from the defaults, so a search never ends worse than the untuned walk.
tuning:
  cost: eq6
  duration: 10.0
  population: 10
  iterations: 11
  start_at_defaults: true
# Chattering is the control's power above 10 Hz: about ten times the gait's step rate
# (one step per 0.9 s, 1.1 Hz), whose harmonics shape the joints' references.
chattering_bandwidth: 10.0
