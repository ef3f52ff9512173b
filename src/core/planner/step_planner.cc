#include "core/planner/step_planner.h"

#include <algorithm>
#include <cmath>

#include "core/planner/target_walk.h"

namespace lipmwalk::planner {
namespace {

constexpr double kTinySpeed = 1e-4;  // [m/s], [rad/s]: below this a speed counts as zero

// Clips v into [lo, hi]; a NaN becomes 0 clipped into the range (the planner's safe value: no
// step, no speed), so that no NaN leaves a clip (issue 11).
double Clamp(double v, double lo, double hi) {
  if (std::isnan(v)) v = 0.0;
  return std::min(std::max(v, lo), hi);
}

// The pose with each non-finite component replaced by 0.
Pose2 FiniteOrZero(const Pose2& p) {
  return {std::isfinite(p.x) ? p.x : 0.0, std::isfinite(p.y) ? p.y : 0.0,
          std::isfinite(p.theta) ? p.theta : 0.0};
}
double Sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

bool SamePose(const Pose2& a, const Pose2& b) {
  return a.x == b.x && a.y == b.y && a.theta == b.theta;
}

// Sideways motion or turning in direction `dir` (+1 left) is taken by the foot that swings into
// the next phase's support: the left foot (next_support == kLeft) takes leftward motion.
bool OuterFootMoves(SupportLeg next_support, double dir) {
  if (dir == 0.0) return false;
  return (next_support == SupportLeg::kLeft) == (dir > 0.0);
}

Pose2 RemainingTarget(const RequestState& request, const Pose2& X_WQ) {
  return Compose(Inverse(X_WQ), request.X_WG);
}

// Within the target tolerances, scaled by `scale`.
bool TargetReached(const PlannerParams& params, const Pose2& X_QG, double scale = 1.0) {
  return std::hypot(X_QG.x, X_QG.y) <= scale * params.target_tolerance_xy &&
         std::abs(X_QG.theta) <= scale * params.target_tolerance_theta;
}

// A standing robot starts towards its target only beyond this multiple of the tolerances: the
// measured steps (observer.measured_odometry) leave it a little off where it stopped, and it
// should not shuffle for that [-].
constexpr double kRestartToleranceScale = 2.0;

}  // namespace

void LatchRequest(const WalkRequest& request, const Pose2& X_WR, RequestState* state) {
  const bool new_request = request.mode != state->latched_mode || request.id != state->latched_id;
  switch (request.mode) {
    case WalkRequest::Mode::kTarget:
      if (new_request || !SamePose(request.target, state->latched_target)) {
        // a goal that is not finite (a non-finite request or frame) is not taken: the old one stays
        const Pose2 X_WG = Compose(X_WR, request.target);
        // the same target updated (a tracker's output): smoothed within its jitter (target_walk.h)
        const bool update = !new_request && state->mode == WalkRequest::Mode::kTarget;
        if (IsFinite(X_WG)) state->X_WG = update ? UpdateTargetGoal(state->X_WG, X_WG) : X_WG;
        state->latched_target = request.target;
      }
      state->target_speed_ratio = Clamp(request.target_speed_ratio, kMinTargetSpeedRatio, 1.0);
      break;
    case WalkRequest::Mode::kSteps: {
      const int n = std::clamp(request.num_steps, 0, kMaxRequestedSteps);
      bool same = !new_request && n == state->latched_num_steps;
      for (int i = 0; same && i < n; ++i) same = SamePose(request.steps[i].step, state->steps[i]);
      if (!same) {
        for (int i = 0; i < n; ++i) state->steps[i] = request.steps[i].step;
        state->num_steps = n;
        state->next_step = 0;
        state->latched_num_steps = n;
      }
      break;
    }
    case WalkRequest::Mode::kSpeed:
    case WalkRequest::Mode::kStand:
      break;
  }
  state->mode = request.mode;
  state->speed = FiniteOrZero(request.speed);
  state->latched_mode = request.mode;
  state->latched_id = request.id;
}

bool WantsToWalk(const PlannerParams& params, const RequestState& request, const Pose2& X_WR) {
  switch (request.mode) {
    case WalkRequest::Mode::kSpeed:
      return true;  // a zero speed walks in place
    case WalkRequest::Mode::kTarget:
      return !TargetReached(params, RemainingTarget(request, X_WR), kRestartToleranceScale);
    case WalkRequest::Mode::kSteps:
      return request.next_step < request.num_steps;
    case WalkRequest::Mode::kStand:
      return false;
  }
  return false;
}

double StepDuration(const PlannerParams& params, double nominal_duration, const Pose2& step) {
  // a negative slope shortens phases (larger lateral amplitude); never below a fifth of nominal
  return std::max(0.2 * nominal_duration, nominal_duration +
                                              params.duration_per_step_x * std::abs(step.x) +
                                              params.duration_per_step_y * std::abs(step.y) +
                                              params.duration_per_step_turn * std::abs(step.theta));
}

Pose2 ClipToSpeedLimits(const PlannerParams& params, const Pose2& speed_in) {
  // not a speed: none (0 x inf below would be NaN)
  if (!IsFinite(speed_in)) return Pose2{};
  Pose2 speed = speed_in;
  // a huge finite speed: its direction, scaled to components of at most 1 first (the ratios to
  // the limits and their squares would overflow to inf and scale it to 0); speeds with every
  // component up to 1e6 take the formula below unchanged
  const double m = std::max({std::abs(speed.x), std::abs(speed.y), std::abs(speed.theta)});
  if (m > 1e6) speed = {speed.x / m, speed.y / m, speed.theta / m};
  const double vx_max = speed.x >= 0.0 ? params.max_speed_forward : params.max_speed_backward;
  auto ratio = [](double v, double v_max) {
    return v_max > 0.0 ? v / v_max : (v != 0.0 ? 1e9 : 0.0);
  };
  const double n = std::sqrt(std::pow(ratio(speed.x, vx_max), 2) +
                             std::pow(ratio(speed.y, params.max_speed_sideways), 2) +
                             std::pow(ratio(speed.theta, params.max_turn_rate), 2));
  double scale = n <= 1.0 ? 1.0 : (n < 1e8 ? 1.0 / n : 0.0);
  // a curve: the centripetal acceleration grows with the square of the scale
  const double centripetal = scale * scale * std::hypot(speed.x, speed.y) * std::abs(speed.theta);
  if (centripetal > params.max_centripetal_accel) {
    scale *= std::sqrt(params.max_centripetal_accel / centripetal);
  }
  if (scale == 1.0) return speed;
  Pose2 clipped{speed.x * scale, speed.y * scale, speed.theta * scale};
  // a direction with a zero limit stays zero
  if (vx_max <= 0.0) clipped.x = 0.0;
  if (params.max_speed_sideways <= 0.0) clipped.y = 0.0;
  if (params.max_turn_rate <= 0.0) clipped.theta = 0.0;
  return clipped;
}

namespace {

// Scales v down along its direction into sum |v_i / limit_i|^p <= 1 (limits <= 0 do not count).
Pose2 ClipToSuperellipsoid(const Pose2& v, double x_max, double y_max, double theta_max, double p) {
  auto share = [p](double value, double limit) {
    return limit > 0.0 && std::isfinite(value) ? std::pow(std::abs(value) / limit, p) : 0.0;
  };
  const double sum = share(v.x, x_max) + share(v.y, y_max) + share(v.theta, theta_max);
  if (!(sum > 1.0)) return v;
  const double scale = 1.0 / std::pow(sum, 1.0 / p);  // the shares scale linearly with v
  return {v.x * scale, v.y * scale, v.theta * scale};
}

}  // namespace

Pose2 ClipToSpeedRegion(const PlannerParams& params, const Pose2& speed) {
  const double p = params.speed_region_exponent;
  if (!(p < 2.0)) return speed;  // the ellipsoid of ClipToSpeedLimits
  return ClipToSuperellipsoid(speed,
                              speed.x >= 0.0 ? params.max_speed_forward : params.max_speed_backward,
                              params.max_speed_sideways, params.max_turn_rate, p);
}

Pose2 ClipStepToRegion(const PlannerParams& params, const Pose2& step) {
  const double p = params.speed_region_exponent;
  if (!(p < 2.0)) return step;  // the per-axis clamp alone, as before
  return ClipToSuperellipsoid(step,
                              step.x >= 0.0 ? params.max_step_forward : params.max_step_backward,
                              params.max_step_sideways, params.max_step_turn, p);
}

Pose2 StepOfSpeed(const Pose2& v, double duration_x, double duration) {
  return {v.x * duration_x, v.y * 2.0 * duration, v.theta * 2.0 * duration};
}

Pose2 SpeedOfStep(const Pose2& step, double duration_x, double duration) {
  return {step.x / duration_x, step.y / (2.0 * duration), step.theta / (2.0 * duration)};
}

Pose2 ClipStepToSpeedRegion(const PlannerParams& params, const Pose2& step, double duration_x,
                            double duration) {
  if (!IsFinite(step) || !(duration_x > 0.0) || !(duration > 0.0)) return step;
  const Pose2 v = SpeedOfStep(step, duration_x, duration);
  return StepOfSpeed(ClipToSpeedRegion(params, ClipToSpeedLimits(params, v)), duration_x, duration);
}

SupportLeg FirstSwingLeg(const RequestState& request, const Pose2& X_WR) {
  Pose2 direction;
  switch (request.mode) {
    case WalkRequest::Mode::kSpeed:
      direction = request.speed;
      break;
    case WalkRequest::Mode::kTarget:
      direction = RemainingTarget(request, X_WR);
      break;
    case WalkRequest::Mode::kSteps:
      if (request.next_step < request.num_steps) direction = request.steps[request.next_step];
      break;
    case WalkRequest::Mode::kStand:
      break;
  }
  if (direction.y != 0.0) return direction.y > 0.0 ? SupportLeg::kLeft : SupportLeg::kRight;
  if (direction.theta != 0.0) return direction.theta > 0.0 ? SupportLeg::kLeft : SupportLeg::kRight;
  return SupportLeg::kLeft;
}

Pose2 TorsoToWalkingFrameSpeed(const Pose2& v, double duration, double heading_lead) {
  const double lead = heading_lead * v.theta * 2.0 * duration;
  const double c = std::cos(lead), s = std::sin(lead);
  return {c * v.x - s * v.y, s * v.x + c * v.y, v.theta};
}

StepPlan PlanStep(const PlannerParams& params, const RequestState& request, const StepInput& in,
                  PlannerState* state) {
  const double T = in.duration;
  // the stored speed, never non-finite (a non-finite one would stay so for good)
  const Pose2 v_prev = in.first_step ? Pose2{} : FiniteOrZero(state->speed);
  StepPlan plan;

  // explicit steps: taken as given (within the step limits) by the foot that moves outward
  if (request.mode == WalkRequest::Mode::kSteps && request.next_step < request.num_steps) {
    const Pose2& s = request.steps[request.next_step];
    const bool inner_y = s.y != 0.0 && !OuterFootMoves(in.next_support, s.y);
    const bool inner_theta = s.theta != 0.0 && !OuterFootMoves(in.next_support, s.theta);
    if (inner_y || inner_theta) {
      // the other foot is due: a zero step, the requested one follows
      plan.step = Pose2{};
    } else {
      plan.step.x = Clamp(s.x, -params.max_step_backward, params.max_step_forward);
      plan.step.y = Clamp(s.y, -params.max_step_sideways, params.max_step_sideways);
      plan.step.theta = Clamp(s.theta, -params.max_step_turn, params.max_step_turn);
      plan.step = ClipStepToRegion(params, plan.step);
      if (params.step_list_speed_limit) {
        plan.step = ClipStepToSpeedRegion(params, plan.step, in.duration_x, T);
      }
      plan.step_consumed = true;
    }
    plan.duration = StepDuration(params, T, plan.step);
    // the speed a later speed request or target accelerates from: the list's last step as a
    // speed, but never outside the speed region (a list's step may be larger than a speed
    // request's: the robot would go on walking faster than any request, issue 11's soak)
    state->speed = FiniteOrZero(ClipToSpeedRegion(
        params, ClipToSpeedLimits(params, SpeedOfStep(plan.step, in.duration_x, T))));
    return plan;
  }

  // the speed the request asks for
  Pose2 v_des;
  Pose2 X_QG;
  const bool target_mode = request.mode == WalkRequest::Mode::kTarget;
  if (request.mode == WalkRequest::Mode::kSpeed) {
    v_des = ClipToSpeedRegion(params, ClipToSpeedLimits(params, request.speed));
  } else if (target_mode) {
    X_QG = RemainingTarget(request, in.X_WQ);
    // a goal that is not finite is no goal: stop (never a non-finite speed from it)
    if (!IsFinite(X_QG)) X_QG = Pose2{};
    if (!TargetReached(params, X_QG)) {
      // the approach, its last step the whole remainder (target_walk.h, issue 13)
      v_des = TargetSpeed(params, X_QG, T, request.target_speed_ratio * params.target_speed_ratio);
    }
  }

  // acceleration limits: the change of speed per step
  Pose2 v;
  v.x = v_prev.x + Clamp(v_des.x - v_prev.x, -params.max_accel_forward, params.max_accel_forward);
  v.y = v_prev.y + Clamp(v_des.y - v_prev.y, -params.max_accel_sideways, params.max_accel_sideways);
  v.theta = v_prev.theta +
            Clamp(v_des.theta - v_prev.theta, -params.max_accel_turn, params.max_accel_turn);

  // stop: nothing more is asked (a speed request, even zero, keeps walking) and the last step was
  // short enough to come to rest after it
  const bool idle = request.mode != WalkRequest::Mode::kSpeed && std::abs(v_des.x) <= kTinySpeed &&
                    std::abs(v_des.y) <= kTinySpeed && std::abs(v_des.theta) <= kTinySpeed;
  if (idle && std::abs(v_prev.x) * T <= params.stop_step_max_x) {
    plan.stop = true;
    plan.step = Pose2{};
    plan.duration = T;
    state->speed = Pose2{};
    return plan;
  }

  const Pose2 v_Q = TorsoToWalkingFrameSpeed(v, T, in.heading_lead);
  plan.step.x = Clamp(v_Q.x * in.duration_x, -params.max_step_backward, params.max_step_forward);
  plan.step.y = OuterFootMoves(in.next_support, v_Q.y)
                    ? Clamp(v_Q.y * 2.0 * T, -params.max_step_sideways, params.max_step_sideways)
                    : 0.0;
  plan.step.theta = OuterFootMoves(in.next_support, v.theta)
                        ? Clamp(v.theta * 2.0 * T, -params.max_step_turn, params.max_step_turn)
                        : 0.0;
  if (target_mode) {
    // never overshoot the target
    auto no_overshoot = [](double step, double remaining) {
      return Sign(step) == Sign(remaining)
                 ? Sign(step) * std::min(std::abs(step), std::abs(remaining))
                 : step;
    };
    plan.step.x = no_overshoot(plan.step.x, X_QG.x);
    plan.step.y = no_overshoot(plan.step.y, X_QG.y);
    plan.step.theta = no_overshoot(plan.step.theta, X_QG.theta);
  }
  plan.duration = StepDuration(params, T, plan.step);
  state->speed = FiniteOrZero(v);
  return plan;
}

}  // namespace lipmwalk::planner
