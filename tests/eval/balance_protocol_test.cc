// The balance measurement's logic on known inputs: the push phase measured from a support-leg
// series, the turning ramp's monotonicity, the per-robot push means and the population spreads,
// the cases of the calibration and no-divergence measurements, the target table and the SVG.
#include "eval/balance_protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/body/nao_data.h"
#include "eval/bootstrap.h"

namespace lipmwalk::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kCycle = 0.012;

// A series of cycles at kCycle with the given support leg per cycle.
std::vector<SeriesSample> Series(const std::vector<int>& legs) {
  std::vector<SeriesSample> s;
  for (std::size_t k = 0; k < legs.size(); ++k) {
    SeriesSample x;
    x.t = static_cast<double>(k) * kCycle;
    x.support_leg = legs[k];
    s.push_back(x);
  }
  return s;
}

std::vector<int> Runs(std::initializer_list<std::pair<int, int>> runs) {
  std::vector<int> legs;
  for (const auto& [leg, n] : runs) legs.insert(legs.end(), n, leg);
  return legs;
}

TEST(BalanceOptions, PushesOnlyKeepsThePushesAndDropsTheRest) {
  const BalanceOptions q = BalanceOptions::Quick();
  const BalanceOptions p = q.PushesOnly();
  EXPECT_FALSE(p.calibration);
  EXPECT_FALSE(p.divergence);
  EXPECT_FALSE(p.tracking);
  EXPECT_FALSE(p.com);
  for (bool ramp : p.ramps) EXPECT_FALSE(ramp);
  // the pushes as the quick protocol has them
  EXPECT_EQ(p.quick, q.quick);
  EXPECT_EQ(p.seeds, q.seeds);
  EXPECT_EQ(p.push_phases, q.push_phases);
  EXPECT_EQ(p.push_legs, q.push_legs);
  EXPECT_EQ(p.push_dirs, q.push_dirs);
  EXPECT_EQ(p.push_speeds, q.push_speeds);
  EXPECT_EQ(p.push_bisection_steps, q.push_bisection_steps);
  EXPECT_EQ(p.push_walk_in_s, q.push_walk_in_s);
  EXPECT_TRUE(q.calibration && q.divergence && q.tracking && q.com);  // the source is unchanged
}

TEST(MeasuredPhase, FractionOfTheSupportRunAtThePushTime) {
  // left cycles 0..19, right 20..39 (phase from t = 0.24 to 0.48), left 40..59
  const std::vector<SeriesSample> s = Series(Runs({{1, 20}, {2, 20}, {1, 20}}));
  EXPECT_NEAR(MeasuredPhase(s, 25 * kCycle), 5.0 / 20.0, 1e-12);
  EXPECT_NEAR(MeasuredPhase(s, 20 * kCycle), 0.0, 1e-12);
  EXPECT_NEAR(MeasuredPhase(s, 39 * kCycle), 19.0 / 20.0, 1e-12);
}

TEST(MeasuredPhase, NaNWhereThePhaseIsNotWhollyInTheSeries) {
  const std::vector<SeriesSample> s = Series(Runs({{1, 10}, {0, 3}, {2, 10}, {1, 10}}));
  EXPECT_TRUE(std::isnan(MeasuredPhase(s, 5 * kCycle)));     // began before the series
  EXPECT_TRUE(std::isnan(MeasuredPhase(s, 11 * kCycle)));    // double support
  EXPECT_TRUE(std::isnan(MeasuredPhase(s, 30 * kCycle)));    // no end in the series
  EXPECT_TRUE(std::isnan(MeasuredPhase(s, 15.5 * kCycle)));  // not a cycle time
  EXPECT_TRUE(std::isnan(MeasuredPhase(s, 100 * kCycle)));   // after the series
  EXPECT_NEAR(MeasuredPhase(s, 18 * kCycle), 5.0 / 10.0, 1e-12);
}

RampPoint Point(double measured, bool holds = true) {
  RampPoint p;
  p.seeds = 1;
  p.falls = holds ? 0 : 1;
  p.measured_mean = holds ? measured : kNaN;
  return p;
}

