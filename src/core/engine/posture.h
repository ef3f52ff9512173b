// Control and act: from the commanded CoM, the feet and the torso orientation to joint targets
// (doc/engine.md "One cycle", steps 5-6; paper section 2: the feet are placed by inverse kinematics
// and the body so that the CoM lands where the pendulum wants it).
#pragma once

#include <Eigen/Core>
#include <limits>

#include "core/body/body_model.h"
#include "core/body/com_placement.h"
#include "core/engine/swing_trajectory.h"
#include "lipmwalk/joints.h"
#include "lipmwalk/params.h"
#include "lipmwalk/types.h"

namespace lipmwalk::engine {

/// The whole-body posture one cycle asks for, in the commanded phase's walking frame F.
struct PostureTarget {
  SolePose left;                        ///< left sole in F
  SolePose right;                       ///< right sole in F
  Eigen::Vector3d p_FC{0.0, 0.0, 0.0};  ///< CoM target, from F's origin [m]
  double torso_roll = 0.0;              ///< [rad]
  /// The walk's planned torso roll (PlannedTorsoRoll; BodyMotionParams::torso_roll_planned) [rad];
  /// NaN = none: the roll is then tied to the CoM offset (CalcTorsoRoll).
  double planned_torso_roll = std::numeric_limits<double>::quiet_NaN();
  double torso_pitch = 0.0;  ///< [rad]
  double torso_yaw = 0.0;    ///< [rad] in F
  double arm_swing = 0.0;    ///< left shoulder pitch offset (the right arm gets the opposite) [rad]
  /// Weight of the left leg in the shared HipYawPitch (body::SolveLegIk); the engine never
  /// changes it: the mean, whichever leg supports.
  double left_weight = 0.5;
  /// When set, the head and arm joints (kUpperBodyJoints) of `upper_body` replace the stance's
  /// (SetArmsAndHead) before the CoM placement, so their mass is placed with them [rad].
  bool has_upper_body = false;
  JointArray upper_body{};
};

/// The joints that are not legs: head, arms, hands.
inline constexpr std::array<Joint, 14> kUpperBodyJoints = {
    Joint::kHeadYaw,        Joint::kHeadPitch,     Joint::kLShoulderPitch, Joint::kLShoulderRoll,
    Joint::kLElbowYaw,      Joint::kLElbowRoll,    Joint::kLWristYaw,      Joint::kLHand,
    Joint::kRShoulderPitch, Joint::kRShoulderRoll, Joint::kRElbowYaw,      Joint::kRElbowRoll,
    Joint::kRWristYaw,      Joint::kRHand};

/// Sole pose as a rigid transform: translation (x, y, z), rotation Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d ToIsometry(const SolePose& pose);

/// Torso orientation R_FT = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d TorsoRotation(double roll, double pitch, double yaw);

/// The torso roll tied to the lateral CoM shift (paper section 4): −gain times the CoM's lateral
/// offset from the middle between the soles [rad], clipped to ±params.max_torso_roll. Beyond the
/// paper: with params.torso_roll_fade_spread > 0 the roll is scaled by
/// clamp(1 − (|left.y − right.y| − stance_width − torso_roll_fade_start) / torso_roll_fade_spread,
/// 0, 1), the soles'
/// lateral distance in F against the stance's stance_width = 2 stance.foot_y [m].
double CalcTorsoRoll(const BodyMotionParams& params, const PostureTarget& target,
                     double stance_width);

/// The planned torso roll of a walking phase (BodyMotionParams::torso_roll_planned) at its
/// progress u (0 at the phase's begin, 1 at its support change; clamped to [0, 1]) [rad]:
/// amplitude·sin(½π e), e = min(1, min(u, 1 − u) / ramp_share): a quarter sine up from 0 over
/// the phase's first ramp_share, the amplitude on the flat top, a quarter sine down to 0 over its
/// last ramp_share; ramp_share (clamped to [0.001, 0.5]) 0.5 is sin(π u). amplitude [rad] is the
/// roll planned for the phase's middle (CalcTorsoRoll of its mid-phase posture). 0 at both ends of
/// every phase, so continuous across the support change, and with the next phase's amplitude of
/// the other sign (the other support foot) and the same span its rate is continuous there too;
/// the fastest rate π |amplitude| / (2 ramp_share span), at the support change, span the phase's
/// t_e − t_b [s].
double PlannedTorsoRoll(double amplitude, double u, double ramp_share);

/// The torso roll `roll` [rad] moved at most max_rate·dt from last cycle's commanded `last_roll`
/// [rad] (max_rate [rad/s], dt [s]); max_rate <= 0 (off) returns `roll`. Beyond the paper
/// (BodyMotionParams::max_torso_roll_rate).
double LimitTorsoRollRate(double roll, double last_roll, double max_rate, double dt);

/// The arm and head joints of the stance with the given arm swing (left arm forward for > 0).
void SetArmsAndHead(const StanceParams& stance, double arm_swing, JointArray* q);

/// Joint targets for a posture: arms and head from the stance (or target.upper_body), legs from the
/// CoM placement (leg IK
/// with the shared HipYawPitch), clamped to the joint limits. p_FT is the torso position guess in
/// F (in: last cycle's, out: this cycle's). Per cycle: no allocation.
body::ComPlacementResult SolvePosture(const body::BodyModel& model, const StanceParams& stance,
                                      const PostureTarget& target, Eigen::Vector3d* p_FT,
                                      JointArray* q);

/// Joint stiffness per group, LoLA order.
LolaJointArray MakeStiffness(const StiffnessParams& params);

}  // namespace lipmwalk::engine
