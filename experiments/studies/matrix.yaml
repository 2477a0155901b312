# Every registered law on every robot at the robot's default gains, disturbance and plan.
# Rendered by report.render_matrix; a run id is ROBOT-LAW.
name: matrix
title: "Any law on any robot: the law x robot matrix"
measures: matrix
quick_duration: 2.0
runs:
  - id: arm-pd
    scenario: {robot: arm, law: pd}
  - id: arm-rise
    scenario: {robot: arm, law: rise}
  - id: arm-twisting
    scenario: {robot: arm, law: twisting}
  - id: arm-smc
    scenario: {robot: arm, law: smc}
  - id: arm-astsmc
    scenario: {robot: arm, law: astsmc}
  - id: arm-tde
    scenario: {robot: arm, law: tde}
  - id: exo-pd
    scenario: {robot: exo, law: pd}
  - id: exo-rise
    scenario: {robot: exo, law: rise}
  - id: exo-twisting
    scenario: {robot: exo, law: twisting}
  - id: exo-smc
    scenario: {robot: exo, law: smc}
  - id: exo-astsmc
    scenario: {robot: exo, law: astsmc}
  - id: exo-tde
    scenario: {robot: exo, law: tde}
  - id: nao-pd
    scenario: {robot: nao, law: pd}
  - id: nao-rise
    scenario: {robot: nao, law: rise}
  - id: nao-twisting
    scenario: {robot: nao, law: twisting}
  - id: nao-smc
    scenario: {robot: nao, law: smc}
  - id: nao-astsmc
    scenario: {robot: nao, law: astsmc}
  - id: nao-tde
    scenario: {robot: nao, law: tde}
