// The capture step backward (src/core/engine/capture_step.h) on the simulated Nao (label sim,
// about 1 s): a backward push on the spot that the closed loop does not hold without it is held
// with it, the capture foot landing behind the other one.
//
// Nominal robot, seed 1, the default physics step (4 ms), stepping on the spot, a push of 0.1 s
// towards -x at phase 0.5 of a left support phase, closed loop. Scanned in steps of 0.0625 N s
// (doc/balance.md "The capture step"): main ef11d20 and this engine with capture.step off hold up
// to 1.50 N s and fall from 1.5625 N s on (up to 1.875); with the capture step of
// config/ablations/capture_step.yaml (gain 0.4 on the deviation, the faster swing, 20 mm extra
// lift) every push from 1.375 to 1.6875 N s is held and 1.75 falls. 1.625 N s lies between. The
// capture step is off by default (it gains 0.06-0.19 N s per case on the nominal robot, short of
// issue 12's 1.3 x the open loop; the population measurement is in doc/balance.md): the test
// switches it on itself. On main the key capture.step does not exist: the scenario is refused.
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

constexpr double kImpulseNs = 1.625;

// The capture step alone: the backward brace (on by default; it holds this push by itself, see
// below) is off here.
Log RunPush(bool capture, const TempDir& dir, RunResult* result) {
  const fs::path file = dir.path / "s.yaml";
  std::ofstream(file) << "robot: nao_v6\nduration_s: 8.5\nseed: 1\nnoise: default\n"
                         "closed_loop: true\n"
                         "params: {capture: {step: "
                      << (capture ? "true" : "false")
                      << ", step_gain: 0.4, rate_weight: 0.0, extra_lift: 0.02, move_share: 0.5,"
                         " hold_threshold: 0}}\n"
                         "commands:\n  - {t: 0, mode: stand}\n"
                         "  - {t: 1, mode: speed, vx: 0, vy: 0, vtheta: 0}\n"
                         "pushes:\n  - {t: 5, impulse_Ns: [-"
                      << kImpulseNs
                      << ", 0, 0], duration_s: 0.1, at_support: left, at_phase: 0.5}\n";
  RunOptions o;
  o.out_dir = (dir.path / "out").string();
  *result = RunScenario(LoadScenario(file.string()), o);
  return Log(dir.path / "out" / "log.csv");
}

// The most backward landing step the engine commanded over (t0, t1) (next_step_x) [m].
double MostBackwardStep(const Log& log, double t0, double t1) {
  const std::vector<double> t = log.Column("time");
  const std::vector<double> sx = log.Column("next_step_x");
  double most = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] > t0 && t[k] < t1) most = std::min(most, sx[k]);
  }
  return most;
}

GTEST_TEST(CaptureStepSimTest, CaptureStepHoldsABackwardPushTheClosedLoopWithoutItDoesNot) {
  const TempDir dir_off("capture_off"), dir_on("capture_on");
  RunResult off, on;
  const Log log_off = RunPush(false, dir_off, &off);
  const Log log_on = RunPush(true, dir_on, &on);
  EXPECT_TRUE(off.fell) << "capture.step off should not hold " << kImpulseNs << " N s backward";
  EXPECT_FALSE(on.fell) << "capture.step on should hold " << kImpulseNs << " N s backward";
  // stepping on the spot the steps are 0 (within the corrections' few millimetres); the capture
  // step starts and commands one backward (8 mm here: 0.4 times the deviation). That the step's
  // placement is not what holds the push (with capture.max_shift 5 mm the same case holds
  // 1.6875 N s too: the correction held for two phases and the prop's double support do) is
  // measured in doc/balance.md.
  const double before = MostBackwardStep(log_on, 4.0, 5.0);
  const double with = MostBackwardStep(log_on, 5.0, 5.8),
               without = MostBackwardStep(log_off, 5.0, 5.8);
  std::printf(
      "most backward step: %.4f m before the push, %.4f m after it with the capture "
      "step, %.4f m without\n",
      before, with, without);
  EXPECT_GT(before, -0.005);
  EXPECT_GT(without, -0.005);
  EXPECT_LT(with, -0.005);
}

