# Experiment (issue 12, doc/balance.md "The capture step that is not a pendulum re-plan"): the
# capture step backward on the spot switched on, with the settings measured there (also the
# defaults of the other capture.* keys); off by default (+0.1 N s backward on the nominal robot,
# backward on the spot ratio 0.92 -> 1.08 and forward 1.07 -> 1.00 over the quick protocol's 5
# robots).
capture:
  step: true
  step_gain: 0.4
  rate_weight: 0.0
  extra_lift: 0.02
  move_share: 0.5
