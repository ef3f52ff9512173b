# Ablation (issue 12, doc/balance.md "The forward brace over the population"): the forward brace
# off and the brace's hold back at 1 s, i.e. main 6fa5482's brace (the backward one alone).
# Population evaluation: the closed loop's forward push held on the spot 2.375 -> 2.00 N s
# (median of 9 robots), every other median the same.
# Use: lipmwalk-eval --params FILE
capture:
  hold_forward_threshold: 0.0
  hold_time: 1.0
