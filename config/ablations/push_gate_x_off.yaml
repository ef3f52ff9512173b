# Ablation (issue 12): the push gate forward/backward switched off alone: the x deviation gets
# the sideways 40 mm threshold again (the gate before push12's second round, doc/balance.md).
reaction:
  gate_threshold_x: 0.04
