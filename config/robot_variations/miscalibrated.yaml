# A robot whose joint calibration is off (e.g. after a repair without recalibration) and whose IMU
# sits slightly tilted. Fields: src/sim/robot_variation.h; the numbers: doc/robot_variation.md.
#
# joint_offset_rad: 1 deg (0.01745 rad) on three leg joints, *estimated*: typical offsets of worn
#   or repaired robots are not published (teams keep per-robot offset files, B-Human's
#   jointCalibration.cfg, and calibrate them, Kastner et al. 2014); 1 deg is two standard deviations
#   of the random draw's 0.5 deg and 11 encoder steps (12-bit, 0.088 deg). The issue's test robot
#   (1.5 deg on one hip roll and one ankle pitch) falls; this one is milder.
# imu_angle_bias_rad: roll 0.5 deg, pitch -0.3 deg, *estimated* (range 0-1 deg): the mounting
#   tolerance of the inertial board in the torso; not published.
joint_offset_rad: {LHipRoll: 0.01745, RAnklePitch: -0.01745, LKneePitch: 0.01745}
imu_angle_bias_rad: [0.00873, -0.00524]
