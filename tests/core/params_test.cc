#include "lipmwalk/params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <string>

namespace lipmwalk {
namespace {

GTEST_TEST(ParamsTest, DefaultsAreValid) { EXPECT_EQ(ValidateParams(Params{}).key, nullptr); }

GTEST_TEST(ParamsTest, KeysAreUniqueAndDefaultsInsideTheirRanges) {
  std::set<std::string> keys;
  Params p;
  VisitParams(p, [&](const char* k, const auto& v, ParamRange r, const char* unit) {
    EXPECT_TRUE(keys.insert(k).second) << k;
    EXPECT_GE(static_cast<double>(v), r.min) << k;
    EXPECT_LE(static_cast<double>(v), r.max) << k;
    EXPECT_NE(unit, nullptr);
  });
  EXPECT_GT(keys.size(), 40u);
}

GTEST_TEST(ParamsTest, OutOfRangeAndNaNAreRejectedWithTheKey) {
  Params p;
  p.stance.com_height = 0.5;
  ParamError e = ValidateParams(p);
  ASSERT_NE(e.key, nullptr);
  EXPECT_STREQ(e.key, "stance.com_height");

  p = Params{};
  p.pendulum.height_y = std::nan("");
  e = ValidateParams(p);
  ASSERT_NE(e.key, nullptr);
  EXPECT_STREQ(e.key, "pendulum.height_y");
  EXPECT_STREQ(e.reason, "not a finite number");
}

GTEST_TEST(ParamsTest, InterpolateMovesTheDoublesAndTakesTheRestFromTheEnd) {
  Params from;
  Params to;
  to.stance.com_height = from.stance.com_height - 0.02;
  to.observer.enabled = !from.observer.enabled;
  to.observer.orientation_source = 1 - from.observer.orientation_source;
  to.calibration.joint_offset[3] = 0.01;
  Params out;
  InterpolateParams(from, to, 0.0, &out);
  EXPECT_EQ(out.stance.com_height, from.stance.com_height);
  EXPECT_EQ(out.calibration.joint_offset[3], 0.0);
  EXPECT_EQ(out.observer.enabled, to.observer.enabled);  // ints and bools: the end's at once
  EXPECT_EQ(out.observer.orientation_source, to.observer.orientation_source);
  InterpolateParams(from, to, 0.25, &out);
  EXPECT_DOUBLE_EQ(out.stance.com_height, from.stance.com_height - 0.005);
  EXPECT_DOUBLE_EQ(out.calibration.joint_offset[3], 0.0025);
  EXPECT_EQ(out.stance.foot_y, from.stance.foot_y);  // equal ends stay exactly
  InterpolateParams(from, to, 1.0, &out);
  EXPECT_EQ(out.stance.com_height, to.stance.com_height);  // exactly the end
  EXPECT_EQ(out.calibration.joint_offset[3], 0.01);
}

GTEST_TEST(ParamsTest, RelationsAreChecked) {
  Params p;
  p.pendulum.balance_pivot_x_max = 0.001;  // inside the planning cap of 0.004
  ParamError e = ValidateParams(p);
  ASSERT_NE(e.key, nullptr);
  EXPECT_EQ(std::strncmp(e.key, "pendulum.balance_pivot_x", 24), 0);
}

}  // namespace
}  // namespace lipmwalk
