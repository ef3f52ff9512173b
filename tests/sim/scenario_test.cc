#include "sim/scenario.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/temp_dir.h"
#include "config/yaml_reader.h"
#include "sim/runner.h"

namespace lipmwalk::sim {
namespace {

std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? v : ".";
}

// The scenario of the issue, verbatim.
constexpr const char* kIssueExample = R"(robot: nao_v6
cycle_s: 0.012          # engine cycle
duration_s: 20
seed: 1
noise: default          # or none
closed_loop: true       # false = observer/correction off (once they exist)
params: {}              # overrides of engine parameters (names as in the parameter file)
commands:               # piecewise-constant walk requests
  - {t: 0.0, mode: stand}
  - {t: 1.0, mode: speed, vx: 0.20, vy: 0.0, vtheta: 0.0}      # m/s, m/s, rad/s
  - {t: 8.0, mode: target, x: 1.0, y: 0.5, theta: 1.57}        # relative target, m and rad
pushes:
  - {t: 5.0, impulse_Ns: [0.0, 1.5, 0.0], duration_s: 0.1}     # applied at the torso CoM
)";

GTEST_TEST(ScenarioTest, ReadsTheIssuesExample) {
  const Scenario s = ParseScenario(kIssueExample, "example.yaml");
  EXPECT_EQ(s.robot, "nao_v6");
  EXPECT_EQ(s.version, body::RobotVersion::kV6);
  EXPECT_EQ(s.cycle_s, 0.012);
  EXPECT_EQ(s.duration_s, 20.0);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.noise_name, "default");
  EXPECT_TRUE(s.noise.quantize_joints);
  EXPECT_TRUE(s.closed_loop);
  EXPECT_TRUE(s.params.IsMap());
  ASSERT_EQ(s.commands.size(), 3u);
  EXPECT_EQ(s.commands[1].request.mode, WalkRequest::Mode::kSpeed);
  EXPECT_EQ(s.commands[1].request.speed.x, 0.20);
  EXPECT_EQ(s.commands[2].request.mode, WalkRequest::Mode::kTarget);
  EXPECT_EQ(s.commands[2].request.target.theta, 1.57);
  EXPECT_EQ(s.commands[2].request.id, 3u);
  ASSERT_EQ(s.pushes.size(), 1u);
  EXPECT_EQ(s.pushes[0].impulse[1], 1.5);
  EXPECT_EQ(s.pushes[0].duration, 0.1);
  EXPECT_EQ(CommandedPartStart(s), 1.0);
}

GTEST_TEST(ScenarioTest, DefaultsFollowTheRobot) {
  const Scenario v6 = ParseScenario("duration_s: 1\n", "v6");
  EXPECT_EQ(v6.cycle_s, 0.012);
  EXPECT_EQ(v6.latency.actuator_frames, 1);
  EXPECT_EQ(v6.latency.sensor_frames, 1);
  EXPECT_EQ(v6.controller, "walk");
  EXPECT_EQ(v6.noise_name, "default");
  EXPECT_TRUE(v6.stop_on_fall);
  const Scenario v5 = ParseScenario("robot: nao_v5\nduration_s: 1\n", "v5");
  EXPECT_EQ(v5.cycle_s, 0.010);
  EXPECT_EQ(v5.latency.actuator_frames, 2);
  const Scenario custom = ParseScenario(
      "duration_s: 1\nlatency: {sensor_frames: 3}\nnoise: {base: none, gyro_std: 0.01}\n"
      "params: {walk: {height: 0.25}}\n",
      "custom");
  EXPECT_EQ(custom.latency.actuator_frames, 1);
  EXPECT_EQ(custom.latency.sensor_frames, 3);
  EXPECT_EQ(custom.noise_name, "custom");
  EXPECT_EQ(custom.noise.gyro_std, 0.01);
  EXPECT_FALSE(custom.noise.quantize_joints);
  // the engine's parameters are kept as written, with their lines
  EXPECT_EQ(custom.params["walk"]["height"].as<double>(), 0.25);
  EXPECT_EQ(custom.params.Mark().line, 3);
}