TEST(TurningDrop, LargestDropBelowAnEarlierHoldingPointUpToTheLimit) {
  SpeedRamp monotonic(0.1, 1.0, 2);
  for (double v : {0.1, 0.2, 0.3}) monotonic.Add(Point(v));
  EXPECT_DOUBLE_EQ(TurningDrop(monotonic), 0.0);

  // 1.0 then 0.8 (20 % below) then 0.9; a failing point and the points after the highest
  // holding request do not count
  SpeedRamp dropping(0.1, 1.0, 2);
  dropping.Add(Point(0.5));
  dropping.Add(Point(1.0));
  dropping.Add(Point(0.8));
  dropping.Add(Point(0.0, false));
  dropping.Add(Point(0.9));
  EXPECT_NEAR(TurningDrop(dropping), 0.2, 1e-12);

  SpeedRamp none(0.1, 1.0, 2);
  none.Add(Point(0.0, false));
  none.Add(Point(0.0, false));
  EXPECT_TRUE(std::isnan(TurningDrop(none)));
}

// A search whose trials end with `largest` holding: doubling 1, 2, 4 (fails), bisection once.
BalancePushSearch Search(int robot, bool closed, int gait, BalancePush dir, bool hold_3) {
  BalanceOptions o;
  o.push_first_Ns = 1.0;
  o.push_cap_Ns = 6.0;
  o.push_bisection_steps = 1;
  BalancePushSearch s(robot, closed, gait, dir, SupportLeg::kRight, 0.5, o);
  for (int i = 0; !s.search.done(); ++i) {
    ImpulseTrial t;
    t.seeds = 1;
    const double J = s.search.Next();
    t.falls = J >= 4.0 || (J == 3.0 && !hold_3) ? 1 : 0;
    s.search.Add(t);
  }
  return s;
}

TEST(PushMean, MeanOfTheHeldImpulsesOfOneRobotLoopGaitAndAxis) {
  std::vector<BalancePushSearch> v;
  v.push_back(Search(0, true, 0, BalancePush::kLateralLeft, true));    // 3
  v.push_back(Search(0, true, 0, BalancePush::kLateralRight, false));  // 2
  v.push_back(Search(0, false, 0, BalancePush::kLateralLeft, false));  // 2 (open)
  v.push_back(Search(1, true, 0, BalancePush::kLateralLeft, false));   // 2 (robot 1)
  v.push_back(Search(0, true, 1, BalancePush::kLateralLeft, false));   // 2 (half speed)
  v.push_back(Search(0, true, 0, BalancePush::kForward, true));        // 3
  EXPECT_DOUBLE_EQ(v[0].Held(), 3.0);
  EXPECT_DOUBLE_EQ(v[1].Held(), 2.0);
  EXPECT_DOUBLE_EQ(PushMean(v, 0, true, 0, PushAxis::kLateral), 2.5);
  EXPECT_DOUBLE_EQ(PushMean(v, 0, false, 0, PushAxis::kLateral), 2.0);
  EXPECT_DOUBLE_EQ(PushMean(v, 0, true, 0, PushAxis::kForward), 3.0);
  EXPECT_TRUE(std::isnan(PushMean(v, 0, true, 0, PushAxis::kBackward)));
  EXPECT_DOUBLE_EQ(PushMean(v, 1, true, 0, PushAxis::kLateral), 2.0);
}

TEST(PushSearch, NothingHeldCountsAsZero) {
  BalanceOptions o;
  o.push_bisection_steps = 0;
  BalancePushSearch s(0, true, 0, BalancePush::kBackward, SupportLeg::kLeft, 0.2, o);
  ImpulseTrial t;
  t.seeds = 1;
  t.falls = 1;
  s.search.Add(t);
  ASSERT_TRUE(s.search.done());
  EXPECT_DOUBLE_EQ(s.Held(), 0.0);
}

TEST(SpreadOf, MedianPercentilesSkipNaNAndSortFallsLast) {
  const Spread s = SpreadOf({4.0, kNaN, 1.0, 3.0, 2.0, 5.0});
  EXPECT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_NEAR(s.p10, 1.4, 1e-12);  // h = 0.4 between 1 and 2
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  const Spread f = SpreadOf({1.0, kInf, 2.0});
  EXPECT_DOUBLE_EQ(f.median, 2.0);
  EXPECT_TRUE(std::isinf(f.max));
  EXPECT_EQ(SpreadOf({kNaN}).n, 0);
}

