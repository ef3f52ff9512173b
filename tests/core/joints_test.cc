#include "lipmwalk/joints.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace lipmwalk {
namespace {

// The LoLA order, as in the RoboCupper documentation (doc/lola.md).
GTEST_TEST(JointsTest, LolaOrderMatchesTheProtocol) {
  const char* lola[kNumLolaJoints] = {
      "HeadYaw",        "HeadPitch",     "LShoulderPitch", "LShoulderRoll", "LElbowYaw",
      "LElbowRoll",     "LWristYaw",     "LHipYawPitch",   "LHipRoll",      "LHipPitch",
      "LKneePitch",     "LAnklePitch",   "LAnkleRoll",     "RHipRoll",      "RHipPitch",
      "RKneePitch",     "RAnklePitch",   "RAnkleRoll",     "RShoulderPitch", "RShoulderRoll",
      "RElbowYaw",      "RElbowRoll",    "RWristYaw",      "LHand",         "RHand"};
  for (int i = 0; i < kNumLolaJoints; ++i) {
    EXPECT_STREQ(JointName(static_cast<Joint>(i)), lola[i]) << "index " << i;
  }
  EXPECT_STREQ(JointName(Joint::kRHipYawPitch), "RHipYawPitch");
}

GTEST_TEST(JointsTest, NamesAreUniqueAndRoundTrip) {
  std::set<std::string> names;
  for (int i = 0; i < kNumJoints; ++i) {
    const Joint j = static_cast<Joint>(i);
    names.insert(JointName(j));
    Joint back{};
    ASSERT_TRUE(JointFromName(JointName(j), &back));
    EXPECT_EQ(back, j);
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(kNumJoints));
  Joint unused{};
  EXPECT_FALSE(JointFromName("LHipYaw", &unused));
  EXPECT_FALSE(JointFromName(nullptr, &unused));
}

GTEST_TEST(JointsTest, CoupledHipFollowsTheLeftOneAtTheBoundary) {
  LolaJointArray lola{};
  for (int i = 0; i < kNumLolaJoints; ++i) lola[i] = 0.01 * i;
  const JointArray all = FromLola(lola);
  EXPECT_DOUBLE_EQ(all[Index(Joint::kRHipYawPitch)], lola[Index(Joint::kLHipYawPitch)]);
  const LolaJointArray back = ToLola(all);
  for (int i = 0; i < kNumLolaJoints; ++i) EXPECT_DOUBLE_EQ(back[i], lola[i]);
}

}  // namespace
}  // namespace lipmwalk
