summary: a plugin's pendulum
paper_laws: [toy_p]
urdf: pendulum.urdf
duration: 2.0
reference: {amplitude: [0.5], frequency: [2.0], phase: [0.0], offset: [0.0]}
tuning: {cost: mrse, duration: 0.5, population: 2, iterations: 1}
gains:
  toy_p: {kp: 40.0, kd: 4.0}
