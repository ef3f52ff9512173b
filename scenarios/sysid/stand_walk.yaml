# System identification on the floor: stand 2 s, walk forward at 0.15 m/s for 4 s, stand 2 s
# (closed loop, as a team walks). Its torso angles and FSR centre of pressure show the encoder
# offsets that a robot held in the air does not (doc/sysid.md).
robot: nao_v6
controller: walk
physics_dt_s: 0.002     # the fit's replay step (src/sysid/sysid.h kReplayPhysicsStep_s)
duration_s: 8
seed: 2
noise: default
commands:
  - {t: 0.0, mode: stand}
  - {t: 2.0, mode: speed, vx: 0.15, vy: 0.0, vtheta: 0.0}
  - {t: 6.0, mode: stand}
