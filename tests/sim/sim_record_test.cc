#include "sim/sim_record.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/controller_factory.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace lipmwalk::sim {
namespace {

namespace fs = std::filesystem;

// RunOptions::record_path: one row per cycle with the frame the controller got and its output,
// bit for bit up to the 9 significant digits of the file; the simulator's currents and winding
// temperatures at the cycle; the metadata say where it came from.
GTEST_TEST(SimRecordTest, RecordHoldsTheFramesAndTheOutputsOfTheRun) {
  const Scenario scenario = ParseScenario(
      "controller: walk\nduration_s: 1.2\nseed: 4\nnoise: default\ncommands:\n"
      "  - {t: 0.0, mode: stand}\n  - {t: 0.3, mode: speed, vx: 0.1, vy: 0, vtheta: 0}\n",
      "inline.yaml");
  const fs::path file =
      fs::temp_directory_path() / ("lipmwalk_sim_record_" + std::to_string(getpid()) + ".csv");
  RunOptions o;
  o.write_files = false;
  o.record_path = file.string();
  std::vector<SensorFrame> frames;
  std::vector<MotionOutput> outputs;
  o.on_cycle = [&](const CycleRecord& c) {
    frames.push_back(*c.frame);
    outputs.push_back(*c.output);
  };
  // the currents and temperatures at each cycle: the same run again, its simulator stepped here
  std::vector<LolaJointArray> currents, temperatures;
  {
    Simulator sim(MakeSimOptions(scenario));
    ControllerSetup setup = MakeController(scenario, sim);
    sim.Reset(setup.initial_posture, setup.initial_stiffness);
    MotionOutput out;
    for (int k = 0; k < 100; ++k) {
      setup.controller->Update(sim.frame(), RequestAt(scenario, sim.time()), &out);
      currents.push_back(sim.joint_current_a());
      temperatures.push_back(sim.joint_temperature_c());
      sim.Step(out.joint_target, out.stiffness);
    }
  }
  const RunResult r = RunScenario(scenario, o);
  const record::Record rec = record::ReadRecord(file.string());
  fs::remove(file);
  EXPECT_EQ(rec.Meta("source"), "lipmwalk-sim");
  EXPECT_EQ(rec.Meta("scenario"), "inline.yaml");
  EXPECT_EQ(rec.Meta("base"), "free");
  EXPECT_EQ(rec.Meta("cycle_s"), "0.012000");
  EXPECT_EQ(rec.Meta("seed"), "4");
  ASSERT_EQ(static_cast<int>(rec.rows.size()), r.cycles);
  ASSERT_EQ(rec.rows.size(), frames.size());
  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-8 * (1 + std::abs(a)); };
  for (std::size_t k = 0; k < rec.rows.size(); ++k) {
    const record::CycleRow& row = rec.rows[k];
    EXPECT_TRUE(near(row.time_s, frames[k].time));
    for (int j = 0; j < kNumLolaJoints; ++j) {
      EXPECT_TRUE(near(row.target[j], outputs[k].joint_target[j])) << k << " " << j;
      EXPECT_TRUE(near(row.stiffness[j], outputs[k].stiffness[j]));
      EXPECT_TRUE(near(row.measured[j], frames[k].joint_position[j]));
      EXPECT_TRUE(near(row.current_a[j], currents[k][j])) << k << " " << j;
      EXPECT_TRUE(near(row.temperature_c[j], temperatures[k][j]));
    }
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(near(row.accelerometer[i], frames[k].accelerometer[i]));
      EXPECT_TRUE(near(row.gyroscope[i], frames[k].gyroscope[i]));
    }
    for (int i = 0; i < 2; ++i) EXPECT_TRUE(near(row.torso_angles[i], frames[k].torso_angles[i]));
    for (int i = 0; i < 8; ++i) EXPECT_TRUE(near(row.fsr[i], frames[k].fsr[i]));
  }
  // the knee carries the robot: a current flows, and the winding is above zero Celsius
  EXPECT_GT(rec.rows.back().current_a[Index(Joint::kLKneePitch)], 0.01);
  EXPECT_GT(rec.rows.back().temperature_c[Index(Joint::kLKneePitch)], 10.0);
  // the walk started: the knee targets move
  EXPECT_NE(rec.rows.back().target[Index(Joint::kLKneePitch)],
            rec.rows.front().target[Index(Joint::kLKneePitch)]);
}

// `fixed_base: true` reaches the simulator, and the record says so.
GTEST_TEST(SimRecordTest, FixedBaseScenarioIsRecordedAsFixed) {
  const Scenario scenario =
      ParseScenario("controller: excite\nfixed_base: true\nduration_s: 3\n", "air.yaml");
  EXPECT_TRUE(scenario.fixed_base);
  EXPECT_TRUE(MakeSimOptions(scenario).model.fixed_base);
  EXPECT_EQ(SimRecordMetadata(scenario)[3].first, "base");
  EXPECT_EQ(SimRecordMetadata(scenario)[3].second, "fixed");
  EXPECT_FALSE(ParseScenario("duration_s: 1\n", "floor.yaml").fixed_base);
  EXPECT_THROW(ParseScenario("fixed_base: maybe\nduration_s: 1\n", "bad.yaml"), ScenarioError);
}

}  // namespace
}  // namespace lipmwalk::sim
