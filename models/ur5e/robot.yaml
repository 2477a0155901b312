# Universal Robots' UR5e, from its published DH, mass and centre-of-mass table and the ROS
# description's joint limits (ur5e.urdf). A data robot: no Python of its own.
summary: UR5e 6-DOF arm from data alone (URDF + this file), joint-space sines
paper_laws: [pd, smc]
urdf: ur5e.urdf
period: 0.001
plant_time_step: 0.001
duration: 10.0
# Sines about a pose with the elbow up and the wrist down, away from the joint limits.
reference:
  amplitude: [0.4, 0.3, 0.3, 0.4, 0.4, 0.5]
  frequency: [0.8, 1.0, 1.2, 1.0, 0.9, 1.1]
  phase: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  offset: [0.0, -1.2, 1.2, -1.57, -1.57, 0.0]
tuning: {cost: mrse, duration: 5.0, t_start: 0.0, population: 10, iterations: 5, start_at_defaults: true}
gains: {}
