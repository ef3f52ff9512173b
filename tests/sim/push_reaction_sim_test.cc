// The fast loop's capture step (src/core/engine/push_reaction.h) on the simulated Nao (label
// sim, about 2 s): a lateral push that the closed loop without it does not hold is held with it,
// the swing foot landing wider than the gait's own stance.
//
// The impulse is from a bisection as in doc/balance.md ("The fast loop, measured"): nominal
// robot, seed 1, stepping on the spot, a push of 0.1 s towards +y at phase 0.2 of a right support
// phase (the left foot swinging), closed loop. At the default 4 ms physics step (issue 10; the
// scenario sets none): held with reaction.step off 3.039 N s (3.047 fell), with it on 3.383 N s
// (3.391 fell); 3.20 N s lies between (checked directly: 3.10, 3.15, 3.20, 3.25 and 3.30 fall
// without it and are held with it). At the former 2 ms step the bisection gave 3.31 / 3.44 N s
// and the test pushed 3.40 N s, which at 4 ms falls with it on too. The 2 ms bisection was
// measured with reaction.threshold_y 25 mm; the 35 mm default gives the
// same held impulses (3.44 N s on, 12 cases alike). reaction.step is off by default (a walk of the
// weak_knees profile falls with it, doc/balance.md): the test switches it on and off itself.
// The bisection was made before the push gate (below) existed: this test isolates the capture
// step and switches the gate off (reaction.gate_threshold 0); with the gate on the step-off run
// holds 3.20 N s too.
#include <gtest/gtest.h>

#include <algorithm>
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

constexpr double kImpulseNs = 3.20;

Log RunPush(bool reaction, const TempDir& dir, RunResult* result) {
  const fs::path file = dir.path / "s.yaml";
  std::ofstream(file) << "robot: nao_v6\nduration_s: 8.5\nseed: 1\nnoise: default\n"
                         "closed_loop: true\n"
                         "params: {reaction: {gate_threshold: 0, step: "
                      << (reaction ? "true" : "false")
                      << "}}\n"
                         "commands:\n  - {t: 0, mode: stand}\n"
                         "  - {t: 1, mode: speed, vx: 0, vy: 0, vtheta: 0}\n"
                         "pushes:\n  - {t: 6, impulse_Ns: [0, "
                      << kImpulseNs << ", 0], duration_s: 0.1, at_support: right, at_phase: 0.2}\n";
  RunOptions o;
  o.out_dir = (dir.path / "out").string();
  *result = RunScenario(LoadScenario(file.string()), o);
  return Log(dir.path / "out" / "log.csv");
}

GTEST_TEST(PushReactionSimTest, CaptureStepHoldsAPushTheClosedLoopWithoutItDoesNot) {
  const TempDir dir_off("push_off"), dir_on("push_on");
  RunResult off, on;
  RunPush(false, dir_off, &off);
  const Log log = RunPush(true, dir_on, &on);
  EXPECT_TRUE(off.fell) << "reaction.step off should not hold " << kImpulseNs << " N s";
  EXPECT_FALSE(on.fell) << "reaction.step on should hold " << kImpulseNs << " N s";
  // the left foot landed wider than the stance (feet 0.10 m apart, at most 0.103 m measured
  // before the push): the capture step, not luck
  const std::vector<double> t = log.Column("time");
  const std::vector<double> ly = log.Column("gt_left_sole_y"), ry = log.Column("gt_right_sole_y");
  double before = 0.0, after = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] > 5.0 && t[k] < 6.0) before = std::max(before, ly[k] - ry[k]);
    if (t[k] > 6.0 && t[k] < 7.5) after = std::max(after, ly[k] - ry[k]);
  }
  std::printf("feet apart: %.3f m before the push, %.3f m after it\n", before, after);
  EXPECT_GT(after, before + 0.02);
}

// The push gate (push_reaction.h UpdatePushGate, reaction.gate_threshold 40 mm by default): the
// slow loop's CoM offset integrates a push as if it were the robot's own offset and the commanded
// CoM absorbs it in the steps after the push. Nominal robot, seed 1, on the spot, +y at phase 0.5
// of a right support phase, closed loop, physics_dt_s 0.002 (set here: the impulses were bisected
// at that step). Bisected (doc/balance.md, "The push gate"): held 2.75 N s without the gate
// (2.8125 fell; 2.78 held, 2.82 and 2.85 fell), 2.875 with it at 40 mm (2.9375 fell; the same at
// 20 and 30 mm; 2.82 and 2.85 held at 20 mm); with the offset integrator off altogether 3.00.
// 2.84 N s lies between: held only with the gate. The test sets the threshold both ways itself.
constexpr double kGateImpulseNs = 2.84;

