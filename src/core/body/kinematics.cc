#include "core/body/kinematics.h"

#include "core/body/rotation.h"

namespace lipmwalk::body {
namespace {

constexpr std::array<Link, 2> kFeet = {Link::kLFoot, Link::kRFoot};
constexpr std::array<Joint, 2> kHands = {Joint::kLHand, Joint::kRHand};
constexpr std::array<Link, 2> kWrists = {Link::kLWrist, Link::kRWrist};

// X_TB(child) = X_TB(parent) * Trans(p_PJ) * Rot(axis, q)
void CalcChildPose(const JointModel& j, double q, const Eigen::Isometry3d& X_TP,
                   Eigen::Isometry3d* X_TB) {
  X_TB->translation() = X_TP.translation() + X_TP.linear() * j.p_PJ;
  double sign = 1.0;
  const int i = CoordinateAxis(j.axis, &sign);
  if (i >= 0) {
    // a coordinate axis (every joint but HipYawPitch): two columns turn
    Eigen::Matrix3d R_TB = X_TP.linear();
    RotateColumnsAbout(i, sign * q, &R_TB);
    X_TB->linear() = R_TB;
  } else {
    X_TB->linear() = X_TP.linear() * Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
  }
  X_TB->makeAffine();
}

// The twelve leg joints: the left leg's six and the right leg's five in one run of the enum, and
// the coupled kRHipYawPitch at its end.
bool IsLegJoint(Joint j) {
  return (Index(j) >= Index(Joint::kLHipYawPitch) && Index(j) <= Index(Joint::kRAnkleRoll)) ||
         j == Joint::kRHipYawPitch;
}

}  // namespace

const std::array<Joint, 6>& LegJoints(Side side) {
  return side == Side::kLeft ? kLeftLegJoints : kRightLegJoints;
}

void CalcLinkPoses(const BodyModel& model, const JointArray& q, LinkPoses* poses) {
  // root first, then every link after its parent
  for (Link l : model.link_order) {
    const LinkModel& link = model.links[Index(l)];
    if (link.is_root) {
      poses->X_TB[Index(l)].setIdentity();
      continue;
    }
    const int j = Index(link.moved_by);
    const JointModel& joint = model.joints[j];
    CalcChildPose(joint, q[j], poses->X_TB[Index(joint.parent)], &poses->X_TB[Index(l)]);
  }
}

void CalcUpperBodyLinkPoses(const BodyModel& model, const JointArray& q, LinkPoses* poses) {
  for (Link l : model.link_order) {
    const LinkModel& link = model.links[Index(l)];
    if (link.is_root) {
      poses->X_TB[Index(l)].setIdentity();
      continue;
    }
    if (IsLegJoint(link.moved_by)) continue;
    const int j = Index(link.moved_by);
    const JointModel& joint = model.joints[j];
    CalcChildPose(joint, q[j], poses->X_TB[Index(joint.parent)], &poses->X_TB[Index(l)]);
  }
}

void CalcLegLinkPoses(const BodyModel& model, const JointArray& q, Side side, LinkPoses* poses) {
  // the leg joints are one chain from the torso, hip to ankle
  for (Joint jn : LegJoints(side)) {
    const JointModel& joint = model.joints[Index(jn)];
    CalcChildPose(joint, q[Index(jn)], poses->X_TB[Index(joint.parent)],
                  &poses->X_TB[Index(joint.child)]);
  }
}

Eigen::Isometry3d CalcAnklePose(const LinkPoses& poses, Side side) {
  return poses.X_TB[Index(kFeet[Index(side)])];
}

Eigen::Isometry3d CalcSolePose(const BodyModel& model, const LinkPoses& poses, Side side) {
  Eigen::Isometry3d X_TS = CalcAnklePose(poses, side);
  X_TS.translation() -= X_TS.linear().col(2) * model.leg.foot_height;
  return X_TS;
}

Eigen::Vector3d CalcHandPosition(const BodyModel& model, const LinkPoses& poses, Side side) {
  const int s = Index(side);
  return poses.X_TB[Index(kWrists[s])] * model.joints[Index(kHands[s])].p_PJ;
}

Eigen::Vector3d CalcLinkCenterOfMass(const BodyModel& model, const LinkPoses& poses, Link link) {
  return poses.X_TB[Index(link)] * model.links[Index(link)].p_BCm;
}

Eigen::Vector3d CalcCenterOfMass(const BodyModel& model, const LinkPoses& poses) {
  // mass-weighted sum of the link CoMs
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumLinks; ++i) {
    moment += model.links[i].mass * (poses.X_TB[i] * model.links[i].p_BCm);
  }
  return moment / model.total_mass;
}

Eigen::Vector3d CalcCenterOfMass(const BodyModel& model, const JointArray& q) {
  LinkPoses poses;
  CalcLinkPoses(model, q, &poses);
  return CalcCenterOfMass(model, poses);
}

Eigen::Vector3d CalcLegCenterOfMass(const BodyModel& model, const LinkPoses& poses, Side side) {
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (Joint jn : LegJoints(side)) {
    const Link l = model.joints[Index(jn)].child;
    moment += model.links[Index(l)].mass * CalcLinkCenterOfMass(model, poses, l);
  }
  return moment / LegMass(model, side);
}

}  // namespace lipmwalk::body
