// The soak (src/eval/soak.h): the timeline is reproducible from its seed and stays inside the
// planner's limits with the documented shares, the fall classes on known requests, a segment's
// scenario replays the timeline, a 20 s game on the nominal robot gives a consistent report, and
// a fall forced by a push far beyond what the robot holds is detected, recorded with its command
// and followed by a fresh segment; the bias estimate of the shipped defaults and the population
// limits hold a backward runaway that the paper's observer falls on.
#include "eval/soak.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "config/params_yaml.h"
#include "sim/engine_controller.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace lipmwalk::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;

Params DefaultParams() {
  return sim::MakeEngineParams(sim::ParseScenario("duration_s: 1\n", "soak_test.yaml"));
}

bool SameRequest(const WalkRequest& a, const WalkRequest& b) {
  if (a.mode != b.mode || a.num_steps != b.num_steps) return false;
  for (int i = 0; i < a.num_steps; ++i) {
    if (a.steps[i].step.x != b.steps[i].step.x || a.steps[i].step.y != b.steps[i].step.y ||
        a.steps[i].step.theta != b.steps[i].step.theta) {
      return false;
    }
  }
  return a.speed.x == b.speed.x && a.speed.y == b.speed.y && a.speed.theta == b.speed.theta &&
         a.target.x == b.target.x && a.target.y == b.target.y && a.target.theta == b.target.theta &&
         a.target_speed_ratio == b.target_speed_ratio;
}

class SoakTimelineTest : public ::testing::Test {
 protected:
  Params params_ = DefaultParams();
  SpeedLimits limits_ = ReadSpeedLimits(params_);
  StepLimits steps_ = ReadStepLimits(params_);
};

TEST_F(SoakTimelineTest, ReproducibleFromTheSeed) {
  const SoakTimeline a = DrawTimeline(limits_, steps_, 600.0, true, 7);
  const SoakTimeline b = DrawTimeline(limits_, steps_, 600.0, true, 7);
  const SoakTimeline c = DrawTimeline(limits_, steps_, 600.0, true, 8);
  ASSERT_EQ(a.commands.size(), b.commands.size());
  ASSERT_EQ(a.pushes.size(), b.pushes.size());
  for (std::size_t i = 0; i < a.commands.size(); ++i) {
    EXPECT_EQ(a.commands[i].t, b.commands[i].t);
    EXPECT_TRUE(SameRequest(a.commands[i].request, b.commands[i].request)) << i;
  }
  for (std::size_t i = 0; i < a.pushes.size(); ++i) {
    EXPECT_EQ(a.pushes[i].t, b.pushes[i].t);
    EXPECT_EQ(a.pushes[i].impulse, b.pushes[i].impulse);
  }
  EXPECT_NE(a.commands[1].t, c.commands[1].t);  // another seed, another game
}

