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

// The mean true yaw rate over [4 s, 14 s] of a turn on the spot at `request_dps` [deg/s].
double TurnRateDps(double request_dps, const TempDir& dir, bool* fell) {
  const fs::path file = dir.path / "s.yaml";
  std::ofstream(file) << "robot: nao_v6\nduration_s: 14\nseed: 1\nnoise: default\n"
                         "closed_loop: true\n"
                         "params: {planner: {max_turn_rate: 3.2, max_step_turn: 1.2}}\n"
                         "commands:\n  - {t: 0, mode: stand}\n"
                         "  - {t: 1, mode: speed, vx: 0, vy: 0, vtheta: "
                      << request_dps * kPi / 180.0 << "}\n";
  RunOptions o;
  o.out_dir = (dir.path / "out").string();
  *fell = RunScenario(LoadScenario(file.string()), o).fell;
  const Log log(dir.path / "out" / "log.csv");
  const std::vector<double> t = log.Column("time"), yaw = log.Column("gt_yaw");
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

}  // namespace
}  // namespace lipmwalk::sim