TEST(BalancePushImpulse, DirectionsInTheWorldFrame) {
  EXPECT_EQ(BalancePushImpulse(BalancePush::kLateralLeft, 2.0), (std::array<double, 3>{0, 2, 0}));
  EXPECT_EQ(BalancePushImpulse(BalancePush::kLateralRight, 2.0), (std::array<double, 3>{0, -2, 0}));
  EXPECT_EQ(BalancePushImpulse(BalancePush::kForward, 2.0), (std::array<double, 3>{2, 0, 0}));
  EXPECT_EQ(BalancePushImpulse(BalancePush::kBackward, 2.0), (std::array<double, 3>{-2, 0, 0}));
  EXPECT_EQ(AxisOf(BalancePush::kLateralRight), PushAxis::kLateral);
  EXPECT_EQ(AxisOf(BalancePush::kBackward), PushAxis::kBackward);
}

TEST(CalibrationCases, EverySingleLegJointAndEveryPairAtBothSigns) {
  const double off = 0.0349;
  const std::vector<CalibrationCase> c = CalibrationCases(off);
  const std::size_t singles = 2 * LegJoints().size(), pairs = 2 * CalibrationPairs().size();
  ASSERT_EQ(LegJoints().size(), 11u);  // 5 per leg and the coupled hip yaw-pitch
  ASSERT_EQ(c.size(), 1 + singles + pairs);
  EXPECT_EQ(c[0].name, kCalibrationReference);
  EXPECT_TRUE(c[0].offsets_rad.empty());
  EXPECT_EQ(c[1].name, "LHipYawPitch+2.0deg");
  EXPECT_EQ(c[2].name, "LHipYawPitch-2.0deg");
  ASSERT_EQ(c[2].offsets_rad.size(), 1u);
  EXPECT_DOUBLE_EQ(c[2].offsets_rad[0].second, -off);
  const CalibrationCase& first_pair = c[1 + singles];
  EXPECT_EQ(first_pair.name, "LHipRoll+2.0deg,LAnklePitch+2.0deg");
  ASSERT_EQ(first_pair.offsets_rad.size(), 2u);
  EXPECT_EQ(first_pair.offsets_rad[1].first, Joint::kLAnklePitch);
  EXPECT_DOUBLE_EQ(c[singles + 2].offsets_rad[0].second, -off);
}

TEST(DivergenceCases, TorsoComOffsetsWeakLegsAndLegBacklash) {
  const std::vector<DivergenceCase> c = DivergenceCases(0.03, 0.5, 0.026);
  ASSERT_EQ(c.size(), 6u);
  const int torso = static_cast<int>(body::Link::kTorso);
  EXPECT_DOUBLE_EQ(c[0].variation.link_com_offset_m[torso][0], 0.03);
  EXPECT_DOUBLE_EQ(c[1].variation.link_com_offset_m[torso][0], -0.03);
  EXPECT_DOUBLE_EQ(c[2].variation.link_com_offset_m[torso][1], 0.03);
  EXPECT_DOUBLE_EQ(c[3].variation.link_com_offset_m[torso][1], -0.03);
  EXPECT_EQ(c[4].name, "servo_strength_legs_x0.50");
  EXPECT_DOUBLE_EQ(c[4].variation.servo_strength_scale[Index(Joint::kRKneePitch)], 0.5);
  EXPECT_DOUBLE_EQ(c[4].variation.servo_strength_scale[Index(Joint::kLShoulderPitch)], 1.0);
  EXPECT_DOUBLE_EQ(c[5].variation.backlash_rad[Index(Joint::kLAnkleRoll)], 0.026);
  EXPECT_DOUBLE_EQ(c[5].variation.backlash_rad[Index(Joint::kHeadYaw)], 0.0);
}

TEST(Combine, AddsOffsetsAndMultipliesScalesOnTheRobotsOwnVariation) {
  sim::RobotVariation base, change;
  base.name = "worn";
  base.joint_offset_rad[Index(Joint::kLHipRoll)] = 0.01;
  base.servo_strength_scale[Index(Joint::kLKneePitch)] = 0.8;
  change.joint_offset_rad[Index(Joint::kLHipRoll)] = 0.0349;
  change.servo_strength_scale[Index(Joint::kLKneePitch)] = 0.5;
  const sim::RobotVariation v = Combine(base, change);
  EXPECT_DOUBLE_EQ(v.joint_offset_rad[Index(Joint::kLHipRoll)], 0.0449);
  EXPECT_DOUBLE_EQ(v.servo_strength_scale[Index(Joint::kLKneePitch)], 0.4);
  EXPECT_EQ(v.name, "worn+custom");
  EXPECT_EQ(Combine(base, sim::RobotVariation{}).name, "worn");
}