TEST_F(SoakTimelineTest, DrawsInsideTheLimitsWithTheDocumentedShares) {
  const double duration = 36000.0;  // 10 h: shares within a few per cent
  const SoakTimeline tl = DrawTimeline(limits_, steps_, duration, true, 3);
  ASSERT_EQ(tl.commands.front().request.mode, WalkRequest::Mode::kStand);
  EXPECT_EQ(tl.commands.front().t, 0.0);
  int counts[4] = {0, 0, 0, 0};
  int reversals = 0;
  double max_norm = 0.0;
  bool backward_sideways_turning = false;
  for (std::size_t i = 1; i < tl.commands.size(); ++i) {
    const SoakCommand& c = tl.commands[i];
    const double gap = c.t - tl.commands[i - 1].t;
    EXPECT_GE(gap, kSoakCommandMinS);
    EXPECT_LE(gap, kSoakCommandMaxS);
    EXPECT_LT(c.t, duration);
    ++counts[static_cast<int>(c.request.mode)];
    switch (c.request.mode) {
      case WalkRequest::Mode::kSpeed: {
        const double n = SpeedRegionNorm(limits_, c.request.speed);
        EXPECT_LE(n, 1.0 + 1e-12) << i;
        max_norm = std::max(max_norm, n);
        const Pose2& v = c.request.speed;
        if (v.x < -0.1 && std::abs(v.y) > 0.05 && std::abs(v.theta) > 0.5) {
          backward_sideways_turning = true;
        }
        if (c.reversal) {
          ++reversals;
          // the last speed request negated, scaled by k in (0, 1] into the ellipsoid
          std::size_t j = i - 1;
          while (tl.commands[j].request.mode != WalkRequest::Mode::kSpeed) --j;
          const Pose2& p = tl.commands[j].request.speed;
          const double k = -(v.x * p.x + v.y * p.y + v.theta * p.theta) /
                           (p.x * p.x + p.y * p.y + p.theta * p.theta);
          EXPECT_GT(k, 0.0);
          EXPECT_LE(k, 1.0 + 1e-12);
          EXPECT_NEAR(v.x, -k * p.x, 1e-12);
          EXPECT_NEAR(v.y, -k * p.y, 1e-12);
          EXPECT_NEAR(v.theta, -k * p.theta, 1e-12);
        }
        break;
      }
      case WalkRequest::Mode::kTarget:
        EXPECT_LE(std::hypot(c.request.target.x, c.request.target.y), kSoakTargetRadiusM);
        EXPECT_LE(std::abs(c.request.target.theta), kPi);
        EXPECT_GE(c.request.target_speed_ratio, 0.3);
        EXPECT_LE(c.request.target_speed_ratio, 1.0);
        break;
      case WalkRequest::Mode::kSteps:
        EXPECT_GE(c.request.num_steps, 2);
        EXPECT_LE(c.request.num_steps, 6);
        for (int k = 0; k < c.request.num_steps; ++k) {
          const Pose2& s = c.request.steps[k].step;
          const double sx = s.x / (s.x >= 0 ? steps_.forward : steps_.backward);
          EXPECT_LE(std::sqrt(sx * sx + std::pow(s.y / steps_.sideways, 2) +
                              std::pow(s.theta / steps_.turn, 2)),
                    1.0 + 1e-12);
        }
        break;
      case WalkRequest::Mode::kStand:
        break;
    }
  }
  const double n = static_cast<double>(tl.commands.size() - 1);
  // mean gap 2 s: about 18000 commands; binomial standard deviations below 0.4 %
  EXPECT_NEAR(counts[1] / n, 0.60, 0.02);
  EXPECT_NEAR(counts[2] / n, 0.25, 0.02);
  EXPECT_NEAR(counts[0] / n, 0.10, 0.02);
  EXPECT_NEAR(counts[3] / n, 0.05, 0.01);
  EXPECT_NEAR(reversals / static_cast<double>(counts[1]), kSoakReversalShare, 0.03);
  EXPECT_GT(max_norm, 0.98);  // the whole region, up to its boundary
  EXPECT_TRUE(backward_sideways_turning);
  // pushes: 0.5-1.5 N s, horizontal, 4-12 s apart, never while the command is stand
  ASSERT_GT(tl.pushes.size(), 1000u);
  for (std::size_t i = 0; i < tl.pushes.size(); ++i) {
    const sim::Push& p = tl.pushes[i];
    const double J = std::hypot(p.impulse[0], p.impulse[1]);
    EXPECT_GE(J, kSoakPushMinNs - 1e-12);
    EXPECT_LE(J, kSoakPushMaxNs + 1e-12);
    EXPECT_EQ(p.impulse[2], 0.0);
    EXPECT_NE(tl.commands[CommandIndexAt(tl, p.t)].request.mode, WalkRequest::Mode::kStand);
    if (i > 0) {
      EXPECT_GE(p.t - tl.pushes[i - 1].t, kSoakPushMinS);
    }
  }
  EXPECT_TRUE(DrawTimeline(limits_, steps_, 600.0, false, 3).pushes.empty());
}

// The region grid (--grid): 26 directions x 2 radii, each point at its ellipsoid norm, every sign
// pattern of (vx, vy, vθ) once per radius; a point's game holds it, then its reversal, scaled down
// to the point's norm where it would exceed it (the backward limit is below the forward one).
TEST_F(SoakTimelineTest, RegionGridCoversTheEllipsoidAndReversesEachPoint) {
  const std::vector<Pose2> points = RegionGridPoints(limits_);
  ASSERT_EQ(points.size(), 52u);
  std::set<std::array<int, 4>> patterns;
  auto sign = [](double v) { return v > 1e-12 ? 1 : (v < -1e-12 ? -1 : 0); };
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Pose2& v = points[i];
    const double r = kGridRadii[i % 2];
    EXPECT_NEAR(SpeedRegionNorm(limits_, v), r, 1e-12) << i;
    patterns.insert({sign(v.x), sign(v.y), sign(v.theta), static_cast<int>(i % 2)});
    const SoakTimeline tl = GridTimeline(limits_, v);
    ASSERT_EQ(tl.commands.size(), 2u);
    EXPECT_EQ(tl.duration_s, 2.0 * kGridHoldS);
    EXPECT_EQ(tl.commands[0].t, 0.0);
    EXPECT_EQ(tl.commands[1].t, kGridHoldS);
    EXPECT_TRUE(tl.pushes.empty());
    const Pose2& a = tl.commands[0].request.speed;
    const Pose2& b = tl.commands[1].request.speed;
    EXPECT_EQ(tl.commands[1].request.mode, WalkRequest::Mode::kSpeed);
    EXPECT_TRUE(tl.commands[1].reversal);
    EXPECT_EQ(a.x, v.x);
    EXPECT_EQ(a.theta, v.theta);
    if (v.x > 0.0) {
      EXPECT_NEAR(SpeedRegionNorm(limits_, b), r, 1e-12) << i;  // scaled down to v's norm
    } else {
      EXPECT_EQ(b.x, -v.x);  // the exact negation (inside v's norm)
      EXPECT_EQ(b.y, -v.y);
      EXPECT_EQ(b.theta, -v.theta);
      EXPECT_LE(SpeedRegionNorm(limits_, b), r + 1e-12) << i;
    }
    EXPECT_EQ(sign(b.x), -sign(v.x));
    EXPECT_EQ(sign(b.y), -sign(v.y));
    EXPECT_EQ(sign(b.theta), -sign(v.theta));
    // the reversal is the negated point scaled along its direction
    const double k = -b.theta / (v.theta != 0.0 ? v.theta : 1.0);
    if (v.theta != 0.0) {
      EXPECT_NEAR(b.y, -k * v.y, 1e-12);
    }
  }
  EXPECT_EQ(patterns.size(), 52u);
  // forward 0.30 and backward 0.22 m/s: the pure forward point at radius 1 is the limit itself
  int pure_forward = 0;
  for (const Pose2& v : points) {
    if (v.y == 0.0 && v.theta == 0.0 && v.x > 0.0) {
      ++pure_forward;
      EXPECT_TRUE(std::abs(v.x - limits_.configured[0]) < 1e-12 ||
                  std::abs(v.x - 0.6 * limits_.configured[0]) < 1e-12);
    }
  }
  EXPECT_EQ(pure_forward, 2);
}

