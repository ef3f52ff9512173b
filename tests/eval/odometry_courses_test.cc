#include "eval/odometry_courses.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "sim/controller_factory.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace lipmwalk::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.012;

// A stand-in for the engine: it walks for `walk_cycles` after each new request id or speed, then
// stands; it records the requests it got.
class FakeEngine : public sim::Controller {
 public:
  explicit FakeEngine(int walk_cycles) : walk_cycles_(walk_cycles) {}
  void Update(const SensorFrame&, const WalkRequest& r, MotionOutput* out) override {
    requests.push_back(r);
    const bool fresh =
        r.mode != WalkRequest::Mode::kStand && (r.id != last_id_ || r.mode != last_mode_);
    if (fresh) left_ = walk_cycles_;
    if (r.mode == WalkRequest::Mode::kSpeed) left_ = walk_cycles_;
    last_id_ = r.id;
    last_mode_ = r.mode;
    out->state = left_ > 0 ? WalkState::kWalking : WalkState::kStanding;
    if (left_ > 0) --left_;
  }
  std::vector<WalkRequest> requests;

 private:
  int walk_cycles_;
  int left_ = 0;
  std::uint32_t last_id_ = 0;
  WalkRequest::Mode last_mode_ = WalkRequest::Mode::kStand;
};

// The next target is sent only once the robot has stood kLegSettleS after the previous one: each
// target leg walks 100 cycles, then stands 0.5 s (42 cycles) before the next.
GTEST_TEST(OdometryCoursesTest, TheNextTargetWaitsUntilTheRobotStands) {
  auto fake = std::make_unique<FakeEngine>(100);
  FakeEngine* engine = fake.get();
  const std::vector<CourseLeg> legs = {
      {false, {1.0, 0.0, 0.0}, 0.0}, {false, {0.0, 0.0, 1.57}, 0.0}, {true, {0.0, 0.0, 1.0}, 1.2}};
  CourseController c(std::move(fake), legs, 1.0, kDt);
  MotionOutput out;
  SensorFrame frame;
  const int cycles = static_cast<int>(20.0 / kDt);
  for (int k = 0; k < cycles; ++k) c.Update(frame, WalkRequest{}, &out);
  ASSERT_TRUE(c.done());
  ASSERT_EQ(c.leg_starts().size(), 4u);
  const int settle = static_cast<int>(std::ceil(kLegSettleS / kDt - 1e-9));
  // leg 1 starts once the first leg's 100 walking cycles and the settle have passed
  const double leg1 = c.leg_starts()[1] - c.leg_starts()[0];
  EXPECT_NEAR(leg1, (100 + settle) * kDt, 2.5 * kDt);
  // the requests: stand, then target 1 (one id), target 2 (a new id), the speed, stand
  int first_target = -1, second_target = -1, speed = -1;
  for (int k = 0; k < static_cast<int>(engine->requests.size()); ++k) {
    const WalkRequest& r = engine->requests[k];
    if (r.mode == WalkRequest::Mode::kTarget && first_target < 0) first_target = k;
    if (r.mode == WalkRequest::Mode::kTarget && r.target.theta > 1.0 && second_target < 0) {
      second_target = k;
      EXPECT_NE(r.id, engine->requests[first_target].id);
    }
    if (r.mode == WalkRequest::Mode::kSpeed && speed < 0) speed = k;
  }
  EXPECT_NEAR(first_target * kDt, 1.0, 1.5 * kDt);
  EXPECT_GT(second_target, first_target + 100 + settle - 3);
  EXPECT_GT(speed, second_target + 100 + settle - 3);
  // the speed leg holds its 1.2 s, then stands
  int speed_cycles = 0;
  for (const WalkRequest& r : engine->requests) speed_cycles += r.mode == WalkRequest::Mode::kSpeed;
  EXPECT_NEAR(speed_cycles * kDt, 1.2, 1.5 * kDt);
  EXPECT_EQ(engine->requests.back().mode, WalkRequest::Mode::kStand);
}

