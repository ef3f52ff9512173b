#include "core/engine/push_reaction.h"

#include <algorithm>
#include <cmath>

#include "core/engine/gait_geometry.h"
#include "core/engine/swing_trajectory.h"

namespace lipmwalk::engine {
namespace {

using pendulum::PhaseType;

// The wanted shift must grow by this much over the one taken before the landing point moves
// again (one re-plan per few cycles during a push, none from noise) [m].
constexpr double kMinShiftChange = 0.005;
// The progress step of the swing path's numerical slope [-].
constexpr double kSlopeStep = 1e-4;
// The hip strategy's offset fades by this factor per cycle once the capture point is back [-].
constexpr double kHipFade = 0.8;
// The push gate's hold counts down by the cycle time; what is left below this is the rounding of
// the subtractions, not time to hold [s].
constexpr double kHoldRounding = 1e-9;

}  // namespace

Eigen::Vector2d CapturePointDeviation(const Eigen::Vector2d& e, const Eigen::Vector2d& e_rate,
                                      const Eigen::Vector2d& k) {
  return e + e_rate.cwiseQuotient(k);
}

void UpdateDeviation(const Eigen::Vector2d& e, double dt, double alpha, bool valid,
                     PushReactionState* state) {
  if (!valid || !e.allFinite()) {
    state->have_last = false;
    state->e_rate.setZero();
    return;
  }
  if (state->have_last && dt > 0.0) {
    state->e_rate += alpha * ((e - state->e) / dt - state->e_rate);
  }
  state->e = e;
  state->have_last = true;
}

Eigen::Vector2d WantedLandingShift(const ReactionParams& params, const Eigen::Vector2d& xi,
                                   double swing_sign) {
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();
  const double outward = swing_sign * xi.y();
  if (outward > params.threshold_y) {
    shift.y() = swing_sign * std::min(params.step_gain * outward, params.max_widening);
  }
  if (params.step_x && std::abs(xi.x()) > params.threshold_x) {
    shift.x() = std::clamp(params.step_gain * xi.x(), -params.max_shift_x, params.max_shift_x);
  }
  return shift;
}

void SwingPathAndSlope(const Params& params, const PhaseFeet& feet, double u, double p[3],
                       double dp[3]) {
  const SolePose s = CalcSwingSoleInEndFrame(params, feet, u);
  const double lo = std::max(0.0, u - kSlopeStep), hi = std::min(1.0, u + kSlopeStep);
  const SolePose a = CalcSwingSoleInEndFrame(params, feet, lo);
  const SolePose b = CalcSwingSoleInEndFrame(params, feet, hi);
  p[0] = s.x;
  p[1] = s.y;
  p[2] = s.z;
  const double du = hi - lo;
  dp[0] = (b.x - a.x) / du;
  dp[1] = (b.y - a.y) / du;
  dp[2] = (b.z - a.z) / du;
}

bool MoveLandingPoint(const Params& params, const Eigen::Vector2d& shift,
                      const Eigen::Vector2d& already, double extra_lift, PhaseQueue* queue) {
  if (queue->count < 2) return false;
  PhaseSlot& s0 = queue->slot[0];
  if (s0.pendulum.type != PhaseType::kWalk || !s0.feet.swing ||
      queue->slot[1].pendulum.type != PhaseType::kWalk) {
    return false;
  }
  const double tau = s0.pendulum.t + params.observer.delay;  // the commanded time
  if (!(tau < s0.pendulum.t_e)) return false;
  const double u0 = PhaseProgress(s0.pendulum, tau);
  if (u0 > params.reaction.max_progress) return false;

  const PhaseQueue saved = *queue;
  double p_old[3], dp_old[3];
  SwingPathAndSlope(params, s0.feet, u0, p_old, dp_old);
  const double rate_old = 1.0 / (s0.pendulum.t_e - s0.pendulum.t_b);

  // the moved step; Algorithm 1 re-times the support change for it, system (9) re-solves x
  queue->slot[1].pendulum.s += shift - already;
  const pendulum::ComState com = EvalCom(s0.pendulum, s0.pendulum.t);
  if (!ReplanSuccessor(params, 0, com.p_QC.x(), com.v_QC.x(), true, 0.0, queue)) {
    *queue = saved;
    return false;
  }
  // the commanded progress stays where it was: the phase's begin moves with the new end
  pendulum::PendulumPhase& ph = queue->slot[0].pendulum;
  const double t_b = (tau - u0 * ph.t_e) / (1.0 - u0);
  if (!(ph.t_e > tau + params.cycle_time) || !(t_b <= ph.t) || !std::isfinite(t_b)) {
    *queue = saved;
    return false;
  }
  ph.t_b = t_b;
  const double rate_new = 1.0 / (ph.t_e - ph.t_b);

  // the swing path joined to the new one without a jump in position or velocity
  PhaseFeet& feet = queue->slot[0].feet;
  feet.correction = SwingCorrection{};
  double b_new[3], db_new[3];
  SwingPathAndSlope(params, feet, u0, b_new, db_new);
  feet.correction =
      StartSwingCorrection(u0, p_old, dp_old, b_new, db_new, rate_old, rate_new, extra_lift);
  return true;
}

bool ReactToPush(const Params& params, const Eigen::Vector2d& e, bool valid, int phase_id,
                 PhaseQueue* queue, PushReactionState* state) {
  const bool walking =
      valid && queue->count >= 2 && queue->slot[0].pendulum.type == PhaseType::kWalk;
  UpdateDeviation(e, params.cycle_time, params.reaction.velocity_filter, walking, state);
  if (!walking) {
    state->xi.setZero();
    return false;
  }
  const PhaseSlot& s0 = queue->slot[0];
  state->xi = CapturePointDeviation(state->e, state->e_rate, s0.pendulum.k);
  if (phase_id != state->phase_id) {
    state->phase_id = phase_id;
    state->applied.setZero();
  }
  if (!params.reaction.step) return false;
  const double swing_sign = SideSign(OtherLeg(s0.pendulum.support));
  Eigen::Vector2d wanted = WantedLandingShift(params.reaction, state->xi, swing_sign);
  // never back: a shift taken stays (the push's deviation falls as the new step catches it)
  for (int i = 0; i < 2; ++i) {
    if (std::abs(wanted[i]) < std::abs(state->applied[i]) || wanted[i] * state->applied[i] < 0.0) {
      wanted[i] = state->applied[i];
    }
  }
  if ((wanted - state->applied).cwiseAbs().maxCoeff() < kMinShiftChange) return false;
  const bool first = state->applied.isZero();
  if (!MoveLandingPoint(params, wanted, state->applied, first ? params.reaction.extra_lift : 0.0,
                        queue)) {
    return false;
  }
  state->applied = wanted;
  ++state->reactions;
  return true;
}

double HipRollOffset(const ReactionParams& params, double support_sign, double roll_rate,
                     bool valid, PushReactionState* state) {
  // the capture point leaving over the support foot's outside
  const bool over_support = valid && support_sign * state->xi.y() > params.threshold_y;
  if (over_support && params.hip_roll_gain != 0.0 && std::isfinite(roll_rate)) {
    state->hip_roll =
        std::clamp(params.hip_roll_gain * roll_rate, -params.max_hip_roll, params.max_hip_roll);
  } else {
    state->hip_roll *= kHipFade;
  }
  return state->hip_roll;
}

bool UpdatePushGate(const ReactionParams& params, const Eigen::Vector2d& e, double dt,
                    PushGateState* state) noexcept {
  if (!(params.gate_threshold > 0.0)) {
    state->hold_s = 0.0;
    return false;
  }
  // forward/backward its own threshold (0: the sideways one)
  const double threshold_x =
      params.gate_threshold_x > 0.0 ? params.gate_threshold_x : params.gate_threshold;
  if (e.allFinite() && (std::abs(e.x()) > threshold_x || std::abs(e.y()) > params.gate_threshold)) {
    state->hold_s = std::max(params.gate_hold, dt);
  } else {
    state->hold_s = std::max(0.0, state->hold_s - std::max(0.0, dt));
  }
  return state->hold_s > kHoldRounding;
}

Eigen::Vector2d PushDampingOffset(const ReactionParams& params, bool holding, bool imu_valid,
                                  const Eigen::Vector2d& gyro_xy) noexcept {
  if (!holding || !imu_valid || !gyro_xy.allFinite()) return Eigen::Vector2d::Zero();
  const double m = params.damping_max;
  return {std::clamp(params.damping_pitch_gain * gyro_xy.y(), -m, m),
          std::clamp(params.damping_roll_gain * gyro_xy.x(), -m, m)};
}

}  // namespace lipmwalk::engine