TEST(SoakPushSectorTest, NinetyDegreeSectorsInTheTorsoFrame) {
  EXPECT_EQ(PushSector(0.0), "forward");
  EXPECT_EQ(PushSector(0.25 * kPi), "forward");  // an edge goes to forward / backward
  EXPECT_EQ(PushSector(0.26 * kPi), "left");
  EXPECT_EQ(PushSector(-0.5 * kPi), "right");
  EXPECT_EQ(PushSector(0.75 * kPi), "backward");
  EXPECT_EQ(PushSector(-kPi), "backward");
  EXPECT_EQ(PushSector(2.0 * kPi + 0.1), "forward");  // wrapped
}

TEST_F(SoakTimelineTest, CommandClassesAndReversals) {
  WalkRequest r;
  r.mode = WalkRequest::Mode::kSpeed;
  r.speed = {-0.15, -0.02, 0.83};  // the example: back and turning, the sideways small
  EXPECT_EQ(CommandClass(limits_, r), "speed back+turn");
  r.speed = {0.3, 0.06, 0.0};
  EXPECT_EQ(CommandClass(limits_, r), "speed fwd+left");
  r.speed = {0.0, 0.0, 0.1};
  EXPECT_EQ(CommandClass(limits_, r), "speed ~0");
  WalkRequest t;
  t.mode = WalkRequest::Mode::kTarget;
  EXPECT_EQ(CommandClass(limits_, t), "target");
  WalkRequest a = r, b = r;
  a.speed = {0.0, 0.1, 0.0};
  b.speed = {0.0, -0.1, 0.0};
  EXPECT_TRUE(IsReversal(limits_, a, b));
  b.speed = {0.0, 0.01, 0.0};
  EXPECT_FALSE(IsReversal(limits_, a, b));
  EXPECT_FALSE(IsReversal(limits_, t, a));
  // the ellipsoid norm: on the forward, backward and turning axes' limits exactly 1
  EXPECT_DOUBLE_EQ(SpeedRegionNorm(limits_, {0.30, 0.0, 0.0}), 1.0);
  EXPECT_DOUBLE_EQ(SpeedRegionNorm(limits_, {-0.22, 0.0, 0.0}), 1.0);
  EXPECT_DOUBLE_EQ(SpeedRegionNorm(limits_, {0.0, 0.0, -1.6}), 1.0);
}

TEST_F(SoakTimelineTest, SegmentScenarioReplaysTheTimeline) {
  const SoakTimeline tl = DrawTimeline(limits_, steps_, 120.0, true, 5);
  const double from = tl.commands[10].t;
  const std::string yaml =
      SegmentScenarioYaml(tl, from, "{profile: worn}", ParamsYaml(params_), 42);
  const sim::Scenario s = sim::ParseScenario(yaml, "segment.yaml");
  EXPECT_NEAR(s.duration_s, kSoakSettleS + 120.0 - from, 1e-9);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.variation.name, "worn");
  EXPECT_EQ(RequestAt(s, 0.5 * kSoakSettleS).mode, WalkRequest::Mode::kStand);
  for (std::size_t i = 10; i < tl.commands.size(); ++i) {
    const double t = kSoakSettleS + tl.commands[i].t - from + 1e-6;
    const WalkRequest r = RequestAt(s, t);
    const WalkRequest& e = tl.commands[i].request;
    EXPECT_EQ(r.mode, e.mode) << i;
    // the text keeps 12 significant digits
    EXPECT_NEAR(r.speed.x, e.speed.x, 1e-9);
    EXPECT_NEAR(r.speed.theta, e.speed.theta, 1e-9);
    EXPECT_NEAR(r.target.y, e.target.y, 1e-9);
    EXPECT_EQ(r.num_steps, e.num_steps);
  }
  std::size_t later = 0;
  for (const sim::Push& p : tl.pushes) later += p.t >= from ? 1 : 0;
  EXPECT_EQ(s.pushes.size(), later);
}

