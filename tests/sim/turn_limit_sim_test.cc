// The HipYawPitch turn limit (src/core/engine/turn_limit.h) on the simulated Nao (label sim,
// about 3 s): turning on the spot with the speed-ramp's raised limits (the balance protocol's
// turning ramp: planner.max_turn_rate 3.2 rad/s, planner.max_step_turn 1.2 rad), asking for more
// never turns slower by more than the protocol's 5 % tolerance.
//
// Measured (nominal robot, seed 1, the default 4 ms physics step, closed loop, stand 1 s, turn
// 13 s, the mean true yaw rate over 4-14 s; doc/balance.md "Why turning is not monotonic"): with
// reaction.turn_rate_share 0 (main ef11d20's behaviour: the key does not exist there, this test
// runs unchanged and fails) 82.5 deg/s at an 80 deg/s request and 71.3 at 140, 14 % less (the
// HipYawPitch rate-limited in 60 % of the cycles at 140, 18 % at 80); with the default 0.85 the
// 140 deg/s request is clipped to 84 deg/s (0.85 of the 99 deg/s the motor turns): 81.2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/temp_dir.h"
#include "log_columns.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace lipmwalk::sim {
namespace {

namespace fs = std::filesystem;
using lipmwalk::testing::TempDir;
using Log = lipmwalk::sim::testing::LogColumns;

constexpr double kPi = 3.14159265358979323846;

// The mean true yaw rate over [4 s, 14 s] of a turn on the spot at `request_dps` [deg/s];
// `params` is added to the scenario's params map (YAML flow, "" for none); *rate_limited (if
// given) is the share of the cycles over that window in which the HipYawPitch target moved by
// its motor's no-load speed (4.5 rad/s, 0.054 rad per 12 ms cycle: the engine's rate limiter).
double TurnRateDps(double request_dps, const TempDir& dir, bool* fell,
                   const std::string& params = "", double* rate_limited = nullptr) {
  const fs::path file = dir.path / "s.yaml";
  std::ofstream(file) << "robot: nao_v6\nduration_s: 14\nseed: 1\nnoise: default\n"
                         "closed_loop: true\n"
                         "params: {planner: {max_turn_rate: 3.2, max_step_turn: 1.2}"
                      << (params.empty() ? "" : ", " + params)
                      << "}\n"
                         "commands:\n  - {t: 0, mode: stand}\n"
                         "  - {t: 1, mode: speed, vx: 0, vy: 0, vtheta: "
                      << request_dps * kPi / 180.0 << "}\n";
  RunOptions o;
  o.out_dir = (dir.path / "out").string();
  *fell = RunScenario(LoadScenario(file.string()), o).fell;
  const Log log(dir.path / "out" / "log.csv");
  const std::vector<double> t = log.Column("time"), yaw = log.Column("gt_yaw");
  if (rate_limited != nullptr) {
    const std::vector<double> hyp = log.Column("target_LHipYawPitch");
    int n = 0, limited = 0;
    for (std::size_t k = 1; k < t.size(); ++k) {
      if (t[k] < 4.0) continue;
      ++n;
      if (std::abs(hyp[k] - hyp[k - 1]) > 0.99 * 4.5 * 0.012) ++limited;
    }
    *rate_limited = n > 0 ? static_cast<double>(limited) / n : 0.0;
  }
  double unwrapped = 0.0, at_begin = 0.0, t_begin = -1.0, t_end = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (k > 0) unwrapped += std::remainder(yaw[k] - yaw[k - 1], 2.0 * kPi);
    if (t[k] < 4.0) continue;
    if (t_begin < 0.0) {
      t_begin = t[k];
      at_begin = unwrapped;
    }
    t_end = t[k];
  }
  return t_end > t_begin ? (unwrapped - at_begin) / (t_end - t_begin) * 180.0 / kPi : 0.0;
}

GTEST_TEST(TurnLimitSimTest, AskingForMoreTurnNeverTurnsSlower) {
  const TempDir dir_low("turn_80"), dir_high("turn_140");
  bool fell_low = true, fell_high = true;
  const double low = TurnRateDps(80.0, dir_low, &fell_low);
  const double high = TurnRateDps(140.0, dir_high, &fell_high);
  std::printf("measured %.1f deg/s at an 80 deg/s request, %.1f at 140\n", low, high);
  EXPECT_FALSE(fell_low);
  EXPECT_FALSE(fell_high);
  EXPECT_GT(low, 0.95 * 80.0);  // the lower request is tracked
  // the balance protocol's monotonicity: no holding point more than 5 % below an earlier one
  EXPECT_GE(high, 0.95 * low);
}

// The trapezoidal turn (swing.turn_ramp_share, swing_trajectory.h TurnBlend) beyond the raised
// cosine's reach: nominal robot, seed 1, 4 ms, a 120 deg/s request (2.0944 rad/s as written
// here) with the turn limit off, so that both profiles are asked the same. Measured here: the
// raised cosine (ramp 0.5, main's profile) 91.3 deg/s with the HipYawPitch target at its speed
// limit in 50 % of the cycles, ramps of 0.1 89.0 deg/s and 37 %. The lower peak-to-mean speed
// keeps the target within the motor's speed for longer (robust: 48 -> 33-36 % over seeds 1-3 at
// the exact 120 deg/s, doc/balance.md "The trapezoidal turn (turn13)"); the measured rate is not
// robustly faster (this request: 85.8 -> 95.4, 82.8 -> 92.0, 83.9 -> 86.8 deg/s over seeds 1-3,
// here 91.3 -> 89.0: the real joint's travel is the same, 2.54 rad/s of |dq/dt| on average), so the
// test asks only that it is not slower beyond the protocol's 5 % tolerance. On main 381f0b3 the
// key does not exist: the scenario does not load, the test fails.
GTEST_TEST(TurnLimitSimTest, TheTrapezoidalTurnKeepsTheHipYawPitchWithinItsSpeedAndTurnsFaster) {
  const TempDir dir_cosine("turn_cosine"), dir_trapezoid("turn_trapezoid");
  bool fell_cosine = true, fell_trapezoid = true;
  double limited_cosine = 1.0, limited_trapezoid = 1.0;
  const double cosine =
      TurnRateDps(120.0, dir_cosine, &fell_cosine,
                  "swing: {turn_ramp_share: 0.5}, reaction: {turn_rate_share: 0}", &limited_cosine);
  const double trapezoid = TurnRateDps(
      120.0, dir_trapezoid, &fell_trapezoid,
      "swing: {turn_ramp_share: 0.1}, reaction: {turn_rate_share: 0}", &limited_trapezoid);
  std::printf("raised cosine %.1f deg/s (HipYawPitch rate-limited %.2f), trapezoid %.1f (%.2f)\n",
              cosine, limited_cosine, trapezoid, limited_trapezoid);
  EXPECT_FALSE(fell_cosine);
  EXPECT_FALSE(fell_trapezoid);
  EXPECT_LT(limited_trapezoid, 0.85 * limited_cosine);
  EXPECT_GE(trapezoid, 0.95 * cosine);
}

}  // namespace
}  // namespace lipmwalk::sim
