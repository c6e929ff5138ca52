#include "manikin/sim/joint_coordinates.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "manikin/core/assert.h"
#include "manikin/core/rotation.h"

namespace manikin::sim {

namespace {

Eigen::Matrix3d QuaternionMatrix(const double* q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

// Visits the primitives of joint j: f(link, the degree of freedom of each of the primitive's
// coordinates (translations first for free), from the model's layout).
template <typename F>
void ForEachPrimitive(const Model& m, JointIndex j, F&& f) {
  for (int k = 0; k < m.joint_nlinks[j]; ++k) {
    const LinkIndex l = m.joint_first_link[j] + k;
    f(l, m.link_dof[l]);
  }
}

}  // namespace

const std::vector<std::string>& JointDofNames(JointType type) {
  // The names of the joint table as strings, once per type.
  static const std::vector<std::vector<std::string>> kNames = [] {
    std::vector<std::vector<std::string>> v;
    for (const JointTypeInfo& info : JointTypes())
      v.emplace_back(info.dofs.begin(), info.dofs.end());
    return v;
  }();
  return kNames[static_cast<size_t>(type)];
}

namespace {

// Whether the links of joint j carry exactly the primitives `prims`.
bool LinksAre(const Model& m, JointIndex j, const std::vector<JointPrimitive>& prims) {
  if (static_cast<int>(prims.size()) != m.joint_nlinks[j]) return false;
  for (int k = 0; k < m.joint_nlinks[j]; ++k) {
    if (m.link_primitive[m.joint_first_link[j] + k] != prims[k].primitive) return false;
  }
  return true;
}

}  // namespace

void BuildJointDofLayout(Model& m) {
  std::vector<std::array<int, 6>> link_dof(m.nlink());
  std::vector<int> ndof(m.joint_name.size());
  for (JointIndex j = 0; j < static_cast<JointIndex>(m.joint_name.size()); ++j) {
    // The joint's links are the table's primitives, or its driven form (MOTION.JOINT_*).
    const JointTypeInfo& info = GetJointType(m.joint_type[j]);
    const bool plain = LinksAre(m, j, info.primitives);
    if (!plain && !LinksAre(m, j, info.PrimitivesFor(true))) {
      throw std::invalid_argument("BuildJointDofLayout: the links of joint '" + m.joint_name[j] +
                                  "' are not the primitives of " + std::string(info.element));
    }
    const std::vector<JointPrimitive>& prims = info.PrimitivesFor(!plain);
    ndof[j] = static_cast<int>(info.dofs.size());
    for (int k = 0; k < m.joint_nlinks[j]; ++k) {
      const LinkIndex l = m.joint_first_link[j] + k;
      std::copy(prims[k].dof.begin(), prims[k].dof.end(), link_dof[l].begin());
    }
  }
  m.link_dof = std::move(link_dof);
  m.joint_ndof = std::move(ndof);
}

Eigen::Matrix3d CardanRateMatrix(const Eigen::Vector3d& phi) {
  const double c1 = std::cos(phi[0]), s1 = std::sin(phi[0]);
  const double c2 = std::cos(phi[1]), s2 = std::sin(phi[1]);
  Eigen::Matrix3d E;
  E.col(0) << 1, 0, 0;
  E.col(1) << 0, c1, s1;
  E.col(2) << s2, -s1 * c2, c1 * c2;
  return E;
}

namespace {

// CardanLoadMap from the sines and cosines of phi1 and phi2.
bool CardanLoadMapOf(double c1, double s1, double c2, double s2, double min_det,
                     Eigen::Matrix3d& E_inv_T) {
  // The columns of E^-T are the dual basis of E's columns (CardanRateMatrix), in closed
  // form: (e1 x e2, e2 x e0, e0 x e1) / det with det = cos(phi2).
  double det = c2;
  const bool guarded = std::abs(det) < min_det;
  if (guarded) det = det < 0 ? -min_det : min_det;
  const double inv = 1.0 / det;
  E_inv_T.col(0) << c2 * inv, s1 * s2 * inv, -c1 * s2 * inv;
  E_inv_T.col(1) << 0.0, c1 * c2 * inv, s1 * c2 * inv;
  E_inv_T.col(2) << 0.0, -s1 * inv, c1 * inv;
  return guarded;
}

}  // namespace

bool CardanLoadMap(const Eigen::Vector3d& phi, double min_det, Eigen::Matrix3d& E_inv_T) {
  return CardanLoadMapOf(std::cos(phi[0]), std::sin(phi[0]), std::cos(phi[1]), std::sin(phi[1]),
                         min_det, E_inv_T);
}

bool CardanAnglesAndLoadMap(const Eigen::Matrix3d& R, double min_det, Eigen::Vector3d& phi,
                            Eigen::Matrix3d& E_inv_T) {
  const std::array<double, 3> a = SuccessiveAngles(R, {0, 1, 2});
  phi = Eigen::Vector3d(a[0], a[1], a[2]);
  // R = Rx(phi1) Ry(phi2) Rz(phi3): R02 = s2, R12 = -s1 c2, R22 = c1 c2, so away from the
  // singularity the sines and cosines come from R without evaluating them.
  // The entries of a rotation are within [-1, 1]: no overflow for std::hypot to guard.
  const double c2 = std::sqrt(R(1, 2) * R(1, 2) + R(2, 2) * R(2, 2));
  if (c2 < 1e-6) return CardanLoadMap(phi, min_det, E_inv_T);
  return CardanLoadMapOf(R(2, 2) / c2, -R(1, 2) / c2, c2, std::clamp(R(0, 2), -1.0, 1.0), min_det,
                         E_inv_T);
}

namespace {

// The successive x-y-z angles of a spherical or free primitive's rotation (quaternion at
// q_rot), their rates for the primitive's angular velocity omega (child axes) and the map.
struct BallAngles {
  Eigen::Matrix3d R;  // the primitive's rotation
  Eigen::Vector3d w;  // angular velocity in the input frame
  Eigen::Vector3d phi, phi_dot;
  Eigen::Matrix3d E_inv_T;
};

BallAngles CalcBallAngles(const double* q_rot, const double* omega,
                          JointBallMap* load_map = nullptr) {
  BallAngles b;
  b.R = QuaternionMatrix(q_rot);
  b.w = b.R * Eigen::Map<const Eigen::Vector3d>(omega);
  if (load_map) {
    // The load map first: unless it is guarded it equals the rates' map (the same closed
    // form of the same entries of R, no clamp in either), which is then not computed again.
    load_map->R = b.R;
    load_map->guarded = CardanAnglesAndLoadMap(b.R, kJointLoadMinDet, b.phi, load_map->E_inv_T);
    if (load_map->guarded)
      CardanAnglesAndLoadMap(b.R, 1e-9, b.phi, b.E_inv_T);
    else
      b.E_inv_T = load_map->E_inv_T;
  } else {
    CardanAnglesAndLoadMap(b.R, 1e-9, b.phi, b.E_inv_T);
  }
  b.phi_dot = b.E_inv_T.transpose() * b.w;
  return b;
}

}  // namespace

namespace {

// CalcJointDofs, filling `ball` when it is not null.
void JointDofs(const Model& m, const Eigen::VectorXd& q, const Eigen::VectorXd& v, JointIndex j,
               std::vector<double>& values, std::vector<double>* rates, JointBallMap* ball) {
  if (ball) ball->link = -1;
  const size_t n = static_cast<size_t>(m.joint_ndof[j]);
  values.assign(n, 0.0);
  if (rates) rates->assign(n, 0.0);
  auto set = [&](int dof, double value, double rate) {
    if (dof < 0) return;
    values[dof] = value;
    if (rates) (*rates)[dof] = rate;
  };
  ForEachPrimitive(m, j, [&](LinkIndex l, const std::array<int, 6>& dof) {
    const double* ql = q.data() + m.link_q[l];
    const double* vl = v.data() + m.link_v[l];
    const Primitive p = m.link_primitive[l];
    if (p == Primitive::kFixed) return;
    if (p != Primitive::kSpherical && p != Primitive::kFree) {
      set(dof[0], ql[0], vl[0]);
      return;
    }
    const bool free = p == Primitive::kFree;
    const BallAngles b = CalcBallAngles(ql + (free ? 3 : 0), vl, ball);
    if (ball) ball->link = l;
    const int r0 = free ? 3 : 0;
    for (int k = 0; k < 3; ++k) set(dof[r0 + k], b.phi[k], b.phi_dot[k]);
    if (free) {
      const Eigen::Vector3d d_dot = b.R * Eigen::Map<const Eigen::Vector3d>(vl + 3);
      for (int k = 0; k < 3; ++k) set(dof[k], ql[k], d_dot[k]);
    }
  });
}

}  // namespace

void CalcJointDofs(const Model& m, const Eigen::VectorXd& q, const Eigen::VectorXd& v, JointIndex j,
                   std::vector<double>& values, std::vector<double>* rates) {
  JointDofs(m, q, v, j, values, rates, nullptr);
}

void CalcJointDofs(const Model& m, const Eigen::VectorXd& q, const Eigen::VectorXd& v, JointIndex j,
                   std::vector<double>& values, std::vector<double>& rates, JointBallMap& ball) {
  JointDofs(m, q, v, j, values, &rates, &ball);
}

void CalcJointDofAccelerations(const Model& m, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                               const Eigen::VectorXd& qdd, JointIndex j, std::vector<double>& acc) {
  acc.assign(static_cast<size_t>(m.joint_ndof[j]), 0.0);
  auto set = [&](int dof, double value) {
    if (dof >= 0) acc[dof] = value;
  };
  ForEachPrimitive(m, j, [&](LinkIndex l, const std::array<int, 6>& dof) {
    const double* ql = q.data() + m.link_q[l];
    const double* vl = v.data() + m.link_v[l];
    const double* al = qdd.data() + m.link_v[l];
    const Primitive p = m.link_primitive[l];
    if (p == Primitive::kFixed) return;
    if (p != Primitive::kSpherical && p != Primitive::kFree) {
      set(dof[0], al[0]);
      return;
    }
    const bool free = p == Primitive::kFree;
    const BallAngles b = CalcBallAngles(ql + (free ? 3 : 0), vl);
    const Eigen::Matrix3d& R = b.R;
    const Eigen::Vector3d& phi = b.phi;
    const Eigen::Vector3d& phi_dot = b.phi_dot;
    const Eigen::Map<const Eigen::Vector3d> omega(vl), omega_dot(al);  // child axes
    // In the input frame dw/dt = R (omega x omega + omega_dot) = R omega_dot.
    const Eigen::Vector3d w_dot = R * omega_dot;
    // w = E(phi) phi_dot, so phi_ddot = E^-1 (dw/dt - dE/dt phi_dot); E's first column is
    // constant, the others are (0, c1, s1) and (s2, -s1 c2, c1 c2) (CardanRateMatrix).
    const double c1 = std::cos(phi[0]), s1 = std::sin(phi[0]), c2 = std::cos(phi[1]),
                 s2 = std::sin(phi[1]);
    const Eigen::Vector3d e1_dot = phi_dot[0] * Eigen::Vector3d(0, -s1, c1);
    const Eigen::Vector3d e2_dot(c2 * phi_dot[1], -c1 * c2 * phi_dot[0] + s1 * s2 * phi_dot[1],
                                 -s1 * c2 * phi_dot[0] - c1 * s2 * phi_dot[1]);
    const Eigen::Vector3d phi_ddot =
        b.E_inv_T.transpose() * (w_dot - e1_dot * phi_dot[1] - e2_dot * phi_dot[2]);
    const int r0 = free ? 3 : 0;
    for (int k = 0; k < 3; ++k) set(dof[r0 + k], phi_ddot[k]);
    if (free) {
      // d/dt (R u) = R (omega x u + u_dot) for the linear velocity u in child axes.
      const Eigen::Map<const Eigen::Vector3d> u(vl + 3), u_dot(al + 3);
      const Eigen::Vector3d d_ddot = R * (omega.cross(u) + u_dot);
      for (int k = 0; k < 3; ++k) set(dof[k], d_ddot[k]);
    }
  });
}

namespace {

// The generalised forces of the loads Qr on the angles and Qd on the translations of a
// ball primitive at velocity index iv with rotation R and load map E_inv_T.
void AddBallLoads(const Eigen::Matrix3d& R, const Eigen::Matrix3d& E_inv_T, bool free, int iv,
                  const Eigen::Vector3d& Qr, const Eigen::Vector3d& Qd, Eigen::VectorXd& tau) {
  // tau . v_link = Q . dphi/dt with dphi/dt = E^-1 R v_link.
  tau.segment<3>(iv) += R.transpose() * (E_inv_T * Qr);
  if (free) tau.segment<3>(iv + 3) += R.transpose() * Qd;
}

}  // namespace

void AddJointDofLoads(const Model& m, const JointBallMap& ball, JointIndex j, const double* Q,
                      Eigen::VectorXd& tau) {
  auto load = [&](int dof) { return dof < 0 ? 0.0 : Q[dof]; };
  ForEachPrimitive(m, j, [&](LinkIndex l, const std::array<int, 6>& dof) {
    const Primitive p = m.link_primitive[l];
    const int iv = m.link_v[l];
    if (p == Primitive::kFixed) return;
    if (p != Primitive::kSpherical && p != Primitive::kFree) {
      tau[iv] += load(dof[0]);
      return;
    }
    MANIKIN_ASSERT(ball.link == l, "AddJointDofLoads: the ball map is not of this joint");
    const bool free = p == Primitive::kFree;
    const int r0 = free ? 3 : 0;
    AddBallLoads(ball.R, ball.E_inv_T, free, iv,
                 Eigen::Vector3d(load(dof[r0]), load(dof[r0 + 1]), load(dof[r0 + 2])),
                 Eigen::Vector3d(load(dof[0]), load(dof[1]), load(dof[2])), tau);
  });
}

void AddJointDofLoads(const Model& m, const Eigen::VectorXd& q, JointIndex j, const double* Q,
                      Eigen::VectorXd& tau) {
  // The ball primitive's rotation and load map at q, then the loads as from CalcJointDofs'.
  JointBallMap ball;
  ForEachPrimitive(m, j, [&](LinkIndex l, const std::array<int, 6>&) {
    const Primitive p = m.link_primitive[l];
    if (p != Primitive::kSpherical && p != Primitive::kFree) return;
    ball.link = l;
    ball.R = QuaternionMatrix(q.data() + m.link_q[l] + (p == Primitive::kFree ? 3 : 0));
    const std::array<double, 3> a = SuccessiveAngles(ball.R, {0, 1, 2});
    ball.guarded = CardanLoadMap(Eigen::Vector3d(a[0], a[1], a[2]), kJointLoadMinDet, ball.E_inv_T);
  });
  AddJointDofLoads(m, ball, j, Q, tau);
}

}  // namespace manikin::sim
