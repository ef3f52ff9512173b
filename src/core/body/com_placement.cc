#include "core/body/com_placement.h"

#include "core/body/kinematics.h"

namespace lipmwalk::body {
namespace {

// One evaluation: leg IK at the torso position p_FT, then the CoM in F.
struct Evaluation {
  LegIkResult ik;
  Eigen::Vector3d p_FC;  // [m]
};

Evaluation Evaluate(const BodyModel& model, const Eigen::Isometry3d& X_FL,
                    const Eigen::Isometry3d& X_FR, const Eigen::Matrix3d& R_FT,
                    const Eigen::Vector3d& p_FT, double left_weight, JointArray* q,
                    LinkPoses* poses) {
  Eigen::Isometry3d X_FT = Eigen::Isometry3d::Identity();
  X_FT.linear() = R_FT;
  X_FT.translation() = p_FT;
  const Eigen::Isometry3d X_TF = X_FT.inverse(Eigen::Isometry);
  Evaluation e;
  e.ik = SolveLegIk(model, X_TF * X_FL, X_TF * X_FR, left_weight, q);
  // only the legs moved: recompute their links, keep arms and head
  CalcLegLinkPoses(model, *q, Side::kLeft, poses);
  CalcLegLinkPoses(model, *q, Side::kRight, poses);
  e.p_FC = X_FT * CalcCenterOfMass(model, *poses);
  return e;
}

void CopyLegs(const JointArray& from, JointArray* to) {
  for (Side side : {Side::kLeft, Side::kRight}) {
    for (Joint j : LegJoints(side)) (*to)[Index(j)] = from[Index(j)];
  }
}

}  // namespace

Eigen::Vector3d ColdStartTorsoPosition(const BodyModel& model, const Eigen::Vector3d& p_FC_target,
                                       const Eigen::Matrix3d& R_FT) {
  return p_FC_target - R_FT * model.p_TC_zero_pose;
}

ComPlacementResult PlaceCom(const BodyModel& model, const Eigen::Isometry3d& X_FL,
                            const Eigen::Isometry3d& X_FR, const Eigen::Vector3d& p_FC_target,
                            const Eigen::Matrix3d& R_FT, double left_weight, Eigen::Vector3d* p_FT,
                            JointArray* q) {
  ComPlacementResult result;
  // reject what has no meaning; nothing is written
  if (!p_FT->allFinite() || !p_FC_target.allFinite() || !R_FT.allFinite()) {
    result.ik_status = IkStatus::kInvalidInput;
    return result;
  }
  // gain: the upper body moves with the torso, the feet stay, the legs move about half as much
  const double m = model.total_mass;
  const double gain = m / (m - 0.5 * (model.leg_mass[0] + model.leg_mass[1]));

  // arms and head do not change during the iteration: their poses once (every evaluation sets
  // both legs before it uses them)
  LinkPoses poses;
  CalcUpperBodyLinkPoses(model, *q, &poses);

  // the last evaluation with reachable legs, to fall back to
  bool have_reachable = false;
  Eigen::Vector3d p_FT_reachable = *p_FT;
  JointArray q_reachable = *q;
  Evaluation e_reachable;

  Eigen::Vector3d p = *p_FT;
  Evaluation e;
  for (int it = 1; it <= kComPlacementMaxIterations; ++it) {
    e = Evaluate(model, X_FL, X_FR, R_FT, p, left_weight, q, &poses);
    result.iterations = it;
    if (e.ik.status == IkStatus::kInvalidInput) break;
    const bool reachable = e.ik.status != IkStatus::kUnreachable;
    if (reachable) {
      have_reachable = true;
      p_FT_reachable = p;
      CopyLegs(*q, &q_reachable);
      e_reachable = e;
    }
    const Eigen::Vector3d error = p_FC_target - e.p_FC;
    if (reachable && error.norm() < kComPlacementTolerance) break;
    if (it == kComPlacementMaxIterations) break;
    if (!reachable && have_reachable) {
      // halve the step towards the last reachable torso position
      p = p_FT_reachable + 0.5 * (p - p_FT_reachable);
    } else {
      // fixed point step
      p += gain * error;
    }
  }

  // return a consistent pair (torso position, leg joints): the last reachable one if the last
  // evaluation was not
  if (e.ik.status == IkStatus::kUnreachable && have_reachable) {
    p = p_FT_reachable;
    CopyLegs(q_reachable, q);
    e = e_reachable;
  }
  *p_FT = p;
  result.ik_status = e.ik.status;
  result.residual = (p_FC_target - e.p_FC).norm();
  result.converged = e.ik.status != IkStatus::kUnreachable &&
                     e.ik.status != IkStatus::kInvalidInput &&
                     result.residual < kComPlacementTolerance;
  return result;
}

}  // namespace lipmwalk::body