RunResult RunGatePush(double gate_threshold_m, const TempDir& dir) {
  const fs::path file = dir.path / "s.yaml";
  std::ofstream(file) << "robot: nao_v6\nduration_s: 8.5\nseed: 1\nnoise: default\n"
                         "physics_dt_s: 0.002\nclosed_loop: true\n"
                         "params: {reaction: {gate_threshold: "
                      << gate_threshold_m
                      << "}}\n"
                         "commands:\n  - {t: 0, mode: stand}\n"
                         "  - {t: 1, mode: speed, vx: 0, vy: 0, vtheta: 0}\n"
                         "pushes:\n  - {t: 6, impulse_Ns: [0, "
                      << kGateImpulseNs
                      << ", 0], duration_s: 0.1, at_support: right, at_phase: 0.5}\n";
  RunOptions o;
  o.out_dir = (dir.path / "out").string();
  return RunScenario(LoadScenario(file.string()), o);
}

GTEST_TEST(PushReactionSimTest, PushGateHoldsAPushTheSlowLoopsOffsetOtherwiseLoses) {
  const TempDir dir_off("gate_off"), dir_on("gate_on");
  const RunResult off = RunGatePush(0.0, dir_off);
  const RunResult on = RunGatePush(0.04, dir_on);
  EXPECT_TRUE(off.fell) << "without the push gate " << kGateImpulseNs << " N s should fall";
  EXPECT_FALSE(on.fell) << "with the push gate " << kGateImpulseNs << " N s should be held";
}

// The push gate forward and backward (reaction.gate_threshold_x 25 mm by default, the sideways
// 40 mm before): a forward push on the spot keeps the x deviation at 35-48 mm for 0.3 s, the
// 40 mm gate starts late or not at all, the offset integrator takes the push and commands the
// rebound into a backward fall. Nominal robot, seed 1, on the spot, +x at phase 0.2 of a right
// support phase, closed loop, the default 4 ms physics step (doc/balance.md "The push gate
// forward and backward"): bisected in 9 s runs with the push at 5 s, held 1.81 N s with the x
// threshold at 40 mm (1.875 fell), 1.94 with it at 25 mm (2.0 fell); the open loop holds 2.25,
// the closed loop without the offset integrator 2.25. Checked directly in this test's scenario
// (push at 6 s): 1.85, 1.90 and 1.95 N s fall at 40 mm and are held at 25 mm.
constexpr double kGateXImpulseNs = 1.90;

RunResult RunForwardPush(const std::string& params_yaml, const TempDir& dir) {
  const fs::path file = dir.path / "s.yaml";
  std::ofstream(file) << "robot: nao_v6\nduration_s: 8.5\nseed: 1\nnoise: default\n"
                         "closed_loop: true\n"
                      << params_yaml
                      << "commands:\n  - {t: 0, mode: stand}\n"
                         "  - {t: 1, mode: speed, vx: 0, vy: 0, vtheta: 0}\n"
                         "pushes:\n  - {t: 6, impulse_Ns: ["
                      << kGateXImpulseNs
                      << ", 0, 0], duration_s: 0.1, at_support: right, at_phase: 0.2}\n";
  RunOptions o;
  o.out_dir = (dir.path / "out").string();
  return RunScenario(LoadScenario(file.string()), o);
}

GTEST_TEST(PushReactionSimTest, PushGateForwardHoldsAForwardPushThe40mmGateLoses) {
  const TempDir dir_old("gate_x_40"), dir_default("gate_x_default");
  // The forward brace (capture.hold_forward_threshold, on by default since it was measured)
  // holds this push by itself: both cases switch it off so that the gate alone is compared.
  const RunResult old = RunForwardPush(
      "params: {reaction: {gate_threshold_x: 0.04}, capture: {hold_forward_threshold: 0}}\n",
      dir_old);
  const RunResult now = RunForwardPush("params: {capture: {hold_forward_threshold: 0}}\n",
                                       dir_default);  // the shipped gate
  EXPECT_TRUE(old.fell) << "with the 40 mm gate forward " << kGateXImpulseNs << " N s should fall";
  EXPECT_FALSE(now.fell) << "with the default gate " << kGateXImpulseNs << " N s should be held";
}

}  // namespace
}  // namespace lipmwalk::sim