PopulationRobot Nominal() {
  PopulationRobot r;
  r.name = "nominal";
  r.kind = "nominal";
  return r;
}

// A shipped profile of config/robot_variations/ (worn, weak_knees, miscalibrated, ...).
PopulationRobot ProfileRobot(const std::string& name) {
  PopulationRobot r;
  r.name = name;
  r.kind = "profile";
  return r;
}

TEST(SoakGameTest, TwentySecondGameOnTheNominalRobotGivesAConsistentReport) {
  SoakOptions o;
  o.params = DefaultParams();
  o.draw_params = o.params;
  o.minutes = 20.0 / 60.0;
  SoakResult result;
  result.options = o;
  result.robots = {Nominal()};
  result.games = {RunSoakGame(Nominal(), 1, o)};
  result.cpu_s = 1.0;
  result.wall_s = 1.0;
  const SoakGameResult& g = result.games[0];
  // without a fall one segment: the settling stand and the 20 s game; with falls, shorter
  EXPECT_GE(g.segments, 1);
  if (g.falls.empty()) {
    EXPECT_NEAR(g.simulated_s, kSoakSettleS + 20.0, 0.013);
  }
  EXPECT_GT(g.cycles, 0);
  EXPECT_NEAR(g.cycles * 0.012, g.simulated_s, 0.013 * g.segments);
  EXPECT_EQ(g.nonfinite_outputs, 0);
  EXPECT_EQ(g.limit_violations, 0);
  const YAML::Node json = YAML::Load(FormatSoakJson(result));
  EXPECT_NEAR(json["simulated_h"].as<double>(), g.simulated_s / 3600.0, 1e-6);
  EXPECT_EQ(json["falls"].as<int>(), static_cast<int>(g.falls.size()));
  EXPECT_NEAR(json["falls_per_hour"]["total"].as<double>(), g.falls_per_hour(), 1e-3);
  EXPECT_TRUE(json["checks"]["nonfinite_output_cycles"]);
  EXPECT_TRUE(json["checks"]["joint_limit_violation_cycles"]);
  EXPECT_TRUE(json["cost"]["peak_rss_kb"]);
  EXPECT_NEAR(json["cost"]["cpu_per_simulated_s"].as<double>(), 1.0 / g.simulated_s, 1e-6);
  EXPECT_EQ(json["games"].size(), 1u);
  EXPECT_EQ(json["fall_list"].size(), g.falls.size());
  const std::string report = FormatSoakReport(result);
  EXPECT_NE(report.find("falls/h total"), std::string::npos);
  EXPECT_NE(report.find("peak RSS"), std::string::npos);
  // the same game again: the same result (simulator and timeline are deterministic)
  const SoakGameResult again = RunSoakGame(Nominal(), 1, o);
  EXPECT_EQ(again.cycles, g.cycles);
  EXPECT_EQ(again.falls.size(), g.falls.size());
}

TEST(SoakGameTest, ForcedFallIsRecordedWithItsCommandAndTheGameGoesOn) {
  SoakOptions o;
  o.params = DefaultParams();
  o.draw_params = o.params;
  SoakTimeline tl;
  tl.duration_s = 14.0;
  tl.commands.resize(3);
  tl.commands[1].t = 1.0;
  tl.commands[1].request.mode = WalkRequest::Mode::kSpeed;
  tl.commands[1].request.speed = {0.10, 0.0, 0.0};
  tl.commands[2].t = 8.0;  // after the fall: the next segment starts here
  tl.commands[2].request.mode = WalkRequest::Mode::kStand;
  sim::Push push;
  push.t = 4.0;
  push.impulse = {0.0, 15.0, 0.0};  // five times the largest lateral push held (README)
  push.duration = 0.1;
  tl.pushes.push_back(push);
  const SoakGameResult g = RunSoakTimeline(Nominal(), tl, 1, o);
  ASSERT_EQ(g.falls.size(), 1u);
  const SoakFall& f = g.falls[0];
  EXPECT_GT(f.game_time_s, 4.0);
  EXPECT_LT(f.game_time_s, 8.0);
  EXPECT_EQ(f.command.request.mode, WalkRequest::Mode::kSpeed);
  EXPECT_EQ(f.command.request.speed.x, 0.10);
  EXPECT_EQ(f.command_class, "speed fwd");
  EXPECT_EQ(f.previous_class, "stand");
  EXPECT_TRUE(f.pushed_before);
  EXPECT_NEAR(f.since_command_s, f.game_time_s - 1.0, 1e-9);
  EXPECT_NEAR(f.segment_fall_time_s, f.game_time_s + kSoakSettleS, 1e-9);
  EXPECT_NEAR(f.before.t, f.segment_fall_time_s - kSoakStateLeadS, 0.013);
  EXPECT_TRUE(std::isfinite(f.before.measured_speed.x));
  // the push: 15 N s to the left of a robot walking straight ahead from its start heading
  EXPECT_NEAR(f.push_impulse_ns, 15.0, 1e-9);
  EXPECT_NEAR(f.push_direction_rad, 0.5 * kPi, 0.2);
  EXPECT_EQ(PushSector(f.push_direction_rad), "left");
  EXPECT_NEAR(f.push_before_s, f.game_time_s - 4.0, 1e-9);
  EXPECT_TRUE(f.push_support_leg == 1 || f.push_support_leg == 2);  // walking: single support
  EXPECT_GE(f.push_phase, 0.0);
  EXPECT_LE(f.push_phase, 1.0);
  // motor heat of the fall's segment: some joint warmed above the 25 C ambient
  EXPECT_FALSE(f.hottest_joint.empty());
  EXPECT_GT(f.max_joint_temperature_c, 25.0);
  EXPECT_GE(g.max_joint_temperature_c, f.max_joint_temperature_c);
  // the second segment: settling, then the stand from 8 s to 14 s, without a fall
  EXPECT_EQ(g.segments, 2);
  EXPECT_NEAR(g.simulated_s, f.segment_fall_time_s + kSoakSettleS + 6.0, 0.03);
  EXPECT_NEAR(g.falls_per_hour(), 3600.0 / g.simulated_s, 1e-9);
}

