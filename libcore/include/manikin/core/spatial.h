#pragma once
// Spatial (6D) vector algebra after Featherstone, "Rigid Body Dynamics Algorithms" (2008),
// ch. 2 (docs/theory/dynamics.md). Motion vectors are [angular; linear] = [w; v], force
// vectors [moment; force] = [n; f], both about the origin of the frame they are expressed in.

#include <Eigen/Dense>

#include "manikin/core/rotation.h"

// The libraries and their clients must agree on Eigen's alignment and allocator, or the
// types below and every struct holding them differ in layout and in who may free their
// memory (docs/architecture.md, "Building and compile flags"). The CMake targets define
// these; a build by hand must too.
#if EIGEN_MAX_ALIGN_BYTES != 16 || EIGEN_MAX_STATIC_ALIGN_BYTES != 16 || \
    !EIGEN_MALLOC_ALREADY_ALIGNED
#error "manikin: define EIGEN_MAX_ALIGN_BYTES=16, EIGEN_MAX_STATIC_ALIGN_BYTES=16 and"
#error "EIGEN_MALLOC_ALREADY_ALIGNED=1 (set by the manikin CMake targets)"
#endif

namespace manikin {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// The Plücker transform X_BA from frame A to frame B, stored as B's orientation and
// position relative to A: E = R_AB^T (B coordinates from A coordinates) and r = p_AoBo_A.
// A point fixed in space has p_B = E * (p_A - r).
struct SpatialTransform {
  Eigen::Matrix3d E = Eigen::Matrix3d::Identity();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();

  // Frame B given by its pose in A: rotation R_AB and origin p_AoBo_A.
  static SpatialTransform FromPose(const Eigen::Matrix3d& R_AB, const Eigen::Vector3d& p_AoBo_A) {
    return {R_AB.transpose(), p_AoBo_A};
  }
  Eigen::Matrix3d R() const { return E.transpose(); }  // R_AB

  // Motion vector from A to B coordinates: w_B = E w_A, v_B = E (v_A - r x w_A).
  Vector6d Motion(const Vector6d& m) const {
    Vector6d out;
    out.head<3>() = E * m.head<3>();
    out.tail<3>() = E * (m.tail<3>() - r.cross(m.head<3>()));
    return out;
  }
  // Motion vector from B back to A coordinates.
  Vector6d InverseMotion(const Vector6d& m) const {
    Vector6d out;
    out.head<3>() = E.transpose() * m.head<3>();
    out.tail<3>() = E.transpose() * m.tail<3>() + r.cross(out.head<3>());
    return out;
  }
  // Force vector from A to B coordinates: n_B = E (n_A - r x f_A), f_B = E f_A.
  Vector6d Force(const Vector6d& f) const {
    Vector6d out;
    out.head<3>() = E * (f.head<3>() - r.cross(f.tail<3>()));
    out.tail<3>() = E * f.tail<3>();
    return out;
  }
  // Force vector from B back to A coordinates (X_BA^T applied to f_B).
  Vector6d InverseForce(const Vector6d& f) const {
    Vector6d out;
    out.tail<3>() = E.transpose() * f.tail<3>();
    out.head<3>() = E.transpose() * f.head<3>() + r.cross(out.tail<3>());
    return out;
  }
  // X_CA = X_CB * X_BA, where *this is X_CB and `a` is X_BA.
  SpatialTransform operator*(const SpatialTransform& a) const {
    return {E * a.E, a.r + a.E.transpose() * r};
  }
  SpatialTransform Inverse() const { return {E.transpose(), -E * r}; }
  // The 6x6 motion transform matrix.
  Matrix6d MotionMatrix() const {
    Matrix6d X = Matrix6d::Zero();
    X.topLeftCorner<3, 3>() = E;
    X.bottomRightCorner<3, 3>() = E;
    X.bottomLeftCorner<3, 3>() = -E * Skew(r);
    return X;
  }
  // Transforms a spatial inertia (or articulated inertia) from B to A coordinates:
  // I_A = X_BA^T I_B X_BA.
  Matrix6d InertiaToParent(const Matrix6d& I_B) const {
    const Matrix6d X = MotionMatrix();
    return X.transpose() * I_B * X;
  }
  // InertiaToParent of an articulated inertia that has only a linear block,
  // I_B = [0 0; 0 M] (what a spherical joint passes to its parent): with N = E^T M E,
  // I_A = [-r~ N r~, r~ N; -N r~, N] (r~ the cross-product matrix of r), about a fifth of
  // the dense product's work.
  Matrix6d LinearInertiaToParent(const Eigen::Matrix3d& M) const {
    const Eigen::Matrix3d N = E.transpose() * M * E;
    const Eigen::Matrix3d rN = Skew(r) * N;  // r~ N
    Matrix6d I;
    I.bottomRightCorner<3, 3>() = N;
    I.topRightCorner<3, 3>() = rN;
    I.bottomLeftCorner<3, 3>() = rN.transpose();  // (r~ N)^T = -N r~
    I.topLeftCorner<3, 3>() = -rN * Skew(r);
    return I;
  }
};

// Spatial inertia about a frame's origin of a body of mass m [kg], mass centre c [m] and
// rotational inertia I_c about the mass centre [kg*m^2], all expressed in that frame.
inline Matrix6d SpatialInertia(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& I_c) {
  const Eigen::Matrix3d C = Skew(c);
  Matrix6d I;
  I.topLeftCorner<3, 3>() = I_c + m * C * C.transpose();
  I.topRightCorner<3, 3>() = m * C;
  I.bottomLeftCorner<3, 3>() = m * C.transpose();
  I.bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  return I;
}

// Motion cross product v x m.
inline Vector6d CrossMotion(const Vector6d& v, const Vector6d& m) {
  Vector6d out;
  out.head<3>() = v.head<3>().cross(m.head<3>());
  out.tail<3>() = v.head<3>().cross(m.tail<3>()) + v.tail<3>().cross(m.head<3>());
  return out;
}

// Force cross product v x* f.
inline Vector6d CrossForce(const Vector6d& v, const Vector6d& f) {
  Vector6d out;
  out.head<3>() = v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  out.tail<3>() = v.head<3>().cross(f.tail<3>());
  return out;
}

}  // namespace manikin
