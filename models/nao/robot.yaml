# The NAO paper's humanoid (NAO V5): nao_v5.urdf on a seeded carpet, joints behind
# position servos (the PD law is the stock servo itself).
description: smclab.diagrams.robots.nao:Nao
summary: NAO V5 walking on a carpet, position servos (NAO paper)
paper_laws: [pd, tde]
# Default gains per law, over each gains class's defaults (the PD: the servo's PdServoGains).
gains:
  # Model-free laws against the servos' 3 N m effort limits.
  rise: {ks: 2.0, beta1: 0.2, alpha1: 10.0, alpha2: 5.0}
  twisting: {c1: 2.0, c2: 1.0}
  # The implicit laws: the explicit twisting's gains above, smc's class defaults (the NAO has
  # no nominal model: the law is its robust part), rho = 0.5 of the servo-loaded inertias.
  smc_implicit: {inertia_share: 0.5}
  twisting_implicit: {c1: 2.0, c2: 1.0, inertia_share: 0.5}
# smclab tune: the joints' mean tracking error norm after the first second of a 5 s walk,
# inf when it falls; from the defaults.
tuning:
  cost: mrse
  duration: 5.0
  t_start: 1.0
  population: 10
  iterations: 5
  start_at_defaults: true
# Chattering is the control's power above 20 Hz: about ten times the walk's step rate
# (one step per 0.5 s, 2 Hz), whose harmonics shape the joints' references.
chattering_bandwidth: 20.0