const BalanceTarget& Row(const std::vector<BalanceTarget>& t, const std::string& key) {
  for (const BalanceTarget& r : t) {
    if (r.key == key) return r;
  }
  static BalanceTarget none;
  ADD_FAILURE() << "no row " << key;
  return none;
}

// A result of three robots (nominal, a, b) with empty per-robot figures.
BalanceResult ThreeRobots() {
  BalanceResult r;
  for (const char* name : {"nominal", "a", "b"}) {
    PopulationRobot robot;
    robot.name = name;
    r.robots.push_back(robot);
  }
  r.per_robot.resize(3);
  return r;
}

TEST(BalanceTargets, RatiosPerRobotThenTheMedianAndTheNominalFigures) {
  BalanceResult r = ThreeRobots();
  // lateral on the spot: closed 3.5, 2.0, 4.0; open 2.5, 2.0, 2.0 -> ratios 1.4, 1.0, 2.0
  const double closed[3] = {3.5, 2.0, 4.0}, open[3] = {2.5, 2.0, 2.0};
  for (int i = 0; i < 3; ++i) {
    r.per_robot[i].push_mean_Ns[0][0][0] = closed[i];
    r.per_robot[i].push_mean_Ns[1][0][0] = open[i];
    // forward on the spot: closed 2.0 (below 2.19), open 1.0 -> ratio 2
    r.per_robot[i].push_mean_Ns[0][0][1] = 2.0;
    r.per_robot[i].push_mean_Ns[1][0][1] = 1.0;
  }
  r.calibration = {{"nominal", kCalibrationReference, 0.3, {2, 2}, {0, 1}},
                   {"nominal", "LHipRoll+2.0deg", 0.3, {1, 1}, {0, 1}},
                   {"nominal", "LHipRoll+2.0deg,LAnklePitch+2.0deg", 0.3, {1, 1}, {1, 1}}};
  r.divergence = {{"nominal", "torso_com_x-0.03m", 0.3, {1, 1}, {1, 0}},
                  {"nominal", "backlash", 0.0, {1, 1}, {1, 1}}};
  const std::vector<BalanceTarget> t = BalanceTargets(r);

  const BalanceTarget& lat = Row(t, "push_ratio.on_the_spot.lateral");
  EXPECT_TRUE(lat.measured);
  EXPECT_DOUBLE_EQ(lat.ratio, 1.4);
  EXPECT_DOUBLE_EQ(lat.closed, 3.5);
  EXPECT_DOUBLE_EQ(lat.open, 2.0);
  EXPECT_TRUE(lat.reached);
  EXPECT_DOUBLE_EQ(Row(t, "push_ratio.on_the_spot.forward").ratio, 2.0);
  EXPECT_FALSE(Row(t, "push_ratio.half_speed.lateral").measured);

  const BalanceTarget& nominal_lat = Row(t, "push_nominal.on_the_spot.lateral");
  EXPECT_DOUBLE_EQ(nominal_lat.closed, 3.5);
  EXPECT_DOUBLE_EQ(nominal_lat.open, 2.5);
  EXPECT_TRUE(nominal_lat.reached);                                  // >= 3.25
  EXPECT_FALSE(Row(t, "push_nominal.on_the_spot.forward").reached);  // 2.0 < 2.19

  const BalanceTarget& single = Row(t, "calibration.single_joint");
  EXPECT_DOUBLE_EQ(single.closed, 0.0);
  EXPECT_DOUBLE_EQ(single.open, 1.0);
  EXPECT_TRUE(single.reached);
  // the reference is not a case; its falls are in the note
  EXPECT_EQ(single.note, "1 cases; without offset 0/2 closed, 1/2 open runs fell");
  EXPECT_FALSE(Row(t, "calibration.joint_pairs").reached);

  const BalanceTarget& div = Row(t, "divergence");
  EXPECT_DOUBLE_EQ(div.ratio, 1.0);  // the torso case: closed falls, open walks
  EXPECT_DOUBLE_EQ(div.closed, 2.0);
  EXPECT_DOUBLE_EQ(div.open, 1.0);
  EXPECT_FALSE(div.reached);

  EXPECT_FALSE(Row(t, "tracking.forward_0.10").measured);
  EXPECT_FALSE(Row(t, "max_speed.forward").measured);
}

