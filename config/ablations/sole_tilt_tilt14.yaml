# The slow loop's sole tilt on, tilt14's variant (issue 12, doc/balance.md "The sole tilt without
# the torso angle's bias (tilt14)"; off by default): each leg's support-sole roll, learnt standing
# and in mid single support from a flat sole, the legs' common part within
# observer.sole_tilt_common_deadband (the torso angle's bias) left out of the correction (the
# defaults of the other sole_tilt keys). Quick balance protocol: encoder offsets on two leg joints
# 2 -> 0 of 18 cases with a fall, backward maximum 0.264 -> 0.311 m/s, but the forward maximum
# 0.357 -> 0.348 m/s and the turning maximum 86.8 -> 81.3 deg/s (why it is off).
# Use: lipmwalk-eval --params FILE
observer:
  sole_tilt_time_constant: 0.5
