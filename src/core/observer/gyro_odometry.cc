#include "core/observer/gyro_odometry.h"

#include <algorithm>
#include <cmath>

namespace lipmwalk::observer {
namespace {

constexpr double kMaxPitch = 1.2;  // [rad]: beyond it 1 / cos θ grows without bound (a fall)

void Initialize(GyroYawState* state) {
  if (state->initialized) return;
  state->initialized = true;
  state->bias_var = kInitialBiasStd * kInitialBiasStd;
}

}  // namespace

double CalcHeadingRate(const std::array<double, 3>& gyroscope, double roll, double pitch) {
  const double p = std::clamp(pitch, -kMaxPitch, kMaxPitch);
  return (std::sin(roll) * gyroscope[1] + std::cos(roll) * gyroscope[2]) / std::cos(p);
}

double CalcVerticalYawRate(const std::array<double, 3>& gyroscope, double roll, double pitch) {
  const double sr = std::sin(roll), cr = std::cos(roll);
  const double sp = std::sin(pitch), cp = std::cos(pitch);
  return -sp * gyroscope[0] + sr * cp * gyroscope[1] + cr * cp * gyroscope[2];
}

double UpdateGyroYaw(const std::array<double, 3>& gyroscope, double roll, double pitch, double dt,
                     bool valid, GyroMotion motion, const GyroBiasParams& params,
                     GyroYawState* state) {
  Initialize(state);
  if (!valid) {
    state->step_valid = false;
    state->has_last_tilt = false;
    return 0.0;
  }
  // the gyro's rate is the mean over the cycle, the tilt is the cycle's end: the rate is taken
  // at the mid tilt (the mean of the last frame's and this one's)
  const double mid_roll = state->has_last_tilt ? 0.5 * (roll + state->last_roll) : roll;
  const double mid_pitch = state->has_last_tilt ? 0.5 * (pitch + state->last_pitch) : pitch;
  state->last_roll = roll;
  state->last_pitch = pitch;
  state->has_last_tilt = true;
  const double rate = CalcHeadingRate(gyroscope, mid_roll, mid_pitch);
  if (motion == GyroMotion::kStanding) {
    state->still_time += dt;
    // before the first walk there is no walk's tail to wait for
    const bool settled = !state->walked || state->still_time >= params.settle_time;
    const bool still = std::abs(rate - state->bias) <= params.max_still_rate;
    if (settled && still) {
      const int window =
          std::max(1, static_cast<int>(std::lround(params.stand_time_constant / dt)));
      state->bias_samples = std::min(state->bias_samples + 1, window);
      const double n = state->bias_samples;
      const double delta = rate - state->bias;
      state->bias += delta / n;
      // Welford's running variance about the mean, over the same window
      state->rate_var += (delta * (rate - state->bias) - state->rate_var) / n;
      // the mean of n frames: var / n, never above the prior (one frame says little)
      state->bias_var =
          std::min(kInitialBiasStd * kInitialBiasStd, std::max(state->rate_var, 1e-12) / n);
      // the new frame replaces 1/n of the estimate: its error keeps (1 − 1/n) of its
      // correlation with the error the heading already carries
      state->bias_walk_time *= 1.0 - 1.0 / n;
      return 0.0;
    }
    return (rate - state->bias) * dt;  // the walk's tail, or the robot being turned
  }
  state->still_time = 0.0;
  state->walked = true;
  if (motion != GyroMotion::kWalkingInPlace) state->step_in_place = false;
  state->step_yaw += (rate - state->bias) * dt;
  state->step_raw += rate * dt;
  state->step_time += dt;
  return 0.0;
}

void StartGyroStep(GyroYawState* state) {
  Initialize(state);
  state->step_yaw = 0.0;
  state->step_raw = 0.0;
  state->step_time = 0.0;
  state->step_valid = true;
  state->step_in_place = true;
}

GyroStep TakeGyroStep(double dt, const GyroBiasParams& params, GyroYawState* state) {
  Initialize(state);
  GyroStep step;
  step.valid = state->step_valid && state->step_time > 0.0;
  step.yaw = state->step_yaw;
  step.duration = state->step_time;
  const double T = state->step_time;
  const double t = state->bias_walk_time;
  step.var = state->bias_var * ((t + T) * (t + T) - t * t) + state->rate_var * dt * T;
  step.step_var = state->bias_var * T * T + state->rate_var * dt * T;
  state->bias_walk_time += T;
  state->in_place_steps = step.valid && state->step_in_place ? state->in_place_steps + 1 : 0;
  const double mean = T > 0.0 ? state->step_raw / T : 0.0;
  if (state->in_place_steps >= kMinInPlaceSteps && T > 0.0 &&
      std::abs(mean - state->bias) <= params.max_still_rate) {
    // walking in place the torso does not turn: the phase's mean rate is the bias (and the
    // soles' creep), a running mean over walk_time_constant
    const double w = std::min(1.0, T / std::max(T, params.walk_time_constant));
    const double mean_var = state->rate_var * dt / T;
    state->bias += w * (mean - state->bias);
    state->bias_var = (1.0 - w) * (1.0 - w) * state->bias_var + w * w * mean_var;
    state->bias_walk_time *= 1.0 - w;
  }
  StartGyroStep(state);
  return step;
}

double TakeStepYaw(double commanded, double max_deviation, GyroYawState* state, bool* used_gyro) {
  const bool ok = state->step_valid && std::abs(state->step_yaw - commanded) <= max_deviation;
  const double yaw = ok ? state->step_yaw : commanded;
  if (used_gyro != nullptr) *used_gyro = ok;
  StartGyroStep(state);
  return yaw;
}

}  // namespace lipmwalk::observer