TEST(BalanceTargets, SpeedsTrackingTurningAndComFromThePerRobotValues) {
  BalanceResult r;
  r.robots.resize(2);
  r.robots[0].name = "nominal";
  r.robots[1].name = "x";
  r.per_robot.resize(2);
  for (int i = 0; i < 2; ++i) {
    RobotBalance& b = r.per_robot[i];
    for (int l = 0; l < 2; ++l) {
      for (int d = 0; d < kNumDirections; ++d) b.ramps[l].emplace_back(0.1, 2.5, 2);
      // forward ramp: 0.1, 0.2 hold (measured 0.12, 0.24 + 0.1 i), then two falls
      b.ramps[l][0].Add(Point(0.12));
      RampPoint top = Point(0.24 + 0.1 * i);
      top.com_error_y_mm = 2.5 + i + l;  // closed 2.5, 3.5; open 3.5, 4.5
      b.ramps[l][0].Add(top);
      b.ramps[l][0].Add(Point(0.0, false));
      b.ramps[l][0].Add(Point(0.0, false));
      b.tracking_ratio[l] = {1.02 + 0.1 * l, 1.0, 1.0, 1.0, 1.0};
      b.com_spot_mm[l] = i == 0 ? 2.0 : kInf;
    }
    // turning, closed: monotonic; open: a 20 % drop
    b.ramps[0][3].Add(Point(1.0));
    b.ramps[0][3].Add(Point(2.1));
    b.ramps[1][3].Add(Point(1.0));
    b.ramps[1][3].Add(Point(0.8));
  }
  Summarise(&r);
  const std::vector<BalanceTarget>& t = r.targets;
  EXPECT_NEAR(Row(t, "max_speed.forward").closed, 0.29, 1e-12);  // median of 0.24, 0.34
  EXPECT_FALSE(Row(t, "max_speed.forward").reached);
  EXPECT_NEAR(Row(t, "max_speed.turning").closed, 2.1 * 180.0 / 3.14159265358979323846, 1e-9);
  EXPECT_NEAR(Row(t, "tracking.forward_0.10").closed, 1.02, 1e-12);
  EXPECT_TRUE(Row(t, "tracking.forward_0.10").reached);
  EXPECT_NEAR(Row(t, "tracking.forward_0.10").open, 1.12, 1e-12);
  EXPECT_DOUBLE_EQ(Row(t, "turning_monotonic").closed, 2.0);
  EXPECT_DOUBLE_EQ(Row(t, "turning_monotonic").open, 0.0);
  EXPECT_TRUE(Row(t, "turning_monotonic").reached);
  // CoM on the spot: 2 mm and a fall -> the median touches the fall
  EXPECT_TRUE(std::isinf(Row(t, "com_error_y.on_the_spot").closed));
  EXPECT_FALSE(Row(t, "com_error_y.on_the_spot").reached);
  // full speed: the CoM error of the forward ramp's highest holding point
  EXPECT_DOUBLE_EQ(Row(t, "com_error_y.full_speed").closed, 3.0);
  EXPECT_DOUBLE_EQ(Row(t, "com_error_y.full_speed").open, 4.0);
  EXPECT_TRUE(Row(t, "com_error_y.full_speed").reached);
}

const BalanceStatistic& Stat(const std::vector<BalanceStatistic>& all, const std::string& key) {
  for (const BalanceStatistic& s : all) {
    if (s.key == key) return s;
  }
  static BalanceStatistic none;
  ADD_FAILURE() << "no statistic " << key;
  return none;
}

// A ramp point of two seeds (NaN: the seed fell there).
RampPoint TwoSeeds(double s1, double s2, double com1, double com2) {
  RampPoint p;
  p.seeds = 2;
  p.falls = std::isnan(s1) + std::isnan(s2);
  p.measured_per_seed = {s1, s2};
  p.com_error_per_seed = {com1, com2};
  p.measured_mean = p.falls == 0 ? 0.5 * (s1 + s2) : kNaN;
  return p;
}

