// The sensitivity cases: the nominal robot first, then exactly one variation field per case at
// the documented ends of its range; the reduced protocol that each case runs; the table.
#include "eval/sensitivity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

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

GTEST_TEST(SensitivityTest, TheTableShowsTheChangeAgainstTheNominalRow) {
  const std::vector<SensitivityCase> cases = SensitivityCases();
  std::vector<SensitivityRow> rows(2);
  rows[0].c = cases[0];
  rows[1].c = cases[1];
  for (int i = 0; i < 2; ++i) {
    rows[i].result.options = SensitivityOptions(2);
    rows[i].result.fixed_forward[0] = {true, 0.3, 2, 0, i == 0 ? 0.35 : 0.33, 2.0};
    rows[i].result.fixed_forward[1] = {false, 0.3, 2, i, 0.36, 2.5};
  }
  const std::string md = FormatSensitivityTable(rows);
  EXPECT_NE(md.find("*Simulated*"), std::string::npos);
  EXPECT_NE(md.find("| *nominal* | - | 0.350 | 0.360 | 2.00 | 2.50 |"), std::string::npos) << md;
  EXPECT_NE(
      md.find("| `" + cases[1].field + "` | " + cases[1].value + " | 0.330 (-0.020) | **fell** |"),
      std::string::npos)
      << md;
}

}  // namespace
}  // namespace lipmwalk::eval
