# Experiment (issue 12, doc/balance.md "The backward brace (push13)"): the backward brace on the
# spot switched on: a backward deviation of the measured CoM beyond 15 mm brings the swing foot
# down (both ankles take the push) and holds the paper's correction for 1 s after it is back.
# Off by default: the soak with pushes fell 8.62 times per hour with it, 2.99 without
# (doc/balance.md "The backward brace over the population and in the soak").
capture:
  hold_threshold: 0.015
