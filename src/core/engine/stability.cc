#include "core/engine/stability.h"

#include <cmath>
#include <limits>

namespace lipmwalk::engine {

double TorsoTilt(const StabilityInput& in) noexcept {
  if (!in.imu_valid || !std::isfinite(in.roll) || !std::isfinite(in.pitch) ||
      !std::isfinite(in.pitch_held)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return std::hypot(in.roll, in.pitch - in.pitch_held);
}

Stability ClassifyStability(const StabilityInput& in) noexcept {
  const double tilt = TorsoTilt(in);  // NaN: unknown, the CoM error alone decides
  if (tilt > kFallenTiltRad) return Stability::kFallen;
  const bool com_far =
      in.joints_valid && in.com_error.allFinite() && in.com_error.norm() > kUnstableComErrorM;
  return tilt > kUnstableTiltRad || com_far ? Stability::kUnstable : Stability::kStable;
}

}  // namespace lipmwalk::engine
