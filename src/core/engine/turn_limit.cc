#include "core/engine/turn_limit.h"

#include <algorithm>
#include <cmath>

#include "core/engine/swing_trajectory.h"

namespace lipmwalk::engine {
double HipTurnRate(const SwingParams& swing, double hip_speed, double yaw_per_hip_angle) noexcept {
  const TurnWindow widest = WidestTurnWindow(swing);
  const double w_max = widest.end - widest.begin;
  // θ_max / (2 T) with θ_max = w_max T share hip_speed yaw_per_hip_angle / (peak / mean)
  const double rate = w_max * swing.turn_speed_share * hip_speed * yaw_per_hip_angle /
                      (2.0 * TurnPeakToMean(widest.ramp));
  return std::isfinite(rate) && rate > 0.0 && hip_speed > 0.0 && yaw_per_hip_angle > 0.0 ? rate
                                                                                         : 0.0;
}

double ClipTurnRate(double theta_rate, double share, double hip_turn_rate) noexcept {
  if (!(share > 0.0) || !(hip_turn_rate > 0.0) || !std::isfinite(theta_rate)) return theta_rate;
  const double limit = share * hip_turn_rate;
  return std::clamp(theta_rate, -limit, limit);
}

}  // namespace lipmwalk::engine
