#include "core/engine/capture_step.h"

#include <algorithm>
#include <cmath>

#include "core/engine/gait_geometry.h"
#include "core/engine/push_reaction.h"
#include "core/engine/swing_trajectory.h"

namespace lipmwalk::engine {
namespace {

using pendulum::PhaseType;

// The landing target follows the capture point in steps of at least this (one change per few
// cycles while the deviation grows, none from noise) [m].
constexpr double kMinShiftChange = 0.005;

// The swing being commanded: slot 0's while the commanded time t + delay is in the in-sync phase,
// slot 1's once it has crossed the support change; its progress at the commanded time. False
// where neither is a walk phase that swings into a walk phase.
bool CommandedSwing(const Params& params, const PhaseQueue& q, int* c, double* u) {
  if (q.count < 2) return false;
  const pendulum::PendulumPhase& p0 = q.slot[0].pendulum;
  const double tau = p0.t + params.observer.delay;
  const bool crossed = p0.type != PhaseType::kStop && tau >= p0.t_e;
  *c = crossed ? 1 : 0;
  if (*c + 1 >= q.count) return false;
  const PhaseSlot& s = q.slot[*c];
  if (s.pendulum.type != PhaseType::kWalk || !s.feet.swing ||
      q.slot[*c + 1].pendulum.type != PhaseType::kWalk) {
    return false;
  }
  *u =
      crossed ? PhaseProgress(s.pendulum, s.pendulum.t_b + (tau - p0.t_e)) : PhaseProgress(p0, tau);
  return true;
}

}  // namespace

bool CaptureStepWanted(const CaptureParams& params, double e, double xi) noexcept {
  if (!params.step || !std::isfinite(e) || !std::isfinite(xi)) return false;
  const double th = params.threshold_x;
  if (e < -th && xi < -th) return true;
  return params.forward && e > th && xi > th;
}

double CaptureLandingX(const Params& params, double planned_x, double xi) noexcept {
  const CaptureParams& cp = params.capture;
  const double shift = std::clamp(cp.step_gain * xi, -cp.max_shift, cp.max_shift);
  return std::clamp(planned_x + shift, -kStepReachRatio * params.planner.max_step_backward,
                    kStepReachRatio * params.planner.max_step_forward);
}

bool MoveLandingX(const Params& params, int c, double step_x, double u, double extra_lift,
                  PhaseQueue* queue) noexcept {
  if (c < 0 || c + 1 >= queue->count || !(u < 1.0) || !std::isfinite(step_x)) return false;
  PhaseFeet& feet = queue->slot[c].feet;
  if (!feet.swing) return false;
  u = std::max(0.0, u);
  double p_old[3], dp_old[3];
  SwingPathAndSlope(params, feet, u, p_old, dp_old);
  Pose2 step = feet.next_step;
  step.x = step_x;
  // the commanded CoM stays: the successor's pivot takes the difference (eq. (7): r̄ + s̄)
  KeepStep(c, step, queue);
  feet.correction = SwingCorrection{};
  const double share = params.capture.move_share;
  if (share < 1.0) {
    // the faster swing: the plan's own path stands at the landing point, the correction carries
    // the foot there by u1 (then it comes down vertically)
    const SupportLeg swing_leg = OtherLeg(feet.support);
    const Pose2 nominal = Compose(Inverse(feet.step), SupportSolePose(params, swing_leg));
    const Pose2 landing = Compose(feet.next_step, SupportSolePose(params, swing_leg));
    feet.lift_off_shift.x = landing.x - nominal.x;
    feet.lift_off_shift.y = landing.y - nominal.y;
  }
  double b_new[3], db_new[3];
  SwingPathAndSlope(params, feet, u, b_new, db_new);
  // the phase keeps its timing: the progress rate does not change
  feet.correction = StartSwingCorrection(u, p_old, dp_old, b_new, db_new, 1.0, 1.0, extra_lift);
  if (share < 1.0 && feet.correction.active) {
    feet.correction.u1 = std::min(1.0, u + std::max(0.05, share) * (1.0 - u));
  }
  return true;
}

bool UpdateCaptureStep(const Params& params, double e_x, double xi_x, bool valid, int phase_id,
                       PhaseQueue* queue, CaptureStepState* state) noexcept {
  // the prop phase is over: the gait goes on from where the plan had it
  if (state->moved_phase >= 0 && state->moved_phase + 1 < phase_id) state->moved_phase = -1;
  if (!valid || !params.capture.step) return false;
  int c = 0;
  double u = 0.0;
  if (!CommandedSwing(params, *queue, &c, &u)) return false;
  if (!(u <= params.capture.max_progress)) return false;
  const int target = phase_id + c;
  PhaseFeet& feet = queue->slot[c].feet;
  if (state->moved_phase >= 0 && state->moved_phase != target) return false;  // one at a time
  if (state->moved_phase != target) {
    if (!CaptureStepWanted(params.capture, e_x, xi_x)) return false;
    const double planned = feet.next_step.x;
    const double x = CaptureLandingX(params, planned, xi_x);
    if (std::abs(x - planned) < kMinShiftChange) return false;
    if (!MoveLandingX(params, c, x, u, params.capture.extra_lift, queue)) return false;
    state->moved_phase = target;
    state->planned_x = planned;
    state->applied_x = x - planned;
    ++state->steps;
    return true;
  }
  // the same landing: the target follows the capture point outwards, never back
  const double x = CaptureLandingX(params, state->planned_x, xi_x);
  const double shift = x - state->planned_x;
  if (shift * state->applied_x <= 0.0 ||
      std::abs(shift) < std::abs(state->applied_x) + kMinShiftChange) {
    return false;
  }
  if (!MoveLandingX(params, c, x, u, 0.0, queue)) return false;
  state->applied_x = shift;
  return true;
}

bool CaptureStepHoldsCorrection(const CaptureStepState& state, int phase_id) noexcept {
  return state.moved_phase >= 0 &&
         (state.moved_phase == phase_id || state.moved_phase + 1 == phase_id);
}

bool StepsOnTheSpot(const CaptureParams& params, const Pose2& planned,
                    const Pose2& asked) noexcept {
  const double v = params.max_speed, w = params.max_turn_rate;
  // written so that NaN fails every comparison
  return std::abs(planned.x) <= v && std::abs(planned.y) <= v && std::abs(asked.x) <= v &&
         std::abs(asked.y) <= v && std::abs(planned.theta) <= w && std::abs(asked.theta) <= w;
}

bool BraceOnTheSpot(const CaptureParams& params, bool speed_request, const Pose2& planned,
                    const Pose2& asked) noexcept {
  return speed_request && StepsOnTheSpot(params, planned, asked);
}

int BraceWanted(const CaptureParams& params, double e_x, double pitch_rate) noexcept {
  if (!std::isfinite(e_x)) return 0;
  // written so that NaN fails every comparison
  const bool rate_on = params.hold_rate_threshold > 0.0;
  if (params.hold_threshold > 0.0) {
    if (e_x < -params.hold_threshold) return -1;
    if (rate_on && pitch_rate < -params.hold_rate_threshold && e_x <= -params.hold_rate_deviation) {
      return -1;
    }
  }
  if (params.hold_forward_threshold > 0.0) {
    if (e_x > params.hold_forward_threshold) return 1;
    if (rate_on && pitch_rate > params.hold_rate_threshold && e_x >= params.hold_rate_deviation) {
      return 1;
    }
  }
  return 0;
}

bool UpdateBrace(const CaptureParams& params, double e_x, double pitch_rate, bool on_the_spot,
                 bool valid, double dt, BraceState* state) noexcept {
  if (!(params.hold_threshold > 0.0) && !(params.hold_forward_threshold > 0.0)) {
    *state = BraceState{};
    return false;
  }
  const double step = std::isfinite(dt) ? std::max(0.0, dt) : 0.0;
  if (!on_the_spot) {
    state->hold_s = 0.0;  // a walk or a turn asked: let go at once
  } else if (valid && BraceWanted(params, e_x, pitch_rate) != 0) {
    state->hold_s = std::max(params.hold_time, step);
  } else {
    state->hold_s = std::max(0.0, state->hold_s - step);
  }
  const bool holding = state->hold_s > 1e-9;
  const double target = holding ? std::clamp(params.hold_lift_scale, 0.0, 1.0) : 1.0;
  const double max_change = step / kBraceFadeTime;
  state->lift_scale += std::clamp(target - state->lift_scale, -max_change, max_change);
  return holding;
}

PhaseFeet BracedFeet(const PhaseFeet& feet, double lift_scale) noexcept {
  const double k = std::isfinite(lift_scale) ? std::clamp(lift_scale, 0.0, 1.0) : 1.0;
  PhaseFeet braced = feet;
  braced.step_height *= k;
  braced.correction.lift *= k;
  return braced;
}

bool CaptureStepPlanning(const CaptureStepState& state, int phase_id) noexcept {
  return state.moved_phase >= 0 && state.moved_phase == phase_id;
}

void UndoCaptureStep(const CaptureStepState& state, PhaseQueue* queue) noexcept {
  if (queue->count < 2) return;
  Pose2 step = queue->slot[0].feet.next_step;
  step.x -= state.applied_x;
  KeepStep(0, step, queue);
}

void PropAfterCaptureStep(const CaptureStepState& state, bool prop_down,
                          PhaseQueue* queue) noexcept {
  if (queue->count < 2) return;
  Pose2 step = queue->slot[0].feet.next_step;
  step.x += state.applied_x;
  KeepStep(0, step, queue);
  if (queue->count < 3) return;
  // the old support foot lands where the plan had it: the capture foot props, the CoM goes on
  // slot 1's frame moved by the shift (its pivot took it back: the CoM fixed in the world); its
  // step moves by minus the shift, so slot 2's frame, pivot and CoM stay the plan's in the world
  Pose2 next = queue->slot[1].feet.next_step;
  next.x -= state.applied_x;
  queue->slot[1].feet.next_step = next;
  // the old support foot stays down: the prop phase is a double support (capture.prop_down)
  queue->slot[1].feet.swing = !prop_down;
  queue->slot[2].feet.step = next;
  queue->slot[2].pendulum.s = EffectiveStep(next);
}

}  // namespace lipmwalk::engine
