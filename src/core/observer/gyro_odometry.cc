#include "core/observer/gyro_odometry.h"

#include <algorithm>
#include <cmath>

namespace lipmwalk::observer {

double CalcVerticalYawRate(const std::array<double, 3>& gyroscope, double roll, double pitch) {
  const double sr = std::sin(roll), cr = std::cos(roll);
  const double sp = std::sin(pitch), cp = std::cos(pitch);
  return -sp * gyroscope[0] + sr * cp * gyroscope[1] + cr * cp * gyroscope[2];
}

void UpdateGyroYaw(const std::array<double, 3>& gyroscope, double roll, double pitch, double dt,
                   bool valid, bool standing, double bias_time_constant, GyroYawState* state) {
  if (!valid) {
    state->step_valid = false;
    return;
  }
  const double rate = CalcVerticalYawRate(gyroscope, roll, pitch);
  if (standing) {
    const int window = std::max(1, static_cast<int>(std::lround(bias_time_constant / dt)));
    state->bias_samples = std::min(state->bias_samples + 1, window);
    state->bias += (rate - state->bias) / state->bias_samples;
    return;
  }
  state->step_yaw += (rate - state->bias) * dt;
}

void StartGyroStep(GyroYawState* state) {
  state->step_yaw = 0.0;
  state->step_valid = true;
}

double TakeStepYaw(double commanded, double max_deviation, GyroYawState* state, bool* used_gyro) {
  const bool ok = state->step_valid && std::abs(state->step_yaw - commanded) <= max_deviation;
  const double yaw = ok ? state->step_yaw : commanded;
  if (used_gyro != nullptr) *used_gyro = ok;
  StartGyroStep(state);
  return yaw;
}

}  // namespace lipmwalk::observer
