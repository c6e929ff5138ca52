#pragma once
// Kernels of the tree dynamics (dynamics.cc) specialised to what every primitive has: a
// constant, sparse motion subspace S (a unit column, the angular block, or the identity)
// and an elementary joint transform. Products with S become column selections, and the
// spatial transform of an inertia X^T I X is done on 3x3 blocks with cross products
// instead of 6x6 products (Featherstone, "Rigid Body Dynamics Algorithms" (2008), ch. 2
// and section 4.2). Private to the solver.

#include <cmath>

#include "manikin/core/spatial.h"
#include "manikin/sim/model.h"

namespace manikin::sim {

// The one spatial axis of a revolute or prismatic primitive, S = e_axis (0..2 angular x, y,
// z; 3..5 linear x, y, z), or -1 for the others.
inline int PrimitiveAxis(Primitive p) {
  switch (p) {
    case Primitive::kRevoluteX:
      return 0;
    case Primitive::kRevoluteY:
      return 1;
    case Primitive::kRevoluteZ:
      return 2;
    case Primitive::kPrismaticX:
      return 3;
    case Primitive::kPrismaticY:
      return 4;
    case Primitive::kPrismaticZ:
      return 5;
    default:
      return -1;
  }
}

// out += S v for a primitive with `nv` active degrees of freedom (its PrimitiveNv, or 0).
inline void AddSubspaceMotion(Primitive p, int nv, const double* v, Vector6d& out) {
  if (nv == 0) return;
  if (nv == 1) {
    out[PrimitiveAxis(p)] += v[0];
  } else {
    for (int k = 0; k < nv; ++k) out[k] += v[k];  // spherical [1; 0], free 1
  }
}

// tau = S^T f (nv entries) for a primitive with `nv` active degrees of freedom.
inline void SubspaceTransposeForce(Primitive p, int nv, const Vector6d& f, double* tau) {
  if (nv == 1) {
    tau[0] = f[PrimitiveAxis(p)];
  } else {
    for (int k = 0; k < nv; ++k) tau[k] = f[k];
  }
}

// r~ M: the cross product of r with every column of M.
inline Eigen::Matrix3d CrossColumns(const Eigen::Vector3d& r, const Eigen::Matrix3d& M) {
  Eigen::Matrix3d out;
  for (int k = 0; k < 3; ++k) out.col(k) = r.cross(M.col(k));
  return out;
}

// E^T S E for a symmetric S: its upper triangle from T = S E, mirrored (exactly symmetric).
inline Eigen::Matrix3d RotateSymmetric(const Eigen::Matrix3d& E, const Eigen::Matrix3d& S) {
  Eigen::Matrix3d T;
  T.noalias() = S * E;
  Eigen::Matrix3d out;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r <= c; ++r) out(r, c) = out(c, r) = E.col(r).dot(T.col(c));
  }
  return out;
}

// I_A += X^T I_B X for X = X_BA = [E 0; -E r~ E] and a symmetric (articulated) inertia
// I_B = [A B; B^T C]. With the rotated blocks A' = E^T A E, B' = E^T B E, C' = E^T C E and
// K = B' + r~ C':  X^T I_B X = [A' + r~ B'^T - K r~,  K;  K^T,  C']  (K r~ = -(r~ K^T)^T).
inline void AddInertiaToParent(const SpatialTransform& X, const Matrix6d& I_B, Matrix6d& I_A) {
  const Eigen::Matrix3d& E = X.E;
  const Eigen::Matrix3d A = RotateSymmetric(E, I_B.topLeftCorner<3, 3>());
  const Eigen::Matrix3d C = RotateSymmetric(E, I_B.bottomRightCorner<3, 3>());
  Eigen::Matrix3d T;
  T.noalias() = I_B.topRightCorner<3, 3>() * E;
  Eigen::Matrix3d B;
  B.noalias() = E.transpose() * T;
  I_A.bottomRightCorner<3, 3>() += C;
  if (X.r.isZero(0.0)) {
    // Frames with one origin (the primitives of one joint): a rotation only.
    I_A.topLeftCorner<3, 3>() += A;
    I_A.topRightCorner<3, 3>() += B;
    I_A.bottomLeftCorner<3, 3>() += B.transpose();
    return;
  }
  const Eigen::Matrix3d K = B + CrossColumns(X.r, C);
  I_A.topLeftCorner<3, 3>() +=
      A + CrossColumns(X.r, B.transpose()) + CrossColumns(X.r, K.transpose()).transpose();
  I_A.topRightCorner<3, 3>() += K;
  I_A.bottomLeftCorner<3, 3>() += K.transpose();
}

