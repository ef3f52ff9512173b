#include "lola/robot_loop.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include "core/body/nao_data.h"
#include "lola/emulator.h"
#include "lola_test_util.h"

namespace lipmwalk::lola {
namespace {

// An emulated robot: LoLA in lockstep (deterministic on a loaded machine) serving a standing
// robot whose joints are where they were last commanded (a kinematic echo, starting in the
// engine's stand posture). Records every actuator command with its cycle.
class EchoRobot {
 public:
  explicit EchoRobot(const std::string& path, int stall_begin = -1, int stall_end = -1,
                     int max_cycles = -1, bool single_client = true) {
    const Params params = testing::RobotParams();
    WalkingEngine engine(params);
    position_ = engine.StandPosture();
    gravity_ = params.pendulum.gravity;
    EmulatorOptions eo;
    eo.socket_path = path;
    eo.period = 0.0;
    eo.max_cycles = max_cycles;
    eo.single_client = single_client;
    emulator_ = std::make_unique<Emulator>(
        eo,
        [this, stall_begin, stall_end](int cycle, SensorFrame* f, LolaSensors* s) {
          std::lock_guard<std::mutex> lock(mutex_);
          StandingSensors(position_, gravity_, body::NaoData().total_mass, f, s);
          return !(cycle >= stall_begin && cycle < stall_end);
        },
        [this](int cycle, const ActuatorCommand& c) {
          std::lock_guard<std::mutex> lock(mutex_);
          commands_.push_back(c);
          cycles_.push_back(cycle);
          if (c.has_position) position_ = c.position;
          if (on_command_) on_command_(cycle);
        });
    std::string error;
    EXPECT_TRUE(emulator_->Start(&error)) << error;
  }

  void OnCommand(std::function<void(int)> f) {
    std::lock_guard<std::mutex> lock(mutex_);
    on_command_ = std::move(f);
  }
  // The commands received so far, after waiting up to 5 s for at least `n` of them (the last one
  // may still be on its way when the client's cycle returns).
  std::vector<ActuatorCommand> commands(std::size_t n = 0) {
    for (int k = 0; k < 5000; ++k) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (commands_.size() >= n) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    return commands_;
  }
  std::vector<int> cycles() {
    std::lock_guard<std::mutex> lock(mutex_);
    return cycles_;
  }
  Emulator& emulator() { return *emulator_; }