GTEST_TEST(ScenarioTest, RequestsArePiecewiseConstant) {
  const Scenario s = ParseScenario(kIssueExample, "example.yaml");
  EXPECT_EQ(RequestAt(s, 0.5).mode, WalkRequest::Mode::kStand);
  EXPECT_EQ(RequestAt(s, 1.0).mode, WalkRequest::Mode::kSpeed);
  EXPECT_EQ(RequestAt(s, 7.999).mode, WalkRequest::Mode::kSpeed);
  EXPECT_EQ(RequestAt(s, 8.0).mode, WalkRequest::Mode::kTarget);
  EXPECT_EQ(RequestAt(s, 100.0).mode, WalkRequest::Mode::kTarget);
  const Scenario steps = ParseScenario(
      "duration_s: 5\ncommands:\n  - {t: 1, mode: steps, steps: [[0.05, 0, 0], [0.05, 0.01, "
      "0.1]]}\n",
      "steps");
  const WalkRequest r = RequestAt(steps, 2.0);
  EXPECT_EQ(r.mode, WalkRequest::Mode::kSteps);
  EXPECT_EQ(r.num_steps, 2);
  EXPECT_EQ(r.steps[1].step.theta, 0.1);
  EXPECT_EQ(RequestAt(steps, 0.5).mode, WalkRequest::Mode::kStand);
}

struct BadCase {
  const char* text;
  std::vector<const char*> expected;  // substrings of the message
};

GTEST_TEST(ScenarioTest, AnyCommandCarriesAHeadRequest) {
  const Scenario s = ParseScenario(
      "duration_s: 4\ncommands:\n  - {t: 0, mode: stand, head: [0.5, -0.25]}\n"
      "  - {t: 1, mode: speed, vx: 0.1}\n",
      "head.yaml");
  ASSERT_EQ(s.commands.size(), 2u);
  EXPECT_TRUE(s.commands[0].request.upper_body.head);
  EXPECT_EQ(s.commands[0].request.upper_body.head_yaw_rad, 0.5);
  EXPECT_EQ(s.commands[0].request.upper_body.head_pitch_rad, -0.25);
  EXPECT_FALSE(s.commands[1].request.upper_body.head);  // each command is the whole request
}

GTEST_TEST(ScenarioTest, ErrorsNameTheFileTheLineAndTheKey) {
  const std::vector<BadCase> cases = {
      {"duration_s: 2\npushs: []\n", {"bad.yaml:2:1:", "pushs", "unknown key"}},
      {"duration_s: 2\ncycle_s: fast\n",
       {"bad.yaml:2:10:", "cycle_s", "expected a number", "fast"}},
      {"duration_s: 2\nseed: 1.5\n", {"bad.yaml:2:7:", "seed", "integer"}},
      {"duration_s: 2\nclosed_loop: maybe\n", {"bad.yaml:2:14:", "closed_loop", "true or false"}},
      {"duration_s: 2\ncommands:\n  - {t: 0, mode: speed, vx: 5}\n",
       {"bad.yaml:3:", "commands[0].vx", "out of range"}},
      {"duration_s: 2\ncommands:\n  - {t: 0, mode: speed, speed: 1}\n",
       {"bad.yaml:3:", "commands[0].speed", "unknown key"}},
      {"duration_s: 2\ncommands:\n  - {t: 1, mode: stand}\n  - {t: 0.5, mode: stand}\n",
       {"bad.yaml:4:", "commands[1].t", "increase"}},
      {"duration_s: 2\ncommands:\n  - {t: 1, mode: run}\n", {"bad.yaml:3:", "commands[0].mode"}},
      {"duration_s: 2\ncommands:\n  - {t: 0, mode: stand, head: [0.5]}\n",
       {"bad.yaml:3:", "commands[0].head", "[yaw, pitch]"}},
      {"duration_s: 2\ncommands:\n  - {t: 0, mode: stand, head: [0.5, 9]}\n",
       {"bad.yaml:3:", "commands[0].head[1]", "out of range"}},
      {"duration_s: 2\npushes:\n  - {t: 1, impulse_Ns: [1, 2], duration_s: 0.1}\n",
       {"bad.yaml:3:", "pushes[0].impulse_Ns"}},
      {"duration_s: 2\nnoise: loud\n", {"bad.yaml:2:8:", "noise", "loud"}},
      {"duration_s: 2\nlatency: {sensor_frames: -1}\n",
       {"bad.yaml:2:", "latency.sensor_frames", "out of range"}},
      {"duration_s: 2\nphysics_dt_s: 0.002\ncycle_s: 0.011\n",
       {"bad.yaml:3:10: cycle_s: must be a whole multiple of physics_dt_s (0.002 s)"}},
      // the robot's own cycle (no cycle_s): the step is the key at fault (issue 10; on 318aef7
      // this was accepted and failed only in the Simulator's constructor, without file or line)
      {"duration_s: 2\nrobot: nao_v5\nphysics_dt_s: 0.004\n",
       {"bad.yaml:3:15: physics_dt_s: nao_v5's cycle of 0.01 s must be a whole multiple of it"}},
      {"duration_s: 2\nphysics_dt_s: 0.005\n",
       {"bad.yaml:2:15: physics_dt_s: nao_v6's cycle of 0.012 s must be a whole multiple"}},
      // the engine's controller: a cycle the engine's parameters reject (found by the invariant
      // of fuzz/scenario_file_fuzz.cc: the run failed later, in the engine's constructor)
      {"duration_s: 2\ncycle_s: 0.03\n",
       {"bad.yaml:2:10: cycle_s: value 0.03 is outside the engine's cycle_time range [0.005, "
        "0.02]"}},
      {"duration_s: 2\ncontroller: walk\ncycle_s: 0.004\n", {"bad.yaml:3:10: cycle_s", "engine"}},
      {"robot: nao_v6\n", {"bad.yaml", "duration_s", "missing"}},
      {"duration_s: 2\nrobot: [nao\n", {"bad.yaml:", "YAML syntax error"}},
  };
  for (const BadCase& c : cases) {
    try {
      ParseScenario(c.text, "bad.yaml");
      ADD_FAILURE() << "accepted:\n" << c.text;
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      for (const char* part : c.expected) {
        EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
      }
    }
  }
}