// The same for an inertia with only a linear block, I_B = [0 0; 0 M] (what a spherical
// primitive passes to its parent): with N = E^T M E, X^T I_B X = [-r~ N r~, r~ N; -N r~, N].
inline void AddLinearInertiaToParent(const SpatialTransform& X, const Eigen::Matrix3d& M,
                                     Matrix6d& I_A) {
  const Eigen::Matrix3d N = RotateSymmetric(X.E, M);
  const Eigen::Matrix3d rN = CrossColumns(X.r, N);                             // r~ N
  I_A.topLeftCorner<3, 3>() += CrossColumns(X.r, rN.transpose()).transpose();  // -r~ N r~
  I_A.topRightCorner<3, 3>() += rN;
  I_A.bottomLeftCorner<3, 3>() += rN.transpose();
  I_A.bottomRightCorner<3, 3>() += N;
}

// x = A^-1 b for a symmetric positive definite 6x6 A (its lower triangle is read), by a
// Cholesky factorisation A = L L^T unrolled for the size (Eigen's LLT of a fixed 6x6 runs
// its general loop, about three times as long). A matrix that is not positive definite
// gives non-finite entries (the square root of a negative number), which the step reports.
inline Vector6d SolveSpd6(const Matrix6d& A, const Vector6d& b) {
  double L[6][6];
  double inv_diag[6];
  for (int j = 0; j < 6; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    const double ljj = std::sqrt(d);
    inv_diag[j] = 1.0 / ljj;
    for (int i = j + 1; i < 6; ++i) {
      double s = A(i, j);
      for (int k = 0; k < j; ++k) s -= L[i][k] * L[j][k];
      L[i][j] = s * inv_diag[j];
    }
  }
  // L z = b, then L^T x = z.
  double z[6];
  for (int i = 0; i < 6; ++i) {
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= L[i][k] * z[k];
    z[i] = s * inv_diag[i];
  }
  Vector6d x;
  for (int i = 5; i >= 0; --i) {
    double s = z[i];
    for (int k = i + 1; k < 6; ++k) s -= L[k][i] * x[k];
    x[i] = s * inv_diag[i];
  }
  return x;
}

// X_link_parent = X_J(q) X_tree built directly for the primitive: a revolute joint turns
// two rows of E_tree (one sine and cosine), a prismatic one shifts r along a row of E_tree,
// a quaternion rotates E_tree. Equal to PrimitiveTransform(p, q) * X_tree.
inline void ComposeJointTransform(Primitive p, const double* q, const SpatialTransform& X_tree,
                                  SpatialTransform& X) {
  switch (p) {
    case Primitive::kFixed:
      X = X_tree;
      return;
    case Primitive::kRevoluteX:
    case Primitive::kRevoluteY:
    case Primitive::kRevoluteZ: {
      // E_J = R_axis(q)^T: rows b and c of E_tree turn by q about the axis a.
      const int a = PrimitiveAxis(p), b = (a + 1) % 3, c = (a + 2) % 3;
      const double cs = std::cos(q[0]), sn = std::sin(q[0]);
      X.E.row(a) = X_tree.E.row(a);
      X.E.row(b) = cs * X_tree.E.row(b) + sn * X_tree.E.row(c);
      X.E.row(c) = cs * X_tree.E.row(c) - sn * X_tree.E.row(b);
      X.r = X_tree.r;
      return;
    }
    case Primitive::kPrismaticX:
    case Primitive::kPrismaticY:
    case Primitive::kPrismaticZ: {
      const int a = PrimitiveAxis(p) - 3;
      X.E = X_tree.E;
      X.r = X_tree.r + q[0] * X_tree.E.row(a).transpose();
      return;
    }
    case Primitive::kSpherical: {
      const Eigen::Quaterniond Q = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
      X.E.noalias() = Q.toRotationMatrix().transpose() * X_tree.E;
      X.r = X_tree.r;
      return;
    }
    case Primitive::kFree: {
      const Eigen::Quaterniond Q = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized();
      X.E.noalias() = Q.toRotationMatrix().transpose() * X_tree.E;
      X.r = X_tree.r + X_tree.E.transpose() * Eigen::Vector3d(q[0], q[1], q[2]);
      return;
    }
  }
}

}  // namespace manikin::sim
