#include "core/body/kinematics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace lipmwalk::body {
namespace {

// Published link lengths (nao_model.md §2) [m], typed here on purpose: the tests compare the
// model's FK against arithmetic done by hand from the documentation, not against the model.
constexpr double kHipY = 0.050;
constexpr double kHipZ = 0.085;
constexpr double kThigh = 0.100;
constexpr double kTibia = 0.1029;
constexpr double kFoot = 0.04519;
constexpr double kPi = 3.14159265358979323846;

// Sums of link lengths are exact to rounding: 1e-12 m is far below any physical effect.
constexpr double kExact = 1e-12;

void ExpectNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol)
      << "got " << a.transpose() << "\nexpected " << b.transpose();
}

const BodyModel& Model() {
  static const BodyModel model = MakeBodyModel();
  return model;
}

GTEST_TEST(KinematicsTest, ZeroPoseMatchesTheLinkLengths) {
  JointArray q{};
  LinkPoses poses;
  CalcLinkPoses(Model(), q, &poses);
  // every frame is parallel to T at the zero pose
  for (int i = 0; i < kNumLinks; ++i) {
    EXPECT_LT((poses.X_TB[i].linear() - Eigen::Matrix3d::Identity()).norm(), kExact);
  }
  // sole: 85 + 100 + 102.9 + 45.19 = 333.09 mm below T, 50 mm to the side
  ExpectNear(CalcSolePose(Model(), poses, Side::kLeft).translation(),
             Eigen::Vector3d(0.0, kHipY, -(kHipZ + kThigh + kTibia + kFoot)), kExact);
  ExpectNear(CalcSolePose(Model(), poses, Side::kRight).translation(),
             Eigen::Vector3d(0.0, -kHipY, -0.33309), kExact);
  ExpectNear(CalcAnklePose(poses, Side::kLeft).translation(),
             Eigen::Vector3d(0.0, kHipY, -(kHipZ + kThigh + kTibia)), kExact);
  // hips: the HipYawPitch, HipRoll and HipPitch frames share the hip joint
  for (Link l : {Link::kLPelvis, Link::kLHip, Link::kLThigh}) {
    ExpectNear(poses.X_TB[Index(l)].translation(), Eigen::Vector3d(0.0, kHipY, -kHipZ), kExact);
  }
  // head: NeckOffsetZ 126.5 mm
  ExpectNear(poses.X_TB[Index(Link::kHead)].translation(), Eigen::Vector3d(0.0, 0.0, 0.1265),
             kExact);
  // hands: shoulder (0, 98, 100) + elbow (105, 15, 0) + wrist (55.95, 0, 0) + hand
  // (57.75, 0, -12.31) = (218.7, 113, 87.69) mm, arms pointing forward
  ExpectNear(CalcHandPosition(Model(), poses, Side::kLeft),
             Eigen::Vector3d(0.105 + 0.05595 + 0.05775, 0.098 + 0.015, 0.100 - 0.01231), kExact);
  ExpectNear(CalcHandPosition(Model(), poses, Side::kRight),
             Eigen::Vector3d(0.2187, -0.113, 0.08769), kExact);
}

