# The arm paper (seed 002): RISE vs twisting with the paper's gains, the paper's tau_d, from
# rest; the same two on a continuous plant (full study only). Rendered by report.render_arm.
name: arm
title: "arm: RISE vs twisting on the 3-DOF manipulator (seed 002)"
measures: arm
quick_duration: 3.0
runs:
  - id: rise
    scenario: {robot: arm, law: rise}
    files: true
  - id: twisting
    scenario: {robot: arm, law: twisting}
    files: true
  - id: rise_continuous
    scenario: {robot: arm, law: rise, plant_time_step: 0.0}
    full: true
  - id: twisting_continuous
    scenario: {robot: arm, law: twisting, plant_time_step: 0.0}
    full: true
