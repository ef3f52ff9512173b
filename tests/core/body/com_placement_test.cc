#include "core/body/com_placement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "common/alloc_counter.h"  // counts this program's heap allocations
#include "core/body/kinematics.h"

namespace lipmwalk::body {
namespace {

int* volatile g_probe = nullptr;  // escapes, so the probe allocation cannot be elided

const BodyModel& Model() {
  static const BodyModel model = MakeBodyModel();
  return model;
}

Eigen::Isometry3d Pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

Eigen::Matrix3d RollPitch(double roll, double pitch) {
  return (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .matrix();
}

// Arms hanging down beside the body (elbow rolls inside their limits), head straight.
JointArray ArmsDown() {
  JointArray q{};
  q[Index(Joint::kLShoulderPitch)] = 1.5;
  q[Index(Joint::kRShoulderPitch)] = 1.5;
  q[Index(Joint::kLShoulderRoll)] = 0.15;
  q[Index(Joint::kRShoulderRoll)] = -0.15;
  q[Index(Joint::kLElbowRoll)] = -0.1;
  q[Index(Joint::kRElbowRoll)] = 0.1;
  return q;
}

// Checks that (p_FT, q) is a consistent solution: the soles by FK are the targets, and the CoM by
// FK lies within the placement tolerance of the target.
void ExpectConsistent(const Eigen::Isometry3d& X_FL, const Eigen::Isometry3d& X_FR,
                      const Eigen::Vector3d& p_FC_target, const Eigen::Matrix3d& R_FT,
                      const Eigen::Vector3d& p_FT, const JointArray& q, double com_tolerance) {
  Eigen::Isometry3d X_FT = Eigen::Isometry3d::Identity();
  X_FT.linear() = R_FT;
  X_FT.translation() = p_FT;
  LinkPoses poses;
  CalcLinkPoses(Model(), q, &poses);
  // the IK is exact for reachable targets (rounding only)
  EXPECT_LT(((X_FT * CalcSolePose(Model(), poses, Side::kLeft)).translation() - X_FL.translation())
                .norm(),
            1e-9);
  EXPECT_LT(((X_FT * CalcSolePose(Model(), poses, Side::kRight)).translation() - X_FR.translation())
                .norm(),
            1e-9);
  EXPECT_LT((X_FT * CalcCenterOfMass(Model(), poses) - p_FC_target).norm(), com_tolerance);
}

GTEST_TEST(ComPlacementTest, StandingConvergesFromAColdStart) {
  const Eigen::Isometry3d X_FL = Pose(0.0, 0.05, 0.0, 0.0);
  const Eigen::Isometry3d X_FR = Pose(0.0, -0.05, 0.0, 0.0);
  const Eigen::Vector3d target(0.01, 0.0, 0.262);  // the paper's CoM height
  const Eigen::Matrix3d R_FT = Eigen::Matrix3d::Identity();
  JointArray q = ArmsDown();
  Eigen::Vector3d p_FT = ColdStartTorsoPosition(Model(), target, R_FT);
  const ComPlacementResult r = PlaceCom(Model(), X_FL, X_FR, target, R_FT, 0.5, &p_FT, &q);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.ik_status, IkStatus::kOk);
  EXPECT_LE(r.iterations, kComPlacementMaxIterations);
  EXPECT_LT(r.residual, kComPlacementTolerance);
  ExpectConsistent(X_FL, X_FR, target, R_FT, p_FT, q, kComPlacementTolerance);
  // the arms were not touched
  EXPECT_EQ(q[Index(Joint::kLShoulderPitch)], 1.5);
}

GTEST_TEST(ComPlacementTest, SwingFootLifted3cmConverges) {
  // left support foot, the right foot 3 cm up, 4 cm ahead and turned; CoM over the support foot;
  // torso pitched forward and rolled a little
  const Eigen::Isometry3d X_FL = Pose(0.0, 0.05, 0.0, 0.0);
  const Eigen::Isometry3d X_FR = Pose(0.04, -0.05, 0.03, -0.2);
  const Eigen::Vector3d target(0.015, 0.035, 0.26);
  const Eigen::Matrix3d R_FT = RollPitch(0.03, 0.15);
  JointArray q = ArmsDown();
  Eigen::Vector3d p_FT = ColdStartTorsoPosition(Model(), target, R_FT);
  // the support leg's HipYawPitch is kept exact
  const ComPlacementResult r = PlaceCom(Model(), X_FL, X_FR, target, R_FT, 1.0, &p_FT, &q);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.ik_status, IkStatus::kOk);
  EXPECT_LE(r.iterations, kComPlacementMaxIterations);
  ExpectConsistent(X_FL, X_FR, target, R_FT, p_FT, q, kComPlacementTolerance);
}

GTEST_TEST(ComPlacementTest, WarmStartConvergesInFewerIterations) {
  const Eigen::Isometry3d X_FL = Pose(0.0, 0.05, 0.0, 0.0);
  const Eigen::Isometry3d X_FR = Pose(0.02, -0.05, 0.01, 0.0);
  Eigen::Vector3d target(0.0, 0.02, 0.26);
  const Eigen::Matrix3d R_FT = RollPitch(0.0, 0.1);
  JointArray q = ArmsDown();
  Eigen::Vector3d p_FT = ColdStartTorsoPosition(Model(), target, R_FT);
  const ComPlacementResult cold = PlaceCom(Model(), X_FL, X_FR, target, R_FT, 0.5, &p_FT, &q);
  ASSERT_TRUE(cold.converged);
  // next cycle: the pendulum moved the CoM by 2 mm (170 mm/s over 12 ms)
  target += Eigen::Vector3d(0.0, -0.002, 0.0);
  const ComPlacementResult warm = PlaceCom(Model(), X_FL, X_FR, target, R_FT, 0.5, &p_FT, &q);
  EXPECT_TRUE(warm.converged);
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_LE(warm.iterations, 3);
  ExpectConsistent(X_FL, X_FR, target, R_FT, p_FT, q, kComPlacementTolerance);
  // an unchanged target converges at the first evaluation
  const ComPlacementResult again = PlaceCom(Model(), X_FL, X_FR, target, R_FT, 0.5, &p_FT, &q);
  EXPECT_TRUE(again.converged);
  EXPECT_EQ(again.iterations, 1);
}

GTEST_TEST(ComPlacementTest, ConvergesOverTheWalkRangeFromColdStarts) {
  std::mt19937 rng(2011);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int max_iterations = 0;
  for (int n = 0; n < 2000; ++n) {
    // support foot at the origin; swing foot 9.2-10.8 cm to the side, up to 5 cm ahead or
    // behind, up to 3 cm up, turned up to 0.25 rad; the CoM 2-3.5 cm from the support foot
    // towards the swing foot, 30-50 % of the way forward, 25-26.5 cm high (the paper: 26.2 cm);
    // torso pitched 0-0.2 rad and rolled up to 0.05 rad. Wider or lower stances reach the ankle
    // roll limits (kJointLimit), higher CoM targets with a long step the straight swing leg.
    const double sy = u(rng) > 0.0 ? 1.0 : -1.0;  // +1: left foot supports
    const Eigen::Isometry3d X_FS = Pose(0.0, 0.0, 0.0, 0.0);
    const Eigen::Isometry3d X_FN =
        Pose(0.05 * u(rng), -sy * (0.10 + 0.008 * u(rng)), 0.015 + 0.015 * u(rng), 0.25 * u(rng));
    const Eigen::Vector3d target(X_FN.translation().x() * (0.4 + 0.1 * u(rng)),
                                 -sy * (0.0275 + 0.0075 * u(rng)), 0.2575 + 0.0075 * u(rng));
    const Eigen::Matrix3d R_FT = RollPitch(0.05 * u(rng), 0.1 + 0.1 * u(rng));
    const Eigen::Isometry3d& X_FL = sy > 0.0 ? X_FS : X_FN;
    const Eigen::Isometry3d& X_FR = sy > 0.0 ? X_FN : X_FS;
    JointArray q = ArmsDown();
    Eigen::Vector3d p_FT = ColdStartTorsoPosition(Model(), target, R_FT);
    const ComPlacementResult r =
        PlaceCom(Model(), X_FL, X_FR, target, R_FT, sy > 0.0 ? 1.0 : 0.0, &p_FT, &q);
    ASSERT_TRUE(r.converged) << n << " residual " << r.residual << " it " << r.iterations << " ik "
                             << static_cast<int>(r.ik_status) << " N "
                             << X_FN.translation().transpose() << " C " << target.transpose();
    ASSERT_EQ(r.ik_status, IkStatus::kOk);
    max_iterations = std::max(max_iterations, r.iterations);
    ExpectConsistent(X_FL, X_FR, target, R_FT, p_FT, q, kComPlacementTolerance);
  }
  EXPECT_LE(max_iterations, kComPlacementMaxIterations);
  RecordProperty("max_iterations", max_iterations);
}

GTEST_TEST(ComPlacementTest, TooHighTargetReturnsTheLastReachablePlacement) {
  const Eigen::Isometry3d X_FL = Pose(0.0, 0.05, 0.0, 0.0);
  const Eigen::Isometry3d X_FR = Pose(0.0, -0.05, 0.0, 0.0);
  const Eigen::Vector3d target(0.0, 0.0, 0.40);  // the straight legs hold the CoM at 0.30 m
  const Eigen::Matrix3d R_FT = Eigen::Matrix3d::Identity();
  JointArray q = ArmsDown();
  Eigen::Vector3d p_FT = ColdStartTorsoPosition(Model(), Eigen::Vector3d(0.0, 0.0, 0.26), R_FT);
  const ComPlacementResult r = PlaceCom(Model(), X_FL, X_FR, target, R_FT, 0.5, &p_FT, &q);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.ik_status, IkStatus::kUnreachable);
  EXPECT_GT(r.residual, 0.05);
  EXPECT_TRUE(p_FT.allFinite());
  for (double v : q) EXPECT_TRUE(std::isfinite(v));
  // the pair is consistent (the soles are where they were asked), with the CoM as high as the
  // iteration got: the residual is the distance to the target
  ExpectConsistent(X_FL, X_FR, target, R_FT, p_FT, q, r.residual + 1e-9);
}

