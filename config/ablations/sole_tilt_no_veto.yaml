# fwd13's sole tilt without the FSR veto (issue 12, doc/balance.md "The sole tilt (fwd13)"), on top
# of the defaults since tilt14: the variant that makes random:2 and random:3 walk 0.30 m/s (single
# runs), but leaves two calibration pairs falling in the quick balance protocol.
# Use: lipmwalk-eval --params FILE
observer:
  sole_tilt_time_constant: 1.0
  sole_tilt_edge_share: 0.0
  sole_tilt_common_deadband: 0.0
  sole_tilt_standing: false
  sole_tilt_flat_share: 0.0
