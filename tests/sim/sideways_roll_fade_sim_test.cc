// The torso roll's fade over the soles' spread (body_motion.torso_roll_fade_spread,
// src/core/engine/posture.h) on the simulated Nao (label sim, about 2 s): walking sideways at
// 0.16 m/s with the balance protocol's raised sideways limits (planner.max_speed_sideways
// 0.24 m/s, max_step_sideways 0.15 m: the ramp's), the nominal robot holds the walk with the fade
// and walks faster sideways than the 0.118 m/s maximum it reached without it.
//
// Measured (nominal robot, seeds 1 and 2, the default 4 ms physics step, closed loop, stand 1 s,
// walk 13 s, the mean true y speed over 4-14 s; doc/balance.md "What limits the maxima"): with
// the fade off (90c1194's behaviour: the keys do not exist there, so this test fails) the robot
// falls 3.1 s into the walk (seed 1), its torso rolling -0.29..+0.12 rad and a joint target
// rate-limited in 41 % of the cycles from 1.7 to 3.9 s; with the fade from 5 cm beyond the stance
// width over 4 cm it holds, 0.151 m/s (seeds 1 and 2).
//
// The torso roll's speed limit (body_motion.max_torso_roll_rate, posture.h LimitTorsoRollRate;
// doc/balance.md "The torso roll's speed") with the fade, as config/ablations/torso_roll_rate.yaml
// sets them (both off by default): walking backward and sideways at the planner's limit (the
// (−0.155, ±0.085) m/s requests of walk_scenarios_test's RequestsAtTheLimitsDoNotFall) with the
// model alone, the robot holds, its true torso roll stays within 0.125 rad from 4 s on and it
// walks more than 0.075 m/s sideways. Measured (4 ms, open loop, seed 1, over 4-12 s): on main
// 381f0b3 (neither; the keys do not exist there, so this test fails) the true roll swings to
// 0.146 / 0.143 rad, the sideways speed is 0.056 / 0.054 m/s and the feet's weight transfer lags
// the planned support change by 48-60 ms; with the limit (1.0 rad/s) and the fade: 0.100 / 0.101
// rad, 0.097 / 0.096 m/s, 0-12 ms. The fade on without the limit falls at 8.5 / 5.8 s.
#include <gtest/gtest.h>

#include <algorithm>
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

// The mean true y speed over [4 s, 14 s] of a sideways walk at 0.16 m/s [m/s].
double SidewaysSpeed(int seed, const TempDir& dir, bool* fell) {
  const fs::path file = dir.path / "s.yaml";
  std::ofstream(file) << "robot: nao_v6\nduration_s: 14\nseed: " << seed
                      << "\nnoise: default\nclosed_loop: true\n"
                         "params: {planner: {max_speed_sideways: 0.24, max_step_sideways: 0.15}, "
                         "body_motion: {torso_roll_planned: false, torso_roll_fade_spread: 0.04, "
                         "torso_roll_fade_start: 0.05}}\n"
                         "commands:\n  - {t: 0, mode: stand}\n"
                         "  - {t: 1, mode: speed, vx: 0, vy: 0.16, vtheta: 0}\n";
  RunOptions o;
  o.out_dir = (dir.path / "out").string();
  *fell = RunScenario(LoadScenario(file.string()), o).fell;
  const Log log(dir.path / "out" / "log.csv");
  const std::vector<double> t = log.Column("time"), y = log.Column("gt_y");
  std::size_t begin = 0;
  while (begin < t.size() && t[begin] < 4.0) ++begin;
  if (begin + 1 >= t.size()) return 0.0;
  return (y.back() - y[begin]) / (t.back() - t[begin]);
}

GTEST_TEST(SidewaysRollFadeSimTest, NominalRobotHoldsTheSidewaysSpeedItFellAt) {
  for (const int seed : {1, 2}) {
    const TempDir dir("sideways_" + std::to_string(seed));
    bool fell = true;
    const double v = SidewaysSpeed(seed, dir, &fell);
    std::printf("seed %d: %.3f m/s at a 0.16 m/s request, %s\n", seed, v, fell ? "fell" : "held");
    EXPECT_FALSE(fell) << seed;
    // above the 0.118 m/s the nominal robot's sideways ramp reached without the fade
    EXPECT_GT(v, 0.13) << seed;
  }
}

// The open-loop walk at (vx, vy) m/s with the roll's speed limit and fade: whether it fell, the
// largest true |torso roll| from 4 s to the end [rad] and the mean true y speed over that window
// [m/s].
struct DiagonalResult {
  bool fell = true;
  double max_roll = 0.0;
  double speed_y = 0.0;
};
DiagonalResult WalkDiagonal(double vx, double vy, const TempDir& dir) {
  const fs::path file = dir.path / "d.yaml";
  std::ofstream(file) << "robot: nao_v6\nduration_s: 12\nseed: 1\nnoise: default\n"
                         "closed_loop: false\nparams: {body_motion: {torso_roll_planned: false, "
                         "max_torso_roll_rate: 1.0, "
                         "torso_roll_fade_spread: 0.04, torso_roll_fade_start: 0.05}}\n"
                         "commands:\n  - {t: 0, mode: stand}\n"
                         "  - {t: 1, mode: speed, vx: "
                      << vx << ", vy: " << vy << ", vtheta: 0}\n";
  RunOptions o;
  o.out_dir = (dir.path / "out").string();
  DiagonalResult r;
  r.fell = RunScenario(LoadScenario(file.string()), o).fell;
  const Log log(dir.path / "out" / "log.csv");
  const std::vector<double> t = log.Column("time"), y = log.Column("gt_y"),
                            roll = log.Column("gt_roll");
  std::size_t begin = 0;
  while (begin < t.size() && t[begin] < 4.0) ++begin;
  if (begin + 1 >= t.size()) return r;
  for (std::size_t i = begin; i < t.size(); ++i)
    r.max_roll = std::max(r.max_roll, std::abs(roll[i]));
  r.speed_y = (y.back() - y[begin]) / (t.back() - t[begin]);
  return r;
}

