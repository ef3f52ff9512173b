# A robot with two weak knee motors: what a team sees when the knees are hot or worn. Fields:
# src/sim/robot_variation.h; the numbers: doc/robot_variation.md.
#
# servo_strength_scale: 0.7 on both knees. The motor boards reduce the stiffness (the current
#   limit) "by more than 30 %" when a joint reaches temperature status 2, "very hot" (Aldebaran's
#   actuator and sensor list); a knee with 70 % of its torque is such a knee (here without the
#   heat). B-Human's damage configuration has a per-robot `weakLeg` flag for such robots; its
#   strength is not published, so the 0.7 is *estimated* (range 0.6-0.85).
# backlash: 1.0 deg on the knees, *estimated* (the middle of B-Human's 0.5-1.4 deg scale).
servo_strength_scale: {LKneePitch: 0.7, RKneePitch: 0.7}
backlash_rad: {LKneePitch: 0.01745, RKneePitch: 0.01745}
