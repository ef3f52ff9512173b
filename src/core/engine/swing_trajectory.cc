#include "core/engine/swing_trajectory.h"

#include <algorithm>
#include <cmath>

namespace lipmwalk::engine {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

double Blend(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return 0.5 - 0.5 * std::cos(kPi * u);
}

double LiftProfile(double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return 0.5 - 0.5 * std::cos(2.0 * kPi * u);
}

double MoveProfile(double u, double move_delay) {
  const double span = 1.0 - 2.0 * move_delay;
  return span > 1e-6 ? Blend((u - move_delay) / span) : (u < 0.5 ? 0.0 : 1.0);
}

double TurnPeakToMean(double ramp) {
  if (!(ramp < 0.5)) return 0.5 * kPi;  // the raised cosine (and NaN)
  const double r = std::max(ramp, kMinTurnRamp);
  return 1.0 / (1.0 - 2.0 * r * (1.0 - 2.0 / kPi));
}

double TurnRampForPeakToMean(double peak_to_mean) {
  if (!(peak_to_mean < 0.5 * kPi)) return 0.5;
  const double r = (1.0 - 1.0 / std::max(peak_to_mean, 1.0)) / (2.0 * (1.0 - 2.0 / kPi));
  return std::clamp(r, kMinTurnRamp, 0.5);
}

double TurnBlend(double s, double ramp) {
  if (!(ramp < 0.5)) return Blend(s);
  s = std::clamp(s, 0.0, 1.0);
  const double r = std::max(ramp, kMinTurnRamp);
  const double v = TurnPeakToMean(r);
  const double ramp_travel = v * 2.0 * r / kPi;  // P(r)
  auto rising = [&](double x) {                  // P on [0, 1/2]
    return x <= r ? ramp_travel * (1.0 - std::cos(0.5 * kPi * x / r)) : ramp_travel + v * (x - r);
  };
  return s <= 0.5 ? rising(s) : 1.0 - rising(1.0 - s);
}

double TurnProfile(double u, const TurnWindow& window) {
  const double span = window.end - window.begin;
  return span > 1e-6 ? TurnBlend((u - window.begin) / span, window.ramp)
                     : (u < window.begin ? 0.0 : 1.0);
}

double MeanTurnProgress(const TurnWindow& window) {
  // the blend is point-symmetric about the window's middle (any ramp): its mean over the window
  // is 1/2, and it is 1 after the window
  return 1.0 - 0.5 * (window.begin + window.end);
}

TurnWindow WidestTurnWindow(const SwingParams& params) {
  TurnWindow w;
  w.begin = std::clamp(params.turn_delay, 0.0, 0.9);
  w.end = std::max(w.begin + 0.05, 1.0 - params.move_delay);
  w.ramp = params.turn_ramp_share;
  return w;
}

TurnWindow CalcTurnWindow(const SwingParams& params, double rotation, double duration,
                          double hip_speed, double yaw_per_hip_angle) {
  const TurnWindow widest = WidestTurnWindow(params);
  TurnWindow w;  // the raised cosine (ramp 0.5)
  w.begin = widest.begin;
  const double last = widest.end;
  double span = params.turn_end - w.begin;
  const double speed = params.turn_speed_share * hip_speed;
  // the window's span times its peak-to-mean ratio that keeps the peak speed within `speed`
  double needed = 0.0;
  if (duration > 0.0 && speed > 0.0 && yaw_per_hip_angle > 0.0) {
    const double travel = std::abs(rotation) / yaw_per_hip_angle;  // HipYawPitch [rad]
    needed = travel / (speed * duration);
    span = std::max(span, TurnPeakToMean(w.ramp) * needed);
  }
  w.end = std::clamp(w.begin + span, w.begin + 0.05, last);
  // beyond the widest window's raised cosine: the longest ramps whose peak fits, no shorter than
  // swing.turn_ramp_share (then the rate limiter slows the joint)
  const double width = w.end - w.begin;
  if (widest.ramp < 0.5 && needed > 0.0 && TurnPeakToMean(w.ramp) * needed > width) {
    w.ramp = std::max(widest.ramp, TurnRampForPeakToMean(width / needed));
  }
  return w;
}

SolePose CalcSwingPose(double u, const Pose2& start, const Pose2& target, double height,
                       double outward, double outward_sign, double pitch, double move_delay,
                       const TurnWindow& turn) {
  const double b = MoveProfile(u, move_delay);
  const double l = LiftProfile(u);
  SolePose p;
  p.x = start.x + b * (target.x - start.x);
  p.y = start.y + b * (target.y - start.y) + outward_sign * outward * l;
  p.z = height * l;
  p.yaw = start.theta + TurnProfile(u, turn) * WrapAngle(target.theta - start.theta);
  p.pitch = pitch * l;
  return p;
}

void EvalSwingCorrection(const SwingCorrection& c, double u, double offset[3]) {
  offset[0] = offset[1] = offset[2] = 0.0;
  if (!c.active || u < c.u0) return;
  const double L = c.u1 - c.u0;
  const double s = std::min(1.0, (u - c.u0) / L);
  const double h00 = (2.0 * s - 3.0) * s * s + 1.0;  // 2s^3 - 3s^2 + 1
  const double h10 = ((s - 2.0) * s + 1.0) * s;      // s^3 - 2s^2 + s
  for (int i = 0; i < 3; ++i) offset[i] = h00 * c.p0[i] + h10 * L * c.m0[i];
  offset[2] += c.lift * LiftProfile(s);
}

void EvalSwingCorrectionSlope(const SwingCorrection& c, double u, double slope[3]) {
  slope[0] = slope[1] = slope[2] = 0.0;
  if (!c.active) return;
  const double L = c.u1 - c.u0;
  const double s = std::clamp((u - c.u0) / L, 0.0, 1.0);
  if (u < c.u0) return;
  const double d00 = 6.0 * s * (s - 1.0);        // d h00 / ds
  const double d10 = (3.0 * s - 4.0) * s + 1.0;  // d h10 / ds
  for (int i = 0; i < 3; ++i) slope[i] = (d00 * c.p0[i]) / L + d10 * c.m0[i];
  slope[2] += c.lift * kPi * std::sin(2.0 * kPi * s) / L;
}

SwingCorrection StartSwingCorrection(double u0, const double p_old[3], const double dp_old[3],
                                     const double b_new[3], const double db_new[3], double rate_old,
                                     double rate_new, double lift) {
  SwingCorrection c;
  if (!(u0 < 1.0) || !(rate_old > 0.0) || !(rate_new > 0.0)) return c;
  c.active = true;
  c.u0 = std::max(0.0, u0);
  for (int i = 0; i < 3; ++i) {
    c.p0[i] = p_old[i] - b_new[i];
    c.m0[i] = dp_old[i] * rate_old / rate_new - db_new[i];
  }
  c.lift = lift;
  return c;
}

}  // namespace lipmwalk::engine
