// Rotations and spatial algebra: closed forms and round trips.

#include "manikin/core/rotation.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "manikin/core/spatial.h"

namespace manikin {
namespace {

TEST(RotationTest, ElementaryRotationsTurnAxes) {
  // Rz(90deg): the new x axis is the old y axis.
  const Eigen::Matrix3d R = ElementaryRotation(2, std::numbers::pi / 2);
  EXPECT_LT((R.col(0) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  // Successive rotations are intrinsic: Rx(90deg) takes y to z; turning 90deg about that
  // new y axis (the old z) takes the x axis to the old -y... i.e. x_new = R_x R_y e_x.
  const Eigen::Matrix3d S =
      SuccessiveRotation({0, 1, 2}, {std::numbers::pi / 2, std::numbers::pi / 2, 0});
  // Ry(90) e_x = -e_z; Rx(90) (-e_z) = +e_y.
  EXPECT_LT((S.col(0) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
}

TEST(RotationTest, SuccessiveAnglesRoundTripForEveryTaitBryanSequence) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-3.0, 3.0), mid(-1.5, 1.5);
  const std::array<std::array<Axis, 3>, 6> sequences = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (const auto& axes : sequences) {
    for (int k = 0; k < 200; ++k) {
      const std::array<double, 3> a = {u(rng), mid(rng), u(rng)};
      const Eigen::Matrix3d R = SuccessiveRotation(axes, a);
      const std::array<double, 3> b = SuccessiveAngles(R, axes);
      EXPECT_LT((SuccessiveRotation(axes, b) - R).norm(), 1e-12);
      EXPECT_NEAR(b[1], a[1], 1e-9);
    }
    // At the singularity the rotation is still reproduced.
    const Eigen::Matrix3d G = SuccessiveRotation(axes, {0.4, std::numbers::pi / 2, 0.0});
    EXPECT_LT((SuccessiveRotation(axes, SuccessiveAngles(G, axes)) - G).norm(), 1e-9);
  }
}

TEST(RotationTest, QuaternionFromRotationVector) {
  const Eigen::Vector3d phi(0.3, -0.2, 0.9);
  const Eigen::Matrix3d R = QuaternionFromRotationVector(phi).toRotationMatrix();
  EXPECT_LT((R - Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix()).norm(), 1e-15);
  EXPECT_LT((QuaternionFromRotationVector(Eigen::Vector3d::Zero()).toRotationMatrix() -
             Eigen::Matrix3d::Identity())
                .norm(),
            1e-15);
}

// The small-angle series (below 0.05 rad) against the closed form in long double, from
// 1e-14 rad to past the switch, in random directions: equal to round-off and of unit norm.
TEST(RotationTest, QuaternionFromSmallRotationVectorMatchesClosedForm) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n;
  double worst = 0.0;
  for (double angle = 1e-14; angle < 0.2; angle *= 1.07) {
    const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3d phi = angle * axis;
    const Eigen::Quaterniond q = QuaternionFromRotationVector(phi);
    const long double a = static_cast<long double>(phi.norm()), h = a / 2;
    const long double k = std::sin(h) / a;
    const long double want[4] = {std::cos(h), k * phi.x(), k * phi.y(), k * phi.z()};
    const double got[4] = {q.w(), q.x(), q.y(), q.z()};
    for (int i = 0; i < 4; ++i)
      worst = std::max(worst, static_cast<double>(std::abs(got[i] - want[i])));
    EXPECT_NEAR(q.norm(), 1.0, 4e-16) << angle;
  }
  EXPECT_LT(worst, 4e-16);
}

TEST(SpatialTest, TransformsAgreeWithTheirMatricesAndInverses) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n;
  for (int k = 0; k < 50; ++k) {
    const SpatialTransform X = SpatialTransform::FromPose(
        Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix(),
        Eigen::Vector3d(n(rng), n(rng), n(rng)));
    const SpatialTransform Y = SpatialTransform::FromPose(
        Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix(),
        Eigen::Vector3d(n(rng), n(rng), n(rng)));
    const Vector6d m = Vector6d::Random(), f = Vector6d::Random();
    EXPECT_LT((X.Motion(m) - X.MotionMatrix() * m).norm(), 1e-12);
    EXPECT_LT((X.InverseMotion(X.Motion(m)) - m).norm(), 1e-12);
    EXPECT_LT((X.InverseForce(f) - X.MotionMatrix().transpose() * f).norm(), 1e-12);
    EXPECT_LT(((Y * X).MotionMatrix() - Y.MotionMatrix() * X.MotionMatrix()).norm(), 1e-12);
    EXPECT_LT((X.Inverse().MotionMatrix() - X.MotionMatrix().inverse()).norm(), 1e-10);
    // Power is invariant: f . m is the same in both frames.
    EXPECT_NEAR(X.Force(f).dot(X.Motion(m)), f.dot(m), 1e-12);
    // The linear-block form of the inertia transform equals the dense one.
    const Eigen::Matrix3d A = Eigen::Matrix3d::Random(), M = A * A.transpose();
    Matrix6d I_B = Matrix6d::Zero();
    I_B.bottomRightCorner<3, 3>() = M;
    EXPECT_LT((X.LinearInertiaToParent(M) - X.InertiaToParent(I_B)).norm(), 1e-12 * (1 + M.norm()));
  }
}

TEST(SpatialTest, SpatialInertiaOfAPointMassOffset) {
  // Kinetic energy of a point mass m at c spinning with w about the origin: 1/2 m |w x c|^2.
  const double m = 2.0;
  const Eigen::Vector3d c(0.3, -0.1, 0.2), w(0.5, 1.0, -2.0);
  const Matrix6d I = SpatialInertia(m, c, Eigen::Matrix3d::Zero());
  Vector6d v;
  v << w, Eigen::Vector3d::Zero();
  EXPECT_NEAR(0.5 * v.dot(I * v), 0.5 * m * w.cross(c).squaredNorm(), 1e-14);
}

}  // namespace
}  // namespace manikin
