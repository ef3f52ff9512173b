# System identification, the held-out log: a walk the fit never sees (sideways and turning), to
# compare how well the default and the fitted simulator predict the joint angles (doc/sysid.md).
robot: nao_v6
controller: walk
physics_dt_s: 0.002     # the fit's replay step (src/sysid/sysid.h kReplayPhysicsStep_s)
duration_s: 8
seed: 3
noise: default
commands:
  - {t: 0.0, mode: stand}
  - {t: 1.5, mode: speed, vx: 0.10, vy: 0.04, vtheta: 0.3}
  - {t: 6.5, mode: stand}
