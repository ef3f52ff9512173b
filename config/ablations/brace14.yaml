# Overlay (issue 12, doc/balance.md "The brace earlier and forward (brace14)"): the forward brace
# (the swing foot down while the measured CoM is 10 mm ahead on the spot) and the brace's start
# from the gyro's torso pitch rate (1.0 rad/s towards the brace's side), the hold 0.5 s instead of
# 1 s (the 1 s hold let random:1's lateral rocking grow after a small forward push). Off by
# default (the soak with pushes, doc/balance.md).
capture:
  hold_forward_threshold: 0.01
  hold_rate_threshold: 1.0
  hold_time: 0.5
