# A worn robot after a season of games: more gear play, stiffer gears, weaker motors. Fields:
# src/sim/robot_variation.h; the numbers: doc/robot_variation.md.
#
# backlash: 1.4 deg (0.02443 rad) on the leg joints, the "bad robot" end of B-Human's joint-play
#   quality scale (0.5 deg good .. 1.4 deg bad; BHumanCodeRelease JointPlayProvider). B-Human
#   reports that the play grows as robots age. Arms and head: 1.0 deg, *estimated* (between the
#   two ends; the arms carry little load and wear less).
# joint_friction_scale: 1.5 on the legs, *estimated* (range 1.2-2.0): worn gear teeth and dried
#   grease raise the friction; no measurement of the Nao's gear friction is published.
# servo_strength_scale: 0.9 on the legs, *estimated* (range 0.85-0.95): worn brushes and motors
#   that ran hot lose torque; the datasheet's stall torque tolerance alone is +-8 %.
backlash_rad: {all: 0.01745, legs: 0.02443}
joint_friction_scale: {legs: 1.5}
servo_strength_scale: {legs: 0.9}
