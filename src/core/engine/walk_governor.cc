#include "core/engine/walk_governor.h"

#include <algorithm>
#include <cmath>

namespace lipmwalk::engine {

double GovernorInstability(const PlannerParams& params, const StabilityInput& in) noexcept {
  const double tilt = TorsoTilt(in);
  if (!std::isfinite(tilt)) return 0.0;
  const double span = params.governor_tilt_full - params.governor_tilt_start;
  if (!(span > 0.0)) return tilt > params.governor_tilt_start ? 1.0 : 0.0;
  return std::clamp((tilt - params.governor_tilt_start) / span, 0.0, 1.0);
}

void UpdateWalkGovernor(const PlannerParams& params, const StabilityInput& in, double dt,
                        WalkGovernorState* state, bool push) noexcept {
  const double min_scale = std::clamp(params.governor_min_scale, 0.0, 1.0);
  const double push_scale = std::isfinite(params.governor_push_scale)
                                ? std::clamp(params.governor_push_scale, 0.0, 1.0)
                                : 1.0;
  const bool off = !(min_scale < 1.0) && !(push_scale < 1.0);
  if (off || !(dt > 0.0) || !std::isfinite(dt)) {
    if (off) *state = WalkGovernorState{};
    return;
  }
  const double u = min_scale < 1.0 ? GovernorInstability(params, in) : 0.0;
  const bool pushed = push && push_scale < 1.0;
  if (!std::isfinite(state->scale)) state->scale = 1.0;
  if (u > 0.0 || pushed) {
    double target = 1.0 - u * (1.0 - min_scale);
    if (pushed) target = std::min(target, push_scale);
    state->scale = std::min(state->scale, target);
    state->held_s = 0.0;
    return;
  }
  state->held_s += dt;
  if (state->held_s <= params.governor_hold) return;
  // back from the lowest scale either source sets in governor_recovery
  const double lowest = std::min(min_scale, push_scale);
  const double rate = params.governor_recovery > 0.0 ? (1.0 - lowest) / params.governor_recovery
                                                     : 1.0 / dt;  // 0: back at once
  state->scale = std::min(1.0, state->scale + rate * dt);
}

planner::RequestState GovernRequest(const WalkGovernorState& state,
                                    const planner::RequestState& request) noexcept {
  const double s = std::isfinite(state.scale) ? std::clamp(state.scale, 0.0, 1.0) : 1.0;
  planner::RequestState governed = request;
  if (s >= 1.0) return governed;
  switch (request.mode) {
    case WalkRequest::Mode::kSpeed:
      governed.speed = {request.speed.x * s, request.speed.y * s, request.speed.theta * s};
      break;
    case WalkRequest::Mode::kTarget:
      governed.target_speed_ratio =
          std::max(planner::kMinTargetSpeedRatio, request.target_speed_ratio * s);
      break;
    case WalkRequest::Mode::kSteps:
    case WalkRequest::Mode::kStand:
      break;
  }
  return governed;
}

}  // namespace lipmwalk::engine