// The soak's main finding (doc/soak.md): the population's weak robots ran away backward inside the
// default speed region. Backward-left at (-0.12, 0.08, 0) on the weak_knees profile: with the
// paper's observer (observer.bias_time_constant 0, the defaults until issue 11's soak) the robot
// walks backward faster than asked (its measured CoM sits behind the model's, and the observer
// takes that constant error for motion) and falls within seconds; the shipped defaults' bias
// estimate holds the 20 s, and so does config/population_limits.yaml (which clips the request).
TEST(SoakGameTest, BiasEstimateAndPopulationLimitsHoldABackwardRunawayThePapersObserverFallsOn) {
  const PopulationRobot weak = ProfileRobot("weak_knees");
  SoakTimeline tl;
  tl.duration_s = 20.0;
  tl.commands.resize(2);
  tl.commands[1].t = 1.0;
  tl.commands[1].request.mode = WalkRequest::Mode::kSpeed;
  tl.commands[1].request.speed = {-0.12, 0.08, 0.0};  // norm 0.87 in the default ellipsoid
  SoakOptions o;
  o.params = DefaultParams();
  o.draw_params = o.params;
  ASSERT_GT(o.params.observer.bias_time_constant, 0.0);  // the shipped defaults estimate the bias
  const SoakGameResult defaults = RunSoakTimeline(weak, tl, 1, o);
  EXPECT_EQ(defaults.falls.size(), 0u);
  EXPECT_NEAR(defaults.simulated_s, kSoakSettleS + 20.0, 0.013);
  SoakOptions paper = o;
  paper.params.observer.bias_time_constant = 0.0;
  // the paper's observer has no slow loop either (issue 12, slow_loop.h), which holds this walk too
  paper.params.observer.offset_time_constant = 0.0;
  paper.params.observer.duration_ratio_time_constant = 0.0;
  paper.params.observer.step_ratio_time_constant = 0.0;
  paper.params.observer.accelerating_pivot_cap = 0.015;
  const SoakGameResult chased = RunSoakTimeline(weak, tl, 1, paper);
  ASSERT_GE(chased.falls.size(), 1u);
  EXPECT_EQ(chased.falls[0].command_class, "speed back+left");
  EXPECT_LT(chased.falls[0].game_time_s, 10.0);
  EXPECT_LT(chased.falls[0].before.measured_speed.x, -0.12);  // faster backward than asked
  const char* root = std::getenv("LIPMWALK_SOURCE_DIR");      // set by CTest; else the cwd
  config::ApplyParamsFile(
      std::string(root != nullptr ? root : ".") + "/config/population_limits.yaml", &o.params);
  const SoakGameResult limited = RunSoakTimeline(weak, tl, 1, o);
  EXPECT_EQ(limited.falls.size(), 0u);
  EXPECT_NEAR(limited.simulated_s, kSoakSettleS + 20.0, 0.013);
}

// config/population_limits.yaml, the overlay that the soak's best figures ran with.
Params PopulationLimitsParams() {
  Params params = DefaultParams();
  const char* root = std::getenv("LIPMWALK_SOURCE_DIR");  // set by CTest; else the cwd
  config::ApplyParamsFile(
      std::string(root != nullptr ? root : ".") + "/config/population_limits.yaml", &params);
  return params;
}

PopulationRobot RandomRobot(int draw_seed) {
  PopulationRobot r;
  r.name = "random:" + std::to_string(draw_seed);
  r.kind = "random";
  r.draw_seed = static_cast<std::uint64_t>(draw_seed);
  return r;
}

