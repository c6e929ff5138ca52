// Featherstone's algorithms over the link forest (docs/theory/dynamics.md):
// Table 7.1 (articulated-body algorithm), Table 5.1 (recursive Newton-Euler) and
// Table 6.2 (composite-rigid-body algorithm) of "Rigid Body Dynamics Algorithms" (2008).
// Every primitive has a constant motion subspace S in link coordinates, so the velocity-
// product term c_J is zero and c_i = v_i x v_J.

#include "manikin/sim/dynamics.h"

#include <algorithm>

#include "tree_kernels.h"

namespace manikin::sim {

namespace {

using SubspaceMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

// The active degrees of freedom of a link's primitive: none when its joint is locked.
inline int ActiveNv(const Model& m, const State& s, LinkIndex i) {
  const JointIndex j = m.link_joint[i];
  if (j >= 0 && j < static_cast<int>(s.locked.size()) && s.locked[j]) return 0;
  return PrimitiveNv(m.link_primitive[i]);
}

SubspaceMatrix Subspace(const Model& m, LinkIndex i) {
  return PrimitiveSubspace(m.link_primitive[i]);
}

Eigen::Quaterniond Quat(const double* q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

}  // namespace

SpatialTransform PrimitiveTransform(Primitive p, const double* q) {
  switch (p) {
    case Primitive::kFixed:
      return {};
    case Primitive::kRevoluteX:
      return {ElementaryRotation(0, q[0]).transpose(), Eigen::Vector3d::Zero()};
    case Primitive::kRevoluteY:
      return {ElementaryRotation(1, q[0]).transpose(), Eigen::Vector3d::Zero()};
    case Primitive::kRevoluteZ:
      return {ElementaryRotation(2, q[0]).transpose(), Eigen::Vector3d::Zero()};
    case Primitive::kPrismaticX:
      return {Eigen::Matrix3d::Identity(), Eigen::Vector3d(q[0], 0, 0)};
    case Primitive::kPrismaticY:
      return {Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, q[0], 0)};
    case Primitive::kPrismaticZ:
      return {Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, q[0])};
    case Primitive::kSpherical:
      return {Quat(q).toRotationMatrix().transpose(), Eigen::Vector3d::Zero()};
    case Primitive::kFree:
      return {Quat(q + 3).toRotationMatrix().transpose(), Eigen::Vector3d(q[0], q[1], q[2])};
  }
  return {};
}

void ForwardKinematics(const Model& m, const State& s, Kinematics& kin) {
  const int n = m.nlink();
  kin.X_link_parent.resize(n);
  kin.X_link_world.resize(n);
  kin.v_link.resize(n);
  kin.kept.resize(n, 0);
  if (kin.q_kept.size() != m.nq) kin.q_kept.setZero(m.nq);
  for (LinkIndex i = 0; i < n; ++i) {
    const LinkIndex p = m.link_parent[i];
    const Primitive prim = m.link_primitive[i];
    const int nv = ActiveNv(m, s, i);
    // X_link_parent = X_J(q) X_tree, built for the primitive (tree_kernels.h); kept for a
    // link without active freedom whose coordinates have not changed.
    SpatialTransform& X = kin.X_link_parent[i];
    const double* q = s.q.data() + m.link_q[i];
    double* q_kept = kin.q_kept.data() + m.link_q[i];
    const int nq = PrimitiveNq(prim);
    if (nv > 0 || !kin.kept[i] || !std::equal(q, q + nq, q_kept)) {
      ComposeJointTransform(prim, q, m.link_X_tree[i], X);
      kin.kept[i] = nv == 0;
      if (nv == 0) std::copy(q, q + nq, q_kept);
    }
    // X_link_world = X_link_parent X_parent_world, and v = X v_parent + S qd.
    SpatialTransform& X_W = kin.X_link_world[i];
    Vector6d& v = kin.v_link[i];
    if (p == kWorld) {
      X_W = X;
      v.setZero();
    } else {
      const SpatialTransform& X_PW = kin.X_link_world[p];
      X_W.E.noalias() = X.E * X_PW.E;
      X_W.r = X_PW.r;
      X_W.r.noalias() += X_PW.E.transpose() * X.r;
      v = X.Motion(kin.v_link[p]);
    }
    AddSubspaceMotion(prim, nv, s.v.data() + m.link_v[i], v);
  }
}

