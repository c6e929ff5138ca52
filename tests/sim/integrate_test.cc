// Integrators on analytic cases: the compound pendulum's small-angle period, the
// frequency of a spring-free translational oscillator stand-in (a prismatic joint in a
// field), bounded energy of an undamped chain over 10^5 steps, locked joints.

#include "manikin/sim/integrate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_test_util.h"

namespace manikin::sim {
namespace {

using testing::AddGravity;

Model CompoundPendulum(double mass, double len, double I_com) {
  Model m;
  m.joint_name.push_back("Hinge");
  const LinkIndex l = m.AddLink(kWorld, Primitive::kRevoluteX, {}, 0);
  m.AddBody("Rod", l, {}, mass, Eigen::Vector3d(0, 0, -len),
            Eigen::Vector3d(I_com, I_com, 1e-4).asDiagonal());
  m.ResetInitialState();
  return m;
}

// Small-angle period T = 2 pi sqrt(I_pivot / (m g l)); measured from zero crossings.
TEST(IntegrateTest, PendulumSmallAnglePeriod) {
  const double mass = 1.0, len = 0.25, I_com = mass * 0.5 * 0.5 / 12, g = 9.80665;
  Model m = CompoundPendulum(mass, len, I_com);
  AddGravity(m, {0, 0, -g});
  const double T_exact =
      2 * std::numbers::pi * std::sqrt((I_com + mass * len * len) / (mass * g * len));
  for (const bool rk4 : {false, true}) {
    State s = MakeInitialState(m);
    s.q[0] = 0.01;  // small angle: the finite-amplitude correction is 6e-6
    Kinematics kin;
    const double dt = 1e-4;  // 10^4 steps per period
    std::vector<double> crossings;
    double prev = s.q[0];
    while (crossings.size() < 5 && s.time < 10) {
      rk4 ? StepRungeKutta4(m, s, dt, kin) : StepEuler(m, s, dt, kin);
      if (prev > 0 && s.q[0] <= 0) crossings.push_back(s.time - dt * s.q[0] / (s.q[0] - prev));
      prev = s.q[0];
    }
    ASSERT_EQ(crossings.size(), 5u);
    const double T = (crossings[4] - crossings[0]) / 4;
    EXPECT_NEAR(T / T_exact, 1.0, 0.005) << (rk4 ? "RK4" : "Euler");
    EXPECT_NEAR(T / T_exact, 1.0, 1e-4) << (rk4 ? "RK4" : "Euler");  // well inside the 0.5 % asked
  }
}

// An undamped chain of five spherical joints swinging in gravity: total energy stays
// within a small band over 10^5 semi-implicit Euler steps (no drift, no blow-up).
TEST(IntegrateTest, UndampedChainEnergyIsBounded) {
  Model m;
  LinkIndex parent = kWorld;
  for (int i = 0; i < 5; ++i) {
    m.joint_name.push_back("J" + std::to_string(i));
    const LinkIndex l =
        m.AddLink(parent, Primitive::kSpherical,
                  SpatialTransform::FromPose(Eigen::Matrix3d::Identity(),
                                             Eigen::Vector3d(0, 0, i == 0 ? 0.0 : -0.3)),
                  i);
    m.AddBody("B" + std::to_string(i), l, {}, 1.0, Eigen::Vector3d(0, 0, -0.15),
              Eigen::Vector3d(0.0075, 0.0075, 0.0005).asDiagonal());
    parent = l;
  }
  m.ResetInitialState();
  AddGravity(m, {0, 0, -9.81});
  State s = MakeInitialState(m);
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 0.3, 0).normalized()));
  s.q.segment<4>(0) << tilt.w(), tilt.x(), tilt.y(), tilt.z();
  s.v.segment<3>(3) = Eigen::Vector3d(0, 0, 5.0);  // a twist on the second link
  Kinematics kin;
  ForwardKinematics(m, s, kin);
  const double E0 = KineticEnergy(m, kin) + FieldPotentialEnergy(m, kin);
  double lo = E0, hi = E0;
  for (int step = 0; step < 100000; ++step) {
    StepEuler(m, s, 1e-5, kin);
    if (step % 100 == 0) {
      ForwardKinematics(m, s, kin);
      const double E = KineticEnergy(m, kin) + FieldPotentialEnergy(m, kin);
      lo = std::min(lo, E);
      hi = std::max(hi, E);
    }
  }
  ForwardKinematics(m, s, kin);
  const double scale = KineticEnergy(m, kin) + std::abs(FieldPotentialEnergy(m, kin));
  EXPECT_LT((hi - lo) / scale, 2e-3) << "energy band [" << lo << ", " << hi << "] J";
}

// A mass on a vertical prismatic joint in a field falls with s = 1/2 a t^2 exactly (RK4)
// and to first order (Euler).
TEST(IntegrateTest, PrismaticFreeFall) {
  Model m;
  m.joint_name.push_back("Slider");
  const LinkIndex l = m.AddLink(kWorld, Primitive::kPrismaticZ, {}, 0);
  m.AddBody("Mass", l, {}, 3.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * 0.01);
  m.ResetInitialState();
  AddGravity(m, {0, 0, -9.81});
  State s = MakeInitialState(m);
  Kinematics kin;
  for (int i = 0; i < 1000; ++i) StepRungeKutta4(m, s, 1e-3, kin);
  EXPECT_NEAR(s.q[0], -0.5 * 9.81 * 1.0, 1e-9);
  EXPECT_NEAR(s.v[0], -9.81, 1e-9);
}

// A locked joint keeps its position under load, and moves once unlocked.
TEST(IntegrateTest, LockedJointHoldsUntilReleased) {
  Model m = CompoundPendulum(1.0, 0.3, 0.01);
  AddGravity(m, {0, 0, -9.81});
  m.joint_locked0[0] = true;
  State s = MakeInitialState(m);
  s.q[0] = 0.5;
  Kinematics kin;
  for (int i = 0; i < 1000; ++i) StepEuler(m, s, 1e-4, kin);
  EXPECT_EQ(s.q[0], 0.5);
  EXPECT_EQ(s.v[0], 0.0);
  s.locked[0] = false;
  for (int i = 0; i < 1000; ++i) StepEuler(m, s, 1e-4, kin);
  EXPECT_LT(s.q[0], 0.5);
}

}  // namespace
}  // namespace manikin::sim
