# Forward at the planner's limit, 0.30 m/s, for 10 s: the servo and contact measurements of
# doc/simulator.md (forward speed, the loaded sole's yaw creep, the physics-step convergence).
# Noise on, the model alone (closed_loop: false), as the walk scenarios.
robot: nao_v6
duration_s: 12
seed: 1
noise: default
closed_loop: false
commands:
  - {t: 0.0, mode: stand}
  - {t: 1.0, mode: speed, vx: 0.30, vy: 0.0, vtheta: 0.0}