void CalcFieldForces(const Model& m, const Kinematics& kin, double time,
                     std::vector<Vector6d>& f_ext, bool varying_only) {
  f_ext.assign(m.nlink(), Vector6d::Zero());
  for (const AccelerationField& field : m.fields) {
    const Eigen::Vector3d a_W =
        varying_only ? Eigen::Vector3d(field.At(time) - field.constant) : field.At(time);
    if (a_W.isZero(0.0)) continue;
    for (LinkIndex i = 0; i < m.nlink(); ++i) {
      if (m.link_mass[i] == 0.0 || !field.on_link[i]) continue;
      // The field acts as a force m*a at the mass centre (a d'Alembert view of a moving
      // reference frame for crash pulses, plain weight for gravity).
      const Eigen::Vector3d F_L = m.link_mass[i] * (kin.X_link_world[i].E * a_W);
      f_ext[i].head<3>() += m.link_com[i].cross(F_L);
      f_ext[i].tail<3>() += F_L;
    }
  }
}

namespace {

// A spherical primitive with its three degrees of freedom active (S = [1; 0]).
inline bool IsBall(const Model& m, LinkIndex i, int k) {
  return k == 3 && m.link_primitive[i] == Primitive::kSpherical;
}
// A free primitive with its six degrees of freedom active (S = 1).
inline bool IsFree(const Model& m, LinkIndex i, int k) {
  return k == 6 && m.link_primitive[i] == Primitive::kFree;
}
// A prescribed coordinate (MOTION.JOINT_*) that is not locked.
inline bool IsPrescribed(const Model& m, const AbaWorkspace& ws, LinkIndex i) {
  return ws.nv[i] > 0 && m.link_prescribed[i] >= 0;
}
// The spatial axis of a prescribed coordinate: the first column of S.
inline int PrescribedAxis(const Model& m, LinkIndex i) {
  const int a = PrimitiveAxis(m.link_primitive[i]);
  return a >= 0 ? a : 0;
}

// The parent of link i in the passes: its parent link, or that link's composite root when
// the parent is a member; and the transform from that parent's frame to link i's.
inline LinkIndex PassParent(const Model& m, const AbaWorkspace& ws, LinkIndex i) {
  const LinkIndex p = m.link_parent[i];
  return p != kWorld && ws.member[p] ? ws.composite_root[p] : p;
}
inline const SpatialTransform& PassTransform(const Model& m, const Kinematics& kin,
                                             const AbaWorkspace& ws, LinkIndex i) {
  const LinkIndex p = m.link_parent[i];
  return p != kWorld && ws.member[p] ? ws.X_up[i] : kin.X_link_parent[i];
}

// Whether the composites in `ws` were built for this lock state and these member positions
// (a locked joint's coordinates do not change while it is locked, but a caller may evaluate
// another state with the same workspace).
bool CompositesCurrent(const State& s, const AbaWorkspace& ws) {
  if (!ws.composite_built || ws.composite_merged != ws.merge_locked) return false;
  if (ws.composite_locked != s.locked) return false;
  if (!ws.merge_locked) return true;
  if (ws.composite_q.size() != s.q.size()) return false;
  for (const auto& [first, end] : ws.composite_q_ranges) {
    if (!std::equal(s.q.data() + first, s.q.data() + end, ws.composite_q.data() + first))
      return false;
  }
  return true;
}

// Merges every link without active freedom below a parent into the composite of its
// nearest ancestor with freedom (or a root of the forest): its constant transform from the
// root's frame, and its inertia added to the root's. Without merge_locked every link is a
// root of its own. Into the workspace's storage: no allocation once sized.
void BuildComposites(const Model& m, const State& s, const Kinematics& kin, AbaWorkspace& ws) {
  ws.nmembers = 0;
  ws.composite_q_ranges.clear();
  ws.composite_q_ranges.reserve(m.nlink());  // a rebuild in a step does not allocate
  for (LinkIndex i = 0; i < m.nlink(); ++i) {
    const LinkIndex p = m.link_parent[i];
    const bool member = ws.merge_locked && p != kWorld && ws.nv[i] == 0;
    ws.member[i] = member;
    if (!member) {
      ws.composite_root[i] = i;
      ws.I_composite[i] = m.link_inertia[i];
      ws.composite_massive[i] = m.link_body[i] >= 0;
      continue;
    }
    ++ws.nmembers;
    // The member's coordinates, joined to the last range where they follow it.
    const int iq = m.link_q[i], end = iq + PrimitiveNq(m.link_primitive[i]);
    if (end > iq) {
      if (!ws.composite_q_ranges.empty() && ws.composite_q_ranges.back().second == iq) {
        ws.composite_q_ranges.back().second = end;
      } else {
        ws.composite_q_ranges.emplace_back(iq, end);
      }
    }
    const LinkIndex root = ws.member[p] ? ws.composite_root[p] : p;
    ws.composite_root[i] = root;
    ws.X_member[i] = ws.member[p] ? kin.X_link_parent[i] * ws.X_member[p] : kin.X_link_parent[i];
    AddInertiaToParent(ws.X_member[i], m.link_inertia[i], ws.I_composite[root]);
    if (m.link_body[i] >= 0) ws.composite_massive[root] = 1;
  }
  ++ws.composite_generation;
  ws.composite_merged = ws.merge_locked;
  ws.composite_locked = s.locked;
  ws.composite_q = s.q;
  ws.composite_built = true;
}

// Sizes the workspace (a no-op after the first call) and brings the composites up to date.
void PrepareAba(const Model& m, const State& s, const Kinematics& kin, AbaWorkspace& ws) {
  const int n = m.nlink();
  ws.IA.resize(n), ws.pA.resize(n), ws.c.resize(n), ws.a.resize(n);
  ws.Dinv3.resize(n), ws.u3.resize(n), ws.a6.resize(n), ws.D1.resize(n), ws.u1.resize(n);
  ws.X_up.resize(n);
  UpdateComposites(m, s, kin, ws);
}

// Pass 1: velocity products c_i = v_i x v_J and the rigid-body terms of every root; the
// known accelerations of prescribed coordinates go into c (Featherstone section 7.2).
// A link without active freedom (fixed, locked) has v_J = 0 and so c = 0. A member adds
// its external load to its root's bias force; the bias of the composite's rigid motion is
// v x* (I_composite v), since the cross product commutes with the transforms.
void AbaVelocityPass(const Model& m, const State& s, const Kinematics& kin,
                     const std::vector<Vector6d>& f_ext, AbaWorkspace& ws) {
  for (LinkIndex i = 0; i < m.nlink(); ++i) {
    if (ws.member[i]) {
      if (!f_ext.empty()) ws.pA[ws.composite_root[i]] -= ws.X_member[i].InverseForce(f_ext[i]);
      continue;
    }
    const int k = ws.nv[i];
    const Vector6d& v = kin.v_link[i];
    if (k) {
      Vector6d vJ = Vector6d::Zero();
      AddSubspaceMotion(m.link_primitive[i], k, s.v.data() + m.link_v[i], vJ);
      ws.c[i] = CrossMotion(v, vJ);
    } else {
      ws.c[i].setZero();
    }
    ws.IA[i] = ws.I_composite[i];
    // A link without a body (between the primitives of one joint) has zero inertia.
    if (ws.composite_massive[i]) {
      ws.pA[i] = CrossForce(v, ws.I_composite[i] * v);
    } else {
      ws.pA[i].setZero();
    }
    if (!f_ext.empty()) ws.pA[i] -= f_ext[i];
    if (IsPrescribed(m, ws, i))
      ws.c[i][PrescribedAxis(m, i)] += m.prescribed[m.link_prescribed[i]].Acceleration(s.time);
    if (const LinkIndex p = m.link_parent[i]; p != kWorld && ws.member[p])
      ws.X_up[i] = kin.X_link_parent[i] * ws.X_member[p];
  }
}

// Pass 2 for a spherical primitive. With S = [1; 0] and I^A = [A B; B^T C], U = I^A S is
// the left block column, D = A, and I^a has only its linear block M = C - B^T A^-1 B, so
// that I^a c = [0; M c_lin]. `p` is the link's parent in the passes, X the transform from it.
void AbaBallInertia(const Model& m, const SpatialTransform& X, LinkIndex p,
                    const Eigen::VectorXd& tau, LinkIndex i, AbaWorkspace& ws) {
  const Matrix6d& IA = ws.IA[i];
  ws.Dinv3[i] = IA.topLeftCorner<3, 3>().inverse();
  ws.u3[i] = tau.segment<3>(m.link_v[i]) - ws.pA[i].head<3>();
  if (p == kWorld) return;
  const Eigen::Matrix3d B = IA.topRightCorner<3, 3>();
  const Eigen::Matrix3d M = IA.bottomRightCorner<3, 3>() - B.transpose() * (ws.Dinv3[i] * B);
  Vector6d pa = ws.pA[i] + IA.leftCols<3>() * (ws.Dinv3[i] * ws.u3[i]);
  pa.tail<3>() += M * ws.c[i].tail<3>();
  AddLinearInertiaToParent(X, M, ws.IA[p]);
  ws.pA[p] += X.InverseForce(pa);
}

// Pass 2 for a revolute or prismatic primitive, S = e_a: U = I^A e_a is a column of I^A,
// D = I^A_aa and u = tau - p^A_a.
void AbaAxisInertia(const Model& m, const SpatialTransform& X, LinkIndex p,
                    const Eigen::VectorXd& tau, LinkIndex i, AbaWorkspace& ws) {
  const int a = PrimitiveAxis(m.link_primitive[i]);
  const Matrix6d& IA = ws.IA[i];
  const auto U = IA.col(a);
  ws.D1[i] = IA(a, a);
  ws.u1[i] = tau[m.link_v[i]] - ws.pA[i][a];
  if (p == kWorld) return;
  // I^a = I^A - (U / D) U^T.
  const Vector6d U_D = U / ws.D1[i];
  Matrix6d Ia;
  for (int col = 0; col < 6; ++col) Ia.col(col) = IA.col(col) - U_D * U[col];
  Vector6d pa = ws.pA[i] + U * (ws.u1[i] / ws.D1[i]);
  pa += Ia * ws.c[i];
  AddInertiaToParent(X, Ia, ws.IA[p]);
  ws.pA[p] += X.InverseForce(pa);
}

// Pass 2: articulated inertias and bias forces from the leaves to the roots,
// p^a = p^A + I^a c + U D^-1 u with I^a = I^A - U D^-1 U^T (Featherstone Table 7.1), by
// the kernel of each primitive, over the composite roots (members are in their roots'
// inertias). Prescribed links are rigid in the articulated-body sense (k = 0).
void AbaInertiaPass(const Model& m, const Kinematics& kin, const Eigen::VectorXd& tau,
                    AbaWorkspace& ws) {
  for (LinkIndex i = m.nlink() - 1; i >= 0; --i) {
    if (ws.member[i]) continue;
    const bool prescribed = IsPrescribed(m, ws, i);
    const int k = prescribed ? 0 : ws.nv[i];
    const LinkIndex p = PassParent(m, ws, i);
    const SpatialTransform& X = PassTransform(m, kin, ws, i);
    if (IsBall(m, i, k)) {
      AbaBallInertia(m, X, p, tau, i, ws);
    } else if (IsFree(m, i, k)) {
      // With S = 1, I^a = 0 and p^a = tau: the parent (if any) only sees the joint's load,
      // and the link's acceleration is a = (I^A)^-1 (tau - p^A) whatever the parent's
      // (qdd = a - X a_parent - c in pass 3). I^A is symmetric positive definite.
      ws.a6[i] = SolveSpd6(ws.IA[i], Vector6d(tau.segment<6>(m.link_v[i]) - ws.pA[i]));
      if (p != kWorld) ws.pA[p] += X.InverseForce(tau.segment<6>(m.link_v[i]));
    } else if (k == 1) {
      AbaAxisInertia(m, X, p, tau, i, ws);
    } else if (p != kWorld) {
      // No active freedom: I^a = I^A and p^a = p^A + I^A c, where c = 0 unless prescribed.
      if (prescribed) {
        ws.pA[p] += X.InverseForce(Vector6d(ws.pA[i] + ws.IA[i] * ws.c[i]));
      } else {
        ws.pA[p] += X.InverseForce(ws.pA[i]);
      }
      AddInertiaToParent(X, ws.IA[i], ws.IA[p]);
    }
  }
}

// Pass 3: joint and link accelerations from the roots outward; a member moves with its root.
void AbaAccelerationPass(const Model& m, const State& s, const Kinematics& kin, AbaWorkspace& ws,
                         Eigen::VectorXd& qdd) {
  qdd.setZero(m.nv);
  for (LinkIndex i = 0; i < m.nlink(); ++i) {
    if (ws.member[i]) {
      ws.a[i] = ws.X_member[i].Motion(ws.a[ws.composite_root[i]]);
      continue;
    }
    const LinkIndex p = PassParent(m, ws, i);
    Vector6d ai =
        (p == kWorld ? Vector6d::Zero() : PassTransform(m, kin, ws, i).Motion(ws.a[p])) + ws.c[i];
    const int k = ws.nv[i];
    const int iv = m.link_v[i];
    if (IsPrescribed(m, ws, i)) {
      qdd[iv] = m.prescribed[m.link_prescribed[i]].Acceleration(s.time);
    } else if (IsBall(m, i, k)) {
      // U = I^A S is the left block column of I^A.
      const Eigen::Vector3d x = ws.Dinv3[i] * (ws.u3[i] - ws.IA[i].leftCols<3>().transpose() * ai);
      qdd.segment<3>(iv) = x;
      ai.head<3>() += x;
    } else if (IsFree(m, i, k)) {
      qdd.segment<6>(iv) = ws.a6[i] - ai;
      ai = ws.a6[i];
    } else if (k == 1) {
      // U = I^A e_a is column a of I^A.
      const int a = PrimitiveAxis(m.link_primitive[i]);
      const double x = (ws.u1[i] - ws.IA[i].col(a).dot(ai)) / ws.D1[i];
      qdd[iv] = x;
      ai[a] += x;
    }
    ws.a[i] = ai;
  }
}

// The wrench each link's primitive transmits into it, f = I^A a + p^A for a root (its
// composite and what hangs below); for a member, its own rigid-body equation plus what it
// transmits on to its children (Newton-Euler within the composite, leaves first). Unless
// `every`, only the members and the roots below a member.
void AbaJointWrenches(const Model& m, const Kinematics& kin, const std::vector<Vector6d>& f_ext,
                      const AbaWorkspace& ws, bool every, std::vector<Vector6d>& f) {
  const int n = m.nlink();
  f.resize(n);
  for (LinkIndex i = 0; i < n; ++i) {
    if (!ws.member[i]) {
      const LinkIndex p = m.link_parent[i];
      if (every || (p != kWorld && ws.member[p])) f[i] = ws.IA[i] * ws.a[i] + ws.pA[i];
      continue;
    }
    f[i] = m.link_inertia[i] * ws.a[i];
    if (m.link_body[i] >= 0) f[i] += CrossForce(kin.v_link[i], m.link_inertia[i] * kin.v_link[i]);
    if (!f_ext.empty()) f[i] -= f_ext[i];
  }
  if (ws.nmembers == 0) return;
  for (LinkIndex i = n - 1; i >= 0; --i) {
    const LinkIndex p = m.link_parent[i];
    if (p != kWorld && ws.member[p]) f[p] += kin.X_link_parent[i].InverseForce(f[i]);
  }
}

}  // namespace

