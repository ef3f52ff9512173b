# Ablation (issue 12): the push gate switched off alone (both axes): the slow loop's integrators
# and the innovation bias take a push as the robot's own offset (doc/balance.md).
reaction:
  gate_threshold: 0.0
