# Overlay: speed limits the whole simulated robot population walks (the soak, doc/soak.md).
# The defaults (forward 0.30, backward 0.22 m/s, the ellipsoid) are what the nominal simulated
# robot holds; over the population of doc/population.md the random-command soak fell 54 times per
# simulated hour with them, 25 with backward 0.12, 12 with forward 0.22 and backward 0.08, and 7.6
# with these (23 falls in 3.0 simulated h, 9 robots, seeds 1-2), all with the paper's observer.
# With the observer's bias estimate on (the defaults from c537e4c on, doc/soak.md): 16.5 per hour
# with the default limits (seed 1), 3.7 with these (11 falls in 3.0 simulated h, seeds 1-2).
# With the phase-duration floor (min_phase_duration_ratio 0.95, doc/soak.md, third round): 1.66 per
# hour (5 falls in 3.0 simulated h, seeds 1-2); random:3 and random:4 walk the speed they are asked.
# The turn rate 1.0 rad/s: with pushes of 0.5-1.5 N s while walking 10.6 -> 6.6 falls per hour (9
# robots, seed 1; one push during a 1.33 rad/s turn had felled 4 robots at once), without pushes
# no change measured (2 falls in 1.5 simulated h, seed 1, with and without). All of it (this file):
# 4 falls in 3.0 simulated h (1.33 per hour, seeds 1-2), all weak_knees'; the other 8 robots none.
# The heat relief (soak11, doc/soak.md "Fourth round"): weak_knees' falls on main 318aef7 were its
# knee motors overheating (the board derates the current limit from 76 C; the knees reached
# 80-82 C after 300 s of a game and collapsed); the stance rises by up to 15 mm as the hotter knee
# goes from 50 to 70 C (less bent knees need less torque and heat less). Measured (9 robots, seeds
# 1-2, 3.0 simulated h): 2 falls (random:1 at 15 s, random:4), weak_knees none, its knees at most
# 75.9 C; 10 mm from 60 to 74 C: 2 falls too, but weak_knees' knees still reached 82 C. Seeds 1-4
# (6.0 simulated h): 9 falls, weak_knees 1 in 4 games (main 318aef7: 4 in 4, all with 82 C knees).
# The walk governor and the step-list clip (soak11, doc/soak.md "Fifth round"): main 9480e30 with
# this file fell 13 times in 6.0 simulated h (9 robots, seeds 1-4; 5 of them at one moment of seed
# 4: step lists with turning steps of 0.5-0.7 rad); with the governor (the requested speed scaled
# down to 0.25 while the torso tilts 0.10-0.20 rad) 3 falls; with the governor and the step lists
# clipped into the speed region too 1 fall (random:4, seed 1); with pushes of 0.5-1.5 N s while
# walking 3.98 falls per simulated hour (6 in 1.5 h, seed 1; main 12.6).
# Sixth round (soak11b, doc/soak.md): with the correction's accelerating pivot cap narrowed only
# while the CoM moves along the walk (an engine fix, not a key of this file) this file's soak fell
# 0 times in 6.0 simulated h over seeds 1-4 (ef11d20: 1, random:4 seed 1) and 0 times in 3.0 h on
# the held-out seeds 5-6; with pushes of 0.5-1.5 N s while walking 5 falls in 1.5 h, seed 1
# (ef11d20: 11), and 13 in 3.0 h on the held-out seeds 2-3 (4.3 per hour; seeds 1-3: 3.98).
# planner.governor_push_scale 0.5 (the governor on a push) was measured and is not set here: 8
# falls with pushes on seed 1.
# Use: lipmwalk-soak --params config/population_limits.yaml, lipmwalk-sim/eval via params.
planner:
  max_speed_forward: 0.22
  max_speed_backward: 0.08
  max_turn_rate: 1.0
  speed_region_exponent: 1.5
  min_phase_duration_ratio: 0.95
  governor_min_scale: 0.25
  step_list_speed_limit: true
observer:
  heat_relief_height: 0.015
  heat_relief_start_c: 50.0
  heat_relief_full_c: 70.0
