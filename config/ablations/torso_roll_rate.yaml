# Overlay (issue 12; both off by default): the torso roll's speed limit at 1.0 rad/s with the fade
# at wide soles' spreads (0.04 m from 0.05 m beyond the stance width). Quick balance protocol:
# sideways maximum 0.114 -> 0.150 m/s, forward 0.357 -> 0.366, backward 0.264 -> 0.280; off by
# default because two open-loop requests at the planner's limits of tests/sim/walk_scenarios_test
# fail with it (doc/balance.md "The torso roll's speed").
# Use: lipmwalk-eval --params config/ablations/torso_roll_rate.yaml
body_motion:
  max_torso_roll_rate: 1.0
  torso_roll_fade_spread: 0.04
  torso_roll_fade_start: 0.05
