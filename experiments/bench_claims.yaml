# The papers' claims, each restated as a paired comparison on a robot's benchmark ladder
# (experiments/bench/ROBOT.yaml): law against other, on the same scenario and held-out seed,
# over the window the robot's criterion scores. Read by smclab.experiments.bench_claims.
claims:
  - name: exo_astsmc_error
    robot: exo
    statement: "ASTSMC has the lower error under disturbance"
    source: the exo paper
    law: astsmc
    other: smc
    # The paper compares the joints' tracking errors; every level carries the base
    # disturbance (10 % of the peak nominal torques).
    measure: joint_rms
    better: lower
  - name: nao_tde_tracking
    robot: nao
    statement: "TDE tracks better than the stock servo"
    source: the NAO paper
    law: tde
    other: pd
    measure: joint_rms
    better: lower
  - name: arm_rise_chattering
    robot: arm
    statement: "RISE chatters less than twisting"
    source: the arm paper
    law: rise
    other: twisting
    # The control's total variation per second (N m/s), the chattering index.
    measure: chattering
    better: lower
