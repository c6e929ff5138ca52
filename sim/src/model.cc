#include "manikin/sim/model.h"

#include <limits>
#include <stdexcept>

#include "manikin/sim/integrate.h"

namespace manikin::sim {

int PrimitiveNq(Primitive p) {
  switch (p) {
    case Primitive::kFixed:
      return 0;
    case Primitive::kSpherical:
      return 4;
    case Primitive::kFree:
      return 7;
    default:
      return 1;
  }
}

int PrimitiveNv(Primitive p) {
  switch (p) {
    case Primitive::kFixed:
      return 0;
    case Primitive::kSpherical:
      return 3;
    case Primitive::kFree:
      return 6;
    default:
      return 1;
  }
}

MotionSubspace PrimitiveSubspace(Primitive p) {
  MotionSubspace S;
  S.setZero(6, PrimitiveNv(p));
  switch (p) {
    case Primitive::kFixed:
      break;
    case Primitive::kRevoluteX:
      S(0, 0) = 1;
      break;
    case Primitive::kRevoluteY:
      S(1, 0) = 1;
      break;
    case Primitive::kRevoluteZ:
      S(2, 0) = 1;
      break;
    case Primitive::kPrismaticX:
      S(3, 0) = 1;
      break;
    case Primitive::kPrismaticY:
      S(4, 0) = 1;
      break;
    case Primitive::kPrismaticZ:
      S(5, 0) = 1;
      break;
    case Primitive::kSpherical:
      S.topRows<3>().setIdentity();
      break;
    case Primitive::kFree:
      S.setIdentity();
      break;
  }
  return S;
}

LinkIndex Model::AddLink(LinkIndex parent, Primitive p, const SpatialTransform& X_tree,
                         JointIndex joint) {
  if (parent >= nlink()) throw std::invalid_argument("Model::AddLink: parent added after child");
  link_parent.push_back(parent);
  link_primitive.push_back(p);
  link_X_tree.push_back(X_tree);
  link_inertia.push_back(Matrix6d::Zero());
  link_mass.push_back(0.0);
  link_com.push_back(Eigen::Vector3d::Zero());
  link_q.push_back(nq);
  link_v.push_back(nv);
  link_joint.push_back(joint);
  link_body.push_back(-1);
  link_prescribed.push_back(-1);
  nq += PrimitiveNq(p);
  nv += PrimitiveNv(p);
  return nlink() - 1;
}

BodyIndex Model::AddBody(const std::string& name, LinkIndex link,
                         const SpatialTransform& X_body_link, double mass,
                         const Eigen::Vector3d& com_B, const Eigen::Matrix3d& I_com_B) {
  if (link < 0 || link >= nlink())
    throw std::invalid_argument("Model::AddBody: no link " + std::to_string(link));
  // Inertia in the link frame: X_body_link maps link coordinates to body coordinates.
  const Matrix6d I_B = SpatialInertia(mass, com_B, I_com_B);
  link_inertia[link] += X_body_link.InertiaToParent(I_B);
  const Eigen::Vector3d com_L = X_body_link.R() * com_B + X_body_link.r;
  const double m = link_mass[link] + mass;
  link_com[link] = m > 0 ? ((link_mass[link] * link_com[link]) + mass * com_L) / m : com_L;
  link_mass[link] = m;
  link_body[link] = nbody();
  body_name.push_back(name);
  body_path.push_back(name);
  body_system.emplace_back();
  body_loc.push_back({});
  body_link.push_back(link);
  body_X_link.push_back(X_body_link);
  body_mass.push_back(mass);
  body_com.push_back(com_B);
  body_inertia.push_back(I_com_B);
  return nbody() - 1;
}

Eigen::VectorXd Model::NeutralPositions() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq);
  for (LinkIndex i = 0; i < nlink(); ++i) {
    if (link_primitive[i] == Primitive::kSpherical) q[link_q[i]] = 1.0;
    if (link_primitive[i] == Primitive::kFree) q[link_q[i] + 3] = 1.0;
  }
  return q;
}

void Model::ResetInitialState() {
  q0 = NeutralPositions();
  v0 = Eigen::VectorXd::Zero(nv);
  joint_locked0.assign(joint_name.size(), false);
}

BodyIndex ParentBodyOfJoint(const Model& m, JointIndex j) {
  LinkIndex l = m.link_parent[m.joint_first_link[j]];
  while (l != kWorld && m.link_body[l] < 0) l = m.link_parent[l];
  return l == kWorld ? BodyIndex{-1} : m.link_body[l];
}

State MakeInitialState(const Model& model) {
  State s;
  s.q = model.q0;
  s.v = model.v0;
  s.locked = model.joint_locked0;
  if (static_cast<int>(s.locked.size()) < model.njoint()) s.locked.resize(model.njoint(), false);
  // A locked joint starts at rest, whatever INITIAL.JOINT_VEL gives it (the kinematics
  // ignores the velocities of locked joints; the state says so too).
  if (s.v.size() == model.nv) ZeroLockedVelocities(model, s.locked, s.v);
  s.time = model.time_start;
  s.hysteresis.assign(model.nhysteresis, HysteresisState{});
  const size_t nsw = model.switches.size();
  s.switch_on.assign(nsw, false);
  s.switch_armed.assign(nsw, std::numeric_limits<double>::quiet_NaN());
  s.port_count.assign(nsw, 0);
  // Offsets of INITIAL_TYPE="CORRECT" start unknown (NaN) and are set on first evaluation.
  s.contact_offset.assign(model.contact_pairs.size(), std::numeric_limits<double>::quiet_NaN());
  s.restraint_scale_rotational.assign(model.restraints.size(), 1.0);
  s.restraint_scale_translational.assign(model.restraints.size(), 1.0);
  return s;
}

}  // namespace manikin::sim
