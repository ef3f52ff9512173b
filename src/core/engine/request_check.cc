#include "core/engine/request_check.h"

#include <algorithm>
#include <cmath>

namespace lipmwalk::engine {
namespace {

bool ValidMode(WalkRequest::Mode mode) {
  switch (mode) {
    case WalkRequest::Mode::kStand:
    case WalkRequest::Mode::kSpeed:
    case WalkRequest::Mode::kTarget:
    case WalkRequest::Mode::kSteps:
      return true;
  }
  return false;
}

// Clips v into [lo, hi]; sets *clipped when it changed.
double ClipTo(double v, double lo, double hi, bool* clipped) {
  const double c = std::min(std::max(v, lo), hi);
  if (c != v) *clipped = true;
  return c;
}

}  // namespace

RequestVerdict ValidateRequest(const PlannerParams& params, const WalkRequest& request,
                               WalkRequest* in_force) {
  RequestVerdict verdict;
  if (!ValidMode(request.mode)) {
    verdict.error = RequestError::kMode;
    return verdict;
  }
  bool finite = IsFinite(request.speed) && IsFinite(request.target) &&
                std::isfinite(request.target_speed_ratio);
  for (const StepRequest& s : request.steps) finite = finite && IsFinite(s.step);
  const UpperBodyRequest& ub = request.upper_body;
  finite = finite && std::isfinite(ub.head_yaw_rad) && std::isfinite(ub.head_pitch_rad);
  for (int i = 0; i < 6; ++i) {
    finite = finite && std::isfinite(ub.left_arm_rad[i]) && std::isfinite(ub.right_arm_rad[i]);
  }
  if (!finite) {
    verdict.error = RequestError::kNonFinite;
    return verdict;
  }
  if (request.num_steps < 0 || request.num_steps > kMaxRequestedSteps) {
    verdict.error = RequestError::kNumSteps;
    return verdict;
  }
  if (!(request.target_speed_ratio > 0.0)) {
    verdict.error = RequestError::kSpeedRatio;
    return verdict;
  }

  *in_force = request;
  WalkRequest& r = *in_force;
  bool clipped = false;
  if (r.target_speed_ratio > 1.0) {
    r.target_speed_ratio = 1.0;
    clipped = true;
  }
  // the distance without overflow: both coordinates are finite, the larger one scales them
  const double m = std::max(std::abs(r.target.x), std::abs(r.target.y));
  if (m > kMaxTargetDistance) {
    const double scale = (kMaxTargetDistance / m) / std::hypot(r.target.x / m, r.target.y / m);
    r.target.x *= scale;
    r.target.y *= scale;
    clipped = true;
  }
  for (int i = 0; i < r.num_steps; ++i) {
    Pose2& s = r.steps[i].step;
    s.x = ClipTo(s.x, -params.max_step_backward, params.max_step_forward, &clipped);
    s.y = ClipTo(s.y, -params.max_step_sideways, params.max_step_sideways, &clipped);
    s.theta = ClipTo(s.theta, -params.max_step_turn, params.max_step_turn, &clipped);
  }
  verdict.clipped = clipped;
  return verdict;
}

const char* RequestErrorName(RequestError error) {
  switch (error) {
    case RequestError::kNone:
      return "";
    case RequestError::kMode:
      return "mode";
    case RequestError::kNonFinite:
      return "non-finite";
    case RequestError::kNumSteps:
      return "num_steps";
    case RequestError::kSpeedRatio:
      return "target_speed_ratio";
  }
  return "unknown";
}

}  // namespace lipmwalk::engine
