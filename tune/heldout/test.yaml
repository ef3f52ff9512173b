# The held-out test of tune/heldout/train.yaml (doc/cluster.md, "A lateral tuning study through
# Slurm"): one parameter set (particle 0: the defaults, or base_params where a set is put there)
# rated on noise seeds 4..8 of both scenarios, which the training never used.
# Run:  lipmwalk-tune tune/heldout/test.yaml --out out/heldout_defaults
#       (the best set: its values into base_params, see doc/cluster.md)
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
      seed: 4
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
      seed: 4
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
pso: {particles: 1, iterations: 1, inertia: 0.6, personal: 0.8, global: 1.0, random: 0.02, seed: 1}
seeds: 5
