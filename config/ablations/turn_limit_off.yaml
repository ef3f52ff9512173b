# Ablation (issue 12): the HipYawPitch turn limit switched off: the speed request's turn rate
# is not clipped to what the motor turns within the swing (doc/balance.md "Why turning is not
# monotonic").
reaction:
  turn_rate_share: 0