// The backward brace (capture.hold_threshold; doc/balance.md "The backward brace (push13)"):
// nominal robot, seed 1, the default physics step (4 ms), stepping on the spot, a push of 0.1 s
// towards -x at phase 0.5 of a left support phase. Scanned in steps of 0.0625 N s from 1.5 N s:
// the closed loop without the brace (main 381f0b3's engine) holds 1.50 and falls from 1.5625 on,
// the open loop holds 1.5625 and falls from 1.625 on, with the brace at 15 mm (the correction
// running, capture.hold_keeps_correction) every push up to 1.75 N s is held and 1.8125 falls
// (with the correction held too: up to 1.8125). 1.6875 N s lies between. On main the key
// capture.hold_threshold does not exist: the scenario is refused and the test fails. The runs
// without the brace switch it off (it is on by default).
// A 0.1 s push towards x at 5 s while the nominal robot steps on the spot (seed 1), at the phase
// of the support leg given; RunBackwardPush is this scenario backward, brace14's tests below.
RunResult RunBracePush(const std::string& loop_and_params, double impulse_x,
                       const std::string& support, double phase, const TempDir& dir) {
  const fs::path file = dir.path / "s.yaml";
  std::ofstream(file) << "robot: nao_v6\nduration_s: 8.5\nseed: 1\nnoise: default\n"
                      << loop_and_params
                      << "commands:\n  - {t: 0, mode: stand}\n"
                         "  - {t: 1, mode: speed, vx: 0, vy: 0, vtheta: 0}\n"
                         "pushes:\n  - {t: 5, impulse_Ns: ["
                      << impulse_x << ", 0, 0], duration_s: 0.1, at_support: " << support
                      << ", at_phase: " << phase << "}\n";
  RunOptions o;
  o.out_dir = (dir.path / "out").string();
  return RunScenario(LoadScenario(file.string()), o);
}

RunResult RunBackwardPush(const std::string& loop_and_params, const TempDir& dir,
                          double* min_pitch) {
  const RunResult result = RunBracePush(loop_and_params, -1.6875, "left", 0.5, dir);
  const Log log(dir.path / "out" / "log.csv");
  const std::vector<double> t = log.Column("time");
  const std::vector<double> pitch = log.Column("gt_pitch");
  *min_pitch = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] > 5.0 && t[k] < 7.0) *min_pitch = std::min(*min_pitch, pitch[k]);
  }
  return result;
}

GTEST_TEST(CaptureStepSimTest, BackwardBraceHoldsABackwardPushNeitherLoopHoldsWithoutIt) {
  const TempDir dir_off("brace_off"), dir_on("brace_on"), dir_open("brace_open");
  double pitch_off = 0.0, pitch_on = 0.0, pitch_open = 0.0;
  const RunResult off = RunBackwardPush(
      "closed_loop: true\nparams: {capture: {hold_threshold: 0}}\n", dir_off, &pitch_off);
  const RunResult on = RunBackwardPush(
      "closed_loop: true\nparams: {capture: {hold_threshold: 0.015}}\n", dir_on, &pitch_on);
  const RunResult open = RunBackwardPush("closed_loop: false\n", dir_open, &pitch_open);
  std::printf("lowest torso pitch after the push: %.3f rad braced, %.3f without, %.3f open loop\n",
              pitch_on, pitch_off, pitch_open);
  EXPECT_TRUE(off.fell) << "the closed loop without the brace should not hold 1.6875 N s";
  EXPECT_TRUE(open.fell) << "the open loop should not hold 1.6875 N s";
  EXPECT_FALSE(on.fell) << "the backward brace should hold 1.6875 N s";
  // caught, not a late rebound: the torso tilts back by 0.19 rad at most with the brace
  // (measured), the two falls pass 0.7 rad
  EXPECT_GT(pitch_on, -0.3);
}