// The courses' legs compose to where they should end: the L at (3, 2) turned by 90 deg, the
// square back at the start turned by 360 deg.
GTEST_TEST(OdometryCoursesTest, CoursesEndWhereTheyShould) {
  for (const CourseSpec& c : OdometryCourses()) {
    Pose2 X;
    double turn = 0.0;
    for (const CourseLeg& leg : c.legs) {
      if (leg.speed) {
        turn += leg.value.theta * leg.duration_s;
        continue;
      }
      X = Compose(X, leg.value);
      turn += leg.value.theta;
    }
    EXPECT_NEAR(turn, c.turn_rad, 1e-9) << c.name;
    if (c.name == "L") {
      EXPECT_NEAR(X.x, 3.0, 1e-9);
      EXPECT_NEAR(X.y, 2.0, 1e-9);
    }
    if (c.name == "square") {
      EXPECT_NEAR(X.x, 0.0, 1e-9);
      EXPECT_NEAR(X.y, 0.0, 1e-9);
      EXPECT_NEAR(WrapAngle(X.theta), 0.0, 1e-9);
    }
  }
  for (const Pose2& t : TargetAccuracyTargets()) {
    EXPECT_LE(std::hypot(t.x, t.y), 2.0 + 1e-9);
    EXPECT_LE(std::abs(t.theta), kPi);
  }
}

GTEST_TEST(OdometryCoursesTest, SpreadAndErrors) {
  const OdometrySpread s = OdometrySpreadOf({1.0, 2.0, 3.0, 4.0, 5.0});
  EXPECT_EQ(s.n, 5);
  EXPECT_EQ(s.falls, 0);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_DOUBLE_EQ(s.p90, 4.6);  // linear interpolation: h = 0.9 x 4 = 3.6
  const OdometrySpread f = OdometrySpreadOf({1.0, std::numeric_limits<double>::infinity()});
  EXPECT_EQ(f.falls, 1);
  OdometryRun run;
  run.kind = OdometryRunKind::kTarget;
  run.truth_end = {1.0, 0.0, 0.1};
  run.odometry_end = {1.03, 0.04, 0.1 + 2.0 * kPi / 180.0};
  run.path_length_m = 2.0;
  run.target = {1.0, 0.03, 0.05};
  ComputeRunErrors(&run);
  EXPECT_NEAR(run.position_error_m, 0.05, 1e-12);
  EXPECT_NEAR(run.position_error_pct, 2.5, 1e-9);
  EXPECT_NEAR(run.heading_error_deg, 2.0, 1e-9);
  EXPECT_NEAR(run.target_distance_m, 0.03, 1e-12);
  EXPECT_NEAR(run.target_heading_rad, 0.05, 1e-12);
  run.path_length_m = 0.1;  // on the spot: no percentage
  ComputeRunErrors(&run);
  EXPECT_TRUE(std::isnan(run.position_error_pct));
}