// Issue 10: the physics step when a scenario sets none is the robot's converged default
// (doc/simulator.md "The default physics step"): 3 steps per 12 ms V6 cycle for a robot without
// play, 6 with play in any joint (a 4 ms step does not resolve the dead band) or an extra latency
// finer than 4 ms, 5 per 10 ms V5 (10 with play)
// cycle; an explicit physics_dt_s wins; a cycle that is no multiple of the robot's step takes
// the coarsest divisor below it. On 318aef7 every robot simulated at 2 ms.
GTEST_TEST(ScenarioTest, TheDefaultPhysicsStepFollowsTheRobot) {
  const RobotVariation nominal;
  RobotVariation play;
  play.backlash_rad[Index(Joint::kRAnkleRoll)] = 0.001;
  EXPECT_EQ(DefaultPhysicsStep(body::RobotVersion::kV6, nominal), 0.004);
  EXPECT_EQ(DefaultPhysicsStep(body::RobotVersion::kV6, play), 0.002);
  EXPECT_EQ(DefaultPhysicsStep(body::RobotVersion::kV5, nominal), 0.002);
  EXPECT_EQ(DefaultPhysicsStep(body::RobotVersion::kV5, play), 0.001);
  const Scenario v6 = ParseScenario("duration_s: 1\n", "v6");
  EXPECT_EQ(v6.physics_dt_s, 0.004);
  EXPECT_EQ(MakeSimOptions(v6).model.timestep, 0.004);
  const Scenario v5 = ParseScenario("robot: nao_v5\nduration_s: 1\n", "v5");
  EXPECT_EQ(v5.physics_dt_s, 0.002);
  EXPECT_EQ(MakeSimOptions(v5).model.timestep, 0.002);
  // the shipped stand scenario sets cycle_s: 0.012 and no step
  EXPECT_EQ(LoadScenario(Env("LIPMWALK_SOURCE_DIR") + "/scenarios/stand.yaml").physics_dt_s, 0.004);
  // the robot the file simulates: the profiles with play (worn, weak_knees, new) and a random
  // robot at 2 ms, one with only offsets (miscalibrated) at 4 ms
  for (const char* profile : {"worn", "weak_knees", "new"}) {
    EXPECT_EQ(ParseScenario(
                  std::string("duration_s: 1\nrobot_variation: {profile: ") + profile + "}\n", "p")
                  .physics_dt_s,
              0.002)
        << profile;
  }
  EXPECT_EQ(ParseScenario("duration_s: 1\nrobot_variation: {random: {seed: 3, spread: 1}}\n", "r")
                .physics_dt_s,
            0.002);
  EXPECT_EQ(
      ParseScenario("duration_s: 1\nrobot_variation: {profile: miscalibrated}\n", "m").physics_dt_s,
      0.004);
  EXPECT_EQ(
      ParseScenario("duration_s: 1\nrobot_variation: {backlash_rad: {LKneePitch: 0.01}}\n", "b")
          .physics_dt_s,
      0.002);
  // an extra latency in whole 4 ms steps keeps 4 ms; a finer one needs the finer step
  EXPECT_EQ(
      ParseScenario("duration_s: 1\nrobot_variation: {extra_latency_s: 0.008}\n", "l").physics_dt_s,
      0.004);
  EXPECT_EQ(
      ParseScenario("duration_s: 1\nrobot_variation: {extra_latency_s: 0.006}\n", "l").physics_dt_s,
      0.002);
  // an explicit step wins, finer or coarser (where it divides the cycle)
  EXPECT_EQ(ParseScenario("duration_s: 1\nphysics_dt_s: 0.001\n", "s").physics_dt_s, 0.001);
  EXPECT_EQ(
      ParseScenario("duration_s: 1\nphysics_dt_s: 0.004\nrobot_variation: {profile: worn}\n", "s")
          .physics_dt_s,
      0.004);
  EXPECT_EQ(ParseScenario("robot: nao_v5\nduration_s: 1\nphysics_dt_s: 0.0025\n", "s").physics_dt_s,
            0.0025);
  EXPECT_EQ(ParseScenario("robot: nao_v5\nduration_s: 1\nphysics_dt_s: 0.005\n", "s").physics_dt_s,
            0.005);
  // a V6 at the V5's 10 ms cycle: 3 steps of 10/3 ms, the coarsest not above 4 ms
  EXPECT_DOUBLE_EQ(ParseScenario("duration_s: 1\ncycle_s: 0.010\n", "s").physics_dt_s, 0.010 / 3);
  EXPECT_DOUBLE_EQ(DefaultPhysicsStep(body::RobotVersion::kV6, nominal, 0.016), 0.004);
  EXPECT_DOUBLE_EQ(DefaultPhysicsStep(body::RobotVersion::kV6, play, 0.005), 0.005 / 3);
  EXPECT_DOUBLE_EQ(DefaultPhysicsStep(body::RobotVersion::kV5, nominal, 0.005), 0.005 / 3);
  EXPECT_DOUBLE_EQ(
      ParseScenario("robot: nao_v5\nduration_s: 1\nrobot_variation: {profile: worn}\n", "v5w")
          .physics_dt_s,
      0.001);
  EXPECT_DOUBLE_EQ(DefaultPhysicsStep(body::RobotVersion::kV6, nominal, 0.002), 0.002);
}

