# Universal Robots' UR5e, from its published DH, mass and centre-of-mass table and the ROS
# description's joint limits (ur5e.urdf). A data robot: no Python of its own.
summary: UR5e 6-DOF arm from data alone (URDF + this file), joint-space sines
paper_laws: [pd, smc]
urdf: ur5e.urdf
# 0.5 ms law and plant step: RISE's derivative gain ks + 1 is at least 1 N m s/rad, above
# wrist_3's 1 ms sampling limit 2 A / T = 0.91 (A = 4.56e-4 kg m^2); at 0.5 ms every law runs.
period: 0.0005
plant_time_step: 0.0005
duration: 10.0
# Sines about a pose with the elbow up and the wrist down, away from the joint limits.
reference:
  amplitude: [0.4, 0.3, 0.3, 0.4, 0.4, 0.5]
  frequency: [0.8, 1.0, 1.2, 1.0, 0.9, 1.1]
  phase: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  offset: [0.0, -1.2, 1.2, -1.57, -1.57, 0.0]
tuning: {cost: mrse, duration: 5.0, t_start: 0.0, population: 10, iterations: 5, start_at_defaults: true}
# Default gains per law, over each gains class's defaults, per joint (shoulder_pan,
# shoulder_lift, elbow, wrist_1, wrist_2, wrist_3), from the arm's own numbers at the initial
# pose q_d(0), at a 1 ms step (the robot's 0.5 ms is inside every limit): the apparent inertias A_i = 1 / (M^-1)_ii = [1.53, 1.31, 0.242, 0.0127,
# 0.00526, 0.000456] kg m^2, whose 1 ms sampling limits 2 A_i / T are [3060, 2620, 485, 25.3,
# 10.5, 0.912] N m s/rad, and the peak inverse-dynamics torque along the reference (gravity
# and motion), [0.549, 45.7, 20.3, 1.89, 0.205, 0.000484] N m. A gain that acts on the
# acceleration is scaled by A_i, so every joint gets the same closed-loop rates.
gains:
  # Over the model's feed-forward: poles at 30 rad/s, critically damped, kp = 30^2 A_i,
  # kd = 2 (30) A_i (kd T / A_i = 0.06; the coupled M^-1 diag(A) has eigenvalues <= 2.1).
  pd:
    kp: [1380.0, 1180.0, 218.0, 11.4, 4.73, 0.410]
    kd: [91.8, 78.6, 14.5, 0.762, 0.316, 0.0274]
  # The PD's poles: lam = 30 1/s and, inside the layer, S decaying at K / (phi A_i) = 30 1/s,
  # so K = 30 phi A_i; phi = 1 rad/s holds the starting |S| (|v_d(0)| <= 0.55 rad/s).
  smc:
    lam: 30.0
    k: [45.9, 39.3, 7.26, 0.381, 0.158, 0.0137]
    phi: 1.0
  # The SMC's lam; A in units of A_i: a0 = 40 A_i, floor a_m = 10 A_i, rates w1 = 100 A_i,
  # eta = 50 A_i per second, so the sampled 2-cycle |S| ~ (T A / 2 A_i)^2 <= 4e-4 rad/s stays
  # inside mu = 0.05 on every joint.
  astsmc:
    lam: 30.0
    a0: [61.2, 52.4, 9.68, 0.508, 0.210, 0.0182]
    a_m: [15.3, 13.1, 2.42, 0.127, 0.0526, 0.00456]
    w1: [153.0, 131.0, 24.2, 1.27, 0.526, 0.0456]
    eta: [76.5, 65.5, 12.1, 0.635, 0.263, 0.0228]
  # Model-free: Abar = 0.5 A_i with the current acceleration (estimate loop r = 0.5 < 2);
  # beta = 30 1/s as lam; K2 = 10 rad/s^2 (Abar carries it to torque), sigma's 1 ms chatter
  # T K2 = 0.01 rad/s.
  tde: {beta: 30.0, k2: 10.0, abar_model: 0.5, current_acceleration: 1.0}
  # Model-free: c1 = 3 tau_max,i, c2 = 1.5 tau_max,i, so c1 - c2 and c2 each exceed the peak
  # torque the reference needs (gravity included) by half.
  twisting:
    c1: [1.65, 137.0, 60.9, 5.67, 0.615, 0.00145]
    c2: [0.824, 68.6, 30.5, 2.84, 0.308, 0.000726]
  # The implicit laws: the explicit smc's and twisting's gains; rho = 0.5 of A_i, since
  # M(q)^-1 diag(A) has eigenvalues up to 3.03 along the reference (rho < 2 / 3.03 needed).
  smc_implicit:
    lam: 30.0
    k: [45.9, 39.3, 7.26, 0.381, 0.158, 0.0137]
    inertia_share: 0.5
  twisting_implicit:
    c1: [1.65, 137.0, 60.9, 5.67, 0.615, 0.00145]
    c2: [0.824, 68.6, 30.5, 2.84, 0.308, 0.000726]
    inertia_share: 0.5
  # super_twisting_implicit: the astsmc's lam and A at its start, held fixed (k1 = a0),
  # k2 = eps a0 (its beta / 2 at eps = 2); rho = 0.5 as the other implicit laws'.
  super_twisting_implicit:
    lam: 30.0
    k1: [61.2, 52.4, 9.68, 0.508, 0.210, 0.0182]
    k2: [122.4, 104.8, 19.36, 1.016, 0.420, 0.0364]
    inertia_share: 0.5
  # Model-free: ks + 1 = 60 A_i (the PD's kd per unit inertia; ks floored at 0 on the wrists),
  # alpha1 = alpha2 = 10 1/s (Routh: 60 (alpha1 + alpha2) > alpha1 alpha2), beta1 = 1.5 times
  # the peak |d tau / dt| along the reference (the robot's 0.5 ms step, above).
  rise:
    ks: [90.8, 77.6, 13.5, 0.0, 0.0, 0.0]
    alpha1: 10.0
    alpha2: 10.0
    beta1: [1.32, 24.5, 6.23, 1.74, 0.285, 0.00105]
# Chattering is the control's power above 2 Hz: about ten times the reference's highest
# frequency, 1.2 rad/s (0.19 Hz).
chattering_bandwidth: 2.0
