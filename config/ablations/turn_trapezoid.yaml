# Experiment (issue 12, doc/balance.md "The trapezoidal turn (turn13)"): the swing foot's turn as
# a trapezoid with sine ramps of 0.2 of the turn window where the raised cosine does not fit the
# HipYawPitch's speed (swing.turn_ramp_share; the turn limit's ceiling rises with it, 99 -> 133
# deg/s). Off by default (0.5, the raised cosine): over the quick balance protocol the turning
# maximum 86.8 -> 88.9 deg/s (median of 5 robots) but the ramp monotonic on 3 of 5 robots instead
# of 4 (worn and weak_knees drop 36 % and 28 %); every other row unchanged.
swing:
  turn_ramp_share: 0.2
