# Every registered law on every registered robot (smclab's, the search path's and entry
# points') at the robot's default gains, disturbance and plan. Rendered by
# report.render_matrix; a run id is ROBOT-LAW.
name: matrix
title: "Any law on any robot: the law x robot matrix"
measures: matrix
quick_duration: 1.0
grid: {robots: registered, laws: registered}
runs:
  # The NAO paper's own TDE gains (models/nao/robot.yaml presets.paper), beside the NAO's
  # default TDE row of the grid.
  - id: nao-tde_paper
    scenario: {robot: nao, law: tde, gains_preset: paper}
  # Twisting walks straight and right at its NAO defaults and falls under the kicks: its row
  # on that plan says what was measured up to the fall.
  - id: nao-twisting-kicks
    scenario: {robot: nao, law: twisting, plan: kicks}
