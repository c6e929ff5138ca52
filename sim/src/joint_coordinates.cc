#include "manikin/sim/joint_coordinates.h"

#include <algorithm>
#include <cmath>

#include "manikin/core/rotation.h"

namespace manikin::sim {

namespace {

int IndexOf(const std::vector<std::string>& names, const char* name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

const char* kRotation[3] = {"R1", "R2", "R3"};
const char* kTranslation[3] = {"D1", "D2", "D3"};

Eigen::Matrix3d QuaternionMatrix(const double* q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

// Visits the primitives of joint j with the indices of the degrees of freedom they carry:
// f(link, dof index of each of the primitive's coordinates (translations first for free)).
std::array<int, 6> PrimitiveDofs(const Model& m, LinkIndex l, const std::vector<std::string>& names,
                                 int& rot);

template <typename F>
void ForEachPrimitive(const Model& m, JointIndex j, const std::vector<std::string>& names, F&& f) {
  const bool laid_out = m.link_dof.size() == static_cast<size_t>(m.nlink());
  int rot = 0;
  for (int k = 0; k < m.joint_nlinks[j]; ++k) {
    const LinkIndex l = m.joint_first_link[j] + k;
    f(l, laid_out ? m.link_dof[l] : PrimitiveDofs(m, l, names, rot));
  }
}

// The degree of freedom (index into `names`) of each coordinate of link l's primitive;
// `rot` counts the joint's rotations so far (a universal joint's second axis is R2).
std::array<int, 6> PrimitiveDofs(const Model& m, LinkIndex l, const std::vector<std::string>& names,
                                 int& rot) {
  std::array<int, 6> dof = {-1, -1, -1, -1, -1, -1};
  switch (m.link_primitive[l]) {
    case Primitive::kFixed:
      break;
    case Primitive::kRevoluteX:
    case Primitive::kRevoluteY:
    case Primitive::kRevoluteZ:
      dof[0] = IndexOf(names, kRotation[std::min(rot++, 2)]);
      break;
    case Primitive::kPrismaticX:
      dof[0] = IndexOf(names, "D1");
      break;
    case Primitive::kPrismaticY:
      dof[0] = IndexOf(names, "D2");
      break;
    case Primitive::kPrismaticZ:
      dof[0] = IndexOf(names, "D3");
      break;
    case Primitive::kSpherical:
      for (int a = 0; a < 3; ++a) dof[a] = IndexOf(names, kRotation[a]);
      break;
    case Primitive::kFree:
      for (int a = 0; a < 3; ++a) dof[a] = IndexOf(names, kTranslation[a]);
      for (int a = 0; a < 3; ++a) dof[3 + a] = IndexOf(names, kRotation[a]);
      break;
  }
  return dof;
}

// The number of degrees of freedom of joint j.
size_t JointNdof(const Model& m, JointIndex j) {
  return m.joint_ndof.size() == m.joint_name.size() ? static_cast<size_t>(m.joint_ndof[j])
                                                    : JointDofNames(m.joint_type[j]).size();
}

const std::vector<std::string> kNoNames;

// The names are needed only for a model without its layout.
const std::vector<std::string>& NamesIfNeeded(const Model& m, JointIndex j) {
  return m.link_dof.size() == static_cast<size_t>(m.nlink()) ? kNoNames
                                                             : JointDofNames(m.joint_type[j]);
}

}  // namespace

const std::vector<std::string>& JointDofNames(const std::string& type) {
  static const std::vector<std::string> kFree = {"D1", "D2", "D3", "R1", "R2", "R3"},
                                        kSphe = {"R1", "R2", "R3"}, kRevo = {"R1"},
                                        kUniv = {"R1", "R2"}, kTran = {"D1"}, kCyli = {"D1", "R1"},
                                        kUnivTran = {"R1", "R2", "D1"}, kNone = {};
  if (type == "JOINT.FREE" || type == "JOINT.FREE_ROT_DISP") return kFree;
  if (type == "JOINT.SPHE") return kSphe;
  if (type == "JOINT.REVO") return kRevo;
  if (type == "JOINT.UNIV") return kUniv;
  if (type == "JOINT.TRAN") return kTran;
  if (type == "JOINT.CYLI") return kCyli;
  if (type == "JOINT.UNIV_TRAN") return kUnivTran;
  return kNone;
}

void BuildJointDofLayout(Model& m) {
  std::vector<std::array<int, 6>> link_dof(m.nlink());
  std::vector<int> ndof(m.joint_name.size());
  for (JointIndex j = 0; j < static_cast<JointIndex>(m.joint_name.size()); ++j) {
    const std::vector<std::string>& names = JointDofNames(m.joint_type[j]);
    ndof[j] = static_cast<int>(names.size());
    int rot = 0;
    for (int k = 0; k < m.joint_nlinks[j]; ++k) {
      const LinkIndex l = m.joint_first_link[j] + k;
      link_dof[l] = PrimitiveDofs(m, l, names, rot);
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
  const double c2 = std::hypot(R(1, 2), R(2, 2));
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

BallAngles CalcBallAngles(const double* q_rot, const double* omega) {
  BallAngles b;
  b.R = QuaternionMatrix(q_rot);
  b.w = b.R * Eigen::Map<const Eigen::Vector3d>(omega);
  CardanAnglesAndLoadMap(b.R, 1e-9, b.phi, b.E_inv_T);
  b.phi_dot = b.E_inv_T.transpose() * b.w;
  return b;
}

}  // namespace

void CalcJointDofs(const Model& m, const Eigen::VectorXd& q, const Eigen::VectorXd& v, JointIndex j,
                   std::vector<double>& values, std::vector<double>* rates) {
  const std::vector<std::string>& names = NamesIfNeeded(m, j);
  const size_t n = JointNdof(m, j);
  values.assign(n, 0.0);
  if (rates) rates->assign(n, 0.0);
  auto set = [&](int dof, double value, double rate) {
    if (dof < 0) return;
    values[dof] = value;
    if (rates) (*rates)[dof] = rate;
  };
  ForEachPrimitive(m, j, names, [&](LinkIndex l, const std::array<int, 6>& dof) {
    const double* ql = q.data() + m.link_q[l];
    const double* vl = v.data() + m.link_v[l];
    const Primitive p = m.link_primitive[l];
    if (p == Primitive::kFixed) return;
    if (p != Primitive::kSpherical && p != Primitive::kFree) {
      set(dof[0], ql[0], vl[0]);
      return;
    }
    const bool free = p == Primitive::kFree;
    const BallAngles b = CalcBallAngles(ql + (free ? 3 : 0), vl);
    const int r0 = free ? 3 : 0;
    for (int k = 0; k < 3; ++k) set(dof[r0 + k], b.phi[k], b.phi_dot[k]);
    if (free) {
      const Eigen::Vector3d d_dot = b.R * Eigen::Map<const Eigen::Vector3d>(vl + 3);
      for (int k = 0; k < 3; ++k) set(dof[k], ql[k], d_dot[k]);
    }
  });
}

void CalcJointDofAccelerations(const Model& m, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                               const Eigen::VectorXd& qdd, JointIndex j, std::vector<double>& acc) {
  const std::vector<std::string>& names = NamesIfNeeded(m, j);
  acc.assign(JointNdof(m, j), 0.0);
  auto set = [&](int dof, double value) {
    if (dof >= 0) acc[dof] = value;
  };
  ForEachPrimitive(m, j, names, [&](LinkIndex l, const std::array<int, 6>& dof) {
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

void AddJointDofLoads(const Model& m, const Eigen::VectorXd& q, JointIndex j, const double* Q,
                      Eigen::VectorXd& tau) {
  const std::vector<std::string>& names = NamesIfNeeded(m, j);
  auto load = [&](int dof) { return dof < 0 ? 0.0 : Q[dof]; };
  ForEachPrimitive(m, j, names, [&](LinkIndex l, const std::array<int, 6>& dof) {
    const Primitive p = m.link_primitive[l];
    const int iv = m.link_v[l];
    if (p == Primitive::kFixed) return;
    if (p != Primitive::kSpherical && p != Primitive::kFree) {
      tau[iv] += load(dof[0]);
      return;
    }
    const bool free = p == Primitive::kFree;
    const double* ql = q.data() + m.link_q[l];
    const Eigen::Matrix3d R = QuaternionMatrix(ql + (free ? 3 : 0));
    const std::array<double, 3> a = SuccessiveAngles(R, {0, 1, 2});
    Eigen::Matrix3d E_inv_T;
    CardanLoadMap(Eigen::Vector3d(a[0], a[1], a[2]), 1e-2, E_inv_T);
    const int r0 = free ? 3 : 0;
    const Eigen::Vector3d Qr(load(dof[r0]), load(dof[r0 + 1]), load(dof[r0 + 2]));
    // tau . v_link = Q . dphi/dt with dphi/dt = E^-1 R v_link.
    tau.segment<3>(iv) += R.transpose() * (E_inv_T * Qr);
    if (free) {
      const Eigen::Vector3d Qd(load(dof[0]), load(dof[1]), load(dof[2]));
      tau.segment<3>(iv + 3) += R.transpose() * Qd;
    }
  });
}

}  // namespace manikin::sim
