# Overlay (issue 12, doc/balance.md "The brace earlier and forward (brace14)"): brace14's full
# variant, the forward brace (on by default: the swing foot down while the measured CoM is 10 mm
# ahead on the spot, hold 0.5 s) and the brace's start from the gyro's torso pitch rate (1.0 rad/s
# towards the brace's side; off by default: in the soak with pushes a late landing's pitch rate
# started it, 10 falls against 9, doc/balance.md).
capture:
  hold_forward_threshold: 0.01
  hold_rate_threshold: 1.0
  hold_time: 0.5
