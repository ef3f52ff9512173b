#include "core/odometry/heading_hold.h"

#include <algorithm>
#include <cmath>

namespace lipmwalk::odometry {

double HeadingHoldTurn(double gain, bool speed_mode, bool walking, const Pose2& requested,
                       double heading, HeadingHoldState* state) {
  const bool straight = std::abs(requested.theta) < kMinRequestedTurn &&
                        std::hypot(requested.x, requested.y) >= kMinRequestedSpeed;
  if (!(gain > 0.0) || !speed_mode || !walking || !straight || !std::isfinite(heading)) {
    state->holding = false;
    return requested.theta;
  }
  if (!state->holding) {
    state->holding = true;
    state->heading = heading;
  }
  const double turn = gain * WrapAngle(state->heading - heading);
  return std::clamp(turn, -kMaxHoldTurnRate, kMaxHoldTurnRate);
}

}  // namespace lipmwalk::odometry
