#include "core/observer/slow_loop.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/planner/step_planner.h"

namespace lipmwalk::observer {

void UpdateComOffset(const Eigen::Vector2d& residual, double dt, double tau, double max_offset,
                     ComOffsetState* state) noexcept {
  if (!(tau > 0.0) || !(dt > 0.0) || !residual.allFinite()) return;
  const double gain = std::min(1.0, dt / tau);
  const double m = std::max(0.0, max_offset);
  state->offset = (state->offset + gain * residual).cwiseMax(-m).cwiseMin(m);
}

Eigen::Vector2d SoleTilt(const Eigen::Vector3d& z_S) noexcept {
  if (!z_S.allFinite() || !(z_S.squaredNorm() > 0.0)) return Eigen::Vector2d::Zero();
  return {std::atan2(-z_S.y(), std::hypot(z_S.x(), z_S.z())), std::atan2(z_S.x(), z_S.z())};
}

SoleLoad SoleLoadShares(double fl, double fr, double rl, double rr) noexcept {
  const auto pos = [](double f) { return std::isfinite(f) && f > 0.0 ? f : 0.0; };
  fl = pos(fl);
  fr = pos(fr);
  rl = pos(rl);
  rr = pos(rr);
  const double total = fl + fr + rl + rr;
  SoleLoad load;
  if (!(total >= kSoleTiltMinLoad)) return load;
  load.left_share = (fl + rl) / total;
  load.front_share = (fl + fr) / total;
  load.valid = true;
  return load;
}

void UpdateSoleTilt(int side, const Eigen::Vector2d& measured, const SoleLoad& load, double dt,
                    double tau, double max_tilt, double edge_share, bool pitch,
                    SoleTiltState* state) noexcept {
  if (!(tau > 0.0) || !(dt > 0.0) || !measured.allFinite() || side < 0 || side > 1) return;
  const double e = std::isfinite(edge_share) ? std::clamp(edge_share, 0.0, 0.49) : 0.0;
  if (e > 0.0 && !load.valid) return;
  const double m = std::max(0.0, max_tilt);
  if (measured.cwiseAbs().maxCoeff() > 2.0 * m) return;
  Eigen::Vector2d& t = state->tilt[static_cast<std::size_t>(side)];
  const Eigen::Vector2d step = std::min(1.0, dt / tau) * (measured - t);
  const bool veto = e > 0.0;
  const bool roll_vetoed = veto && ((step.x() > 0.0 && load.left_share < e) ||
                                    (step.x() < 0.0 && load.left_share > 1.0 - e));
  const bool pitch_vetoed = veto && ((step.y() > 0.0 && load.front_share > 1.0 - e) ||
                                     (step.y() < 0.0 && load.front_share < e));
  if (!roll_vetoed) t.x() = std::clamp(t.x() + step.x(), -m, m);
  if (pitch && !pitch_vetoed) t.y() = std::clamp(t.y() + step.y(), -m, m);
}

bool SoleIsFlat(const SoleLoad& load, double flat_share) noexcept {
  if (!(flat_share > 0.0)) return true;
  return load.valid && load.left_share >= flat_share && load.left_share <= 1.0 - flat_share;
}

std::array<Eigen::Vector2d, 2> SoleTiltCorrection(const SoleTiltState& state, double deadband,
                                                  double max_tilt) noexcept {
  const double m = std::max(0.0, max_tilt);
  if (!(deadband > 0.0) || !std::isfinite(deadband)) {
    return {state.tilt[0].cwiseMax(-m).cwiseMin(m), state.tilt[1].cwiseMax(-m).cwiseMin(m)};
  }
  std::array<Eigen::Vector2d, 2> out;
  for (int a = 0; a < 2; ++a) {
    const double l = state.tilt[0][a];
    const double r = state.tilt[1][a];
    const double d = 0.5 * (l - r);
    const double c = 0.5 * (l + r);
    const double c_out = std::copysign(std::max(0.0, std::abs(c) - deadband), c);
    out[0][a] = std::clamp(c_out + d, -m, m);
    out[1][a] = std::clamp(c_out - d, -m, m);
  }
  return out;
}

void UpdateRatio(double sample, double weight, double tau, double max_change,
                 RatioEstimate* state) noexcept {
  if (!(tau > 0.0) || !(weight > 0.0) || !std::isfinite(sample)) return;
  const double lo = 1.0 - std::clamp(max_change, 0.0, 0.99);
  const double hi = 1.0 + std::clamp(max_change, 0.0, 0.99);
  const double s = std::clamp(sample, lo, hi);
  const double gain = std::min(1.0, weight / tau);
  state->ratio = std::clamp(state->ratio + gain * (s - state->ratio), lo, hi);
}

void AccumulateLateral(double expected_y, double measured_y, LateralSums* sums) noexcept {
  if (!std::isfinite(expected_y) || !std::isfinite(measured_y)) return;
  ++sums->n;
  sums->e += expected_y;
  sums->m += measured_y;
  sums->ee += expected_y * expected_y;
  sums->em += expected_y * measured_y;
}

double LateralSlope(const LateralSums& sums) noexcept {
  if (sums.n < kMinLateralCycles) return std::numeric_limits<double>::quiet_NaN();
  const double n = sums.n;
  const double mean_e = sums.e / n;
  const double var_e = sums.ee / n - mean_e * mean_e;
  if (!(var_e >= kMinLateralSwing * kMinLateralSwing)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return (sums.em / n - mean_e * sums.m / n) / var_e;
}

void UpdateRhythm(double slope, double weight, double tau, double min_tracking, double max_change,
                  RhythmState* state) noexcept {
  if (!(tau > 0.0) || !(weight > 0.0) || !std::isfinite(slope)) return;
  const double s = std::clamp(slope, -1.0, 2.0);
  state->tracking += std::min(1.0, weight / (kRhythmTrackingShare * tau)) * (s - state->tracking);
  const double low = std::clamp(min_tracking, 0.0, 1.0);
  const double high = 2.0 - low;
  const double gain = std::min(1.0, weight / tau);
  if (state->tracking < low) state->factor += gain * (low - state->tracking);
  if (state->tracking > high) state->factor -= gain * (state->tracking - high);
  state->factor = std::clamp(state->factor, 1.0, 1.0 + std::max(0.0, max_change));
}

double CapRhythmFactor(double factor, double nominal_duration, const Pose2& planned_speed,
                       const Pose2& requested_speed, const PlannerParams& limits) noexcept {
  double cap = factor;
  const auto bound = [&](double step_at_one, double max_step) {
    if (std::isfinite(step_at_one) && step_at_one > 0.0 && max_step > 0.0) {
      cap = std::min(cap, kRhythmStepMargin * max_step / step_at_one);
    }
  };
  const auto larger = [](double a, double b) {
    if (!std::isfinite(b)) return a;
    return std::abs(b) > std::abs(a) ? b : a;
  };
  const Pose2 v{larger(planned_speed.x, requested_speed.x),
                larger(planned_speed.y, requested_speed.y),
                larger(planned_speed.theta, requested_speed.theta)};
  if (std::abs(v.theta) > kRhythmMaxTurnRate) return 1.0;
  const Pose2 step = planner::StepOfSpeed(v, nominal_duration, nominal_duration);
  bound(std::abs(step.x), v.x >= 0.0 ? limits.max_step_forward : limits.max_step_backward);
  bound(std::abs(step.y), limits.max_step_sideways);
  bound(std::abs(step.theta), limits.max_step_turn);
  return std::max(1.0, cap);
}

double HeatReliefTarget(double hottest_c, double start_c, double full_c,
                        double max_raise) noexcept {
  if (!std::isfinite(hottest_c) || !(max_raise > 0.0) || !(full_c > start_c)) return 0.0;
  return max_raise * std::clamp((hottest_c - start_c) / (full_c - start_c), 0.0, 1.0);
}

void UpdateHeatRelief(double hottest_c, double dt, double start_c, double full_c, double max_raise,
                      HeatReliefState* state) noexcept {
  if (!(dt > 0.0)) return;
  const double target = HeatReliefTarget(hottest_c, start_c, full_c, max_raise);
  const double step = kHeatReliefRate * dt;
  state->raise_m += std::clamp(target - state->raise_m, -step, step);
}

double HottestKnee(const LolaJointArray& temperature_c) noexcept {
  double hottest = std::numeric_limits<double>::quiet_NaN();
  for (const Joint j : {Joint::kLKneePitch, Joint::kRKneePitch}) {
    const double t = temperature_c[Index(j)];
    // a plausible winding temperature only (a garbled value cannot raise the stance anyway: the
    // raise is bounded by max_raise)
    if (std::isfinite(t) && t > -50.0 && t < 200.0 && !(t <= hottest)) hottest = t;
  }
  return hottest;
}

}  // namespace lipmwalk::observer