GTEST_TEST(KinematicsTest, UpperBodyPosesEqualTheWholeTreeAndLeaveTheLegs) {
  // a pose with every joint away from zero
  JointArray q{};
  for (int j = 0; j < kNumJoints; ++j) q[j] = 0.1 + 0.03 * j;
  LinkPoses all;
  CalcLinkPoses(Model(), q, &all);
  LinkPoses upper;
  const Eigen::Isometry3d marker =
      Eigen::Translation3d(7.0, 7.0, 7.0) * Eigen::Isometry3d::Identity();
  for (auto& X : upper.X_TB) X = marker;
  CalcUpperBodyLinkPoses(Model(), q, &upper);
  const std::array<Link, 12> legs = {Link::kLPelvis, Link::kLHip,   Link::kLThigh,  Link::kLTibia,
                                     Link::kLAnkle,  Link::kLFoot,  Link::kRPelvis, Link::kRHip,
                                     Link::kRThigh,  Link::kRTibia, Link::kRAnkle,  Link::kRFoot};
  for (int i = 0; i < kNumLinks; ++i) {
    const bool is_leg = std::find(legs.begin(), legs.end(), static_cast<Link>(i)) != legs.end();
    const Eigen::Matrix4d expected = is_leg ? marker.matrix() : all.X_TB[i].matrix();
    // the same arithmetic in the same order: equal, not only near
    EXPECT_EQ(upper.X_TB[i].matrix(), expected) << "link " << i;
  }
  // with both legs added the tree is the whole one
  CalcLegLinkPoses(Model(), q, Side::kLeft, &upper);
  CalcLegLinkPoses(Model(), q, Side::kRight, &upper);
  for (int i = 0; i < kNumLinks; ++i) EXPECT_EQ(upper.X_TB[i].matrix(), all.X_TB[i].matrix());
}

GTEST_TEST(KinematicsTest, KneesBent60DegreesMatchTheLinkLengths) {
  JointArray q{};
  const double knee = kPi / 3.0;
  q[Index(Joint::kLKneePitch)] = knee;
  q[Index(Joint::kRKneePitch)] = knee;
  LinkPoses poses;
  CalcLinkPoses(Model(), q, &poses);
  // thigh vertical; a positive pitch turns the tibia backwards: Ry(60 deg) (0, 0, -tibia) =
  // (-tibia sin 60, 0, -tibia cos 60) = (-89.114, 0, -51.45) mm
  const double sin60 = std::sqrt(3.0) / 2.0, cos60 = 0.5;
  const Eigen::Vector3d p_TA(-kTibia * sin60, kHipY, -kHipZ - kThigh - kTibia * cos60);
  ExpectNear(CalcAnklePose(poses, Side::kLeft).translation(), p_TA, kExact);
  // the foot is pitched with the tibia: the sole is foot_height along the tilted foot z
  const Eigen::Vector3d p_TL = p_TA + Eigen::Vector3d(-kFoot * sin60, 0.0, -kFoot * cos60);
  const Eigen::Isometry3d X_TL = CalcSolePose(Model(), poses, Side::kLeft);
  ExpectNear(X_TL.translation(), p_TL, kExact);
  // = (-128.250, 50, -259.045) mm
  ExpectNear(X_TL.translation(), Eigen::Vector3d(-0.1282497, 0.05, -0.259045), 1e-7);
  // the foot z axis is Ry(60 deg) e_z = (sin 60, 0, cos 60)
  ExpectNear(X_TL.linear().col(2), Eigen::Vector3d(sin60, 0.0, cos60), kExact);
  // the right leg is the mirror image
  const Eigen::Vector3d p_TR = CalcSolePose(Model(), poses, Side::kRight).translation();
  ExpectNear(p_TR, Eigen::Vector3d(p_TL.x(), -p_TL.y(), p_TL.z()), kExact);
}

GTEST_TEST(KinematicsTest, HipRollSwingsTheStraightLegSideways) {
  JointArray q{};
  const double roll = 0.3;
  q[Index(Joint::kLHipRoll)] = roll;
  LinkPoses poses;
  CalcLinkPoses(Model(), q, &poses);
  // Rx(0.3) (0, 0, -L), L = 100 + 102.9 + 45.19 = 248.09 mm: (0, L sin 0.3, -L cos 0.3)
  const double leg = kThigh + kTibia + kFoot;
  ExpectNear(CalcSolePose(Model(), poses, Side::kLeft).translation(),
             Eigen::Vector3d(0.0, kHipY + leg * std::sin(roll), -kHipZ - leg * std::cos(roll)),
             kExact);
  // = (0, 123.316, -322.009) mm
  ExpectNear(CalcSolePose(Model(), poses, Side::kLeft).translation(),
             Eigen::Vector3d(0.0, 0.1233156, -0.3220094), 1e-7);
  // the knee sits on the same line, 100 mm from the hip
  ExpectNear(
      poses.X_TB[Index(Link::kLTibia)].translation(),
      Eigen::Vector3d(0.0, kHipY + kThigh * std::sin(roll), -kHipZ - kThigh * std::cos(roll)),
      kExact);
  // the right leg did not move
  ExpectNear(CalcSolePose(Model(), poses, Side::kRight).translation(),
             Eigen::Vector3d(0.0, -kHipY, -kHipZ - leg), kExact);
}

