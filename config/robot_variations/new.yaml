# A new robot, fresh out of the box and calibrated: the nominal simulated Nao plus the gear play
# of a good robot. Fields: src/sim/robot_variation.h; the numbers: doc/robot_variation.md.
#
# backlash: 0.5 deg (0.00873 rad) on every joint, the "good robot" end of B-Human's joint-play
#   quality scale (0.5 deg good .. 1.4 deg bad; BHumanCodeRelease JointPlayProvider), measured on
#   real robots while walking. That the arms and the head have the same play as the legs is
#   *estimated* (the scale is for the legs).
# Everything else nominal: servo strength, friction and armature as modelled (the motors' datasheet
# values hold for a new motor), no calibration offsets (a new robot is calibrated before use), no
# IMU tilt.
backlash_rad: {all: 0.00873}
