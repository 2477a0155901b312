# The arm paper's 3-DOF planar manipulator: arm3.urdf, base welded, direct torque.
description: smclab.diagrams.robots.arm:Arm
summary: 3-DOF planar arm (arm paper)
paper_laws: [rise, twisting]
# Default gains per law, over each gains class's defaults. RISE and twisting: the paper's
# (Tables 3-4; RISE's alpha1, which the paper does not give, is RiseGains' default).
gains:
  # On top of the fixed-base model's feed-forward: damping ratios 0.5-3 over the joints'
  # inertias (0.1-4.2 kg m^2); kd T / M <= 0.2 keeps the 1 ms sampled derivative stable.
  pd: {kp: 100.0, kd: 20.0}
  # Inside the layer the sampled loop is S+ = (I - T M^-1 K / phi) S, lambda_max(M^-1) =
  # 75.6 at q = 0: phi = 2 keeps its extreme eigenvalue at 1 - 1.13 (stable).
  smc: {phi: 2.0}
  # A sampled super-twisting settles into a 2-cycle of |S| ~ (T A lambda_max / 2)^2, 0.036 at
  # A = 5: inside mu, so the adaptive gain stops growing.
  astsmc: {a0: 5.0, mu: 0.2}
  # The model Abar with the acceleration the held torque itself produced: the coupled arm's
  # estimate loop stays inside its stability bound.
  tde: {abar_model: 0.5, current_acceleration: 1.0}
  # The implicit laws: the explicit smc's and twisting's gains (twisting: the paper's), the
  # prediction at rho = 0.5 of 1 / (M^-1)_ii at q = 0: M(q)^-1 diag(m) has eigenvalues up to
  # 2.28 along the reference, so the sampled S+ = (I - rho M^-1 diag(m)) S stays stable (-0.14).
  smc_implicit: {inertia_share: 0.5}
  twisting_implicit: {inertia_share: 0.5}
  # super_twisting_implicit: SuperTwistingGains' A and beta / 2 = eps A at its start, held
  # fixed (k1 = a0 = 20, k2 = eps a0 = 40), not the astsmc's a0 = 5 above, which keeps the
  # explicit law's 1 ms 2-cycle inside mu (the implicit law has none; at k1 = 5 its tracking
  # error takes 4 s to settle); its lam and model_damping; rho as the smc_implicit's.
  super_twisting_implicit: {k1: 20.0, k2: 40.0, inertia_share: 0.5}
# smclab tune: eq. 12's MRSE over the whole 10 s (Table 2's PSO, 20 particles x 50
# iterations, from a random swarm as the paper's); Tables 3-4's best costs.
tuning:
  cost: mrse
  duration: 10.0
  t_start: 0.0
  population: 20
  iterations: 50
  start_at_defaults: false
  paper_costs: {twisting: 0.001629, rise: 0.001139}
# Chattering is the control's power above 3 Hz: about ten times the reference's 1 rad/s
# (0.16 Hz) and tau_d's 2 rad/s (0.32 Hz), the highest frequencies a smooth law follows.
chattering_bandwidth: 3.0