GTEST_TEST(KinematicsTest, HipYawPitchTurnsAboutTheTiltedAxis) {
  const double a = 0.5;
  const double leg = kThigh + kTibia + kFoot;
  for (Side side : {Side::kLeft, Side::kRight}) {
    const double s = side == Side::kLeft ? 1.0 : -1.0;
    JointArray q{};
    q[Index(side == Side::kLeft ? Joint::kLHipYawPitch : Joint::kRHipYawPitch)] = a;
    LinkPoses poses;
    CalcLinkPoses(Model(), q, &poses);
    // Rodrigues: v = (0, 0, -L) about k = (0, 1, -s)/sqrt2 by a:
    // v cos a + (k x v) sin a + k (k.v)(1 - cos a), k.v = s L/sqrt2, k x v = (-L/sqrt2, 0, 0)
    const double r2 = std::sqrt(2.0);
    const Eigen::Vector3d v_rot(-leg / r2 * std::sin(a), s * leg / 2.0 * (1.0 - std::cos(a)),
                                -leg * std::cos(a) - leg / 2.0 * (1.0 - std::cos(a)));
    ExpectNear(CalcSolePose(Model(), poses, side).translation(),
               Eigen::Vector3d(0.0, s * kHipY, -kHipZ) + v_rot, kExact);
    // the foot yaws towards the other foot by the axis' z part: foot x axis turns by about
    // a/sqrt2 about -s z (exactly: its x axis is Rot(k, a) e_x = (cos a, -s sin a/sqrt2, ...))
    const Eigen::Vector3d ex = CalcSolePose(Model(), poses, side).linear().col(0);
    ExpectNear(ex, Eigen::Vector3d(std::cos(a), -s * std::sin(a) / r2, -std::sin(a) / r2), kExact);
  }
}

GTEST_TEST(KinematicsTest, PosesAreRigidAndLegsAreMirrorImages) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  for (int n = 0; n < 100; ++n) {
    JointArray q{};
    for (double& v : q) v = u(rng);
    // mirror: same pitch and yaw-pitch, negated roll
    JointArray m = q;
    const std::array<double, 6> mirror = {1.0, -1.0, 1.0, 1.0, 1.0, -1.0};
    for (int i = 0; i < 6; ++i) {
      m[Index(kRightLegJoints[i])] = mirror[i] * q[Index(kLeftLegJoints[i])];
    }
    LinkPoses poses;
    CalcLinkPoses(Model(), m, &poses);
    for (int i = 0; i < kNumLinks; ++i) {
      const Eigen::Matrix3d R = poses.X_TB[i].linear();
      // products of a few exact rotations stay orthonormal to rounding
      EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    }
    const Eigen::Isometry3d X_TL = CalcSolePose(Model(), poses, Side::kLeft);
    const Eigen::Isometry3d X_TR = CalcSolePose(Model(), poses, Side::kRight);
    // reflection y -> -y: position (x, -y, z); rotation S R S with S = diag(1, -1, 1)
    const Eigen::Matrix3d S = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
    ExpectNear(X_TR.translation(), S * X_TL.translation(), 1e-15);
    EXPECT_LT((X_TR.linear() - S * X_TL.linear() * S).norm(), 1e-14);
  }
}