GTEST_TEST(ComPlacementTest, InvalidInputWritesNothing) {
  const Eigen::Isometry3d X_FL = Pose(0.0, 0.05, 0.0, 0.0);
  const Eigen::Isometry3d X_FR = Pose(0.0, -0.05, 0.0, 0.0);
  JointArray q = ArmsDown();
  const JointArray before = q;
  Eigen::Vector3d p_FT(std::nan(""), 0.0, 0.3);
  const ComPlacementResult r = PlaceCom(Model(), X_FL, X_FR, Eigen::Vector3d(0.0, 0.0, 0.26),
                                        Eigen::Matrix3d::Identity(), 0.5, &p_FT, &q);
  EXPECT_EQ(r.ik_status, IkStatus::kInvalidInput);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(q, before);
}

GTEST_TEST(ComPlacementTest, PlacementDoesNotAllocate) {
  const Eigen::Isometry3d X_FL = Pose(0.0, 0.05, 0.0, 0.0);
  const Eigen::Isometry3d X_FR = Pose(0.03, -0.05, 0.02, 0.1);
  const Eigen::Matrix3d R_FT = RollPitch(0.0, 0.1);
  JointArray q = ArmsDown();
  Eigen::Vector3d target(0.0, 0.02, 0.26);
  Eigen::Vector3d p_FT = ColdStartTorsoPosition(Model(), target, R_FT);
  int converged = 0;
  const long before = lipmwalk::testing::AllocationCount();
  for (int i = 0; i < 1000; ++i) {
    target.y() = 0.02 * std::sin(0.01 * i);
    converged += PlaceCom(Model(), X_FL, X_FR, target, R_FT, 0.5, &p_FT, &q).converged;
    LinkPoses poses;
    CalcLinkPoses(Model(), q, &poses);
    target.z() += 1e-12 * CalcCenterOfMass(Model(), poses).z();
  }
  EXPECT_EQ(lipmwalk::testing::AllocationCount() - before, 0);
  EXPECT_EQ(converged, 1000);
  // the counter does see a heap allocation
  const long before_probe = lipmwalk::testing::AllocationCount();
  g_probe = new int(3);
  EXPECT_EQ(lipmwalk::testing::AllocationCount() - before_probe, 1);
  delete g_probe;
}

}  // namespace
}  // namespace lipmwalk::body
