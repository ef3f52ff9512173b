// Forward kinematics and centre of mass of the Nao (paper section 3.1: the observer measures the
// CoM through forward kinematics over the measured joint angles).
//
// All functions here are per-cycle: no heap allocation, no exceptions, no I/O. Frames per
// doc/frames.md: T torso, B any link frame (at the joint that moves the link), A ankle (the foot
// link frame, at the AnkleRoll joint), L/R sole (foot_height below A, axes of the foot link),
// C the whole-body CoM, Cm the CoM of one link.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/body/body_model.h"
#include "lipmwalk/joints.h"

namespace lipmwalk::body {

/// Pose of every link frame in the torso frame T, indexed by Link. X_TB[kTorso] is the identity.
struct LinkPoses {
  std::array<Eigen::Isometry3d, kNumLinks> X_TB;
};

enum class Side : int { kLeft = 0, kRight = 1 };

/// Index of a side into [left, right] arrays.
constexpr int Index(Side s) { return static_cast<int>(s); }

/// The six leg joints of one side, hip to ankle (kLeftLegJoints / kRightLegJoints).
const std::array<Joint, 6>& LegJoints(Side side);

/// Forward kinematics of the whole tree:
/// X_TB(child) = X_TB(parent) * Trans(p_PJ) * Rot(axis, q_j), root X_TB(torso) = I.
/// @param q joint angles [rad], indexed by Joint (RHipYawPitch is used as given: on the robot it
///          equals LHipYawPitch)
/// @param poses out: every link pose in T [m]
void CalcLinkPoses(const BodyModel& model, const JointArray& q, LinkPoses* poses);

/// Forward kinematics of every link that no leg joint moves (torso, head, arms); the leg entries
/// of *poses are left as they are. For callers that set the legs themselves (CalcLegLinkPoses
/// after an IK, as the CoM placement does): the same values as CalcLinkPoses for those links.
void CalcUpperBodyLinkPoses(const BodyModel& model, const JointArray& q, LinkPoses* poses);

/// Recomputes only the six links of one leg (Pelvis..Foot) from q; the other entries of *poses
/// are left as they are. X_TB[kTorso] must be the identity (CalcLinkPoses sets it).
void CalcLegLinkPoses(const BodyModel& model, const JointArray& q, Side side, LinkPoses* poses);

/// Ankle pose X_TA: the foot link frame, at the AnkleRoll joint [m].
Eigen::Isometry3d CalcAnklePose(const LinkPoses& poses, Side side);

/// Sole pose X_TL (side kLeft) or X_TR (kRight): X_TA * Trans(0, 0, -foot_height) [m].
Eigen::Isometry3d CalcSolePose(const BodyModel& model, const LinkPoses& poses, Side side);

/// Hand effector point p_TH: the LHand/RHand joint offset in the wrist frame, (57.75, 0, -12.31) mm
/// on the Nao, mapped to T [m].
Eigen::Vector3d CalcHandPosition(const BodyModel& model, const LinkPoses& poses, Side side);

/// CoM of one link, p_TCm = X_TB * p_BCm (e.g. the torso's own CoM) [m].
Eigen::Vector3d CalcLinkCenterOfMass(const BodyModel& model, const LinkPoses& poses, Link link);

/// Whole-body CoM: p_TC = (sum_i m_i X_TB_i p_BCm_i) / (sum_i m_i) [m].
Eigen::Vector3d CalcCenterOfMass(const BodyModel& model, const LinkPoses& poses);

/// Whole-body CoM from joint angles (runs CalcLinkPoses) [m].
Eigen::Vector3d CalcCenterOfMass(const BodyModel& model, const JointArray& q);

/// CoM of one leg's six links (Pelvis, Hip, Thigh, Tibia, Ankle, Foot), in T [m]. Its mass is
/// LegMass(model, side).
Eigen::Vector3d CalcLegCenterOfMass(const BodyModel& model, const LinkPoses& poses, Side side);

/// Mass of one leg's six links [kg].
inline double LegMass(const BodyModel& model, Side side) { return model.leg_mass[Index(side)]; }

}  // namespace lipmwalk::body
