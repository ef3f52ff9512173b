#include "core/engine/gait_geometry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace lipmwalk::engine {
namespace {

Eigen::Vector2d Rotate(double angle, const Eigen::Vector2d& v) {
  return Eigen::Rotation2Dd(angle) * v;
}

}  // namespace

Eigen::Vector2d SupportSolePoint(const Params& params, SupportLeg support) {
  return {-params.pendulum.pivot_x, SideSign(support) * params.stance.foot_y};
}

Pose2 SupportSolePose(const Params& params, SupportLeg support) {
  const Eigen::Vector2d c = SupportSolePoint(params, support);
  return {c.x(), c.y(), 0.0};
}

Pose2 CalcMeasuredStep(const Params& params, SupportLeg old_support, const Pose2& X_LR) {
  const SupportLeg new_support = OtherLeg(old_support);
  const Pose2 X_old_new = old_support == SupportLeg::kLeft ? X_LR : Inverse(X_LR);
  return Compose(Compose(SupportSolePose(params, old_support), X_old_new),
                 Inverse(SupportSolePose(params, new_support)));
}

Pose2 CalcOdometryStep(const Params& params, SupportLeg old_support, const Pose2& commanded,
                       const Pose2& X_LR) {
  constexpr double kMaxDeviation = 0.03;    // [m]
  constexpr double kMaxYawDeviation = 0.2;  // [rad]
  const Pose2 measured = CalcMeasuredStep(params, old_support, X_LR);
  const bool plausible = std::abs(measured.x - commanded.x) <= kMaxDeviation &&
                         std::abs(measured.y - commanded.y) <= kMaxDeviation &&
                         std::abs(WrapAngle(measured.theta - commanded.theta)) <= kMaxYawDeviation;
  return plausible ? Pose2{measured.x, measured.y, commanded.theta} : commanded;
}

double FrameRotation(double step_theta, double u) {
  return step_theta * (1.0 - std::clamp(u, 0.0, 1.0));
}

Pose2 EndToPhaseFrame(const Pose2& X_QendA, double alpha) {
  const Eigen::Vector2d p = Rotate(alpha, Eigen::Vector2d(X_QendA.x, X_QendA.y));
  return {p.x(), p.y(), WrapAngle(X_QendA.theta + alpha)};
}

Pose2 PhaseFrameInEndFrame(double alpha) { return {0.0, 0.0, -alpha}; }

SolePose CalcSwingSoleInEndFrame(const Params& params, const PhaseFeet& feet, double u) {
  u = std::clamp(u, 0.0, 1.0);
  const SupportLeg swing_leg = OtherLeg(feet.support);
  // from where it supported the previous phase to where it lands
  const Pose2 nominal = Compose(Inverse(feet.step), SupportSolePose(params, swing_leg));
  const Pose2 lift_off{nominal.x + feet.lift_off_shift.x, nominal.y + feet.lift_off_shift.y,
                       nominal.theta + feet.lift_off_shift.theta};
  SolePose s;
  if (!feet.swing) {
    s.x = lift_off.x;
    s.y = lift_off.y;
    s.yaw = lift_off.theta;
    return s;
  }
  const Pose2 landing = Compose(feet.next_step, SupportSolePose(params, swing_leg));
  s = CalcSwingPose(u, lift_off, landing, feet.step_height, params.swing.lift_outward,
                    SideSign(swing_leg), feet.sole_pitch, params.swing.move_delay, feet.turn);
  if (feet.correction.active) {
    double d[3];
    EvalSwingCorrection(feet.correction, u, d);
    s.x += d[0];
    s.y += d[1];
    s.z += d[2];
  }
  return s;
}

FeetPoses CalcFeetPoses(const Params& params, const PhaseFeet& feet, double u) {
  u = std::clamp(u, 0.0, 1.0);
  const Eigen::Vector2d c = SupportSolePoint(params, feet.support);
  const double alpha = FrameRotation(feet.step.theta, u);

  SolePose support;
  const Pose2 support_u = EndToPhaseFrame({c.x(), c.y(), 0.0}, alpha);
  support.x = support_u.x;
  support.y = support_u.y;
  support.yaw = support_u.theta;

  const SolePose s = CalcSwingSoleInEndFrame(params, feet, u);
  const Pose2 mapped = EndToPhaseFrame({s.x, s.y, s.yaw}, alpha);
  SolePose swing = s;
  swing.x = mapped.x;
  swing.y = mapped.y;
  swing.yaw = mapped.theta;
  FeetPoses out;
  out.left = feet.support == SupportLeg::kLeft ? support : swing;
  out.right = feet.support == SupportLeg::kLeft ? swing : support;
  return out;
}

bool RetargetSwing(const Params& params, const Pose2& new_next_step, double u, double max_progress,
                   PhaseFeet* feet) {
  u = std::clamp(u, 0.0, 1.0);
  const double b = MoveProfile(u, params.swing.move_delay);
  const double b_turn = TurnProfile(u, feet->turn);
  const bool turns = WrapAngle(new_next_step.theta - feet->next_step.theta) != 0.0;
  if (!feet->swing || b > max_progress || (turns && b_turn > max_progress)) return false;
  const SupportLeg swing_leg = OtherLeg(feet->support);
  const Pose2 old_landing = Compose(feet->next_step, SupportSolePose(params, swing_leg));
  const Pose2 new_landing = Compose(new_next_step, SupportSolePose(params, swing_leg));
  const double g = b / (1.0 - b);
  feet->lift_off_shift.x -= g * (new_landing.x - old_landing.x);
  feet->lift_off_shift.y -= g * (new_landing.y - old_landing.y);
  if (turns) {
    feet->lift_off_shift.theta -=
        b_turn / (1.0 - b_turn) * WrapAngle(new_landing.theta - old_landing.theta);
  }
  feet->next_step = new_next_step;
  return true;
}

double MeanTorsoLead(const TurnWindow& window) { return 0.5 * MeanTurnProgress(window); }

Pose2 CalcRobotFrameInEndFrame(const PhaseFeet& feet, double u) {
  u = std::clamp(u, 0.0, 1.0);
  const Pose2 X_QendQu = PhaseFrameInEndFrame(FrameRotation(feet.step.theta, u));
  const Eigen::Vector2d s = EffectiveStep(feet.next_step);
  // the effective step is expressed in Q(end); move along it in the rotating frame's terms
  const Eigen::Vector2d s_u = Rotate(-X_QendQu.theta, s) * u;
  return Compose(X_QendQu, {s_u.x(), s_u.y(), 0.0});
}

}  // namespace lipmwalk::engine