GTEST_TEST(SidewaysRollFadeSimTest, RollSpeedLimitKeepsTheBackwardDiagonalFromRocking) {
  for (const double vy : {-0.085, 0.085}) {
    const TempDir dir("diagonal_" + std::to_string(vy > 0 ? 1 : 2));
    const DiagonalResult r = WalkDiagonal(-0.155, vy, dir);
    std::printf("(-0.155, %.3f) m/s open loop: %s, true torso roll up to %.3f rad, y %.3f m/s\n",
                vy, r.fell ? "fell" : "held", r.max_roll, r.speed_y);
    EXPECT_FALSE(r.fell) << vy;
    EXPECT_LT(r.max_roll, 0.125) << vy;
    EXPECT_GT(std::abs(r.speed_y), 0.075) << vy;
  }
}

// The planned roll (body_motion.torso_roll_planned, posture.h PlannedTorsoRoll; off by default;
// doc/balance.md "(roll14)") with short ramps (torso_roll_ramp_share 0.12: the roll stays on the
// support side until the support change and switches there) gives the open loop margin at the
// planner's limits: side13's grid, the 12 requests of walk_scenarios_test's
// RequestsAtTheLimitsDoNotFall (walk_forward.yaml: stand 1 s, walk to 12 s, open loop, seed 1:
// the open loop's motion does not depend on the seed) each under 5 variants of the roll (as it
// is; its clip max_torso_roll 0.07 or 0.09 rad, ±12 %; its gain torso_roll_per_com_offset 5 or
// 7 rad/m): fewer of the 60 walks fall than with the paper's roll. Measured (4 ms): the paper's
// roll 4 of 60 (the diagonals (0.21, 0.085) and (−0.155, −0.085) under the variants), the planned
// roll 1 (the raised-cosine ramps first tried: 0; over 13 variants, clip 0.06-0.10 rad by 0.005
// and gain 4, 5, 7, 8: 15 of 156 against 1;
// ramps 0.15-0.2: 4 of 60, 0.5 (the sine): 3). On main 6fa5482 the keys do not exist: this test
// fails. The closed loop measures worse with it (doc/balance.md), which is why it is off.
int LimitRequestFalls(const std::string& roll, const TempDir& dir) {
  const double requests[12][3] = {{0.30, 0.0, 0.0},   {-0.22, 0.0, 0.0},     {0.0, 0.12, 0.0},
                                  {0.0, -0.12, 0.0},  {0.0, 0.0, 1.6},       {0.0, 0.0, -1.6},
                                  {0.21, 0.085, 0.0}, {-0.155, -0.085, 0.0}, {0.30, 0.0, 1.6},
                                  {0.25, 0.1, -1.0},  {-0.2, 0.05, 1.0},     {0.0, 0.1, 1.2}};
  const char* variants[5] = {"", ", max_torso_roll: 0.07", ", max_torso_roll: 0.09",
                             ", torso_roll_per_com_offset: 5.0",
                             ", torso_roll_per_com_offset: 7.0"};
  int falls = 0;
  for (const char* variant : variants) {
    for (const auto& v : requests) {
      const fs::path file = dir.path / "g.yaml";
      std::ofstream(file) << "robot: nao_v6\nduration_s: 12\nseed: 1\nnoise: default\n"
                             "closed_loop: false\nparams: {body_motion: {"
                          << roll << variant
                          << "}}\ncommands:\n  - {t: 0, mode: stand}\n  - {t: 1, mode: speed, vx: "
                          << v[0] << ", vy: " << v[1] << ", vtheta: " << v[2] << "}\n";
      RunOptions o;
      o.write_files = false;
      o.write_timing = false;
      const RunResult r = RunScenario(LoadScenario(file.string()), o);
      if (!r.fell) continue;
      ++falls;
      std::printf("%s%s: (%.3f, %.3f, %.2f) fell at %.1f s\n", roll.c_str(), variant, v[0], v[1],
                  v[2], r.fall_time_s);
    }
  }
  return falls;
}

GTEST_TEST(SidewaysRollFadeSimTest, PlannedRollWithShortRampsHoldsMoreLimitRequests) {
  const TempDir dir("planned_roll_grid");
  const int paper = LimitRequestFalls("torso_roll_planned: false", dir);
  const int planned =
      LimitRequestFalls("torso_roll_planned: true, torso_roll_ramp_share: 0.12", dir);
  std::printf(
      "limit requests x roll variants, open loop: %d of 60 fell with the paper's roll, %d "
      "with the planned roll\n",
      paper, planned);
  EXPECT_LT(planned, paper);
}

}  // namespace
}  // namespace lipmwalk::sim