// The true mean forward speed [m/s] from 2 s after the request to the end of a 14 s walk at
// (vx, 0, 0) from standing (the request at the end of the segment's kSoakSettleS), in the torso's
// start heading; NaN if the robot fell.
double TrueForwardSpeed(const PopulationRobot& robot, const Params& params, double vx) {
  SoakTimeline tl;
  tl.duration_s = 12.0;
  tl.commands.resize(1);
  tl.commands[0].request.mode = WalkRequest::Mode::kSpeed;
  tl.commands[0].request.speed = {vx, 0.0, 0.0};
  const std::string yaml =
      SegmentScenarioYaml(tl, 0.0, VariationYaml(robot), ParamsYaml(params), 1000);
  sim::RunOptions ro;
  ro.write_files = false;
  const double t0 = kSoakSettleS + 2.0;
  Pose2 first, last;
  double t_first = -1.0, t_last = -1.0;
  ro.on_cycle = [&](const sim::CycleRecord& c) {
    if (c.t < t0) return;
    if (t_first < 0.0) {
      first = c.X_0T;
      t_first = c.t;
    }
    last = c.X_0T;
    t_last = c.t;
  };
  const sim::RunResult r = sim::RunScenario(sim::ParseScenario(yaml, "speed.yaml"), ro);
  if (r.fell || !(t_last > t_first)) return std::numeric_limits<double>::quiet_NaN();
  const double c = std::cos(first.theta), s = std::sin(first.theta);
  return (c * (last.x - first.x) + s * (last.y - first.y)) / (t_last - t_first);
}

// doc/soak.md, the runaway: random:3 and random:4 (the population's robots whose measured CoM
// sits 7-9 mm ahead of the model's) asked for 0.19 m/s forward walked 0.234 and 0.246 m/s on
// main 781481a (the corrections re-timed their phases to 0.21 s), 23-29 % faster than asked. With
// the phase-duration floor of config/population_limits.yaml they walked 0.186 and 0.178 m/s
// (soak3), and since the slow loop (observer.duration_ratio_*, slow12) sizes the steps by the
// phases' executed durations they walk 0.142 and 0.160 m/s with the floor, 0.152 and 0.188 m/s
// without it (lipmwalk-sim, seed 1, measured at dfc8ab2): the floor and the slow loop now both
// answer the re-timing, and together walk slower than asked (doc/soak.md). What this test holds
// is the runaway's absence: neither robot walks more than 10 % faster than asked, and both walk
// (more than half the request). The nominal robot's speed at 0.20 m/s stays within 3 % of its
// speed without the floor.
TEST(SoakGameTest, PopulationLimitsKeepTheRunawayRobotsFromRunningAway) {
  const Params limited = PopulationLimitsParams();
  ASSERT_GT(limited.planner.min_phase_duration_ratio, 0.0);
  for (const int seed : {3, 4}) {
    const double v = TrueForwardSpeed(RandomRobot(seed), limited, 0.19);
    EXPECT_LT(v, 1.1 * 0.19) << "random:" << seed;
    EXPECT_GT(v, 0.5 * 0.19) << "random:" << seed;
  }
  PopulationRobot nominal;
  nominal.name = "nominal";
  nominal.kind = "nominal";
  Params off = limited;
  off.planner.min_phase_duration_ratio = 0.0;
  const double v_on = TrueForwardSpeed(nominal, limited, 0.20);
  const double v_off = TrueForwardSpeed(nominal, off, 0.20);
  EXPECT_NEAR(v_on, v_off, 0.03 * v_off);
}

// doc/soak.md, fourth round: weak_knees' falls on main 318aef7 were its knee motors overheating.
// Its seed-1 game (lipmwalk-soak --robots 4 --seeds 2 --params config/population_limits.yaml):
// after 300 s of random commands the knee windings reach 80-82 C, where the simulated motor board
// derates the current limit (from 76 C; x0.7 at 80 C, sim/thermal.h), the knees collapse and the
// robot tips over backward at game time 305.8 s with the overlay of 318aef7 (stance 0.262 m). With
// the overlay's stance 10 mm higher the knees are less bent (less torque, less copper loss) and
// stay below the derating threshold: the same 310 s of the same game, no fall.
TEST(SoakGameTest, PopulationOverlayKeepsWeakKneesCoolInTheGameItFellIn) {
  const PopulationRobot weak = ProfileRobot("weak_knees");
  SoakOptions o;
  o.draw_params = DefaultParams();
  o.params = PopulationLimitsParams();
  SoakTimeline tl =
      DrawTimeline(ReadSpeedLimits(o.draw_params), ReadStepLimits(o.draw_params), 600.0, false, 1);
  tl.duration_s = 310.0;
  while (tl.commands.back().t >= tl.duration_s) tl.commands.pop_back();
  const SoakGameResult g = RunSoakTimeline(weak, tl, 1, o);
  EXPECT_EQ(g.falls.size(), 0u) << "fell at game time " << g.falls[0].game_time_s << " s, "
                                << g.falls[0].hottest_joint << " at "
                                << g.falls[0].max_joint_temperature_c << " C";
  EXPECT_NEAR(g.simulated_s, kSoakSettleS + 310.0, 0.013);
  EXPECT_LT(g.max_joint_temperature_c, 76.0);  // below the board's derating threshold
}

