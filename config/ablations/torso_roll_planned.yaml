# Overlay (issue 12; off by default): the torso roll planned once per phase, A sin(pi u) with the
# paper's roll A of the phase's middle (body_motion.torso_roll_planned, ramp share 0.5; posture.h
# PlannedTorsoRoll). Quick balance protocol (nominal + four profiles, seed 1, 4 ms) against main
# 6fa5482: sideways maximum 0.114 -> 0.152 m/s, backward 0.264 -> 0.326, turning 86.8 -> 90.9
# deg/s, CoM y-error 1.98 / 2.80 -> 1.76 / 2.42 mm, two-joint calibration falls 2 -> 1 of 18;
# worse: turning monotonic 4 -> 3 of 5 robots, forward maximum 0.357 -> 0.343 m/s; on by default
# walk_scenarios_test's WalkToTarget ends 0.13 m from its target (bound 0.10). doc/balance.md
# "(roll14)".
# Use: lipmwalk-eval --params config/ablations/torso_roll_planned.yaml
body_motion:
  torso_roll_planned: true
  torso_roll_ramp_share: 0.5