GTEST_TEST(KinematicsTest, LegPosesUpdateOnlyTheirLeg) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  JointArray q{};
  for (double& v : q) v = u(rng);
  LinkPoses full, zero, partial;
  CalcLinkPoses(Model(), q, &full);
  CalcLinkPoses(Model(), JointArray{}, &zero);
  partial = zero;
  CalcLegLinkPoses(Model(), q, Side::kLeft, &partial);
  for (int i = 0; i < kNumLinks; ++i) {
    const bool left_leg = i >= Index(Link::kLPelvis) && i <= Index(Link::kLFoot);
    // the same arithmetic gives identical results: the left leg as in the full FK, the rest as
    // it was
    const LinkPoses& expected = left_leg ? full : zero;
    EXPECT_EQ((expected.X_TB[i].matrix() - partial.X_TB[i].matrix()).norm(), 0.0) << i;
  }
}

GTEST_TEST(KinematicsTest, CenterOfMassSplitsIntoLegsAndUpperBody) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  const BodyModel& model = Model();
  for (int n = 0; n < 50; ++n) {
    JointArray q{};
    for (double& v : q) v = u(rng);
    LinkPoses poses;
    CalcLinkPoses(model, q, &poses);
    const Eigen::Vector3d p_TC = CalcCenterOfMass(model, poses);
    ExpectNear(CalcCenterOfMass(model, q), p_TC, 0.0);
    // upper body: all links that are not in a leg
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    double mass = 0.0;
    for (int i = 0; i < kNumLinks; ++i) {
      if (i >= Index(Link::kLPelvis)) continue;  // the legs are the last twelve links
      moment += model.links[i].mass * CalcLinkCenterOfMass(model, poses, static_cast<Link>(i));
      mass += model.links[i].mass;
    }
    const double m_l = LegMass(model, Side::kLeft), m_r = LegMass(model, Side::kRight);
    EXPECT_NEAR(mass + m_l + m_r, model.total_mass, 1e-12);
    const Eigen::Vector3d combined =
        (moment + m_l * CalcLegCenterOfMass(model, poses, Side::kLeft) +
         m_r * CalcLegCenterOfMass(model, poses, Side::kRight)) /
        model.total_mass;
    // sums of 25 terms of 0.1 m: rounding only
    ExpectNear(combined, p_TC, 1e-15);
  }
}

GTEST_TEST(KinematicsTest, TorsoCenterOfMassIsItsDataOffset) {
  LinkPoses poses;
  CalcLinkPoses(Model(), JointArray{}, &poses);
  // nao_model.md §5: torso CoM (-4.13, 0, 43.42) mm in T
  ExpectNear(CalcLinkCenterOfMass(Model(), poses, Link::kTorso),
             Eigen::Vector3d(-0.00413, 0.0, 0.04342), kExact);
}

GTEST_TEST(KinematicsTest, BendingTheKneesLowersAndShiftsTheCom) {
  // with the feet fixed on the ground, lowering the hips by bending the knees lowers the CoM
  // relative to the soles: compare CoM heights above the left sole
  JointArray straight{};
  JointArray bent{};
  for (Side side : {Side::kLeft, Side::kRight}) {
    const std::array<Joint, 6>& leg = LegJoints(side);
    bent[Index(leg[2])] = -0.4;  // hip pitch forward
    bent[Index(leg[3])] = 0.8;   // knee
    bent[Index(leg[4])] = -0.4;  // ankle: keeps the sole parallel to T
  }
  auto height = [](const JointArray& q) {
    LinkPoses poses;
    CalcLinkPoses(Model(), q, &poses);
    return CalcCenterOfMass(Model(), poses).z() -
           CalcSolePose(Model(), poses, Side::kLeft).translation().z();
  };
  EXPECT_LT(height(bent), height(straight) - 0.01);
}

}  // namespace
}  // namespace lipmwalk::body