// The region grid's point 42 ((0.212, 0, -1.13) of the default ellipsoid, clipped by the planner
// to the population's region): random:1 fell on it at 3.8 s on main 781481a with
// config/population_limits.yaml of that commit (lipmwalk-soak --grid, doc/soak.md); with the
// overlay of now it holds the request and its reversal.
TEST(SoakGameTest, PopulationLimitsHoldAGridPointThatFellOnMain) {
  SoakOptions o;
  o.draw_params = DefaultParams();
  o.params = PopulationLimitsParams();
  const std::vector<Pose2> points = RegionGridPoints(ReadSpeedLimits(o.draw_params));
  ASSERT_NEAR(points[41].x, 0.212, 0.001);
  ASSERT_NEAR(points[41].theta, -1.131, 0.001);
  const SoakGameResult g = RunSoakTimeline(
      RandomRobot(1), GridTimeline(ReadSpeedLimits(o.draw_params), points[41]), 42, o);
  EXPECT_EQ(g.falls.size(), 0u);
  EXPECT_NEAR(g.simulated_s, kSoakSettleS + 2.0 * kGridHoldS, 0.013);
}

// Soak seed 4 (doc/soak.md, fifth round): a speed request, a 6-step list with turning steps of
// -0.67, +0.47 and +0.57 rad, cut short after 1.4 s by a speed request, then a 3-step list; on
// 9480e30 with config/population_limits.yaml five robots fell within 1.1 s of each other (game
// time 518.9-520.0 s), rocking back and forth until they tipped backward. The same commands from
// game time 512.1 s in a short segment (11.9 s, from standing, cold motors): the fall time in the
// segment, NaN if the robot held.
double Seed4StepListFall(const PopulationRobot& robot, const Params& params,
                         std::uint64_t noise_seed) {
  const Params d = DefaultParams();
  SoakTimeline tl = DrawTimeline(ReadSpeedLimits(d), ReadStepLimits(d), 600.0, false, 4);
  tl.duration_s = 522.0;
  while (tl.commands.back().t >= tl.duration_s) tl.commands.pop_back();
  const std::string yaml =
      SegmentScenarioYaml(tl, 512.1, VariationYaml(robot), ParamsYaml(params), noise_seed);
  sim::RunOptions ro;
  ro.write_files = false;
  const sim::RunResult r = sim::RunScenario(sim::ParseScenario(yaml, "seed4.yaml"), ro);
  EXPECT_NEAR(r.duration_s, r.fell ? r.fall_time_s : 11.9, 0.02);
  return r.fell ? r.fall_time_s : std::numeric_limits<double>::quiet_NaN();
}

// The walk governor (src/core/engine/walk_governor.h, planner.governor_*) and the step-list clip
// (planner.step_list_speed_limit) of config/population_limits.yaml: worn (noise seeds 4001, 4002)
// and random:4 (4003) fall in that segment with main's overlay (on 9480e30 too, at the same
// times: 8.69, 8.47 and 9.41 s) and hold it with the overlay of now (doc/soak.md, fifth round:
// the governor alone held 12 of 12 such runs, the clip alone 6 of 12). Since the sixth round's
// pivot cap (the accelerating side narrowed only while the CoM moves along the walk,
// walking_engine.cc CorrectionParams) main's overlay holds all three too: they fell with it on
// ef11d20 (this test's first expectation, which passed there) and hold now with and without the
// governor.
TEST(SoakGameTest, WalkGovernorHoldsSeed4sStepListsThatFellOnMain) {
  const PopulationRobot worn = ProfileRobot("worn");
  const Params on = PopulationLimitsParams();
  ASSERT_LT(on.planner.governor_min_scale, 1.0);
  ASSERT_TRUE(on.planner.step_list_speed_limit);
  Params off = on;  // main's overlay: neither the governor nor the step-list clip
  off.planner.governor_min_scale = 1.0;
  off.planner.step_list_speed_limit = false;
  const struct {
    PopulationRobot robot;
    std::uint64_t seed;
  } cases[] = {{worn, 4001}, {worn, 4002}, {RandomRobot(4), 4003}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.robot.name + " noise seed " + std::to_string(c.seed));
    const double t_off = Seed4StepListFall(c.robot, off, c.seed);  // fell on ef11d20
    EXPECT_TRUE(std::isnan(t_off)) << "main's overlay fell at " << t_off << " s";
    const double t = Seed4StepListFall(c.robot, on, c.seed);
    EXPECT_TRUE(std::isnan(t)) << "fell at " << t << " s";
  }
}