void UpdateComposites(const Model& m, const State& s, const Kinematics& kin, AbaWorkspace& ws) {
  // Called twice an evaluation (before the loads and in ForwardDynamics): the check first.
  if (static_cast<int>(ws.nv.size()) == m.nlink() && CompositesCurrent(s, ws)) return;
  const int n = m.nlink();
  ws.nv.resize(n), ws.member.resize(n), ws.composite_root.resize(n), ws.X_member.resize(n);
  ws.I_composite.resize(n), ws.composite_massive.resize(n);
  // The active degrees of freedom of each link, which depend on the locks alone.
  for (LinkIndex i = 0; i < n; ++i) ws.nv[i] = ActiveNv(m, s, i);
  BuildComposites(m, s, kin, ws);
}

void ForwardDynamics(const Model& m, const State& s, const Kinematics& kin,
                     const Eigen::VectorXd& tau, const std::vector<Vector6d>& f_ext,
                     AbaWorkspace& ws, Eigen::VectorXd& qdd, std::vector<Vector6d>* a_link,
                     std::vector<Vector6d>* f_joint, bool every_wrench) {
  PrepareAba(m, s, kin, ws);
  AbaVelocityPass(m, s, kin, f_ext, ws);
  AbaInertiaPass(m, kin, tau, ws);
  AbaAccelerationPass(m, s, kin, ws, qdd);
  if (f_joint) AbaJointWrenches(m, kin, f_ext, ws, every_wrench, *f_joint);
  // Handed over by a swap once both have their size (pass 3 writes every entry of ws.a).
  if (a_link) {
    if (a_link->size() == ws.a.size()) {
      a_link->swap(ws.a);
    } else {
      *a_link = ws.a;
    }
  }
}