GTEST_TEST(OdometryCoursesTest, OutputsNameTheirKeys) {
  OdometryResult r;
  r.robots = {"nominal"};
  OdometryRun run;
  run.item = "straight";
  run.robot = "nominal";
  run.completed = true;
  run.path = {{0.0, {}, {}}, {1.0, {1.0, 0.0, 0.0}, {1.02, 0.0, 0.0}}};
  r.runs.push_back(run);
  const std::string json = FormatOdometryJson(r, "lipmwalk-eval --odometry", "abc");
  for (const char* key :
       {"\"mode\": \"odometry\"", "\"courses\"", "\"position_error_pct\"", "\"heading_error_deg\"",
        "\"targets\"", "\"drift_deg_per_s\"", "\"runs\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  const std::string report = FormatOdometryReport(r, "lipmwalk-eval --odometry", "abc");
  EXPECT_NE(report.find("## Keys"), std::string::npos);
  const std::string svg = FormatCoursePathsSvg(r);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
}

GTEST_TEST(OdometryCoursesTest, EveryFigureHasItsMedianAnd95PercentInterval) {
  // 5 distinct values: the percentile bootstrap's interval is their range, its exact coverage
  // P(1 <= B <= 4), B ~ Bin(5, 1/2) = 30/32
  const OdometrySpread s = OdometrySpreadOf({3.0, 1.0, 5.0, 2.0, 4.0});
  EXPECT_DOUBLE_EQ(s.ci95_lo, 1.0);
  EXPECT_DOUBLE_EQ(s.ci95_hi, 5.0);
  EXPECT_DOUBLE_EQ(s.coverage, 30.0 / 32.0);
  // a fall stays in the sample as +inf: the median of {1, 2, inf} is 2, the interval reaches inf
  const OdometrySpread f = OdometrySpreadOf({1.0, std::numeric_limits<double>::infinity(), 2.0});
  EXPECT_EQ(f.falls, 1);
  EXPECT_DOUBLE_EQ(f.median, 2.0);
  EXPECT_DOUBLE_EQ(f.ci95_lo, 1.0);
  EXPECT_TRUE(std::isinf(f.ci95_hi));
  // the report and metrics.json: three straight runs of 1, 2 and 3 %
  OdometryResult r;
  r.robots = {"nominal"};
  for (int seed = 1; seed <= 3; ++seed) {
    OdometryRun run;
    run.item = "straight";
    run.robot = "nominal";
    run.seed = static_cast<std::uint64_t>(seed);
    run.completed = true;
    run.position_error_pct = seed;
    run.heading_error_deg = 0.5 * seed;
    r.runs.push_back(run);
  }
  const std::string report = FormatOdometryReport(r, "lipmwalk-eval --odometry", "abc");
  EXPECT_NE(report.find("95 % confidence"), std::string::npos);
  EXPECT_NE(report.find("| straight: end position error <= 3 % of the distance | 2.00 % | 1.00 .. "
                        "3.00 % (75.0 %) | 2.80 % |"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("| straight: end heading error <= 3 deg | 1.00 deg | 0.50 .. 1.50 deg "
                        "(75.0 %) |"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("ci95_lo, ci95_hi"), std::string::npos);
  const std::string json = FormatOdometryJson(r, "lipmwalk-eval --odometry", "abc");
  EXPECT_NE(json.find("\"median\": 2.000000, \"p90\": 2.800000, \"max\": 3.000000, \"ci95_lo\": "
                      "1.000000, \"ci95_hi\": 3.000000, \"coverage\": 0.750000"),
            std::string::npos)
      << json;
}

// The square course (odometry_courses.h) on the miscalibrated robot with exact sensors (noise
// base none, the encoders' quantisation alone): the odometry's heading is the gyro's, and what is
// left is how it is integrated. This robot's asymmetric gait sways in roll and pitch in phase;
// with the simulator's cycle-mean gyro taken at the cycle's end tilt the heading rate rectified
// dt/2 <roll rate x pitch rate>, about 0.0007 rad/s: on main 318aef7 the odometry ended 3.27 deg
// off the true heading (the nominal robot 0.70 deg). At the cycle's mid tilt
// (gyro_odometry_test ACycleMeanGyroIsTakenAtTheCyclesMidTilt) 1.36 deg (0.2 deg of it the soles'
// creep in the stand after the course, learnt as bias). The bound, 2 deg, leaves the rest of
// issue 13's 3 deg to the gyro bias estimate of a noisy gyro. Simulated, 2 ms step.
GTEST_TEST(OdometryCoursesTest, SquareWithAnExactGyroKeepsTheGyrosHeading) {
  const std::string yaml =
      "robot: nao_v6\nduration_s: 110\nseed: 1\nnoise: {base: none, quantize_joints: true}\n"
      "closed_loop: true\nrobot_variation: {profile: miscalibrated}\n"
      "commands:\n  - {t: 0.0, mode: stand}\n";
  const sim::Scenario scenario = sim::ParseScenario(yaml, "square_exact_gyro.yaml");
  std::vector<CourseLeg> legs;
  for (const CourseSpec& c : OdometryCourses()) {
    if (c.name == "square") legs = c.legs;
  }
  ASSERT_EQ(legs.size(), 8u);
  CourseController* course = nullptr;
  const sim::RunResult r = sim::RunScenario(scenario, CourseRunOptions(legs, &course));
  ASSERT_FALSE(r.fell);
  ASSERT_TRUE(course != nullptr && course->done());
  const double error_deg =
      std::abs(WrapAngle(r.odometry_final_pose.theta - r.gt_final_pose.theta)) * 180.0 / kPi;
  std::printf("square, miscalibrated, exact sensors: odometry heading %.2f deg off the true one\n",
              error_deg);
  EXPECT_LT(error_deg, 2.0);
}

}  // namespace
}  // namespace lipmwalk::eval