// random:4's game of seed 1 with config/population_limits.yaml, the one fall left on main
// ef11d20 without pushes over seeds 1-4 (doc/soak.md, sixth round): standing at 470.5 s of the
// game, then (−0.076, 0.103, 0.13) from 472.1 s. The measured CoM runs forward (+0.2 m/s, the
// torso pitched 5° forward) against the backward walk; the correction's pivot cap, narrowed on the
// front side for a backward walk (observer.accelerating_pivot_cap, 5 mm), leaves system 9 only
// longer forward steps (0.02 → 0.12 m in five steps), and the robot falls at 474.8 s of the game
// (476.83 s of the segment, which starts 2 s earlier). With the narrowing only while the CoM
// estimate moves along the walk (walking_engine.cc, CorrectionParams) the front side brakes with
// its full 15 mm and the steps stay within ±0.02 m. The whole game from its start (the state the
// robot falls from — hot knees, the bias estimate — is not reproduced by a segment from a fresh
// stand: 8 of 8 noise seeds of such a segment held on main), about 13 s of CPU.
TEST(SoakGameTest, Random4Seed1HoldsTheBackwardWalkWhoseCoMRunsForward) {
  const Params d = DefaultParams();
  SoakTimeline tl = DrawTimeline(ReadSpeedLimits(d), ReadStepLimits(d), 600.0, false, 1);
  tl.duration_s = 477.0;  // 1.2 s past main's fall (game time 474.8 s)
  while (tl.commands.back().t >= tl.duration_s) tl.commands.pop_back();
  const std::string yaml = SegmentScenarioYaml(tl, 0.0, VariationYaml(RandomRobot(4)),
                                               ParamsYaml(PopulationLimitsParams()), 1000);
  sim::RunOptions ro;
  ro.write_files = false;
  const sim::RunResult r = sim::RunScenario(sim::ParseScenario(yaml, "random4_seed1.yaml"), ro);
  EXPECT_FALSE(r.fell) << "fell at " << r.fall_time_s << " s of the segment";
  EXPECT_NEAR(r.duration_s, 479.0, 0.02);
}

// The backward brace (capture.hold_threshold, on by default; set here both ways) in a pushed game:
// miscalibrated's game of seed 3 with pushes and config/population_limits.yaml (as `lipmwalk-soak
// --pushes
// --first-seed 2 --seeds 2 --params config/population_limits.yaml` plays it). Without the brace
// the robot falls once in its 10 minutes; with 5440b0f's brace it fell 3 times (the brace counted
// a target or a step list walking off from rest as on the spot, and a walk asked inside the hold
// was walked with the swing foot down; releasing the hold alone on a walk request left 3). With
// the brace on the spot for speed requests only (capture_step.h BraceOnTheSpot) the game is the
// brace-off one: the brace adds no fall (doc/balance.md "The backward brace over the population
// and in the soak"). About 16 s of CPU.
TEST(SoakGameTest, TheBackwardBraceAddsNoFallToAPushedGame) {
  const PopulationRobot miscalibrated = ProfileRobot("miscalibrated");
  SoakOptions o;
  o.draw_params = DefaultParams();
  o.pushes = true;
  o.minutes = 10.0;
  o.params = PopulationLimitsParams();
  o.params.capture.hold_threshold = 0.0;
  const SoakGameResult off = RunSoakGame(miscalibrated, 3, o);
  o.params.capture.hold_threshold = 0.015;
  const SoakGameResult on = RunSoakGame(miscalibrated, 3, o);
  std::printf("falls in the game: %zu with the brace, %zu without\n", on.falls.size(),
              off.falls.size());
  EXPECT_EQ(on.falls.size(), off.falls.size());
  EXPECT_EQ(on.cycles, off.cycles);
}

// --first-seed: RunSoak plays seeds first_seed..first_seed + seeds - 1, each the game its seed
// gives alone (RunSoakGame).
TEST(SoakGameTest, FirstSeedPlaysThoseSeedsGames) {
  SoakOptions o;
  o.params = DefaultParams();
  o.draw_params = o.params;
  o.minutes = 6.0 / 60.0;
  o.seeds = 2;
  o.first_seed = 3;
  const SoakResult r = RunSoak({Nominal()}, o);
  ASSERT_EQ(r.games.size(), 2u);
  EXPECT_EQ(r.games[0].seed, 3u);
  EXPECT_EQ(r.games[1].seed, 4u);
  const SoakGameResult alone = RunSoakGame(Nominal(), 4, o);
  EXPECT_EQ(r.games[1].cycles, alone.cycles);
  EXPECT_DOUBLE_EQ(r.games[1].max_joint_temperature_c, alone.max_joint_temperature_c);
  o.first_seed = 0;
  EXPECT_THROW(RunSoak({Nominal()}, o), std::invalid_argument);
}

}  // namespace
}  // namespace lipmwalk::eval