Eigen::VectorXd ForwardDynamics(const Model& m, const State& s, const Kinematics& kin,
                                const Eigen::VectorXd& tau, const std::vector<Vector6d>& f_ext,
                                std::vector<Vector6d>* a_link, std::vector<Vector6d>* f_joint) {
  AbaWorkspace ws;
  Eigen::VectorXd qdd;
  ForwardDynamics(m, s, kin, tau, f_ext, ws, qdd, a_link, f_joint);
  return qdd;
}

void GeneralisedForces(const Model& m, const State& s, const Kinematics& kin,
                       const std::vector<Vector6d>& f_ext, Eigen::VectorXd& tau,
                       std::vector<Vector6d>& f) {
  f = f_ext;
  tau.setZero(m.nv);
  for (LinkIndex i = m.nlink() - 1; i >= 0; --i) {
    if (const int k = ActiveNv(m, s, i))
      SubspaceTransposeForce(m.link_primitive[i], k, f[i], tau.data() + m.link_v[i]);
    if (const LinkIndex p = m.link_parent[i]; p != kWorld)
      f[p] += kin.X_link_parent[i].InverseForce(f[i]);
  }
}

Eigen::VectorXd GeneralisedForces(const Model& m, const State& s, const Kinematics& kin,
                                  const std::vector<Vector6d>& f_ext) {
  Eigen::VectorXd tau;
  std::vector<Vector6d> subtree;
  GeneralisedForces(m, s, kin, f_ext, tau, subtree);
  return tau;
}

