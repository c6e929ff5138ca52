// Dynamics by agreement and closed forms (STYLE.md §13): the articulated-body algorithm
// against the mass matrix, inverse dynamics against forward dynamics, momentum in free
// flight, and the constraint force of a hanging pendulum.

#include "manikin/sim/dynamics.h"

#include <gtest/gtest.h>

#include "manikin/sim/integrate.h"
#include "manikin/sim/step.h"
#include "sim_test_util.h"

namespace manikin::sim {
namespace {

using testing::AddGravity;
using testing::RandomState;
using testing::RandomTree;

// H(q) qdd + h(q, v) = tau with h from inverse dynamics at qdd = 0 (Featherstone eq. 6.1).
TEST(DynamicsTest, ArticulatedBodyAgreesWithMassMatrixOnRandomTrees) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    Model m = RandomTree(rng, 2 + trial % 12, trial % 2 == 0);
    AddGravity(m, {0, 0, -9.81});
    const State s = RandomState(m, rng);
    Kinematics kin;
    ForwardKinematics(m, s, kin);
    std::vector<Vector6d> f_ext;
    CalcFieldForces(m, kin, 0.0, f_ext);
    Eigen::VectorXd tau = Eigen::VectorXd::Random(m.nv);
    const Eigen::VectorXd qdd = ForwardDynamics(m, s, kin, tau, f_ext);
    const Eigen::MatrixXd H = MassMatrix(m, s, kin);
    const Eigen::VectorXd h = InverseDynamics(m, s, kin, Eigen::VectorXd::Zero(m.nv), f_ext);
    const Eigen::VectorXd qdd_crba = H.ldlt().solve(tau - h);
    EXPECT_LT((qdd - qdd_crba).norm(), 1e-9 * (1 + qdd.norm())) << "trial " << trial;
    // Inverse dynamics of the forward result gives back tau.
    const Eigen::VectorXd tau_back = InverseDynamics(m, s, kin, qdd, f_ext);
    EXPECT_LT((tau_back - tau).norm(), 1e-9 * (1 + tau.norm())) << "trial " << trial;
    // H is symmetric positive definite.
    EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().minCoeff(), 0.0);
  }
}

// Kinetic energy equals 1/2 v^T H v.
TEST(DynamicsTest, KineticEnergyMatchesMassMatrix) {
  std::mt19937 rng(11);
  const Model m = RandomTree(rng, 9);
  const State s = RandomState(m, rng);
  Kinematics kin;
  ForwardKinematics(m, s, kin);
  EXPECT_NEAR(KineticEnergy(m, kin), 0.5 * s.v.dot(MassMatrix(m, s, kin) * s.v), 1e-10);
}

// Without external loads, linear and angular momentum about a fixed point are constant.
TEST(DynamicsTest, FreeFlightConservesMomentum) {
  std::mt19937 rng(3);
  Model m = RandomTree(rng, 6, /*with_free_root=*/true);
  // A floating tree with joints of every kind (children may float freely too).
  State s = RandomState(m, rng);
  Kinematics kin;
  ForwardKinematics(m, s, kin);
  const Vector6d h0 = Momentum(m, kin);
  const double T0 = KineticEnergy(m, kin);
  // Through the step every deck runs (INT_MTH="RUNGE_KUTTA").
  m.time_step = 1e-4;
  m.runge_kutta = true;
  Data d;
  for (int step = 0; step < 2000; ++step) ASSERT_EQ(Step(m, s, d), "");
  ForwardKinematics(m, s, kin);
  const Vector6d h1 = Momentum(m, kin);
  EXPECT_LT((h1 - h0).norm(), 1e-8 * (1 + h0.norm())) << h0.transpose() << "\n" << h1.transpose();
  EXPECT_NEAR(KineticEnergy(m, kin), T0, 1e-7 * T0);
}

// A point-mass-like pendulum released from horizontal passes the bottom with
// w^2 = 2 m g l / I_pivot; the joint then carries m (g + w^2 l) along the rod.
TEST(DynamicsTest, HangingPendulumConstraintForce) {
  Model m;
  m.joint_name.push_back("Hinge");
  const LinkIndex l = m.AddLink(kWorld, Primitive::kRevoluteX, {}, 0);
  const double mass = 2.0, len = 0.8, r = 0.01;
  const Eigen::Matrix3d Ic =
      Eigen::Vector3d(mass * len * len / 100, mass * r * r, mass * len * len / 100).asDiagonal();
  m.AddBody("Bob", l, {}, mass, Eigen::Vector3d(0, 0, -len), Ic);
  m.ResetInitialState();
  const double g = 9.81;
  AddGravity(m, {0, 0, -g});
  State s = MakeInitialState(m);
  s.q[0] = 0.0;
  const double I_pivot = Ic(0, 0) + mass * len * len;
  s.v[0] = 1.7;  // passing the bottom with some angular rate
  Kinematics kin;
  ForwardKinematics(m, s, kin);
  std::vector<Vector6d> f_ext;
  CalcFieldForces(m, kin, 0.0, f_ext);
  const Eigen::VectorXd qdd = ForwardDynamics(m, s, kin, Eigen::VectorXd::Zero(m.nv), f_ext);
  EXPECT_NEAR(qdd[0], 0.0, 1e-12);  // at the bottom gravity has no moment
  std::vector<Vector6d> f_joint;
  InverseDynamics(m, s, kin, qdd, f_ext, &f_joint);
  // The hinge pulls the bob up (+z in the link frame at q = 0) with m (g + w^2 l).
  EXPECT_NEAR(f_joint[0][5], mass * (g + s.v[0] * s.v[0] * len), 1e-9);
  EXPECT_NEAR(f_joint[0][4], 0.0, 1e-12);
  (void)I_pivot;
}

}  // namespace
}  // namespace manikin::sim
