# fwd13's sole tilt with the FSR veto (issue 12, doc/balance.md "The sole tilt (fwd13)"), on top of
# the defaults since tilt14: each leg's ankle roll target takes that leg's support-sole roll,
# measured in mid single support only, whole (the torso angle's bias included), with the FSR veto
# (observer.sole_tilt_edge_share 0.03). Quick balance protocol (fwd13): encoder offsets on two leg
# joints 2 -> 0 of 18 cases with a fall, the backward maximum 0.264 -> 0.203 m/s (tilt14: the IMU
# angle bias in the correction).
# Use: lipmwalk-eval --params FILE
observer:
  sole_tilt_time_constant: 1.0
  sole_tilt_edge_share: 0.03
  sole_tilt_common_deadband: 0.0
  sole_tilt_standing: false
  sole_tilt_flat_share: 0.0
