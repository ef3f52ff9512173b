# The slow loop's sole tilt on (issue 12, doc/balance.md "The sole tilt (fwd13)"; off by default):
# each leg's ankle roll target takes that leg's support-sole roll, measured in mid single support
# from the joint angles and the torso's tilt, with the FSR veto (observer.sole_tilt_edge_share
# 0.03, the default). Quick balance protocol: encoder offsets on two leg joints 2 -> 0 of 18 cases
# with a fall; costs: doc/balance.md.
# Use: lipmwalk-eval --params FILE
observer:
  sole_tilt_time_constant: 1.0