// The turn gate of the capture step and the brace (capture.max_turn_rate 0.1 rad/s): the worn
// profile (2 ms physics step), seed 1, turning on the spot at 1.0 rad/s for 8 s with the brace on.
// Without the gate (max_turn_rate 5) the turn's own x deviation starts the brace and the braced
// robot turns the wrong way (−0.46 rad/s over the last 6 s, measured, against 1.05 with the brace
// off); with it the brace never starts and the run is the brace-off one. On main 381f0b3 neither
// key exists: the scenarios are refused and the test fails.
double TurnRate(const std::string& params, const TempDir& dir) {
  const fs::path file = dir.path / "s.yaml";
  std::ofstream(file) << "robot: nao_v6\nduration_s: 9\nseed: 1\nnoise: default\n"
                         "closed_loop: true\nrobot_variation: {profile: worn}\n"
                      << params
                      << "commands:\n  - {t: 0, mode: stand}\n"
                         "  - {t: 1, mode: speed, vx: 0, vy: 0, vtheta: 1.0}\n";
  RunOptions o;
  o.out_dir = (dir.path / "out").string();
  const RunResult result = RunScenario(LoadScenario(file.string()), o);
  EXPECT_FALSE(result.fell);
  const Log log(dir.path / "out" / "log.csv");
  const std::vector<double> t = log.Column("time");
  const std::vector<double> yaw = log.Column("gt_yaw");
  // the unwrapped turn over the last 6 s
  double turned = 0.0, t0 = -1.0, t1 = 0.0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (t[k] <= 3.0) continue;
    if (t0 < 0.0) t0 = t[k - 1];
    turned += std::remainder(yaw[k] - yaw[k - 1], 2.0 * M_PI);
    t1 = t[k];
  }
  return turned / (t1 - t0);
}

GTEST_TEST(CaptureStepSimTest, TheBraceDoesNotStartWhileTurningOnTheSpot) {
  const TempDir dir_off("turn_off"), dir_on("turn_on"), dir_ungated("turn_ungated");
  const double off = TurnRate("params: {capture: {hold_threshold: 0}}\n", dir_off);
  const double on = TurnRate("params: {capture: {hold_threshold: 0.015}}\n", dir_on);
  const double ungated =
      TurnRate("params: {capture: {hold_threshold: 0.015, max_turn_rate: 5.0}}\n", dir_ungated);
  std::printf("turn rate at a 1.0 rad/s request: %.3f brace off, %.3f on, %.3f without the gate\n",
              off, on, ungated);
  EXPECT_GT(off, 0.85);
  EXPECT_DOUBLE_EQ(on, off);  // the brace never starts: the same run
  EXPECT_LT(ungated, 0.5);    // the defect the gate removes
}

// The forward brace and the start from the gyro's torso pitch rate (brace14: capture.
// hold_forward_threshold, hold_rate_threshold; capture_step.h BraceWanted; doc/balance.md
// "(brace14)"). Nominal robot, seed 1, the default physics step (4 ms), stepping on the spot, a
// 0.1 s push at 5 s. Scanned in steps of 0.0625 N s (measured on this branch):
//   - towards +x at phase 0.8 of a left support phase, 2.125-2.625 N s: the closed loop of main
//     6fa5482 (no forward brace) holds up to 2.1875 and falls from 2.25 on; the open loop holds
//     2.125 and 2.25 and falls from 2.3125 on; the forward brace at 10 mm alone holds up to 2.375
//     and falls from 2.4375 on; the forward brace with the rate start at 1.0 rad/s holds every
//     push of the scan (up to 2.625); the rate start alone (no forward brace) is main's.
//     2.3125 N s: main falls, the forward brace holds; 2.5: only both hold.
//   - towards −x at phase 0.5 of a right support phase, 1.6875-1.9375 N s: main's backward brace
//     (15 mm) holds up to 1.75 and falls from 1.8125 on; with the rate start (1.0 rad/s) it holds
//     up to 1.875 and falls at 1.9375; the open loop falls from 1.6875 on. 1.8125 N s lies between.
// On main 6fa5482 the keys do not exist: the scenarios are refused and the tests fail.
constexpr const char* kNoBraceForward =
    "closed_loop: true\nparams: {capture: {hold_forward_threshold: 0, hold_rate_threshold: 0}}\n";
