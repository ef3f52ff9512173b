# The paper's lateral tuning (tune/lateral.yaml) with train and test seeds apart (doc/cluster.md,
# "A lateral tuning study through Slurm"): both scenarios run on noise seeds 1, 2, 3 (`seed: 1`,
# `seeds: 3`), the rating the mean over them; test.yaml rates a set on seeds 4..8, which the
# search never saw. The scenarios are tune/scenarios/in_place.yaml and forward_20.yaml with the
# seed set to 1.
# Run:  lipmwalk-tune tune/heldout/train.yaml --out out/heldout_train
parameters:
  - {key: pendulum.height_y, min: 0.20, max: 0.40}                # [m] default 0.262
  - {key: pendulum.pivot_y, min: 0.035, max: 0.060}               # [m] default 0.050
  - {key: pendulum.single_support_duration, min: 0.20, max: 0.35} # [s] default 0.25
base_params: {}
scenarios:
  - name: in_place
    text: |
      robot: nao_v6
      controller: walk
      duration_s: 8
      seed: 1
      noise: default
      closed_loop: true
      params: {}
      commands:
        - {t: 0.0, mode: stand}
        - {t: 1.0, mode: speed, vx: 0.0, vy: 0.0, vtheta: 0.0}
  - name: forward_20
    text: |
      robot: nao_v6
      controller: walk
      duration_s: 8
      seed: 1
      noise: default
      closed_loop: true
      params: {}
      commands:
        - {t: 0.0, mode: stand}
        - {t: 1.0, mode: speed, vx: 0.20, vy: 0.0, vtheta: 0.0}
objective:
  com_error_y: 1.0     # per mm of mean |expected - measured| CoM y over the last 4 s
  fall_penalty: 100.0  # per fallen run, plus 100 x the share of the run lost
  speed_error: 0.0
pso: {particles: 8, iterations: 10, inertia: 0.6, personal: 0.8, global: 1.0, random: 0.02, seed: 1}
seeds: 3