// The run takes the step: 3 physics steps per cycle on the V6 (6 with play), 5 on the V5, unless
// the file says.
GTEST_TEST(ScenarioTest, ARunSimulatesAtTheDefaultStep) {
  RunOptions o;
  o.write_files = false;
  const auto steps = [&](const std::string& text) {
    const RunResult r = RunScenario(ParseScenario(text, "run.yaml"), o);
    return static_cast<double>(r.physics_steps) / r.cycles;
  };
  EXPECT_EQ(steps("controller: stand\nduration_s: 0.12\n"), 3.0);
  EXPECT_EQ(steps("robot: nao_v5\ncontroller: stand\nduration_s: 0.1\n"), 5.0);
  EXPECT_EQ(steps("controller: stand\nduration_s: 0.12\nrobot_variation: {profile: worn}\n"), 6.0);
  EXPECT_EQ(steps("controller: stand\nduration_s: 0.12\nphysics_dt_s: 0.002\n"), 6.0);
}

GTEST_TEST(ScenarioTest, OtherControllersKeepTheWholeCycleRange) {
  EXPECT_EQ(ParseScenario("duration_s: 2\ncontroller: stand\ncycle_s: 0.03\n", "s.yaml").cycle_s,
            0.03);
}

GTEST_TEST(ScenarioTest, TheShippedScenariosLoad) {
  int n = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(Env("LIPMWALK_SOURCE_DIR") + "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(LoadScenario(entry.path().string())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 2);
  EXPECT_THROW(LoadScenario("/no/such/file.yaml"), ScenarioError);
}

// Issue 11: each of these was accepted silently (the first of two keys won, the second document
// was ignored). The message names file:line:column: key: what.
GTEST_TEST(ScenarioTest, AKeyTwiceAtAnyDepthOrASecondDocumentIsAnError) {
  const std::vector<BadCase> cases = {
      {"duration_s: 2\nseed: 1\nduration_s: 30\n",
       {"dup.yaml:3:1: duration_s: given twice (first at line 1, column 1)"}},
      {"duration_s: 2\ncommands:\n  - {t: 0, mode: speed, vx: 0.1, vx: 0.3}\n",
       {"dup.yaml:3:34: commands[0].vx: given twice (first at line 3, column 25)"}},
      {"duration_s: 2\nnoise: {base: none, joint_std: 0.01, joint_std: 0.1}\n",
       {"dup.yaml:2:38: noise.joint_std: given twice (first at line 2, column 21)"}},
      {"duration_s: 2\nlatency: {sensor_frames: 1, sensor_frames: 3}\n",
       {"dup.yaml:2:29: latency.sensor_frames: given twice"}},
      {"duration_s: 2\nparams:\n  pendulum: {height_y: 0.3}\n  pendulum: {pivot_y: 0.05}\n",
       {"dup.yaml:4:3: params.pendulum: given twice"}},
      {"duration_s: 2\nrobot_variation:\n  joint_offset_rad: {LHipRoll: 0.01, LHipRoll: 0.02}\n",
       {"dup.yaml:3:38: robot_variation.joint_offset_rad.LHipRoll: given twice"}},
      {"duration_s: 2\n---\nduration_s: 30\n", {"dup.yaml:3:1:", "a second YAML document"}},
  };
  for (const BadCase& c : cases) {
    try {
      ParseScenario(c.text, "dup.yaml");
      ADD_FAILURE() << "accepted:\n" << c.text;
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      for (const char* part : c.expected) {
        EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
      }
    }
  }
}

GTEST_TEST(ScenarioTest, ADirectoryIsNotAScenario) {
  const testing::TempDir dir("scenario_dir");
  try {
    LoadScenario(dir.path.string());
    ADD_FAILURE() << "a directory was read as a scenario";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), dir.path.string() + ": is a directory, not a YAML file");
  }
}

