# One game half (10 minutes, 600 s) of a field player's walking: runs to the ball, turns, curves,
# sideways alignment, approaches of kick poses (target), stands for kicks and set plays, backing
# off. A 60 s pattern repeated ten times, mirrored left/right every other minute (every request is
# within config/default/walk.yaml's speed limits and its 0.12 m/s^2 centripetal limit). Walking
# about 85 % of the time. The runs are at 0.25 m/s and the turns after them at 0.8 rad/s: a run
# at 0.30 (or 0.28) m/s followed by turning on the spot at 1.2 rad/s fell in the closed loop
# (t = 137.7 s), with the servo before issue 10 as with the new one (doc/simulator.md).
# Closed loop with the default noise, as on the field. Used for the motor heat (doc/simulator.md,
# "Motor heat"): `lipmwalk-sim scenarios/game_half.yaml --out DIR`; too long for `make test`.
robot: nao_v6
duration_s: 600
seed: 1
noise: default
closed_loop: true
commands:
  - {t: 0, mode: stand}
  - {t: 4, mode: speed, vx: 0.25, vy: 0, vtheta: 0}
  - {t: 16, mode: speed, vx: 0, vy: 0, vtheta: 0.8}
  - {t: 19, mode: speed, vx: 0.15, vy: 0, vtheta: 0.5}
  - {t: 25, mode: speed, vx: 0, vy: 0.1, vtheta: 0}
  - {t: 29, mode: target, x: 0.6, y: -0.2, theta: 0.5}
  - {t: 39, mode: stand}
  - {t: 44, mode: speed, vx: -0.15, vy: 0, vtheta: 0}
  - {t: 52, mode: speed, vx: 0, vy: -0.1, vtheta: 0}
  - {t: 56, mode: speed, vx: 0, vy: 0, vtheta: -1}
  - {t: 60, mode: stand}
  - {t: 64, mode: speed, vx: 0.25, vy: -0, vtheta: -0}
  - {t: 76, mode: speed, vx: 0, vy: -0, vtheta: -0.8}
  - {t: 79, mode: speed, vx: 0.15, vy: -0, vtheta: -0.5}
  - {t: 85, mode: speed, vx: 0, vy: -0.1, vtheta: -0}
  - {t: 89, mode: target, x: 0.6, y: 0.2, theta: -0.5}
  - {t: 99, mode: stand}
  - {t: 104, mode: speed, vx: -0.15, vy: -0, vtheta: -0}
  - {t: 112, mode: speed, vx: 0, vy: 0.1, vtheta: -0}
  - {t: 116, mode: speed, vx: 0, vy: -0, vtheta: 1}
  - {t: 120, mode: stand}
  - {t: 124, mode: speed, vx: 0.25, vy: 0, vtheta: 0}
  - {t: 136, mode: speed, vx: 0, vy: 0, vtheta: 0.8}
  - {t: 139, mode: speed, vx: 0.15, vy: 0, vtheta: 0.5}
  - {t: 145, mode: speed, vx: 0, vy: 0.1, vtheta: 0}
  - {t: 149, mode: target, x: 0.6, y: -0.2, theta: 0.5}
  - {t: 159, mode: stand}
  - {t: 164, mode: speed, vx: -0.15, vy: 0, vtheta: 0}
  - {t: 172, mode: speed, vx: 0, vy: -0.1, vtheta: 0}
  - {t: 176, mode: speed, vx: 0, vy: 0, vtheta: -1}
  - {t: 180, mode: stand}
  - {t: 184, mode: speed, vx: 0.25, vy: -0, vtheta: -0}
  - {t: 196, mode: speed, vx: 0, vy: -0, vtheta: -0.8}
  - {t: 199, mode: speed, vx: 0.15, vy: -0, vtheta: -0.5}
  - {t: 205, mode: speed, vx: 0, vy: -0.1, vtheta: -0}
  - {t: 209, mode: target, x: 0.6, y: 0.2, theta: -0.5}
  - {t: 219, mode: stand}
  - {t: 224, mode: speed, vx: -0.15, vy: -0, vtheta: -0}
  - {t: 232, mode: speed, vx: 0, vy: 0.1, vtheta: -0}
  - {t: 236, mode: speed, vx: 0, vy: -0, vtheta: 1}
  - {t: 240, mode: stand}
  - {t: 244, mode: speed, vx: 0.25, vy: 0, vtheta: 0}
  - {t: 256, mode: speed, vx: 0, vy: 0, vtheta: 0.8}
  - {t: 259, mode: speed, vx: 0.15, vy: 0, vtheta: 0.5}
  - {t: 265, mode: speed, vx: 0, vy: 0.1, vtheta: 0}
  - {t: 269, mode: target, x: 0.6, y: -0.2, theta: 0.5}
  - {t: 279, mode: stand}
  - {t: 284, mode: speed, vx: -0.15, vy: 0, vtheta: 0}
  - {t: 292, mode: speed, vx: 0, vy: -0.1, vtheta: 0}
  - {t: 296, mode: speed, vx: 0, vy: 0, vtheta: -1}
  - {t: 300, mode: stand}
  - {t: 304, mode: speed, vx: 0.25, vy: -0, vtheta: -0}
  - {t: 316, mode: speed, vx: 0, vy: -0, vtheta: -0.8}
  - {t: 319, mode: speed, vx: 0.15, vy: -0, vtheta: -0.5}
  - {t: 325, mode: speed, vx: 0, vy: -0.1, vtheta: -0}
  - {t: 329, mode: target, x: 0.6, y: 0.2, theta: -0.5}
  - {t: 339, mode: stand}
  - {t: 344, mode: speed, vx: -0.15, vy: -0, vtheta: -0}
  - {t: 352, mode: speed, vx: 0, vy: 0.1, vtheta: -0}
  - {t: 356, mode: speed, vx: 0, vy: -0, vtheta: 1}
  - {t: 360, mode: stand}
  - {t: 364, mode: speed, vx: 0.25, vy: 0, vtheta: 0}
  - {t: 376, mode: speed, vx: 0, vy: 0, vtheta: 0.8}
  - {t: 379, mode: speed, vx: 0.15, vy: 0, vtheta: 0.5}
  - {t: 385, mode: speed, vx: 0, vy: 0.1, vtheta: 0}
  - {t: 389, mode: target, x: 0.6, y: -0.2, theta: 0.5}
  - {t: 399, mode: stand}
  - {t: 404, mode: speed, vx: -0.15, vy: 0, vtheta: 0}
  - {t: 412, mode: speed, vx: 0, vy: -0.1, vtheta: 0}
  - {t: 416, mode: speed, vx: 0, vy: 0, vtheta: -1}
  - {t: 420, mode: stand}
  - {t: 424, mode: speed, vx: 0.25, vy: -0, vtheta: -0}
  - {t: 436, mode: speed, vx: 0, vy: -0, vtheta: -0.8}
  - {t: 439, mode: speed, vx: 0.15, vy: -0, vtheta: -0.5}
  - {t: 445, mode: speed, vx: 0, vy: -0.1, vtheta: -0}
  - {t: 449, mode: target, x: 0.6, y: 0.2, theta: -0.5}
  - {t: 459, mode: stand}
  - {t: 464, mode: speed, vx: -0.15, vy: -0, vtheta: -0}
  - {t: 472, mode: speed, vx: 0, vy: 0.1, vtheta: -0}
  - {t: 476, mode: speed, vx: 0, vy: -0, vtheta: 1}
  - {t: 480, mode: stand}
  - {t: 484, mode: speed, vx: 0.25, vy: 0, vtheta: 0}
  - {t: 496, mode: speed, vx: 0, vy: 0, vtheta: 0.8}
  - {t: 499, mode: speed, vx: 0.15, vy: 0, vtheta: 0.5}
  - {t: 505, mode: speed, vx: 0, vy: 0.1, vtheta: 0}
  - {t: 509, mode: target, x: 0.6, y: -0.2, theta: 0.5}
  - {t: 519, mode: stand}
  - {t: 524, mode: speed, vx: -0.15, vy: 0, vtheta: 0}
  - {t: 532, mode: speed, vx: 0, vy: -0.1, vtheta: 0}
  - {t: 536, mode: speed, vx: 0, vy: 0, vtheta: -1}
  - {t: 540, mode: stand}
  - {t: 544, mode: speed, vx: 0.25, vy: -0, vtheta: -0}
  - {t: 556, mode: speed, vx: 0, vy: -0, vtheta: -0.8}
  - {t: 559, mode: speed, vx: 0.15, vy: -0, vtheta: -0.5}
  - {t: 565, mode: speed, vx: 0, vy: -0.1, vtheta: -0}
  - {t: 569, mode: target, x: 0.6, y: 0.2, theta: -0.5}
  - {t: 579, mode: stand}
  - {t: 584, mode: speed, vx: -0.15, vy: -0, vtheta: -0}
  - {t: 592, mode: speed, vx: 0, vy: 0.1, vtheta: -0}
  - {t: 596, mode: speed, vx: 0, vy: -0, vtheta: 1}
