#include "manikin/sim/summary.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "manikin/sim/dynamics.h"

namespace manikin::sim {

ModelSummary CalcModelSummary(const Model& m) {
  ModelSummary out;
  const State s = MakeInitialState(m);
  Kinematics kin;
  ForwardKinematics(m, s, kin);

  // Bodies: pose from the link, centre and inertia from the body frame.
  std::map<std::string, size_t> system_of;
  auto system = [&](const std::string& name) -> SystemSummary& {
    const auto [it, added] = system_of.emplace(name, out.systems.size());
    if (added) out.systems.push_back({name});
    return out.systems[it->second];
  };
  for (BodyIndex b = 0; b < m.nbody(); ++b) {
    const SpatialTransform X_BW = m.body_X_link[b] * kin.X_link_world[m.body_link[b]];
    BodySummary x;
    x.name = m.body_name[b];
    x.system = m.body_system[b];
    x.mass = m.body_mass[b];
    x.cog_W = X_BW.r + X_BW.R() * m.body_com[b];
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.body_inertia[b],
                                                             Eigen::EigenvaluesOnly);
    for (int k = 0; k < 3; ++k) x.principal[k] = eig.eigenvalues()[k];
    for (SystemSummary* sys : {&system(x.system), &out.total}) {
      sys->nbody += 1;
      sys->mass += x.mass;
      sys->cog_W += x.mass * x.cog_W;
    }
    out.bodies.push_back(std::move(x));
  }
  for (SystemSummary& sys : out.systems) {
    if (sys.mass > 0) sys.cog_W /= sys.mass;
  }
  if (out.total.mass > 0) out.total.cog_W /= out.total.mass;

  // Joints: per type (in the order first met), per system of the child body.
  for (JointIndex j = 0; j < m.njoint(); ++j) {
    auto type = std::find_if(out.joints_by_type.begin(), out.joints_by_type.end(),
                             [&](const auto& t) { return t.first == m.joint_type[j]; });
    if (type == out.joints_by_type.end())
      type = out.joints_by_type.insert(type, {m.joint_type[j], 0});
    type->second += 1;
    const int ndof = m.joint_ndof[j];
    out.total.njoint += 1;
    out.total.ndof += ndof;
    if (m.joint_locked0[j]) out.nlocked += 1;
    const BodyIndex child = m.joint_child_body[j];
    if (child >= 0) {
      SystemSummary& sys = system(m.body_system[child]);
      sys.njoint += 1;
      sys.ndof += ndof;
    }
  }

  for (const Contact& c : m.contacts) {
    out.contacts.push_back({c.name, c.npairs});
    out.npairs += c.npairs;
  }
  return out;
}

namespace {

std::string Fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string Sci(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Left-aligned in `width` characters.
std::string Pad(const std::string& s, size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}
// Right-aligned.
std::string RPad(const std::string& s, size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

}  // namespace

std::string FormatModelSummary(const ModelSummary& x) {
  std::ostringstream o;
  size_t wname = 4, wsys = 6;
  for (const BodySummary& b : x.bodies)
    wname = std::max(wname, b.name.size()), wsys = std::max(wsys, b.system.size());
  for (const SystemSummary& s : x.systems) wsys = std::max(wsys, s.name.size());

  o << "bodies (" << x.bodies.size()
    << "), initial posture: mass [kg], centre of gravity in the reference space "
       "[m], principal moments of inertia about it [kg*m^2]\n";
  o << "  " << Pad("system", wsys) << "  " << Pad("body", wname) << RPad("mass", 10) << RPad("x", 9)
    << RPad("y", 9) << RPad("z", 9) << RPad("I1", 11) << RPad("I2", 11) << RPad("I3", 11) << "\n";
  for (const BodySummary& b : x.bodies) {
    o << "  " << Pad(b.system, wsys) << "  " << Pad(b.name, wname) << RPad(Fixed(b.mass, 3), 10)
      << RPad(Fixed(b.cog_W.x(), 4), 9) << RPad(Fixed(b.cog_W.y(), 4), 9)
      << RPad(Fixed(b.cog_W.z(), 4), 9) << RPad(Sci(b.principal[0]), 11)
      << RPad(Sci(b.principal[1]), 11) << RPad(Sci(b.principal[2]), 11) << "\n";
  }
  o << "\nsystems: bodies, joints, degrees of freedom, mass [kg], centre of gravity [m]\n";
  auto system_line = [&](const SystemSummary& s, const std::string& name) {
    o << "  " << Pad(name, wsys) << RPad(std::to_string(s.nbody), 7)
      << RPad(std::to_string(s.njoint), 7) << RPad(std::to_string(s.ndof), 6)
      << RPad(Fixed(s.mass, 3), 11) << RPad(Fixed(s.cog_W.x(), 4), 9)
      << RPad(Fixed(s.cog_W.y(), 4), 9) << RPad(Fixed(s.cog_W.z(), 4), 9) << "\n";
  };
  o << "  " << Pad("system", wsys) << RPad("bodies", 7) << RPad("joints", 7) << RPad("dof", 6)
    << RPad("mass", 11) << RPad("x", 9) << RPad("y", 9) << RPad("z", 9) << "\n";
  for (const SystemSummary& s : x.systems) system_line(s, s.name);
  system_line(x.total, "total");

  o << "\njoints: " << x.total.njoint << " with " << x.total.ndof << " degrees of freedom, "
    << x.nlocked << " locked at the start";
  for (size_t k = 0; k < x.joints_by_type.size(); ++k) {
    o << (k ? ", " : ": ") << JointTypeName(x.joints_by_type[k].first) << " "
      << x.joints_by_type[k].second;
  }
  o << "\n";

  o << "\ncontacts: " << x.contacts.size() << " with " << x.npairs << " candidate surface pairs\n";
  size_t wc = 7;
  for (const ContactSummary& c : x.contacts) wc = std::max(wc, c.name.size());
  for (const ContactSummary& c : x.contacts) {
    o << "  " << Pad(c.name, wc) << RPad(std::to_string(c.npairs), 6) << " pair"
      << (c.npairs == 1 ? "" : "s") << "\n";
  }
  return o.str();
}

}  // namespace manikin::sim