// A 6 MB scenario grew the simulator to 615 MB (issue 11): files over 1 MiB are refused before
// they are parsed, with the limit in the message.
GTEST_TEST(ScenarioTest, AFileOverTheSizeLimitIsRefusedBeforeParsing) {
  const testing::TempDir dir("scenario_big");
  const std::filesystem::path file = dir.path / "big.yaml";
  {
    std::ofstream out(file);
    out << "duration_s: 2\ncommands:\n";
    for (int i = 0; out.tellp() <= static_cast<std::streamoff>(config::kMaxYamlFileBytes); ++i) {
      out << "  - {t: " << i * 1e-4 << ", mode: speed, vx: 0.1, vy: 0.0, vtheta: 0.0}\n";
    }
  }
  try {
    LoadScenario(file.string());
    ADD_FAILURE() << "a scenario over the limit was read";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(file.string() + ": the file has ", 0), 0u) << what;
    EXPECT_NE(what.find("more than the limit of 1048576 (1 MiB)"), std::string::npos) << what;
  }
  // the same limit for text in memory
  EXPECT_THROW(ParseScenario(std::string(config::kMaxYamlFileBytes + 1, '#'), "big.yaml"),
               ScenarioError);
}

// The command-line tool refuses a bad scenario with the key and line, and runs nothing.
GTEST_TEST(ScenarioTest, TheToolRejectsABadScenarioAndRunsNothing) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("lipmwalk_bad_scenario_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "bad.yaml";
  std::ofstream(file) << "duration_s: 2\ncommands:\n  - {t: 0, mode: stand, vx: 0.1}\n";
  const fs::path out = dir / "out";
  const std::string cmd = Env("LIPMWALK_BINARY_DIR") + "/bin/lipmwalk-sim " + file.string() +
                          " --out " + out.string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string output;
  char buf[256];
  while (std::fgets(buf, sizeof(buf), p) != nullptr) output += buf;
  const int status = pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 2) << output;
  EXPECT_NE(output.find("bad.yaml:3:"), std::string::npos) << output;
  EXPECT_NE(output.find("commands[0].vx"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lipmwalk::sim
