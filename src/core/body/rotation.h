#pragma once
// Rotations about one coordinate axis, built from one sine and one cosine.
//
// The forward kinematics and the leg IK run about 50 times per engine cycle (the CoM placement
// iterates IK and kinematics); Eigen's AngleAxis builds the general Rodrigues matrix, whose
// products cost more than the trigonometry. Every Nao joint but HipYawPitch turns about a
// coordinate axis of its parent, so the kinematics rotates only the two columns that change
// (RotateColumnsAbout). Values agree with AngleAxis to rounding (tests/core/body/rotation_test.cc).

#include <Eigen/Core>
#include <cmath>

namespace lipmwalk::body {

/// Rotation about x by a [rad].
inline Eigen::Matrix3d RotX(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
  return R;
}

/// Rotation about y by a [rad].
inline Eigen::Matrix3d RotY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return R;
}

/// Rotation about z by a [rad].
inline Eigen::Matrix3d RotZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}

/// The coordinate axis (0 x, 1 y, 2 z) that the unit vector `axis` lies on exactly, with its
/// sign in *sign; -1 where it is no coordinate axis.
inline int CoordinateAxis(const Eigen::Vector3d& axis, double* sign) {
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    if (axis[j] == 0.0 && axis[k] == 0.0 && std::abs(axis[i]) == 1.0) {
      *sign = axis[i];
      return i;
    }
  }
  *sign = 1.0;
  return -1;
}

/// R <- R * Rot(axis i, a) for coordinate axis i (0, 1, 2): only the other two columns change.
inline void RotateColumnsAbout(int i, double a, Eigen::Matrix3d* R) {
  const int j = (i + 1) % 3, k = (i + 2) % 3;
  const double c = std::cos(a), s = std::sin(a);
  const Eigen::Vector3d rj = R->col(j), rk = R->col(k);
  // Rot(i, a) maps e_j to c e_j + s e_k and e_k to -s e_j + c e_k (right-handed i, j, k)
  R->col(j) = c * rj + s * rk;
  R->col(k) = c * rk - s * rj;
}

}  // namespace lipmwalk::body