 private:
  std::mutex mutex_;
  LolaJointArray position_{};
  double gravity_ = 0.0;
  std::vector<ActuatorCommand> commands_;
  std::vector<int> cycles_;
  std::function<void(int)> on_command_;
  std::unique_ptr<Emulator> emulator_;
};

RobotLoopOptions Options(const std::string& path) {
  RobotLoopOptions o;
  o.client.socket_path = path;
  o.connect_timeout = 5.0;
  // generous deadlines: the test machine is shared, and only the tests that provoke a late cycle
  // may see one
  o.compute_budget = 0.5;
  o.sensor_timeout = 2.0;
  o.write_timeout = 1.0;
  o.settle_time = 0.05;
  return o;
}

bool SameCommand(const ActuatorCommand& a, const ActuatorCommand& b) {
  return a.position == b.position && a.stiffness == b.stiffness;
}

// 100 cycles against the emulator: every command goes out in time, the sensors decode without
// error, the engine sees no sensor fault, and the chest LED shows the standing state (green).
GTEST_TEST(RobotLoopTest, HundredCyclesInTime) {
  testing::TempSocket path("loop");
  EchoRobot robot(path.path);
  RobotLoop loop(testing::RobotParams(), Options(path.path));
  ASSERT_EQ(loop.Connect(5.0), IoStatus::kOk);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(loop.RunCycle(WalkRequest{}), CycleResult::kOk) << k;
  const RobotLoopStats& st = loop.stats();
  EXPECT_EQ(st.cycles, 100u);
  EXPECT_EQ(st.commands_sent, 100u);
  EXPECT_EQ(st.decode_errors, 0u);
  EXPECT_EQ(st.engine_faults, 0u);
  EXPECT_EQ(st.late_cycles + st.sensor_timeouts + st.safe_commands, 0u);
  EXPECT_GT(st.max_compute_s, 0.0);
  const std::vector<ActuatorCommand> cmds = robot.commands(100);
  ASSERT_EQ(cmds.size(), 100u);
  const auto& chest = cmds.back().leds.values[static_cast<int>(LedGroup::kChest)];
  EXPECT_TRUE(cmds.back().leds.enabled[static_cast<int>(LedGroup::kChest)]);
  EXPECT_EQ(chest[0], 0.0);
  EXPECT_EQ(chest[1], 1.0);
  for (int j = 0; j < kNumLolaJoints; ++j) {
    EXPECT_EQ(cmds.back().position[j], testing::F32(loop.output().joint_target[j]));
  }
}

// A cycle whose computation overruns its deadline: the watchdog sends the previous command (the
// same targets and stiffness) in time, the late result is dropped, and the next cycles are normal.
GTEST_TEST(RobotLoopTest, WatchdogHoldsTheLastCommandWhenACycleIsLate) {
  testing::TempSocket path("late");
  EchoRobot robot(path.path);
  RobotLoopOptions o = Options(path.path);
  o.compute_budget = 0.05;
  RobotLoop loop(testing::RobotParams(), o);
  // cycle 120 (the 120th RunCycle, after the engine's one-second blend-in, walking) takes 0.25 s,
  // five times its budget
  loop.SetComputeHook([](std::uint64_t cycle) {
    if (cycle == 120) std::this_thread::sleep_for(std::chrono::milliseconds(250));
  });
  ASSERT_EQ(loop.Connect(5.0), IoStatus::kOk);
  WalkRequest walk;
  walk.mode = WalkRequest::Mode::kSpeed;
  walk.speed = {0.1, 0.0, 0.0};
  std::vector<CycleResult> results;
  for (int k = 0; k < 130; ++k) results.push_back(loop.RunCycle(walk));
  EXPECT_EQ(results[119], CycleResult::kLate);
  int late = 0;
  for (CycleResult r : results) late += (r == CycleResult::kLate);
  EXPECT_GE(late, 1);
  EXPECT_EQ(loop.stats().late_cycles, static_cast<std::uint64_t>(late));
  EXPECT_EQ(loop.stats().safe_commands, static_cast<std::uint64_t>(late));
  EXPECT_FALSE(loop.stats().fault_stand);  // one late cycle is tolerated

  // every cycle got exactly one command; cycle 119's (0-based) is cycle 118's again
  const std::vector<ActuatorCommand> cmds = robot.commands(130);
  const std::vector<int> cycles = robot.cycles();
  ASSERT_EQ(cmds.size(), 130u);
  for (int k = 0; k < 130; ++k) EXPECT_EQ(cycles[k], k);
  EXPECT_TRUE(SameCommand(cmds[119], cmds[118]));
  // the engine is walking, so a fresh command differs from the previous one
  EXPECT_FALSE(SameCommand(cmds[121], cmds[120]));
}

// --record: one row per cycle, holding the frame the engine got (the echo robot's joints, its
// 30 deg C), and the command that went out: on the late cycle the watchdog's resent one.
GTEST_TEST(RobotLoopTest, RecordsEveryCycleWithTheCommandThatWentOut) {
  testing::TempSocket path("record");
  EchoRobot robot(path.path);
  RobotLoopOptions o = Options(path.path);
  o.compute_budget = 0.05;
  RobotLoop loop(testing::RobotParams(), o);
  loop.SetComputeHook([](std::uint64_t cycle) {
    if (cycle == 120) std::this_thread::sleep_for(std::chrono::milliseconds(250));
  });
  const std::string file = path.path + ".csv";
  record::RecordWriter recorder;
  recorder.Open(file, {{"source", "robot_loop_test"}});
  loop.SetRecorder(&recorder);
  ASSERT_EQ(loop.Connect(5.0), IoStatus::kOk);
  WalkRequest walk;
  walk.mode = WalkRequest::Mode::kSpeed;
  walk.speed = {0.1, 0.0, 0.0};
  std::vector<CycleResult> results;
  std::vector<SensorFrame> frames;
  for (int k = 0; k < 130; ++k) {
    results.push_back(loop.RunCycle(walk));
    frames.push_back(loop.frame());
  }
  ASSERT_TRUE(recorder.Close());
  const std::vector<ActuatorCommand> cmds = robot.commands(130);
  ASSERT_EQ(cmds.size(), 130u);
  ASSERT_EQ(results[119], CycleResult::kLate);

  const record::Record rec = record::ReadRecord(file);
  std::remove(file.c_str());
  EXPECT_EQ(rec.Meta("source"), "robot_loop_test");
  ASSERT_EQ(rec.rows.size(), 130u);
  for (int k = 0; k < 130; ++k) {
    const record::CycleRow& row = rec.rows[k];
    EXPECT_NEAR(row.time_s, frames[k].time, 1e-8);
    for (int j = 0; j < kNumLolaJoints; ++j) {
      // the packet carries float32; the record the double the engine computed
      EXPECT_NEAR(row.target[j], cmds[k].position[j], 1e-6) << k << " " << j;
      EXPECT_NEAR(row.stiffness[j], cmds[k].stiffness[j], 1e-6) << k << " " << j;
      EXPECT_NEAR(row.measured[j], frames[k].joint_position[j], 1e-8);
      EXPECT_NEAR(row.temperature_c[j], 30.0, 1e-6);
      EXPECT_NEAR(row.current_a[j], 0.0, 1e-9);
    }
    EXPECT_NEAR(row.accelerometer[2], frames[k].accelerometer[2], 1e-6);
    EXPECT_NEAR(row.fsr[0], frames[k].fsr[0], 1e-6);
  }
  // the late cycle's row holds the previous command (what the robot executed), not the engine's
  EXPECT_EQ(rec.rows[119].target, rec.rows[118].target);
  EXPECT_NE(rec.rows[119].target, loop.output().joint_target);
}

// LoLA stops sending for 15 cycles: each silent cycle is answered with the last command, and
// after more than max_missed_cycles (10) in a row the loop latches the fault stand: it requests
// stand whatever it is asked, until the fault is cleared.
GTEST_TEST(RobotLoopTest, SilentLolaGetsSafeCommandsThenFaultStand) {
  testing::TempSocket path("silent");
  EchoRobot robot(path.path, 20, 35);
  RobotLoopOptions o = Options(path.path);
  o.sensor_timeout = 0.02;
  RobotLoop loop(testing::RobotParams(), o);
  ASSERT_EQ(loop.Connect(5.0), IoStatus::kOk);
  WalkRequest walk;
  walk.mode = WalkRequest::Mode::kSpeed;
  walk.speed = {0.1, 0.0, 0.0};
  std::vector<CycleResult> results;
  for (int k = 0; k < 45; ++k) results.push_back(loop.RunCycle(walk));
  for (int k = 0; k < 20; ++k) EXPECT_EQ(results[k], CycleResult::kOk) << k;
  for (int k = 20; k < 35; ++k) EXPECT_EQ(results[k], CycleResult::kSensorTimeout) << k;
  for (int k = 35; k < 45; ++k) EXPECT_EQ(results[k], CycleResult::kOk) << k;
  const RobotLoopStats& st = loop.stats();
  EXPECT_EQ(st.sensor_timeouts, 15u);
  EXPECT_EQ(st.safe_commands, 15u);
  EXPECT_TRUE(st.fault_stand);
  EXPECT_EQ(st.fault_stands, 1u);
  EXPECT_EQ(loop.request().mode, WalkRequest::Mode::kStand);
  // the fifteen safe commands repeat the last command before the silence
  const std::vector<ActuatorCommand> cmds = robot.commands(45);
  ASSERT_EQ(cmds.size(), 45u);
  for (int k = 20; k < 35; ++k) EXPECT_TRUE(SameCommand(cmds[k], cmds[19])) << k;
  // the chest turns red in the fault stand
  EXPECT_EQ(cmds.back().leds.values[static_cast<int>(LedGroup::kChest)][0], 1.0);

  loop.ClearFaultStand();
  ASSERT_EQ(loop.RunCycle(walk), CycleResult::kOk);
  EXPECT_EQ(loop.request().mode, WalkRequest::Mode::kSpeed);
}

// Run: walks on the mailbox's request; a new request clears a fault stand; when `stop` is set it
// requests stand and returns once the robot stands still.
GTEST_TEST(RobotLoopTest, RunWalksThenStopsStanding) {
  testing::TempSocket path("run");
  EchoRobot robot(path.path, 60, 75);
  RequestMailbox mailbox;
  WalkRequest walk;
  walk.mode = WalkRequest::Mode::kSpeed;
  walk.speed = {0.1, 0.0, 0.0};
  mailbox.Post(walk);
  std::atomic<bool> stop{false};
  robot.OnCommand([&](int cycle) {
    if (cycle == 100) mailbox.Post(walk);  // the operator sends the request again
    if (cycle == 200) stop = true;
  });
  RobotLoopOptions o = Options(path.path);
  o.sensor_timeout = 0.02;
  RobotLoop loop(testing::RobotParams(), o);
  int reports = 0;
  const RunResult result = loop.Run(mailbox, stop, -1, [&](const RobotLoop&) { ++reports; });
  EXPECT_EQ(result, RunResult::kStopped);
  EXPECT_EQ(loop.output().state, WalkState::kStanding);
  EXPECT_EQ(loop.stats().fault_stands, 1u);
  EXPECT_FALSE(loop.stats().fault_stand);  // cleared by the request at cycle 100
  EXPECT_GT(loop.stats().cycles, 200u);
  // it walked: some command between the fault and the stop is not a standing one
  bool walked = false;
  const std::vector<ActuatorCommand> cmds = robot.commands();
  for (std::size_t k = 110; k + 1 < cmds.size() && k < 200; ++k) {
    walked = walked || !SameCommand(cmds[k], cmds[k + 1]);
  }
  EXPECT_TRUE(walked);
}

// LoLA restarts (the emulator closes the connection after 30 cycles and accepts the next one):
// the loop reconnects, resets the engine and latches the fault stand.
GTEST_TEST(RobotLoopTest, ReconnectsWhenLolaRestarts) {
  testing::TempSocket path("restart");
  EchoRobot robot(path.path, -1, -1, 30, /*single_client=*/false);
  RequestMailbox mailbox;
  std::atomic<bool> stop{false};
  RobotLoop loop(testing::RobotParams(), Options(path.path));
  EXPECT_EQ(loop.Run(mailbox, stop, 75, nullptr), RunResult::kCycleLimit);
  EXPECT_EQ(loop.stats().reconnects, 2u);
  EXPECT_TRUE(loop.stats().fault_stand);
  robot.emulator().Stop();
  EXPECT_EQ(robot.emulator().stats().clients, 3);
}

// LoLA goes away for good: Run gives up after reconnect_timeout. No LoLA at start: kNoConnection.
GTEST_TEST(RobotLoopTest, GivesUpWithoutLola) {
  testing::TempSocket path("gone");
  EchoRobot robot(path.path, -1, -1, 10);
  RequestMailbox mailbox;
  std::atomic<bool> stop{false};
  RobotLoopOptions o = Options(path.path);
  o.reconnect_timeout = 0.05;
  RobotLoop loop(testing::RobotParams(), o);
  EXPECT_EQ(loop.Run(mailbox, stop, -1, nullptr), RunResult::kConnectionLost);
  EXPECT_EQ(loop.stats().commands_sent, 10u);

  testing::TempSocket nothing("nothing");
  o = Options(nothing.path);
  o.connect_timeout = 0.05;
  RobotLoop lonely(testing::RobotParams(), o);
  EXPECT_EQ(lonely.Run(mailbox, stop, -1, nullptr), RunResult::kNoConnection);
  EXPECT_STRNE(RunResultName(RunResult::kNoConnection), "?");
  EXPECT_STREQ(CycleResultName(CycleResult::kLate), "late");
}

}  // namespace
}  // namespace lipmwalk::lola
