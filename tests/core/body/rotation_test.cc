#include "core/body/rotation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace lipmwalk::body {
namespace {

Eigen::Matrix3d Reference(const Eigen::Vector3d& axis, double a) {
  return Eigen::AngleAxisd(a, axis).toRotationMatrix();
}

TEST(RotationTest, ElementaryRotationsEqualAngleAxis) {
  for (double a : {-3.0, -1.2, -1e-9, 0.0, 0.4, 1.5707963267948966, 2.9}) {
    EXPECT_LT((RotX(a) - Reference(Eigen::Vector3d::UnitX(), a)).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((RotY(a) - Reference(Eigen::Vector3d::UnitY(), a)).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((RotZ(a) - Reference(Eigen::Vector3d::UnitZ(), a)).cwiseAbs().maxCoeff(), 1e-15);
  }
  // the right-hand rule: a quarter turn about z takes x to y
  EXPECT_NEAR(
      (RotZ(1.5707963267948966) * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0,
      1e-15);
}

TEST(RotationTest, CoordinateAxisFindsExactAxesOnly) {
  double sign = 0.0;
  EXPECT_EQ(CoordinateAxis(Eigen::Vector3d::UnitX(), &sign), 0);
  EXPECT_EQ(sign, 1.0);
  EXPECT_EQ(CoordinateAxis(-Eigen::Vector3d::UnitY(), &sign), 1);
  EXPECT_EQ(sign, -1.0);
  EXPECT_EQ(CoordinateAxis(Eigen::Vector3d::UnitZ(), &sign), 2);
  // the HipYawPitch axis, 45 degrees in the y-z plane, and a nearly-x axis are no coordinate axes
  EXPECT_EQ(CoordinateAxis(Eigen::Vector3d(0.0, 0.7071067811865476, -0.7071067811865476), &sign),
            -1);
  EXPECT_EQ(CoordinateAxis(Eigen::Vector3d(1.0, 1e-12, 0.0).normalized(), &sign), -1);
}

TEST(RotationTest, RotateColumnsAboutEqualsTheProduct) {
  const Eigen::Matrix3d R0 =
      (Eigen::AngleAxisd(0.3, Eigen::Vector3d(1.0, 2.0, -0.5).normalized())).toRotationMatrix();
  for (int i = 0; i < 3; ++i) {
    for (double a : {-2.1, 0.0, 0.77}) {
      Eigen::Matrix3d R = R0;
      RotateColumnsAbout(i, a, &R);
      const Eigen::Matrix3d expected = R0 * Reference(Eigen::Vector3d::Unit(i), a);
      EXPECT_LT((R - expected).cwiseAbs().maxCoeff(), 1e-15) << "axis " << i << " angle " << a;
    }
  }
}

}  // namespace
}  // namespace lipmwalk::body