TEST(BalanceStatistics, EveryMetricsMedianAndIntervalOverRobotsOrRobotsTimesSeeds) {
  BalanceResult r = ThreeRobots();
  r.options.seeds = 2;
  const double closed[3] = {3.5, 2.0, 4.0}, open[3] = {2.5, 2.0, 2.0};
  for (int i = 0; i < 3; ++i) {
    RobotBalance& b = r.per_robot[i];
    b.push_mean_Ns[0][0][0] = closed[i];
    b.push_mean_Ns[1][0][0] = open[i];
    // tracking forward_0.10, closed, per seed; the nominal robot's seed 2 fell (0)
    b.tracking_ratio_per_seed[0] = {{}};
    b.com_spot_mm_per_seed[0] = {2.0 + 0.1 * i, i == 1 ? kInf : 1.9 - 0.1 * i};
  }
  r.per_robot[0].tracking_ratio_per_seed[0][0] = {1.0, 0.0};
  r.per_robot[1].tracking_ratio_per_seed[0][0] = {0.98, 1.02};
  r.per_robot[2].tracking_ratio_per_seed[0][0] = {1.01, 1.04};
  // the nominal robot's forward ramp, closed: 0.1 holds (0.12 / 0.13), 0.2 fails on seed 2
  for (int d = 0; d < kNumDirections; ++d) r.per_robot[0].ramps[0].emplace_back(0.1, 1.0, 2);
  r.per_robot[0].ramps[0][0].Add(TwoSeeds(0.12, 0.13, 2.4, 2.6));
  r.per_robot[0].ramps[0][0].Add(TwoSeeds(0.24, kNaN, 2.9, kNaN));
  r.calibration = {{"nominal", kCalibrationReference, 0.3, {2, 2}, {0, 1}},
                   {"nominal", "LHipRoll+2.0deg", 0.3, {1, 1}, {0, 1}},
                   {"nominal", "LHipRoll-2.0deg", 0.3, {1, 1}, {1, 1}},
                   {"a", "LHipRoll+2.0deg", 0.3, {1, 1}, {0, 0}},
                   {"a", "LHipRoll-2.0deg", 0.3, {1, 1}, {0, 0}}};
  const std::vector<BalanceStatistic> st = BalanceStatistics(r);

  // pushes: one value per robot; closed {3.5, 2, 4}: the median 3.5, the range, 75 %
  const BalanceStatistic& push = Stat(st, "push.on_the_spot.lateral");
  EXPECT_EQ(push.sample, "robots");
  EXPECT_EQ(push.loop[0].n, 3);
  EXPECT_DOUBLE_EQ(push.loop[0].median, 3.5);
  EXPECT_DOUBLE_EQ(push.loop[0].ci95_lo, 2.0);
  EXPECT_DOUBLE_EQ(push.loop[0].ci95_hi, 4.0);
  EXPECT_DOUBLE_EQ(push.loop[0].coverage, 0.75);
  EXPECT_DOUBLE_EQ(push.loop[1].median, 2.0);  // {2.5, 2, 2}: ties, no coverage
  EXPECT_TRUE(std::isnan(push.loop[1].coverage));
  // the ratio per robot {1.4, 1.0, 2.0}
  const BalanceStatistic& ratio = Stat(st, "push_ratio.on_the_spot.lateral");
  EXPECT_DOUBLE_EQ(ratio.loop[0].median, 1.4);
  EXPECT_DOUBLE_EQ(ratio.loop[0].ci95_lo, 1.0);
  EXPECT_DOUBLE_EQ(ratio.loop[0].ci95_hi, 2.0);
  EXPECT_EQ(ratio.loop[1].n, 0);
  EXPECT_EQ(Stat(st, "push.half_speed.lateral").loop[0].n, 0);  // not run
  // tracking: robot x seed, 6 values, the fall as 0: median (1.0 + 1.01) / 2
  const BalanceStatistic& tr = Stat(st, "tracking.forward_0.10");
  EXPECT_EQ(tr.sample, "robots x seeds");
  EXPECT_EQ(tr.loop[0].n, 6);
  EXPECT_DOUBLE_EQ(tr.loop[0].median, 1.005);
  const ConfidenceInterval ci = BootstrapMedianCi95({1.0, 0.0, 0.98, 1.02, 1.01, 1.04});
  EXPECT_DOUBLE_EQ(tr.loop[0].ci95_lo, ci.lo);
  EXPECT_DOUBLE_EQ(tr.loop[0].ci95_hi, ci.hi);
  EXPECT_DOUBLE_EQ(tr.loop[0].coverage, 50.0 / 64.0);  // x(2) .. x(5) of 6: P(2 <= B <= 4)
  // CoM on the spot: {2.0, 1.9, 2.1, inf, 2.2, 1.7}: the fall kept as +inf
  const BalanceStatistic& com = Stat(st, "com_error_y.on_the_spot");
  EXPECT_EQ(com.loop[0].n, 6);
  EXPECT_EQ(com.loop[0].falls, 1);
  EXPECT_DOUBLE_EQ(com.loop[0].median, 2.05);
  // maximum speed forward: seed 1 reached 0.24 (it did not fall there), seed 2 0.13
  const BalanceStatistic& fwd = Stat(st, "max_speed.forward");
  EXPECT_EQ(fwd.loop[0].n, 2);
  EXPECT_DOUBLE_EQ(fwd.loop[0].median, 0.185);
  EXPECT_DOUBLE_EQ(fwd.loop[0].ci95_lo, 0.13);
  EXPECT_DOUBLE_EQ(fwd.loop[0].ci95_hi, 0.24);
  // full speed: the highest holding point's (0.1) CoM error per seed
  const BalanceStatistic& full = Stat(st, "com_error_y.full_speed");
  EXPECT_EQ(full.loop[0].n, 2);
  EXPECT_DOUBLE_EQ(full.loop[0].median, 2.5);
  // calibration: per robot the per cent of its single-joint cases with a fall (closed: nominal
  // 1 of 2, a 0 of 2; b has no case); the reference is not a case
  const BalanceStatistic& cal = Stat(st, "calibration.single_joint");
  EXPECT_EQ(cal.loop[0].n, 2);
  EXPECT_DOUBLE_EQ(cal.loop[0].median, 25.0);
  EXPECT_DOUBLE_EQ(cal.loop[0].ci95_lo, 0.0);
  EXPECT_DOUBLE_EQ(cal.loop[0].ci95_hi, 50.0);
  EXPECT_DOUBLE_EQ(cal.loop[1].median, 50.0);  // open: 100 % and 0 %

  // the report and metrics.json carry them (not Summarise: it would recompute the pushes from
  // the searches, of which this result has none)
  r.targets = BalanceTargets(r);
  const std::string md = FormatBalanceReport(r, "lipmwalk-eval --balance", "abc");
  EXPECT_NE(md.find("## Over the population and seeds: median and 95 % confidence"),
            std::string::npos);
  EXPECT_NE(md.find("| largest push held, lateral, on the spot [N s] | robots | a search that "
                    "held nothing: 0 | 3 (0) | 3.50 | 2.00 .. 4.00 (75.0 %) | 2.00 | 2.00 .. "
                    "2.50 (ties) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("`balance.statistics[]`"), std::string::npos);
  const std::string json = FormatBalanceJson(r, "lipmwalk-eval --balance", "abc");
  EXPECT_NE(json.find("\"statistics\": ["), std::string::npos);
  EXPECT_NE(json.find("{\"key\": \"push.on_the_spot.lateral\""), std::string::npos);
  EXPECT_NE(json.find("\"closed\": {\"n\": 3, \"falls\": 0, \"median\": 3.5, \"ci95_lo\": 2, "
                      "\"ci95_hi\": 4, \"coverage\": 0.75}"),
            std::string::npos)
      << json.substr(0, 3000);
}

TEST(FormatFig10Svg, TwoPolylinesOverTheSeriesAndThePushBand) {
  std::vector<SeriesSample> s = Series(Runs({{1, 10}, {2, 10}}));
  for (std::size_t k = 0; k < s.size(); ++k) {
    s[k].com_expected_y = 0.001 * static_cast<double>(k);
    s[k].com_measured_y = 0.002 * static_cast<double>(k);
  }
  const std::string svg = FormatFig10Svg(s, 0.06, 2.5);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  std::size_t lines = 0, at = 0;
  while ((at = svg.find("<polyline", at)) != std::string::npos) {
    ++lines;
    ++at;
  }
  EXPECT_EQ(lines, 2u);
  EXPECT_NE(svg.find("2.50 N s"), std::string::npos);
  EXPECT_NE(svg.find("#ffd0d0"), std::string::npos);  // the push band
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(FormatFig10Svg({}, kNaN, kNaN).find("no push held"), std::string::npos);
}

}  // namespace
}  // namespace lipmwalk::eval
