#include "core/planner/target_walk.h"

#include <algorithm>
#include <cmath>

#include "core/planner/step_planner.h"

namespace lipmwalk::planner {
namespace {

double Sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

// A sideways or turning speed: far away half the approach speed (the speed the target mode walked
// before issue 13), the last step the whole remainder.
double OuterFootSpeed(double remaining, double accel, double duration) {
  const double cycle = 2.0 * duration;  // a step of the outer foot covers speed x 2 T
  if (std::abs(remaining) <= accel * cycle) return remaining / cycle;
  return ApproachSpeed(remaining, accel, cycle) / 2.0;
}

}  // namespace

double ApproachSpeed(double distance, double accel_per_step, double duration) {
  const double d = std::abs(distance);
  const double a = accel_per_step;
  const double v = a * (std::sqrt(0.25 + 2.0 * d / (a * duration)) - 0.5);
  return Sign(distance) * std::min(v, d / duration);
}

Pose2 TargetApproachSpeed(const PlannerParams& params, const Pose2& X_QG, double duration) {
  Pose2 v;
  v.x = ApproachSpeed(X_QG.x, params.max_accel_forward, duration);
  v.y = OuterFootSpeed(X_QG.y, params.max_accel_sideways, duration);
  v.theta = OuterFootSpeed(X_QG.theta, params.max_accel_turn, duration);
  return v;
}

Pose2 UpdateTargetGoal(const Pose2& X_WG, const Pose2& X_WG_new) {
  const double dx = X_WG_new.x - X_WG.x, dy = X_WG_new.y - X_WG.y;
  const double dtheta = WrapAngle(X_WG_new.theta - X_WG.theta);
  if (!IsFinite(X_WG) || !(std::hypot(dx, dy) <= kTargetJitterXy) ||
      !(std::abs(dtheta) <= kTargetJitterTheta)) {
    return X_WG_new;
  }
  const double w = kTargetUpdateWeight;
  return {X_WG.x + w * dx, X_WG.y + w * dy, WrapAngle(X_WG.theta + w * dtheta)};
}

Pose2 TargetSpeed(const PlannerParams& params, const Pose2& X_QG, double duration, double ratio) {
  PlannerParams capped = params;
  capped.max_speed_forward *= ratio;
  capped.max_speed_backward *= ratio;
  capped.max_speed_sideways *= ratio;
  capped.max_turn_rate *= ratio;
  capped.max_centripetal_accel *= ratio * ratio;
  return ClipToSpeedRegion(capped,
                           ClipToSpeedLimits(capped, TargetApproachSpeed(params, X_QG, duration)));
}

}  // namespace lipmwalk::planner