constexpr const char* kForwardBrace =
    "closed_loop: true\nparams: {capture: {hold_forward_threshold: 0.01, hold_rate_threshold: "
    "0}}\n";
constexpr const char* kForwardBraceEarly =
    "closed_loop: true\n"
    "params: {capture: {hold_forward_threshold: 0.01, hold_rate_threshold: 1.0}}\n";

GTEST_TEST(CaptureStepSimTest, ForwardBraceHoldsAForwardPushTheClosedLoopLosesWithoutIt) {
  const TempDir d_off("fwd_off"), d_on("fwd_on"), d_open("fwd_open");
  const double impulse = 2.3125;
  EXPECT_TRUE(RunBracePush(kNoBraceForward, impulse, "left", 0.8, d_off).fell)
      << "main's closed loop (no forward brace) should not hold 2.3125 N s forward";
  EXPECT_TRUE(RunBracePush("closed_loop: false\n", impulse, "left", 0.8, d_open).fell)
      << "the open loop should not hold 2.3125 N s forward";
  EXPECT_FALSE(RunBracePush(kForwardBrace, impulse, "left", 0.8, d_on).fell)
      << "the forward brace should hold 2.3125 N s";
  // The default walk has the forward brace on (10 mm, hold 0.5 s): it holds the push that main
  // 6fa5482's default closed loop (no forward brace, the first case) loses.
  const TempDir d_default("fwd_default");
  EXPECT_FALSE(RunBracePush("closed_loop: true\n", impulse, "left", 0.8, d_default).fell)
      << "the default closed loop (forward brace on) should hold 2.3125 N s";
}

GTEST_TEST(CaptureStepSimTest, ThePitchRateStartsTheForwardBraceEarlyEnoughForALargerPush) {
  const TempDir d_late("early_off"), d_early("early_on"), d_rate("rate_only");
  const double impulse = 2.5;
  EXPECT_TRUE(RunBracePush(kForwardBrace, impulse, "left", 0.8, d_late).fell)
      << "the forward brace from the deviation alone should not hold 2.5 N s";
  EXPECT_TRUE(
      RunBracePush("closed_loop: true\n"
                   "params: {capture: {hold_forward_threshold: 0, hold_rate_threshold: 1.0}}\n",
                   impulse, "left", 0.8, d_rate)
          .fell)
      << "the rate start without the forward brace starts nothing forward";
  EXPECT_FALSE(RunBracePush(kForwardBraceEarly, impulse, "left", 0.8, d_early).fell)
      << "the forward brace started from the pitch rate should hold 2.5 N s";
}

GTEST_TEST(CaptureStepSimTest, ThePitchRateStartsTheBackwardBraceEarlyEnoughForALargerPush) {
  const TempDir d_late("bwd_late"), d_early("bwd_early");
  const double impulse = -1.8125;
  EXPECT_TRUE(RunBracePush("closed_loop: true\n"
                           "params: {capture: {hold_threshold: 0.015, hold_rate_threshold: 0}}\n",
                           impulse, "right", 0.5, d_late)
                  .fell)
      << "main's backward brace (15 mm) should not hold 1.8125 N s";
  EXPECT_FALSE(
      RunBracePush("closed_loop: true\n"
                   "params: {capture: {hold_threshold: 0.015, hold_rate_threshold: 1.0}}\n",
                   impulse, "right", 0.5, d_early)
          .fell)
      << "the backward brace started from the pitch rate should hold 1.8125 N s";
}

}  // namespace
}  // namespace lipmwalk::sim
