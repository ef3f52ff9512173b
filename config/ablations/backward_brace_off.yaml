# Ablation (issue 12, doc/balance.md "The backward brace (push13)" and "The backward brace over the
# population and in the soak"): the backward brace on the spot switched off. On by default at
# 15 mm: a backward deviation of the measured CoM beyond it, on the spot by a speed request,
# brings the swing foot down (both ankles take the push) for hold_time (0.5 s) after it is back.
# The forward brace (hold_forward_threshold) stays on: forward_brace_off.yaml switches it off.
capture:
  hold_threshold: 0.0
