#pragma once
// Rotations as the decks write them (docs/notation.md, docs/theory/dynamics.md).
//
// Convention: R_AB is the rotation matrix of frame B relative to frame A; its columns are
// B's axes expressed in A, so p_A = R_AB * p_B. Successive rotations turn frame A about one
// of its own axes by r1, then about an axis of the frame so obtained by r2, then about an
// axis of the newest frame by r3 (body-fixed, "intrinsic" rotations):
//   R_AB = R_axis1(r1) * R_axis2(r2) * R_axis3(r3).
// ORIENTATION.SUCCESSIVE_ROT, INITIAL.JOINT_POS R1..R3 and the cardan angles all use it.

#include <Eigen/Dense>
#include <array>
#include <cmath>

namespace manikin {

// 0 = x, 1 = y, 2 = z.
using Axis = int;

// The elementary rotation by `angle` [rad] about local axis `axis`.
inline Eigen::Matrix3d ElementaryRotation(Axis axis, double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

// R_axis1(r1) * R_axis2(r2) * R_axis3(r3).
inline Eigen::Matrix3d SuccessiveRotation(const std::array<Axis, 3>& axes,
                                          const std::array<double, 3>& angles) {
  return ElementaryRotation(axes[0], angles[0]) * ElementaryRotation(axes[1], angles[1]) *
         ElementaryRotation(axes[2], angles[2]);
}

// The successive angles (r1, r2, r3) of R for a sequence of three different axes
// (Tait-Bryan: xyz, xzy, yxz, yzx, zxy, zyx), with r2 in [-pi/2, pi/2]. At the
// singularity |r2| = pi/2 the split between r1 and r3 is arbitrary; r3 is set to 0.
inline std::array<double, 3> SuccessiveAngles(const Eigen::Matrix3d& R,
                                              const std::array<Axis, 3>& axes) {
  const int i = axes[0], j = axes[1], k = axes[2];
  // Sign of the permutation (i, j, k): +1 for cyclic (xyz, yzx, zxy).
  const double e = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double s2 = std::clamp(e * R(i, k), -1.0, 1.0);
  const double r2 = std::asin(s2);
  double r1, r3;
  if (std::abs(s2) < 1.0 - 1e-12) {
    r1 = std::atan2(-e * R(j, k), R(k, k));
    r3 = std::atan2(-e * R(i, j), R(i, i));
  } else {
    r3 = 0.0;
    r1 = std::atan2(e * R(k, j), R(j, j));
  }
  return {r1, r2, r3};
}

// The cross-product matrix [v]x with [v]x * w = v x w.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Unit quaternion of a rotation vector (axis * angle) [rad], exact for any angle.
inline Eigen::Quaterniond QuaternionFromRotationVector(const Eigen::Vector3d& phi) {
  const double angle2 = phi.squaredNorm();
  // Below 0.05 rad (every step of a run turns a body by far less) cos(x) and sin(x) / x at
  // x = angle / 2 from their Taylor series through x^8: the first term left out, x^10 / 10!,
  // is below 3e-23 there, so the quaternion is the same to round-off, without sin and cos.
  if (angle2 < 0.05 * 0.05) {
    const double x2 = 0.25 * angle2;
    const double c = 1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0)));
    const double s_x = 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0)));
    const double k = 0.5 * s_x;  // sin(x) / angle = (sin(x) / x) / 2
    return Eigen::Quaterniond(c, k * phi.x(), k * phi.y(), k * phi.z());
  }
  const double angle = std::sqrt(angle2);
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, phi / angle));
}

}  // namespace manikin
