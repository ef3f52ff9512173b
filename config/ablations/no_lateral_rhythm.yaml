# Ablation (issue 12, doc/balance.md "The lateral rhythm"): the slow loop's lateral rhythm off (the
# phase duration stays pendulum.single_support_duration whatever the measured CoM y's tracking).
observer:
  rhythm_time_constant: 0.0
