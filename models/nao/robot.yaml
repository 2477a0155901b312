# The NAO paper's humanoid (NAO V5): nao_v5.urdf on a seeded carpet, joints behind
# position servos (the PD law is the stock servo itself).
description: smclab.diagrams.robots.nao:Nao
summary: NAO V5 walking on a carpet, position servos (NAO paper)
paper_laws: [pd, tde]
# Default gains per law, over each gains class's defaults (the PD: the servo's PdServoGains).
# Behind the transformer (q_cmd = q + (tau + Kd v) / Kp) a law whose linear part is the stock
# servo's PD (Kp = 300, ankle pitch 100 N m/rad; Kd = 1.5 N m s/rad) commands q_d + (Kd / Kp)
# v_d: the stock servo's walk. So each law's linear part is that PD, per joint in actuator order
# (LHipYawPitch LHipRoll LHipPitch LKneePitch LAnklePitch LAnkleRoll, then R without the yaw),
# and its bound on |tau| is Kp times 0.1 rad, the stock straight walk's largest tracking error
# (0.082 rad), so the servo, not the law, limits the command.
gains:
  # PD part (ks + 1) e2 = Kd de + Kd alpha1 e: ks + 1 = Kd, alpha1 = Kp / Kd; the integral
  # at alpha2 = 2 rad/s, a decade under the servo's 20-66 rad/s; beta1 as before.
  rise:
    ks: 0.5
    alpha1: [200.0, 200.0, 200.0, 200.0, 66.667, 200.0, 200.0, 200.0, 200.0, 66.667, 200.0]
    alpha2: 2.0
    beta1: 0.2
  # No linear part: a sign law's torque moves the servoed joint by at most (c1 + c2) / Kp per
  # 10 ms tick, so c1 + c2 = Kp h v99 (v99: the joint's 99th-percentile speed in the stock
  # walk) lets it keep up; c1 = 5 c2 (the twisting condition c1 > c2 with margin).
  twisting:
    c1: [0.275, 3.93, 8.85, 14.2, 2.58, 4.45, 3.93, 8.85, 14.2, 2.58, 4.45]
    c2: [0.055, 0.785, 1.77, 2.84, 0.515, 0.89, 0.785, 1.77, 2.84, 0.515, 0.89]
  # Inside the layer K / phi (de + lam e): phi = K / Kd, lam = Kp / Kd, K = Kp 0.1 rad.
  smc:
    lam: [200.0, 200.0, 200.0, 200.0, 66.667, 200.0, 200.0, 200.0, 200.0, 66.667, 200.0]
    k: [30.0, 30.0, 30.0, 30.0, 10.0, 30.0, 30.0, 30.0, 30.0, 10.0, 30.0]
    phi: [20.0, 20.0, 20.0, 20.0, 6.667, 20.0, 20.0, 20.0, 20.0, 6.667, 20.0]
  # lam = Kp / Kd; A fixed (w1 = 0, floor a_m under it) where the describing function of
  # A sqrt|S| sgn S, 1.113 A / sqrt(a), is Kd at a = 2 rad/s, the |S| at which the servo's PD
  # reaches 3 N m.
  astsmc:
    lam: [200.0, 200.0, 200.0, 200.0, 66.667, 200.0, 200.0, 200.0, 200.0, 66.667, 200.0]
    a0: 1.906
    w1: 0.0
    a_m: 1.0
  # nao_tde.variant_gains("tde_stiff", 0.01): the alternative pairing's telescoped PD (Kd =
  # Abar / delta, Kp = beta Abar / delta) at Abar = A_i, the servo-loaded inertia (abar_model
  # 1), beta_i = Kp_i delta / A_i (the servo's Kp), K2 meeting eq. 12 at the 95th percentile of
  # the stock walk's torque change per tick. At 10 ms the summed velocity error it stiffens
  # drifts from the position error; the NAO study's 2 ms tde_stiff is the TDE that walks kicks.
  tde:
    abar_model: 1.0
    current_acceleration: 1.0
    beta: [69.231, 90.156, 61.955, 41.586, 40.502, 55.704, 90.181, 37.791, 40.157, 40.497, 55.702]
    k2: [6.663, 11.815, 11.114, 7.851, 11.275, 6.194, 11.657, 6.758, 7.535, 11.566, 6.114]
  # The projection's linear gain rho m_i / h is Kd with rho_i = Kd h / m_i (m_i the
  # servo-loaded inertias at 10 ms, 0.025-0.079 kg m^2); lam and K as the smc's.
  smc_implicit:
    lam: [200.0, 200.0, 200.0, 200.0, 66.667, 200.0, 200.0, 200.0, 200.0, 66.667, 200.0]
    k: [30.0, 30.0, 30.0, 30.0, 10.0, 30.0, 30.0, 30.0, 30.0, 10.0, 30.0]
    inertia_share: [0.346, 0.45, 0.31, 0.208, 0.607, 0.278, 0.45, 0.189, 0.201, 0.607, 0.278]
  # Solved at the next tick, the signs do not chatter, so c1 + c2 is the smc's bound K (Kp
  # 0.1 rad), c1 = 5 c2; rho as the smc_implicit's.
  twisting_implicit:
    c1: [25.0, 25.0, 25.0, 25.0, 8.333, 25.0, 25.0, 25.0, 25.0, 8.333, 25.0]
    c2: [5.0, 5.0, 5.0, 5.0, 1.667, 5.0, 5.0, 5.0, 5.0, 1.667, 5.0]
    inertia_share: [0.346, 0.45, 0.31, 0.208, 0.607, 0.278, 0.45, 0.189, 0.201, 0.607, 0.278]
  # super_twisting_implicit: the astsmc's lam and A, held fixed (k1 = a0), k2 = eps a0 (its
  # beta / 2 at eps = 2); rho as the smc_implicit's.
  super_twisting_implicit:
    lam: [200.0, 200.0, 200.0, 200.0, 66.667, 200.0, 200.0, 200.0, 200.0, 66.667, 200.0]
    k1: 1.906
    k2: 3.812
    inertia_share: [0.346, 0.45, 0.31, 0.208, 0.607, 0.278, 0.45, 0.189, 0.201, 0.607, 0.278]