Eigen::VectorXd InverseDynamics(const Model& m, const State& s, const Kinematics& kin,
                                const Eigen::VectorXd& qdd, const std::vector<Vector6d>& f_ext,
                                std::vector<Vector6d>* f_joint) {
  const int n = m.nlink();
  std::vector<Vector6d> a(n), f(n);
  for (LinkIndex i = 0; i < n; ++i) {
    const LinkIndex p = m.link_parent[i];
    const int k = ActiveNv(m, s, i);
    Vector6d ai = p == kWorld ? Vector6d::Zero() : kin.X_link_parent[i].Motion(a[p]);
    if (k) {
      const SubspaceMatrix S = Subspace(m, i);
      ai += S * qdd.segment(m.link_v[i], k) +
            CrossMotion(kin.v_link[i], Vector6d(S * s.v.segment(m.link_v[i], k)));
    }
    a[i] = ai;
    const Vector6d& v = kin.v_link[i];
    f[i] = m.link_inertia[i] * ai + CrossForce(v, m.link_inertia[i] * v);
    if (!f_ext.empty()) f[i] -= f_ext[i];
  }
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nv);
  for (LinkIndex i = n - 1; i >= 0; --i) {
    if (const int k = ActiveNv(m, s, i))
      tau.segment(m.link_v[i], k) = Subspace(m, i).transpose() * f[i];
    if (const LinkIndex p = m.link_parent[i]; p != kWorld)
      f[p] += kin.X_link_parent[i].InverseForce(f[i]);
  }
  if (f_joint) *f_joint = f;
  return tau;
}

