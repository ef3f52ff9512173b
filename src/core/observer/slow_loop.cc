#include "core/observer/slow_loop.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lipmwalk::observer {

void UpdateComOffset(const Eigen::Vector2d& residual, double dt, double tau, double max_offset,
                     ComOffsetState* state) noexcept {
  if (!(tau > 0.0) || !(dt > 0.0) || !residual.allFinite()) return;
  const double gain = std::min(1.0, dt / tau);
  const double m = std::max(0.0, max_offset);
  state->offset = (state->offset + gain * residual).cwiseMax(-m).cwiseMin(m);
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