# Named gain sets (a scenario's gains_preset, smclab run --gains-preset NAME), each over the
# gains classes' defaults. paper: the NAO paper's own TDE gains (section 5, eq. 7's pairing);
# the PD is the stock servo it compares against (whose gains Aldebaran does not publish).
presets:
  paper:
    tde: {beta: 7.0, abar: 0.001, k1: 20.0, sigma0: 0.0001, k2: 3.0, d: 0.01, l: 1.0}
    pd: {}
# smclab tune: the joints' mean tracking error norm after the first second of a 5 s walk,
# inf when it falls; from the defaults.
tuning:
  cost: mrse
  duration: 5.0
  t_start: 1.0
  population: 10
  iterations: 5
  start_at_defaults: true
  # The NAO's own search box where its defaults lie outside the gains classes' (the arm
  # paper's Table 2, sized for the arm's torque-driven joints); each searched value is its
  # profile's mean. A sliding slope (lam, RISE's alpha1, TDE's beta) up to pi / h = 314 1/s,
  # the 10 ms cycle's Nyquist frequency: a surface faster than the samples is not resolved.
  # The smc's layer phi up to twice its rule's K / Kd (20 rad/s): the linear gain inside the
  # layer, K / phi, down to half the servo's Kd.
  bounds:
    rise: {alpha1: [0.0, 314.0]}
    smc: {lam: [1.0, 314.0], phi: [0.0, 40.0]}
    astsmc: {lam: [1.0, 314.0]}
    smc_implicit: {lam: [1.0, 314.0]}
    super_twisting_implicit: {lam: [1.0, 314.0]}
    tde: {beta: [0.0, 314.0]}
# Chattering is the control's power above 20 Hz: about ten times the walk's step rate
# (one step per 0.5 s, 2 Hz), whose harmonics shape the joints' references.
chattering_bandwidth: 20.0
# The carpet holds the tiles within 0.1 m of where the plan puts the soles up to the run's
# duration (their contact spheres included), over four times the farthest a stock PD walk's
# foot touches the carpet from the plan's soles (2.2 cm, kicks on carpet seed 4, of the 15-run
# walk-quality table);
# a tile no sole touches changes no contact (benchmarks/bench_contact.py runs both carpets).
# A run with step adjustment, whose feet land off the plan, has every tile.
carpet_margin: 0.1
