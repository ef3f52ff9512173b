#include "core/observer/slow_loop.h"

#include <algorithm>
#include <cmath>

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

}  // namespace lipmwalk::observer
