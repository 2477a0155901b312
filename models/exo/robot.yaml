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
  # Model-free laws, without the PD's feed-forward. RISE's loop is a PID with kd = ks + 1
  # and kp = (ks + 1)(alpha1 + alpha2): ks + 1 is the PD's kd. Started at alpha1 + alpha2 =
  # kp / kd (alpha2 5, beta1 5), the means of alpha1 (its profile kept), alpha2 and beta1 are
  # smclab.tuning.harmony's on eq. 6 of the matrix's walk (the gait's trunk pitch, the exact
  # model): minimize(exo_cost("rise", ("alpha1", "alpha2", "beta1"), torso=(),
  # model_mass_error=0), seed=0, start at the rule, **optimizer_settings("hs", 6, 6)): 1.58
  # against the rule's 7.04 at full precision; these values, to 3 figures, score 2.26 (eq. 6
  # moves by tens of percent under such changes: a walk's cost is a single draw).
  rise:
    ks: [59.0, 59.0, 34.0, 59.0, 59.0, 34.0]
    beta1: 26.2
    alpha1: [0.496, 0.496, 0.744, 0.496, 0.496, 0.744]
    alpha2: 30.2
  # c1 - c2 (the torque left when the two signs oppose) is the joint's peak nominal torque
  # along the gait, c1 + c2 its URDF effort limit (rounded under it), so the command stays
  # within the limit.
  twisting:
    c1: [208.0, 203.0, 183.0, 208.0, 204.0, 183.0]
    c2: [91.7, 97.0, 66.8, 91.7, 95.6, 66.7]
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
  # Per-joint profiles from the rules of smclab.experiments.exo_tde (Abar = 0.5 A_i, the
  # alternative pairing, beta telescoping into the PD's kp, K2 meeting eq. 12 at the PD walk's
  # 95th-percentile torque step per tick, the ankles' capped at 50); the means of beta and K2,
  # and K1, from `smclab tune exo --controller tde --optimizer hs --population 6 --iterations
  # 6 --duration 10` started there (eq. 6 at its model 20 % heavier and its own trunk pitch,
  # 0.416 against the rules' 4.53), to 3 figures; abar is left out (abar_model replaces it).
  tde:
    beta: [3.61, 13.4, 60.4, 3.59, 12.2, 52.8]
    k1: 71.2
    k2: [5.29, 17.9, 69.2, 5.86, 19.2, 69.2]
    abar_model: 0.5
    current_acceleration: 1.0
  # The implicit laws. smc_implicit: the explicit smc's gains, predicting with rho = 0.05 of
  # the joints' apparent inertias, the largest of 0.5, 0.2 and 0.05 that walks the 10 s gait
  # at the default disturbance (0.5 falls at 3.58 s, 0.2 at 4.08 s).
  # twisting_implicit: near the origin it holds at most c1 - c2, so c2 is a tenth of the
  # effort limit and c1 + c2 the limit; rho = 0.5, as tde's Abar = 0.5 A_i (eq. 6, which
  # scores no chattering, prefers rho near 1, where the law chatters as the explicit one).
  smc_implicit:
    k: [300.0, 300.0, 175.0, 300.0, 300.0, 175.0]
    model_damping: 0.0
    inertia_share: 0.05
  twisting_implicit:
    c1: [270.0, 270.0, 225.0, 270.0, 270.0, 225.0]
    c2: [30.0, 30.0, 25.0, 30.0, 30.0, 25.0]
    inertia_share: 0.5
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
  # The exo's own search box where its defaults lie outside the arm paper's Table 2 (35 N m,
  # sized for the arm). Twisting and its implicit twin: c1 + c2 is at most the effort limit
  # (300 N m at the hips and knees, 250 at the ankles) and c2 < c1, so c1 up to 300 and c2
  # up to 150. RISE: ks + 1 is the loop's kd, up to twice the PD's 60 at the hips and knees.
  bounds:
    twisting: {c1: [0.0, 300.0], c2: [0.0, 150.0]}
    twisting_implicit: {c1: [0.0, 300.0], c2: [0.0, 150.0]}
    rise: {ks: [0.0, 120.0]}
  # Twisting's peak command c1 + c2 (both signs agree) within each joint's URDF effort limit
  # (hip, knee, ankle of each leg), which the box on c1 and c2 apart cannot hold.
  sum_limits:
    twisting: {c1+c2: [300.0, 300.0, 250.0, 300.0, 300.0, 250.0]}
    twisting_implicit: {c1+c2: [300.0, 300.0, 250.0, 300.0, 300.0, 250.0]}
# Chattering is the control's power above 10 Hz: about ten times the gait's step rate
# (one step per 0.9 s, 1.1 Hz), whose harmonics shape the joints' references.
chattering_bandwidth: 10.0
