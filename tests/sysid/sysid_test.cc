#include "sysid/sysid.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/temp_dir.h"
#include "record/excitation.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace lipmwalk::sysid {
namespace {

namespace fs = std::filesystem;

using lipmwalk::testing::TempDir;

// A record of a simulated run: `body` is the scenario text, `v` the hidden robot, at the replay's
// physics step.
record::Record Simulate(const std::string& body, const sim::RobotVariation& v,
                        const fs::path& file) {
  sim::Scenario s = sim::ParseScenario(body, "test.yaml");
  s.physics_dt_s = kReplayPhysicsStep_s;  // the replay's model: the same step
  s.variation = v;
  sim::RunOptions o;
  o.write_files = false;
  o.record_path = file.string();
  sim::RunScenario(s, o);
  return record::ReadRecord(file.string());
}

const char kAir[] = "controller: excite\nfixed_base: true\nduration_s: 4\nnoise: none\n";
const char kAirNoisy[] = "controller: excite\nfixed_base: true\nduration_s: 4\nnoise: default\n";

Log AirLog(const record::Record& rec) { return Log{"air", rec, true}; }

TEST(SysidTest, ParametersSetAndReadTheirFields) {
  sim::RobotVariation v;
  for (const Parameter& p : AirParameters()) {
    EXPECT_EQ(p.joints.size(), 11u) << p.name;
    EXPECT_DOUBLE_EQ(Value(p, v), p.nominal) << p.name;
    const double x = 0.5 * (p.lo + p.hi);
    Apply(p, x, &v);
    EXPECT_DOUBLE_EQ(Value(p, v), x);
  }
  EXPECT_DOUBLE_EQ(v.armature_scale[Index(Joint::kRAnkleRoll)], 2.1);
  EXPECT_DOUBLE_EQ(v.armature_scale[Index(Joint::kLShoulderPitch)], 1.0);  // arms untouched
  const std::vector<Parameter> floor = FloorParameters();
  ASSERT_EQ(floor.size(), 13u);
  EXPECT_EQ(floor[1].name, "LHipRoll.joint_offset_rad");
  Apply(floor[1], 0.02, &v);
  EXPECT_DOUBLE_EQ(v.joint_offset_rad[Index(Joint::kLHipRoll)], 0.02);
  Apply(floor[12], -0.01, &v);
  EXPECT_DOUBLE_EQ(v.imu_angle_bias_rad[1], -0.01);
}

// The replay runs the same simulator on the same commands: a noise-free record of the nominal
// robot comes back to the digits of the file; with the default noise (12-bit encoders, step
// 2 pi / 4096 = 1.53 mrad) the residual is about the quantisation's RMS, step / sqrt(12) =
// 0.44 mrad.
TEST(SysidTest, ReplayReproducesTheRecordOfTheSameRobot) {
  TempDir dir("replay");
  const record::Record clean = Simulate(kAir, sim::RobotVariation{}, dir.path / "clean.csv");
  const Residual r0 = Predict(AirLog(clean), sim::RobotVariation{}, FitOptions{});
  EXPECT_EQ(r0.rows, static_cast<int>(clean.rows.size()));
  EXPECT_LT(r0.legs_rad, 1e-7);
  const record::Record noisy = Simulate(kAirNoisy, sim::RobotVariation{}, dir.path / "noisy.csv");
  const Residual r1 = Predict(AirLog(noisy), sim::RobotVariation{}, FitOptions{});
  const double quantisation = 2.0 * 3.14159265358979 / 4096.0 / std::sqrt(12.0);
  // 25 %: the friction holds joints still for many cycles, so the rounding errors are fewer
  // independent draws than rows
  EXPECT_NEAR(r1.legs_rad, quantisation, 0.25 * quantisation);
}

// A delay of 3 physics steps (6 ms) in the air: the nominal replay misses it by mrads; the grid
// finds it exactly (whole steps), and the replay is then exact again (noise-free record).
TEST(SysidTest, ShortFitFindsTheDelayInTheAir) {
  TempDir dir("fit");
  sim::RobotVariation hidden;
  hidden.extra_latency_s = 0.006;
  const record::Record rec = Simulate(kAir, hidden, dir.path / "air.csv");
  FitOptions o;
  o.fit_servo = false;
  o.fit_offsets = false;
  o.max_latency_steps = 6;
  const FitResult fit = Fit({AirLog(rec)}, o);
  EXPECT_NEAR(fit.variation.extra_latency_s, 0.006, 1e-12);
  ASSERT_EQ(fit.stages.size(), 1u);
  EXPECT_GT(fit.stages[0].before.legs_rad, 5e-3);
  EXPECT_LT(fit.stages[0].after.legs_rad, 1e-6);
}

// An encoder offset on a standing robot. The servo closes its loop on the encoder, so the joint
// settles 26 mrad off and the readings still show the target: only the torso angles and the FSRs
// see it. They see the leg's tilt, which the hip roll and the ankle roll (parallel axes in the
// stand posture) make together: the fit pins their sum (to 3 mrad here), not the split, which the
// prior decides (doc/sysid.md, identifiability).
TEST(SysidTest, StandingShowsTheSumOfTheOffsetsAlongALeg) {
  TempDir dir("stand");
  sim::RobotVariation hidden;
  hidden.joint_offset_rad[Index(Joint::kLHipRoll)] = 0.026;
  const record::Record rec =
      Simulate("controller: stand\nduration_s: 3\nnoise: none\n", hidden, dir.path / "s.csv");
  FitOptions o;
  const FitResult fit = Fit({Log{"stand", rec, false}}, o);
  const LolaJointArray& x = fit.variation.joint_offset_rad;
  EXPECT_NEAR(x[Index(Joint::kLHipRoll)] + x[Index(Joint::kLAnkleRoll)], 0.026, 3e-3);
  ASSERT_EQ(fit.stages.size(), 1u);
  std::printf("%s", FitMarkdown(fit, {}, {}).c_str());
  EXPECT_LT(fit.stages[0].after.fsr_kg, 0.1 * fit.stages[0].before.fsr_kg);
}

// The air excitation's smooth part starts 0.5 s after its last jump of more than 0.1 rad, the
// switch from the square waves (+-A, A = 0.15 rad on the pitch joints) to the chirp (which starts
// at q0): at t = hold_s + steps_s = 9 s. The chirp's steepest change, 2 pi f1 A chirp_scale =
// 2 pi 3 Hz 0.075 rad per second, is 17 mrad per 12 ms cycle; its end's jump back to q0 at most
// its amplitude, 0.075 rad: neither counts.
TEST(SysidTest, SmoothRowsStartHalfASecondAfterTheSquareWaves) {
  const record::ExcitationSpec spec;
  LolaJointArray q0{};
  q0[Index(Joint::kLHipPitch)] = q0[Index(Joint::kRHipPitch)] = -0.4;
  q0[Index(Joint::kLKneePitch)] = q0[Index(Joint::kRKneePitch)] = 0.9;
  q0[Index(Joint::kLAnklePitch)] = q0[Index(Joint::kRAnklePitch)] = -0.5;
  record::Record rec;
  int first_chirp_row = -1;
  for (int k = 0; k * 0.012 < spec.duration_s(); ++k) {
    record::CycleRow row;
    row.time_s = k * 0.012;
    row.target = record::ExcitationTargets(spec, q0, row.time_s);
    if (first_chirp_row < 0 && row.time_s - spec.hold_s - spec.steps_s >= 0.0) first_chirp_row = k;
    rec.rows.push_back(row);
  }
  ASSERT_GT(first_chirp_row, 0);
  const int start = SmoothRowsStart(rec);
  ASSERT_GT(start, first_chirp_row);
  EXPECT_GE(rec.rows[start].time_s, rec.rows[first_chirp_row].time_s + 0.5);
  EXPECT_LT(rec.rows[start - 1].time_s, rec.rows[first_chirp_row].time_s + 0.5);
  // the chirp alone has no jump
  record::Record chirp;
  chirp.rows.assign(rec.rows.begin() + first_chirp_row, rec.rows.end());
  EXPECT_EQ(SmoothRowsStart(chirp), -1);
}

// Of a parabola sampled anywhere, the vertex; where the samples show no minimum inside their range
// (concave, or monotonic), the best sample.
TEST(SysidTest, ProfileMinimumIsTheFittedParabolasVertex) {
  std::vector<double> x, c;
  for (int i = -6; i <= 6; ++i) {
    x.push_back(0.005 + 0.00025 * i);
    c.push_back(2e4 * std::pow(x.back() - 0.0061, 2) + 0.3);
  }
  EXPECT_NEAR(ProfileMinimum(x, c), 0.0061, 1e-12);
  // a symmetric ripple on the samples around the vertex leaves it in place
  std::vector<double> rippled = c;
  for (std::size_t i = 0; i < rippled.size(); ++i) rippled[i] += (i % 2 == 0 ? 0.01 : -0.01);
  std::vector<double> xs{0.0049, 0.0055, 0.0061, 0.0067, 0.0073};
  std::vector<double> cs;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    cs.push_back(2e4 * std::pow(xs[i] - 0.0061, 2) + (i % 2 == 0 ? 0.01 : -0.01));
  }
  EXPECT_NEAR(ProfileMinimum(xs, cs), 0.0061, 1e-12);
  // concave: the lower end
  std::vector<double> concave;
  for (double xi : x) concave.push_back(-std::pow(xi - 0.0049, 2));
  EXPECT_DOUBLE_EQ(ProfileMinimum(x, concave), x.back());
  // a vertex beyond the samples: the best sample
  std::vector<double> falling;
  for (double xi : x) falling.push_back(std::pow(xi - 0.02, 2));
  EXPECT_DOUBLE_EQ(ProfileMinimum(x, falling), x.back());
  EXPECT_THROW(ProfileMinimum({0.0, 1.0}, {1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(ProfileMinimum({0.0, 1.0, 2.0}, {1.0, 0.0}), std::invalid_argument);
}

// Stage 1c's scan on a 16 s air log (the square waves, the chirp) of a robot whose only
// difference from the nominal is a 6 mrad dead band in every leg joint, with the default noise
// (the 12-bit encoders): every other parameter exact, the smooth rows' cost is least within a
// fine step (0.25 mrad) of the truth; from the nominal's 0 the coarse scan lands within a coarse
// step (1 mrad).
TEST(SysidTest, BacklashProfileFindsTheDeadBandInTheAir) {
  TempDir dir("backlash");
  sim::RobotVariation hidden;
  for (int j : LegJoints()) hidden.backlash_rad[j] = 0.006;
  const record::Record rec =
      Simulate("controller: excite\nfixed_base: true\nduration_s: 16\nnoise: default\n", hidden,
               dir.path / "air.csv");
  const Log air = AirLog(rec);
  FitOptions o;
  const Parameter backlash = AirParameters()[2];
  ASSERT_EQ(backlash.field, Field::kBacklash);
  const BacklashProfile p = ProfileBacklash({&air}, sim::RobotVariation{}, backlash, o);
  std::printf("coarse %.2f mrad, fitted %.3f mrad, %d replays\n", 1e3 * p.coarse_minimum_rad,
              1e3 * p.backlash_rad, p.evaluations);
  EXPECT_NEAR(p.coarse_minimum_rad, 0.006, o.backlash_coarse_step);
  EXPECT_NEAR(p.backlash_rad, 0.006, o.backlash_fine_step);
  // 31 coarse points over [0, 30 mrad], 12 fine ones
  EXPECT_EQ(p.evaluations, 31 + 2 * o.backlash_fine_points);
  // a log without square waves has no smooth rows: nothing is replayed
  const Log stand{"stand", record::Record{}, true};
  const BacklashProfile none = ProfileBacklash({&stand}, hidden, backlash, o);
  EXPECT_EQ(none.evaluations, 0);
  EXPECT_DOUBLE_EQ(none.backlash_rad, 0.006);
}

// The expectation over the replay's initial state: replays = 1 is Predict itself; a robot
// without backlash replays a walk the same from any initial posture within the encoder's step
// to a fraction of it (the group RMS moves by less than the quantisation's 0.44 mrad).
TEST(SysidTest, PredictMeanAveragesOverTheInitialPosture) {
  TempDir dir("mean");
  const record::Record rec = Simulate(
      "controller: walk\nduration_s: 3\nnoise: default\ncommands:\n  - {t: 0.0, mode: stand}\n"
      "  - {t: 1.0, mode: speed, vx: 0.1, vy: 0.0, vtheta: 0.0}\n",
      sim::RobotVariation{}, dir.path / "walk.csv");
  const Log walk{"walk", rec, false};
  sim::RobotVariation other;
  other.joint_offset_rad[Index(Joint::kLHipRoll)] = 0.01;
  const FitOptions o;
  const Residual one = Predict(walk, other, o);
  const Residual m1 = PredictMean(walk, other, o, 1);
  EXPECT_DOUBLE_EQ(m1.legs_rad, one.legs_rad);
  EXPECT_DOUBLE_EQ(m1.fsr_kg, one.fsr_kg);
  EXPECT_EQ(m1.rows, one.rows);
  const Residual m4 = PredictMean(walk, other, o, 4);
  const double quantisation = 2.0 * 3.14159265358979 / 4096.0 / std::sqrt(12.0);
  EXPECT_NEAR(m4.legs_rad, one.legs_rad, quantisation);
  EXPECT_GT(m4.fsr_kg, 0.0);
  EXPECT_EQ(PredictMean(walk, other, o, 0).rows, 0);
}

TEST(SysidTest, VariationYamlReadsBackAsAProfile) {
  TempDir dir("yaml");
  sim::RobotVariation v;
  v.extra_latency_s = 0.004;
  v.joint_offset_rad[Index(Joint::kLAnklePitch)] = -0.0125;
  v.imu_angle_bias_rad = {0.01, -0.002};
  v.armature_scale.fill(1.0);
  for (int j : LegJoints()) v.servo_strength_scale[j] = 0.8;
  const fs::path file = dir.path / "robot_variation.yaml";
  std::ofstream(file) << VariationYaml(v);
  const sim::RobotVariation back =
      sim::LoadRobotVariationFile(file.string(), sim::DefaultProfileDir());
  EXPECT_NEAR(back.extra_latency_s, 0.004, 1e-9);
  EXPECT_NEAR(back.joint_offset_rad[Index(Joint::kLAnklePitch)], -0.0125, 1e-9);
  EXPECT_NEAR(back.imu_angle_bias_rad[0], 0.01, 1e-9);
  EXPECT_NEAR(back.imu_angle_bias_rad[1], -0.002, 1e-9);
  for (int j : LegJoints()) EXPECT_NEAR(back.servo_strength_scale[j], 0.8, 1e-9);
  EXPECT_DOUBLE_EQ(back.servo_strength_scale[Index(Joint::kHeadYaw)], 1.0);
}

TEST(SysidTest, BaseAndCycleOfARecord) {
  record::Record rec;
  EXPECT_TRUE(IsFixedBase(rec, "r", "fixed"));
  EXPECT_FALSE(IsFixedBase(rec, "r", "free"));
  EXPECT_THROW(IsFixedBase(rec, "r", ""), record::RecordError);
  rec.metadata = {{"base", "free"}};
  EXPECT_FALSE(IsFixedBase(rec, "r", "fixed"));  // the record's own word counts
  rec.metadata = {{"base", "upside down"}};
  EXPECT_THROW(IsFixedBase(rec, "r", "fixed"), record::RecordError);
  EXPECT_DOUBLE_EQ(CycleOf(rec), 0.012);  // nothing to go by
  for (int k = 0; k < 5; ++k) {
    record::CycleRow row;
    row.time_s = 0.01 * k + (k == 2 ? 0.0004 : 0.0);  // jitter
    rec.rows.push_back(row);
  }
  EXPECT_DOUBLE_EQ(CycleOf(rec), 0.010);
  rec.metadata = {{"cycle_s", "0.012000"}};
  EXPECT_DOUBLE_EQ(CycleOf(rec), 0.012);
}

// The program: a record in, the three files out; the YAML loads as a robot variation.
TEST(SysidTest, ProgramWritesTheVariationAndTheReport) {
  TempDir dir("cli");
  sim::RobotVariation hidden;
  hidden.extra_latency_s = 0.004;
  Simulate(kAir, hidden, dir.path / "air.csv");
  const char* bin = std::getenv("LIPMWALK_BINARY_DIR");
  const std::string program = std::string(bin != nullptr ? bin : "build") + "/bin/lipmwalk-sysid";
  const fs::path out = dir.path / "fit";
  const std::string cmd = program + " " + (dir.path / "air.csv").string() + " --out " +
                          out.string() + " --no-servo --no-offsets --quiet > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << cmd;
  const sim::RobotVariation back = sim::LoadRobotVariationFile(
      (out / "robot_variation.yaml").string(), sim::DefaultProfileDir());
  EXPECT_NEAR(back.extra_latency_s, 0.004, 1e-9);
  std::ifstream json(out / "fit.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_NE(text.str().find("\"name\": \"extra_latency_s\", \"nominal\": 0, \"value\": 0.004"),
            std::string::npos)
      << text.str();
  EXPECT_TRUE(fs::exists(out / "fit.md"));
  // a record without `# base:` needs --base
  std::ofstream(dir.path / "robot.csv") << "time_s\n";
  const std::string bad = program + " " + (dir.path / "robot.csv").string() + " --out " +
                          out.string() + " --quiet > /dev/null 2>&1";
  const int s2 = std::system(bad.c_str());
  ASSERT_TRUE(WIFEXITED(s2));
  EXPECT_EQ(WEXITSTATUS(s2), 2);
}

}  // namespace
}  // namespace lipmwalk::sysid
