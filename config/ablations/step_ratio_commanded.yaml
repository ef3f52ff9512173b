# Ablation (issue 12, doc/balance.md "Tracking 0.30 m/s"): the slow loop's step ratio over the
# commanded step (the servos' lag alone), as before observer.step_ratio_planned.
observer:
  step_ratio_planned: false
