// The per-primitive kernels of the tree dynamics (sim/src/tree_kernels.h: column selection
// for the motion subspaces, block-structured inertia transforms, joint transforms built from
// one sine and cosine) against the dense formulas they replaced, kept here as the reference:
// S and the 6x6 transform matrices as matrices, X^T I X and U D^-1 U^T as dense products.
// For every primitive kind, on random trees with random states and some joints locked, the
// kinematics, the accelerations, the link accelerations and transmitted wrenches, and the
// generalised forces agree to 1e-12 relative (the transmitted wrenches to 1e-11).

#include <gtest/gtest.h>

#include "manikin/sim/dynamics.h"
#include "sim_test_util.h"

namespace manikin::sim {
namespace {

using testing::AddGravity;
using testing::RandomInertia;
using testing::RandomRotation;
using testing::RandomState;
using testing::RandomVector;

using DenseSubspace = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;
using DenseSmall = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using DenseVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

int ReferenceNv(const Model& m, const State& s, LinkIndex i) {
  return s.locked[m.link_joint[i]] ? 0 : PrimitiveNv(m.link_primitive[i]);
}

// X^T I X with the 6x6 motion matrix.
Matrix6d DenseInertiaToParent(const SpatialTransform& X, const Matrix6d& I) {
  const Matrix6d M = X.MotionMatrix();
  return M.transpose() * I * M;
}

// The reference kinematics: X_J(q) X_tree as a product of general transforms, v by S v.
void ReferenceKinematics(const Model& m, const State& s, Kinematics& kin) {
  const int n = m.nlink();
  kin.X_link_parent.resize(n), kin.X_link_world.resize(n), kin.v_link.resize(n);
  for (LinkIndex i = 0; i < n; ++i) {
    const LinkIndex p = m.link_parent[i];
    kin.X_link_parent[i] =
        PrimitiveTransform(m.link_primitive[i], s.q.data() + m.link_q[i]) * m.link_X_tree[i];
    kin.X_link_world[i] =
        p == kWorld ? kin.X_link_parent[i] : kin.X_link_parent[i] * kin.X_link_world[p];
    Vector6d v = p == kWorld ? Vector6d::Zero() : kin.X_link_parent[i].Motion(kin.v_link[p]);
    if (const int k = ReferenceNv(m, s, i))
      v += PrimitiveSubspace(m.link_primitive[i]) * s.v.segment(m.link_v[i], k);
    kin.v_link[i] = v;
  }
}

// The reference articulated-body algorithm (Featherstone Table 7.1) with dense S, U, D^-1
// for every primitive alike; returns qdd and fills the link accelerations and wrenches.
// A free primitive (S = 1) keeps the kernel it had before: I^a = 0, p^a = tau, and qdd from
// a Cholesky solve with I^A (the dense U D^-1 U^T leaves round-off in I^a that nested free
// joints amplify beyond 1e-12 in the transmitted wrenches).
Eigen::VectorXd ReferenceAba(const Model& m, const State& s, const Kinematics& kin,
                             const Eigen::VectorXd& tau, const std::vector<Vector6d>& f_ext,
                             std::vector<Vector6d>& a, std::vector<Vector6d>& f_joint) {
  const int n = m.nlink();
  std::vector<Matrix6d> IA(n);
  std::vector<Vector6d> pA(n), c(n);
  std::vector<DenseSubspace> U(n);
  std::vector<DenseSmall> Dinv(n);
  std::vector<DenseVector> u(n);
  for (LinkIndex i = 0; i < n; ++i) {
    const int k = ReferenceNv(m, s, i);
    const DenseSubspace S = PrimitiveSubspace(m.link_primitive[i]);
    const Vector6d vJ = k ? Vector6d(S * s.v.segment(m.link_v[i], k)) : Vector6d::Zero();
    c[i] = CrossMotion(kin.v_link[i], vJ);
    IA[i] = m.link_inertia[i];
    pA[i] = CrossForce(kin.v_link[i], m.link_inertia[i] * kin.v_link[i]) - f_ext[i];
  }
  for (LinkIndex i = n - 1; i >= 0; --i) {
    const int k = ReferenceNv(m, s, i);
    Matrix6d Ia = IA[i];
    Vector6d pa = pA[i];
    if (k == 6) {
      Ia.setZero();
      pa = tau.segment<6>(m.link_v[i]);
    } else if (k) {
      const DenseSubspace S = PrimitiveSubspace(m.link_primitive[i]);
      U[i] = IA[i] * S;
      Dinv[i] = DenseSmall(S.transpose() * U[i]).inverse();
      u[i] = tau.segment(m.link_v[i], k) - S.transpose() * pA[i];
      Ia -= U[i] * Dinv[i] * U[i].transpose();
      pa += U[i] * (Dinv[i] * u[i]);
    }
    pa += Ia * c[i];
    if (const LinkIndex p = m.link_parent[i]; p != kWorld) {
      IA[p] += DenseInertiaToParent(kin.X_link_parent[i], Ia);
      pA[p] += kin.X_link_parent[i].InverseForce(pa);
    }
  }
  Eigen::VectorXd qdd = Eigen::VectorXd::Zero(m.nv);
  a.resize(n), f_joint.resize(n);
  for (LinkIndex i = 0; i < n; ++i) {
    const LinkIndex p = m.link_parent[i];
    Vector6d ai = (p == kWorld ? Vector6d::Zero() : kin.X_link_parent[i].Motion(a[p])) + c[i];
    if (const int k = ReferenceNv(m, s, i); k == 6) {
      const Vector6d x =
          IA[i].llt().solve(Vector6d(tau.segment<6>(m.link_v[i]) - pA[i] - IA[i] * ai));
      qdd.segment<6>(m.link_v[i]) = x;
      ai += x;
    } else if (k) {
      const DenseVector x = Dinv[i] * (u[i] - U[i].transpose() * ai);
      qdd.segment(m.link_v[i], k) = x;
      ai += PrimitiveSubspace(m.link_primitive[i]) * x;
    }
    a[i] = ai;
    f_joint[i] = IA[i] * ai + pA[i];
  }
  return qdd;
}

// tau_i = S_i^T of the subtree sum of f_ext, with dense S.
Eigen::VectorXd ReferenceGeneralisedForces(const Model& m, const State& s, const Kinematics& kin,
                                           std::vector<Vector6d> f) {
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nv);
  for (LinkIndex i = m.nlink() - 1; i >= 0; --i) {
    if (const int k = ReferenceNv(m, s, i))
      tau.segment(m.link_v[i], k) = PrimitiveSubspace(m.link_primitive[i]).transpose() * f[i];
    if (const LinkIndex p = m.link_parent[i]; p != kWorld)
      f[p] += kin.X_link_parent[i].InverseForce(f[i]);
  }
  return tau;
}

// A random tree of n links of one primitive kind (the root free or of the kind too), each
// link carrying a body.
Model KindTree(std::mt19937& rng, int n, Primitive kind, bool free_root) {
  Model m;
  std::uniform_real_distribution<double> mass(0.5, 5.0);
  for (int i = 0; i < n; ++i) {
    const LinkIndex parent = i == 0 ? kWorld : static_cast<LinkIndex>(rng() % i);
    const Primitive p = i == 0 && free_root ? Primitive::kFree : kind;
    m.joint_name.push_back("J" + std::to_string(i));
    const LinkIndex l = m.AddLink(
        parent, p, SpatialTransform::FromPose(RandomRotation(rng), RandomVector(rng, 0.3)), i);
    const double mi = mass(rng);
    m.AddBody("B" + std::to_string(i), l,
              SpatialTransform::FromPose(RandomRotation(rng), RandomVector(rng, 0.1)), mi,
              RandomVector(rng, 0.1), RandomInertia(rng, mi));
  }
  m.ResetInitialState();
  return m;
}

// Largest difference of two lists of vectors relative to the largest reference vector.
double RelativeDifference(const std::vector<Vector6d>& x, const std::vector<Vector6d>& ref) {
  double diff = 0.0, scale = 0.0;
  for (size_t i = 0; i < ref.size(); ++i) {
    diff = std::max(diff, (x[i] - ref[i]).norm());
    scale = std::max(scale, ref[i].norm());
  }
  return diff / std::max(scale, 1e-300);
}

double RelativeDifference(const Eigen::VectorXd& x, const Eigen::VectorXd& ref) {
  return (x - ref).norm() / std::max(ref.norm(), 1e-300);
}

TEST(DynamicsKernelsTest, EveryPrimitiveAgreesWithTheDenseFormulas) {
  const Primitive kinds[] = {Primitive::kFixed,      Primitive::kRevoluteX,  Primitive::kRevoluteY,
                             Primitive::kRevoluteZ,  Primitive::kPrismaticX, Primitive::kPrismaticY,
                             Primitive::kPrismaticZ, Primitive::kSpherical,  Primitive::kFree};
  constexpr double kTol = 1e-12;
  std::mt19937 rng(2026);
  for (const Primitive kind : kinds) {
    for (int trial = 0; trial < 12; ++trial) {
      const bool free_root = trial % 2 == 0 || kind == Primitive::kFixed;
      Model m = KindTree(rng, 3 + trial, kind, free_root);
      AddGravity(m, {0, 0, -9.81});
      State s = RandomState(m, rng);
      // Every third trial locks about a third of the joints (the zero-freedom paths).
      if (trial % 3 == 2) {
        for (JointIndex j = 1; j < m.njoint(); ++j) s.locked[j] = rng() % 3 == 0;
      }
      const std::string what = std::string(PrimitiveName(kind)) + " trial " + std::to_string(trial);

      // Kinematics: transforms and velocities.
      Kinematics kin, ref_kin;
      ForwardKinematics(m, s, kin);
      ReferenceKinematics(m, s, ref_kin);
      for (LinkIndex i = 0; i < m.nlink(); ++i) {
        for (const auto& [X, R] : {std::pair(kin.X_link_parent[i], ref_kin.X_link_parent[i]),
                                   std::pair(kin.X_link_world[i], ref_kin.X_link_world[i])}) {
          EXPECT_LT((X.E - R.E).norm(), kTol) << what << " link " << i;
          EXPECT_LT((X.r - R.r).norm(), kTol * (1 + R.r.norm())) << what << " link " << i;
        }
      }
      EXPECT_LT(RelativeDifference(kin.v_link, ref_kin.v_link), kTol) << what;

      // Articulated-body algorithm with random loads on every link and random joint forces.
      std::vector<Vector6d> f_ext;
      CalcFieldForces(m, ref_kin, 0.0, f_ext);
      for (Vector6d& f : f_ext) f += 10.0 * Vector6d::Random();
      const Eigen::VectorXd tau = 5.0 * Eigen::VectorXd::Random(m.nv);
      std::vector<Vector6d> a, f_joint, ref_a, ref_f_joint;
      const Eigen::VectorXd qdd = ForwardDynamics(m, s, ref_kin, tau, f_ext, &a, &f_joint);
      const Eigen::VectorXd ref_qdd = ReferenceAba(m, s, ref_kin, tau, f_ext, ref_a, ref_f_joint);
      EXPECT_LT(RelativeDifference(qdd, ref_qdd), kTol) << what;
      EXPECT_LT(RelativeDifference(a, ref_a), kTol) << what;
      // The wrench into a free joint's link is I^A a + p^A with a from a 6x6 solve, whose
      // error is the round-off times the condition of I^A: up to 1.1e-12 measured.
      EXPECT_LT(RelativeDifference(f_joint, ref_f_joint), 10 * kTol) << what;

      // Generalised forces of the link loads.
      const Eigen::VectorXd Q = GeneralisedForces(m, s, ref_kin, f_ext);
      const Eigen::VectorXd ref_Q = ReferenceGeneralisedForces(m, s, ref_kin, f_ext);
      EXPECT_LT(RelativeDifference(Q, ref_Q), kTol) << what;
    }
  }
}

}  // namespace
}  // namespace manikin::sim
