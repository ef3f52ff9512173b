# Issue 12: the push damping switched on (off by default: with it the worn robot falls walking
# backward-left, doc/balance.md "The push damping"): while the push gate holds, the support
# ankle pitch gets 0.1 times the torso pitch rate.
reaction:
  damping_pitch_gain: 0.1
