#include "core/engine/posture.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/body/kinematics.h"

namespace lipmwalk::engine {
namespace {

const body::BodyModel& Model() {
  static const body::BodyModel model = body::MakeBodyModel();
  return model;
}

// The joints reproduce the requested posture: FK of the solution puts both soles and the CoM where
// the target says, relative to the torso placed at p_FT with the requested orientation.
GTEST_TEST(PostureTest, JointsReproduceFeetAndComTarget) {
  Params params;
  PostureTarget target;
  target.left = {-0.015, 0.05, 0.0, 0.0, 0.0, 0.1};
  target.right = {0.02, -0.055, 0.02, 0.0, -0.05, -0.1};  // a lifted, pitched swing foot
  target.p_FC = {0.01, 0.02, params.stance.com_height};
  target.torso_roll = -0.03;
  target.torso_pitch = 0.05;
  target.torso_yaw = 0.0;
  target.arm_swing = 0.1;
  Eigen::Vector3d p_FT = body::ColdStartTorsoPosition(
      Model(), target.p_FC, TorsoRotation(target.torso_roll, target.torso_pitch, 0.0));
  JointArray q{};
  const body::ComPlacementResult r = SolvePosture(Model(), params.stance, target, &p_FT, &q);
  ASSERT_TRUE(r.converged);
  Eigen::Isometry3d X_FT = Eigen::Isometry3d::Identity();
  X_FT.linear() = TorsoRotation(target.torso_roll, target.torso_pitch, target.torso_yaw);
  X_FT.translation() = p_FT;
  body::LinkPoses poses;
  body::CalcLinkPoses(Model(), q, &poses);
  const Eigen::Vector3d p_FC = X_FT * body::CalcCenterOfMass(Model(), poses);
  EXPECT_LT((p_FC - target.p_FC).norm(), body::kComPlacementTolerance);
  for (body::Side side : {body::Side::kLeft, body::Side::kRight}) {
    const Eigen::Isometry3d X_FS = X_FT * body::CalcSolePose(Model(), poses, side);
    const Eigen::Isometry3d want =
        ToIsometry(side == body::Side::kLeft ? target.left : target.right);
    // positions are exact; the orientation is exact up to the yaw the shared HipYawPitch forces
    // (mirrored foot yaws under a pitched and rolled torso leave below 1 mrad here)
    EXPECT_LT((X_FS.translation() - want.translation()).norm(), 1e-9);
    EXPECT_LT((X_FS.linear() - want.linear()).norm(), 2e-3);
  }
  // arms mirrored, swinging in opposite directions
  EXPECT_DOUBLE_EQ(q[Index(Joint::kLShoulderPitch)], params.stance.arm_shoulder_pitch - 0.1);
  EXPECT_DOUBLE_EQ(q[Index(Joint::kRShoulderPitch)], params.stance.arm_shoulder_pitch + 0.1);
  EXPECT_DOUBLE_EQ(q[Index(Joint::kRShoulderRoll)], -params.stance.arm_shoulder_roll);
  EXPECT_EQ(q[Index(Joint::kLHipYawPitch)], q[Index(Joint::kRHipYawPitch)]);
}

GTEST_TEST(PostureTest, TorsoRollLeansTowardsTheCom) {
  BodyMotionParams p;
  p.torso_roll_per_com_offset = 2.0;
  PostureTarget t;
  t.left.y = 0.05;
  t.right.y = -0.05;
  t.p_FC.y() = 0.01;                                  // CoM 1 cm towards the left foot
  EXPECT_DOUBLE_EQ(CalcTorsoRoll(p, t, 0.1), -0.02);  // negative roll: the left side goes down
}

// The roll is clipped to body_motion.max_torso_roll, both ways (the gain alone would ask for
// 6 rad/m x 0.03 m = 0.18 rad here).
GTEST_TEST(PostureTest, TorsoRollIsClipped) {
  BodyMotionParams p;
  p.torso_roll_per_com_offset = 6.0;
  p.max_torso_roll = 0.08;
  PostureTarget t;
  t.left.y = 0.05;
  t.right.y = -0.05;
  t.p_FC.y() = 0.03;
  EXPECT_DOUBLE_EQ(CalcTorsoRoll(p, t, 0.1), -0.08);
  t.p_FC.y() = -0.03;
  EXPECT_DOUBLE_EQ(CalcTorsoRoll(p, t, 0.1), 0.08);
  t.p_FC.y() = 0.01;  // inside the clip: the gain's roll
  EXPECT_NEAR(CalcTorsoRoll(p, t, 0.1), -0.06, 1e-12);
}

// The fade over the soles' spread (body_motion.torso_roll_fade_spread): full at the stance's
// width, linear to 0 at the width plus the fade, 0 beyond; off (0) the roll at every width.
GTEST_TEST(PostureTest, TorsoRollFadesWithTheSolesSpread) {
  BodyMotionParams p;
  p.torso_roll_per_com_offset = 2.0;
  p.max_torso_roll = 0.08;
  p.torso_roll_fade_spread = 0.0;  // off
  p.torso_roll_fade_start = 0.0;
  PostureTarget t;
  t.right.y = -0.05;
  t.p_FC.y() = 0.01;  // 1 cm left of the middle (the middle moves with the left foot below)
  const auto roll_at = [&](double left_y) {
    t.left.y = left_y;
    t.p_FC.y() = 0.5 * (t.left.y + t.right.y) + 0.01;
    return CalcTorsoRoll(p, t, 0.1);
  };
  EXPECT_DOUBLE_EQ(roll_at(0.05), -0.02);  // fade off
  EXPECT_DOUBLE_EQ(roll_at(0.20), -0.02);
  p.torso_roll_fade_spread = 0.06;
  EXPECT_DOUBLE_EQ(roll_at(0.05), -0.02);            // the stance's width: full
  EXPECT_NEAR(roll_at(0.08), -0.02 * 0.5, 1e-12);    // 3 of 6 cm wider: half
  EXPECT_NEAR(roll_at(0.095), -0.02 * 0.25, 1e-12);  // 4.5 of 6 cm: a quarter
  EXPECT_EQ(roll_at(0.11), 0.0);                     // at the fade's end
  EXPECT_EQ(roll_at(0.20), 0.0);                     // beyond
  EXPECT_DOUBLE_EQ(roll_at(0.04), -0.02);            // narrower than the stance: full
  // with a start, the same fade shifted: whole up to 5 cm wider than the stance
  p.torso_roll_fade_start = 0.05;
  p.torso_roll_fade_spread = 0.04;
  EXPECT_DOUBLE_EQ(roll_at(0.10), -0.02);          // 5 cm wider: still whole
  EXPECT_NEAR(roll_at(0.12), -0.02 * 0.5, 1e-12);  // 7 cm: halfway through the 4 cm fade
  EXPECT_NEAR(roll_at(0.14), 0.0, 1e-15);          // 9 cm: faded (to rounding)
  EXPECT_EQ(roll_at(0.15), 0.0);                   // beyond
}

// The roll's speed limit (body_motion.max_torso_roll_rate): off (<= 0) the roll as it is; on, at
// most max_rate·dt from the last cycle's roll, either way, and the roll itself once within reach.
GTEST_TEST(PostureTest, TorsoRollRateLimit) {
  EXPECT_EQ(LimitTorsoRollRate(0.08, -0.08, 0.0, 0.012), 0.08);  // off
  EXPECT_EQ(LimitTorsoRollRate(0.08, -0.08, -1.0, 0.012), 0.08);
  // 0.5 rad/s over a 12 ms cycle: 6 mrad per cycle
  EXPECT_NEAR(LimitTorsoRollRate(0.08, -0.08, 0.5, 0.012), -0.074, 1e-15);
  EXPECT_NEAR(LimitTorsoRollRate(-0.08, 0.08, 0.5, 0.012), 0.074, 1e-15);
  EXPECT_EQ(LimitTorsoRollRate(0.013, 0.01, 0.5, 0.012), 0.013);  // within reach: itself
  // a crossing from one clip to the other takes 0.16 rad / 0.5 rad/s = 0.32 s: 27 cycles
  double roll = -0.08;
  int cycles = 0;
  while (roll < 0.08 && cycles < 100) {
    roll = LimitTorsoRollRate(0.08, roll, 0.5, 0.012);
    ++cycles;
  }
  EXPECT_EQ(cycles, 27);
  EXPECT_EQ(roll, 0.08);
}

// The planned roll (body_motion.torso_roll_planned): amplitude·sin(½π e),
// e = min(1, min(u, 1 − u) / ramp_share): 0 at both ends of the phase, the amplitude on the flat
// top between the ramps, sin(π/4) of it halfway up a ramp, symmetric about the phase's middle, u
// clamped to [0, 1]; ramp_share 0.5 is sin(π u); the fastest rate π |amplitude| / (2 ramp_share)
// per unit of u, at the ends, where the next phase (the other foot, the amplitude of the other
// sign) goes on at the same rate: the roll's rate is continuous across the support change.
GTEST_TEST(PostureTest, PlannedTorsoRoll) {
  constexpr double kPi = 3.14159265358979323846;
  const double a = -0.08, share = 0.12;
  EXPECT_EQ(PlannedTorsoRoll(a, 0.0, share), 0.0);  // the phase's begin: the support change
  EXPECT_NEAR(PlannedTorsoRoll(a, 1.0, share), 0.0, 1e-15);  // its end: the next one
  EXPECT_EQ(PlannedTorsoRoll(a, -0.3, share), 0.0);          // clamped
  EXPECT_NEAR(PlannedTorsoRoll(a, 1.4, share), 0.0, 1e-15);
  EXPECT_NEAR(PlannedTorsoRoll(a, 0.06, share), std::sin(kPi / 4) * a, 1e-15);  // halfway up
  EXPECT_NEAR(PlannedTorsoRoll(a, 0.94, share), std::sin(kPi / 4) * a, 1e-15);  // and down
  for (const double u : {0.12, 0.3, 0.5, 0.7, 0.88}) {
    EXPECT_NEAR(PlannedTorsoRoll(a, u, share), a, 1e-15) << u;  // the flat top
  }
  for (const double u : {0.01, 0.05, 0.1, 0.2, 0.37}) {  // symmetric about u = 0.5
    EXPECT_NEAR(PlannedTorsoRoll(a, u, share), PlannedTorsoRoll(a, 1.0 - u, share), 1e-15) << u;
  }
  for (const double u : {0.1, 0.25, 0.5, 0.8}) {  // ramp_share 0.5: sin(π u), no flat top
    EXPECT_NEAR(PlannedTorsoRoll(a, u, 0.5), a * std::sin(kPi * u), 1e-15) << u;
  }
  // the rate by finite differences: π a / (2 share) leaving the support change, the same
  // arriving at the next one with the next phase's amplitude −a, and never faster
  const double h = 1e-7;
  const double leaving = PlannedTorsoRoll(a, h, share) / h;
  const double arriving =
      (PlannedTorsoRoll(-a, 1.0, share) - PlannedTorsoRoll(-a, 1.0 - h, share)) / h;
  EXPECT_NEAR(leaving, kPi * a / (2 * share), 1e-4);
  EXPECT_NEAR(arriving, leaving, 1e-4);
  double steepest = 0.0;
  for (double u = 0.0; u <= 1.0 - h; u += 1e-3) {
    steepest = std::max(
        steepest, std::abs(PlannedTorsoRoll(a, u + h, share) - PlannedTorsoRoll(a, u, share)) / h);
  }
  EXPECT_LE(steepest, kPi * std::abs(a) / (2 * share) + 1e-4);
  EXPECT_EQ(PlannedTorsoRoll(0.0, 0.5, share), 0.0);  // no amplitude (the start phase): no roll
}

GTEST_TEST(PostureTest, StiffnessByGroup) {
  StiffnessParams s;
  s.legs = 0.8;
  s.ankles = 0.7;
  s.arms = 0.2;
  s.head = 0.4;
  const LolaJointArray st = MakeStiffness(s);
  EXPECT_EQ(st[Index(Joint::kLKneePitch)], 0.8);
  EXPECT_EQ(st[Index(Joint::kRHipRoll)], 0.8);
  EXPECT_EQ(st[Index(Joint::kLHipYawPitch)], 0.8);
  EXPECT_EQ(st[Index(Joint::kRAnkleRoll)], 0.7);
  EXPECT_EQ(st[Index(Joint::kLElbowRoll)], 0.2);
  EXPECT_EQ(st[Index(Joint::kRHand)], 0.2);
  EXPECT_EQ(st[Index(Joint::kHeadPitch)], 0.4);
}

}  // namespace
}  // namespace lipmwalk::engine