Eigen::MatrixXd MassMatrix(const Model& m, const State& s, const Kinematics& kin) {
  const int n = m.nlink();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m.nv, m.nv);
  std::vector<Matrix6d> Ic(m.link_inertia);
  for (LinkIndex i = n - 1; i >= 0; --i) {
    if (const LinkIndex p = m.link_parent[i]; p != kWorld)
      Ic[p] += kin.X_link_parent[i].InertiaToParent(Ic[i]);
  }
  for (LinkIndex i = 0; i < n; ++i) {
    const int nvi = PrimitiveNv(m.link_primitive[i]);
    const int k = ActiveNv(m, s, i);
    if (nvi > 0 && k == 0) {
      H.block(m.link_v[i], m.link_v[i], nvi, nvi).setIdentity();
      continue;
    }
    if (!k) continue;
    const SubspaceMatrix Si = Subspace(m, i);
    SubspaceMatrix F = Ic[i] * Si;
    H.block(m.link_v[i], m.link_v[i], k, k) = Si.transpose() * F;
    // Walk up the tree, carrying the composite force to each ancestor.
    for (LinkIndex j = i; m.link_parent[j] != kWorld;) {
      for (int col = 0; col < k; ++col) F.col(col) = kin.X_link_parent[j].InverseForce(F.col(col));
      j = m.link_parent[j];
      if (const int kj = ActiveNv(m, s, j)) {
        const SmallMatrix Hij = F.transpose() * Subspace(m, j);
        H.block(m.link_v[i], m.link_v[j], k, kj) = Hij;
        H.block(m.link_v[j], m.link_v[i], kj, k) = Hij.transpose();
      }
    }
  }
  return H;
}

double KineticEnergy(const Model& m, const Kinematics& kin) {
  double T = 0.0;
  for (LinkIndex i = 0; i < m.nlink(); ++i)
    T += 0.5 * kin.v_link[i].dot(m.link_inertia[i] * kin.v_link[i]);
  return T;
}

double FieldPotentialEnergy(const Model& m, const Kinematics& kin) {
  double V = 0.0;
  for (const AccelerationField& field : m.fields) {
    for (LinkIndex i = 0; i < m.nlink(); ++i) {
      if (m.link_mass[i] == 0.0 || !field.on_link[i]) continue;
      const Eigen::Vector3d p_W = kin.X_link_world[i].R() * m.link_com[i] + kin.X_link_world[i].r;
      V -= m.link_mass[i] * field.constant.dot(p_W);
    }
  }
  return V;
}

Vector6d Momentum(const Model& m, const Kinematics& kin) {
  Vector6d h = Vector6d::Zero();
  for (LinkIndex i = 0; i < m.nlink(); ++i) {
    h += kin.X_link_world[i].InverseForce(m.link_inertia[i] * kin.v_link[i]);
  }
  return h;
}

}  // namespace manikin::sim
