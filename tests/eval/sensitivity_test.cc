// The sensitivity cases: the nominal robot first, then exactly one variation field per case at
// the documented ends of its range; the reduced protocol that each case runs; the table.
#include "eval/sensitivity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "eval/report.h"

namespace lipmwalk::eval {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The robot_variation keys in which v differs from the nominal robot.
std::vector<std::string> ChangedFields(const sim::RobotVariation& v) {
  const sim::RobotVariation n;
  std::vector<std::string> out;
  if (v.link_mass_scale != n.link_mass_scale) out.push_back("link_mass_scale");
  if (v.link_com_offset_m != n.link_com_offset_m) out.push_back("link_com_offset_m");
  if (v.joint_offset_rad != n.joint_offset_rad) out.push_back("joint_offset_rad");
  if (v.backlash_rad != n.backlash_rad) out.push_back("backlash_rad");
  if (v.servo_strength_scale != n.servo_strength_scale) out.push_back("servo_strength_scale");
  if (v.joint_friction_scale != n.joint_friction_scale) out.push_back("joint_friction_scale");
  if (v.armature_scale != n.armature_scale) out.push_back("armature_scale");
  if (!std::isnan(v.floor_friction)) out.push_back("floor_friction");
  if (v.imu_angle_bias_rad != n.imu_angle_bias_rad) out.push_back("imu_angle_bias_rad");
  if (v.extra_latency_s != n.extra_latency_s) out.push_back("extra_latency_s");
  return out;
}

const SensitivityCase& Find(const std::vector<SensitivityCase>& cases, const std::string& field,
                            const std::string& value) {
  for (const SensitivityCase& c : cases) {
    if (c.field == field && c.value == value) return c;
  }
  ADD_FAILURE() << "no case " << field << " " << value;
  return cases.front();
}

GTEST_TEST(SensitivityTest, EveryCaseChangesOneFieldFromTheNominalRobot) {
  const std::vector<SensitivityCase> cases = SensitivityCases();
  ASSERT_GT(cases.size(), 20u);
  EXPECT_EQ(cases[0].field, "nominal");
  EXPECT_TRUE(cases[0].variation.IsNominal());
  std::set<std::string> names;
  for (std::size_t i = 1; i < cases.size(); ++i) {
    const std::vector<std::string> changed = ChangedFields(cases[i].variation);
    ASSERT_EQ(changed.size(), 1u) << cases[i].field << " " << cases[i].value;
    // the case's field names the changed key
    EXPECT_EQ(cases[i].field.rfind(changed[0], 0), 0u) << cases[i].field;
    EXPECT_FALSE(cases[i].variation.IsNominal()) << cases[i].field;
    EXPECT_TRUE(names.insert(cases[i].variation.name).second) << cases[i].variation.name;
  }
}

GTEST_TEST(SensitivityTest, TheEndsAreTheDocumentedRanges) {
  const std::vector<SensitivityCase> c = SensitivityCases();
  const int torso = static_cast<int>(body::Link::kTorso);
  EXPECT_DOUBLE_EQ(Find(c, "link_mass_scale.Torso", "x0.90").variation.link_mass_scale[torso], 0.9);
  EXPECT_DOUBLE_EQ(Find(c, "link_mass_scale.Torso", "x1.10").variation.link_mass_scale[torso], 1.1);
  EXPECT_DOUBLE_EQ(
      Find(c, "link_com_offset_m.Torso.y", "-1.0 cm").variation.link_com_offset_m[torso][1], -0.01);
  const sim::RobotVariation& hip = Find(c, "joint_offset_rad.LHipRoll", "+1.5 deg").variation;
  EXPECT_NEAR(hip.joint_offset_rad[Index(Joint::kLHipRoll)], 1.5 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(hip.joint_offset_rad[Index(Joint::kRHipRoll)], 0.0);
  // a group: every leg joint, no arm joint
  const sim::RobotVariation& weak = Find(c, "servo_strength_scale.legs", "x0.70").variation;
  for (Joint j : kLeftLegJoints) {
    EXPECT_DOUBLE_EQ(weak.servo_strength_scale[Index(j)], 0.7);
  }
  for (Joint j : {Joint::kRHipRoll, Joint::kRKneePitch, Joint::kRAnkleRoll}) {
    EXPECT_DOUBLE_EQ(weak.servo_strength_scale[Index(j)], 0.7);
  }
  EXPECT_DOUBLE_EQ(weak.servo_strength_scale[Index(Joint::kLShoulderPitch)], 1.0);
  EXPECT_DOUBLE_EQ(weak.servo_strength_scale[Index(Joint::kHeadYaw)], 1.0);
  EXPECT_NEAR(
      Find(c, "backlash_rad.legs", "1.4 deg").variation.backlash_rad[Index(Joint::kLKneePitch)],
      1.4 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(Find(c, "floor_friction", "0.5").variation.floor_friction, 0.5);
  EXPECT_DOUBLE_EQ(Find(c, "imu_angle_bias_rad.pitch", "+0.01 rad").variation.imu_angle_bias_rad[1],
                   0.01);
  EXPECT_DOUBLE_EQ(Find(c, "extra_latency_s", "24 ms").variation.extra_latency_s, 0.024);
}

GTEST_TEST(SensitivityTest, EachCaseRunsTheFixedRequestAndTheLateralPushOnly) {
  const ProtocolOptions o = SensitivityOptions(2);
  EXPECT_EQ(o.seeds, 2);
  EXPECT_TRUE(o.selection.fixed_forward);
  EXPECT_DOUBLE_EQ(o.fixed_forward_request, 0.30);
  for (bool r : o.selection.ramps) EXPECT_FALSE(r);
  EXPECT_FALSE(o.selection.com);
  EXPECT_FALSE(o.selection.odometry);
  EXPECT_TRUE(o.selection.push_axes[static_cast<int>(PushAxis::kLateral)]);
  EXPECT_FALSE(o.selection.push_axes[static_cast<int>(PushAxis::kForward)]);
  EXPECT_FALSE(o.selection.push_axes[static_cast<int>(PushAxis::kBackward)]);
  EXPECT_TRUE(o.selection.push_open_loop);
  EXPECT_FALSE(o.selection.half_speed_pushes);
}

// Two rows over 3 seeds, values chosen by hand: the nominal robot and a case where seed 3 falls
// at the closed-loop request.
std::vector<SensitivityRow> TwoRows() {
  const std::vector<SensitivityCase> cases = SensitivityCases();
  std::vector<SensitivityRow> rows(2);
  rows[0].c = cases[0];
  rows[1].c = cases[1];
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> speed_closed[2] = {{0.35, 0.36, 0.34}, {0.33, 0.30, nan}};
  const std::vector<double> com_closed[2] = {{2.0, 2.2, 1.8}, {2.1, 2.3, nan}};
  const std::vector<double> speed_open[2] = {{0.36, 0.37, 0.35}, {0.36, 0.38, 0.34}};
  const std::vector<double> com_open[2] = {{2.5, 2.5, 2.6}, {2.4, 2.6, 2.7}};
  for (int i = 0; i < 2; ++i) {
    rows[i].result.options = SensitivityOptions(3);
    FixedRequestResult& c = rows[i].result.fixed_forward[0];
    c.closed_loop = true;
    c.request = 0.3;
    c.seeds = 3;
    c.falls = i;
    c.speed_per_seed = speed_closed[i];
    c.com_error_y_mm_per_seed = com_closed[i];
    FixedRequestResult& o = rows[i].result.fixed_forward[1];
    o.closed_loop = false;
    o.request = 0.3;
    o.seeds = 3;
    o.speed_per_seed = speed_open[i];
    o.com_error_y_mm_per_seed = com_open[i];
  }
  return rows;
}

GTEST_TEST(SensitivityTest, EachCellIsTheMedianOverTheSeedsWithItsIntervalAndAFallIsAValue) {
  const std::vector<std::vector<SensitivityCell>> cells = SensitivityCells(TwoRows());
  ASSERT_EQ(cells.size(), 2u);
  ASSERT_EQ(cells[0].size(), static_cast<std::size_t>(kNumSensitivityMetrics));
  // nominal, speed closed: 3 distinct values -> median the middle, the interval their range,
  // coverage P(1 <= B <= 2), B ~ Bin(3, 1/2) = 6/8
  const SampleStatistic& n = cells[0][0].value;
  EXPECT_EQ(n.n, 3);
  EXPECT_DOUBLE_EQ(n.median, 0.35);
  EXPECT_DOUBLE_EQ(n.ci95_lo, 0.34);
  EXPECT_DOUBLE_EQ(n.ci95_hi, 0.36);
  EXPECT_DOUBLE_EQ(n.coverage, 0.75);
  EXPECT_EQ(cells[0][0].vs_nominal.n, 0);  // the nominal row has no difference
  // the case: seed 3 fell -> 0 m/s, a value: {0.33, 0.30, 0}
  const SensitivityCell& speed = cells[1][0];
  EXPECT_DOUBLE_EQ(speed.per_seed[2], 0.0);
  EXPECT_DOUBLE_EQ(speed.value.median, 0.30);
  EXPECT_DOUBLE_EQ(speed.value.ci95_lo, 0.0);
  EXPECT_DOUBLE_EQ(speed.value.ci95_hi, 0.33);
  // paired differences {-0.02, -0.06, -0.34}: the interval lies below 0
  EXPECT_NEAR(speed.vs_nominal.median, -0.06, 1e-12);
  EXPECT_NEAR(speed.vs_nominal.ci95_lo, -0.34, 1e-12);
  EXPECT_NEAR(speed.vs_nominal.ci95_hi, -0.02, 1e-12);
  EXPECT_EQ(speed.verdict, NoiseVerdict::kLower);
  // CoM closed: the fallen seed is +inf; differences {0.1, 0.1, +inf}: above 0
  const SensitivityCell& com = cells[1][2];
  EXPECT_TRUE(std::isinf(com.per_seed[2]));
  EXPECT_EQ(com.value.falls, 1);
  EXPECT_DOUBLE_EQ(com.value.median, 2.3);
  EXPECT_TRUE(std::isinf(com.value.ci95_hi));
  EXPECT_EQ(com.vs_nominal.falls, 1);
  EXPECT_NEAR(com.vs_nominal.median, 0.1, 1e-12);
  EXPECT_NEAR(com.vs_nominal.ci95_lo, 0.1, 1e-12);
  EXPECT_EQ(com.verdict, NoiseVerdict::kHigher);
  // speed open: differences {0, +0.01, -0.01}: the interval [-0.01, 0.01] contains 0
  const SensitivityCell& open = cells[1][1];
  EXPECT_NEAR(open.vs_nominal.median, 0.0, 1e-12);
  EXPECT_NEAR(open.vs_nominal.ci95_lo, -0.01, 1e-12);
  EXPECT_NEAR(open.vs_nominal.ci95_hi, 0.01, 1e-12);
  EXPECT_EQ(open.verdict, NoiseVerdict::kWithinNoise);
  // CoM open: differences {-0.1, +0.1, +0.1}: within noise
  EXPECT_EQ(cells[1][3].verdict, NoiseVerdict::kWithinNoise);
  // no push search: not measured
  EXPECT_EQ(cells[1][4].value.n, 0);
  EXPECT_EQ(cells[1][4].verdict, NoiseVerdict::kNotMeasured);
}

GTEST_TEST(SensitivityTest, TheTableGivesMediansIntervalsAndWhichDifferencesAreWithinNoise) {
  const std::vector<SensitivityRow> rows = TwoRows();
  const std::string md = FormatSensitivityTable(rows);
  EXPECT_NE(md.find("*Simulated*"), std::string::npos);
  EXPECT_NE(md.find("95 % confidence"), std::string::npos) << md;
  EXPECT_NE(md.find("encloses the true median is 75.0 %"), std::string::npos) << md;
  EXPECT_NE(md.find("| *nominal* | - | 0.350 [0.340 .. 0.360] | 0.360 [0.350 .. 0.370] | 2.00 "
                    "[1.80 .. 2.20] | 2.50 [2.50 .. 2.60] |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| `" + rows[1].c.field + "` | " + rows[1].c.value +
                    " | 0.300 [0.000 .. 0.330] (1 fell) |"),
            std::string::npos)
      << md;
  // the differences: speed closed lower beyond noise, speed open within noise
  EXPECT_NE(md.find("| `" + rows[1].c.field + "` | " + rows[1].c.value +
                    " | -0.060 [-0.340 .. -0.020] **lower (beyond noise)** | 0.000 [-0.010 .. "
                    "0.010] within noise | +0.10 [0.10 .. inf] **higher (beyond noise)** |"),
            std::string::npos)
      << md;
  ReportContext ctx;
  ctx.command = "lipmwalk-eval --sensitivity";
  const std::string report = FormatSensitivityReport(rows, ctx);
  EXPECT_NE(report.find("95 % confidence"), std::string::npos);
  EXPECT_NE(report.find("`statistics.<key>`"), std::string::npos);
  const std::string json = FormatSensitivityJson(rows, ctx);
  for (const char* key :
       {"\"statistics\"", "\"forward_speed_mps.closed_loop\"", "\"ci95_lo\"", "\"ci95_hi\"",
        "\"coverage\"", "\"vs_nominal\"", "\"verdict\": \"lower (beyond noise)\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  }
}

}  // namespace
}  // namespace lipmwalk::eval
