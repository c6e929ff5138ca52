// The compile-time stability check of the restraints against the time step
// (docs/theory/dynamics.md, "Stability of the time step").
//
// Semi-implicit Euler is stable for an undamped oscillator of stiffness k and mass m when
// w dt < 2, w = sqrt(k / m), i.e. k < 4 m / dt^2; a damper of coefficient c alone is
// stable when c dt / m < 2. Each restraint component acts on one coordinate whose
// effective mass at the initial posture is m_eff = 1 / (J H^-1 J^T), J the row that maps
// generalised velocities to the coordinate's rate and H the joint-space inertia. Its
// stiffness is the steepest slope of the load function (or HYS_SLOPE, which unloading
// follows), its damping DAMP_COEF times the largest amplification plus the steepest slope
// of the damping-velocity function plus the friction load over its regularisation speed.

#include <cmath>
#include <sstream>

#include "manikin/sim/compile.h"
#include "manikin/sim/dynamics.h"
#include "manikin/sim/forces.h"
#include "manikin/sim/integrate.h"

namespace manikin::sim {

namespace {

double MaxSlope(const std::optional<PiecewiseLinear>& f) {
  if (!f || f->size() < 2) return 0.0;
  double s = 0.0;
  const std::vector<double>& x = f->x();
  const std::vector<double>& y = f->y();
  for (size_t i = 0; i + 1 < x.size(); ++i)
    s = std::max(s, std::abs((y[i + 1] - y[i]) / (x[i + 1] - x[i])));
  return s * std::abs(f->scale().y_scale / f->scale().x_scale);
}

double MaxValue(const std::optional<PiecewiseLinear>& f, double fallback) {
  if (!f) return fallback;
  double v = 0.0;
  for (double y : f->y()) v = std::max(v, std::abs(f->scale().y_scale * y + f->scale().y_offset));
  return v;
}

std::string Num(double v) {
  std::ostringstream o;
  o.precision(3);
  o << v;
  return o.str();
}

}  // namespace

// Contacts: the effective mass of a pair is the reduced mass of the two bodies in
// translation (a body of the reference space counts as infinitely heavy); that is the mass
// a normal contact force sees when neither body is held by its joints, the most demanding
// case for the step.
void CheckContactStability(const Model& m, Diagnostics& diag) {
  const double dt = m.time_step;
  for (const Contact& c : m.contacts) {
    // The pair furthest beyond its limits (stiffness k against 4 m/dt^2, damping against 2 m/dt).
    double worst = 1.0, k_worst = 0.0, c_worst = 0.0, m_worst = 0.0;
    for (int p = c.first_pair; p < c.first_pair + c.npairs; ++p) {
      const ContactPair& cp = m.contact_pairs[p];
      double inv = 0.0;
      for (int sf : {cp.surface_a, cp.surface_b}) {
        const int b = m.surfaces[sf].frame.body;
        if (b >= 0 && m.body_mass[b] > 0) inv += 1.0 / m.body_mass[b];
      }
      if (!(inv > 0)) continue;
      const double m_eff = 1.0 / inv;
      const LoadCharacteristic& ch = m.characteristics[cp.characteristic];
      const double k =
          std::max(MaxSlope(ch.load_function),
                   ch.hysteresis_model == HysteresisModel::kNone ? 0.0 : ch.hysteresis_slope);
      const double damp =
          ch.damping_coefficient * MaxValue(ch.damping_amplification_function, 1.0) +
          c.damping_coefficient * MaxValue(c.damping_amplification, 1.0);
      const double ratio = std::max(k * dt * dt / (4.0 * m_eff), damp * dt / (2.0 * m_eff));
      if (ratio > worst) worst = ratio, k_worst = k, c_worst = damp, m_worst = m_eff;
    }
    if (m_worst == 0.0) continue;
    const double k_limit = 4.0 * m_worst / (dt * dt), c_limit = 2.0 * m_worst / dt;
    if (k_worst > k_limit) {
      diag.Warning(c.loc, "contact '" + c.name + "': stiffness " + Num(k_worst) +
                              " is beyond the stability limit " + Num(k_limit) +
                              " of the time step " + Num(dt) + " s for the reduced mass " +
                              Num(m_worst) +
                              " kg of its lightest pair; the run may become unstable");
    }
    if (c_worst > c_limit) {
      diag.Warning(c.loc, "contact '" + c.name + "': damping " + Num(c_worst) +
                              " is beyond the stability limit " + Num(c_limit) +
                              " of the time step " + Num(dt) + " s for the reduced mass " +
                              Num(m_worst) + " kg of its lightest pair");
    }
  }
}

// CONTACT.MB_FE: the nodes of a group act in parallel on their bodies, so a pair's
// stiffness and damping are the sums over its nodes (times each node's area for a STRESS
// characteristic), against the reduced mass of the surface's body and the lightest body
// that carries nodes of the group: the case of every node touching at once (a face resting
// on a plane), the most demanding one.
void CheckFeContactStability(const Model& m, Diagnostics& diag) {
  const double dt = m.time_step;
  for (const FeContactPair& p : m.fe_contact_pairs) {
    const Contact& c = m.contacts[p.contact];
    const FeGroup& g = m.fe_groups[p.group];
    const LoadCharacteristic& ch = m.characteristics[p.characteristic];
    double area = 0.0, lightest = INFINITY;
    for (int nd : g.nodes) {
      area += p.stress ? m.fe_node_area[nd] : 1.0;
      const LinkIndex l = m.fe_nodes[nd].link;
      if (l != kWorld && m.link_body[l] >= 0)
        lightest = std::min(lightest, m.body_mass[m.link_body[l]]);
    }
    double inv = std::isfinite(lightest) && lightest > 0 ? 1.0 / lightest : 0.0;
    const int b = m.surfaces[p.surface].frame.body;
    if (b >= 0 && m.body_mass[b] > 0) inv += 1.0 / m.body_mass[b];
    if (!(inv > 0)) continue;
    const double m_eff = 1.0 / inv;
    const double k =
        area * std::max(MaxSlope(ch.load_function),
                        ch.hysteresis_model == HysteresisModel::kNone ? 0.0 : ch.hysteresis_slope);
    const double damp =
        area * (ch.damping_coefficient * MaxValue(ch.damping_amplification_function, 1.0) +
                c.damping_coefficient * MaxValue(c.damping_amplification, 1.0));
    const double k_limit = 4.0 * m_eff / (dt * dt), c_limit = 2.0 * m_eff / dt;
    const std::string pair = "contact '" + c.name + "' with all " + std::to_string(g.nodes.size()) +
                             " nodes of GROUP_FE '" + g.name + "' touching '" +
                             m.surfaces[p.surface].name + "'";
    if (k > k_limit) {
      diag.Warning(c.loc, pair + ": stiffness " + Num(k) + " is beyond the stability limit " +
                              Num(k_limit) + " of the time step " + Num(dt) +
                              " s for the reduced mass " + Num(m_eff) +
                              " kg; the run may become unstable");
    }
    if (damp > c_limit) {
      diag.Warning(c.loc, pair + ": damping " + Num(damp) + " is beyond the stability limit " +
                              Num(c_limit) + " of the time step " + Num(dt) +
                              " s for the reduced mass " + Num(m_eff) + " kg");
    }
  }
}

void CheckStability(const Model& m, Diagnostics& diag) {
  CheckContactStability(m, diag);
  CheckFeContactStability(m, diag);
  if (m.restraints.empty() || m.nv == 0) return;
  State s = MakeInitialState(m);
  Kinematics kin;
  ForwardKinematics(m, s, kin);
  const Eigen::MatrixXd H = MassMatrix(m, s, kin);
  const Eigen::LDLT<Eigen::MatrixXd> H_ldlt(H);
  if (H_ldlt.info() != Eigen::Success) return;

  // J rows of every component by unit velocities (locked coordinates stay zero).
  std::vector<std::vector<Eigen::VectorXd>> J(m.restraints.size());
  for (size_t r = 0; r < m.restraints.size(); ++r) {
    J[r].assign(m.restraints[r].ncomponents, Eigen::VectorXd::Zero(m.nv));
  }
  Eigen::VectorXd locked_mask = Eigen::VectorXd::Ones(m.nv);
  ZeroLockedVelocities(m, s.locked, locked_mask);
  ElementLoads loads;
  for (int i = 0; i < m.nv; ++i) {
    if (locked_mask[i] == 0.0) continue;
    s.v.setZero();
    s.v[i] = 1.0;
    ForwardKinematics(m, s, kin);
    loads.f_ext.assign(m.nlink(), Vector6d::Zero());
    loads.tau.setZero(m.nv);
    loads.hysteresis = s.hysteresis;
    CalcRestraintLoads(m, s, kin, loads);
    for (size_t r = 0; r < m.restraints.size(); ++r) {
      for (int k = 0; k < m.restraints[r].ncomponents; ++k)
        J[r][k][i] = loads.component[m.restraints[r].first_component + k].rate;
    }
  }

  const double dt = m.time_step;
  for (size_t r = 0; r < m.restraints.size(); ++r) {
    const Restraint& rs = m.restraints[r];
    for (int k = 0; k < rs.ncomponents; ++k) {
      const Eigen::VectorXd& Jk = J[r][k];
      if (Jk.squaredNorm() < 1e-24) continue;  // the coordinate does not move (locked or fixed)
      const double inv_mass = Jk.dot(H_ldlt.solve(Jk));
      if (!(inv_mass > 0)) continue;
      const double m_eff = 1.0 / inv_mass;
      const LoadCharacteristic& ch =
          m.characteristics[m.restraint_components[rs.first_component + k].characteristic];
      const double stiffness =
          std::max(MaxSlope(ch.load_function),
                   ch.hysteresis_model == HysteresisModel::kNone ? 0.0 : ch.hysteresis_slope);
      const double damping =
          ch.damping_coefficient * MaxValue(ch.damping_amplification_function, 1.0) +
          MaxSlope(ch.damping_velocity_function) + ch.friction_load / ch.friction_velocity;
      const double k_limit = 4.0 * m_eff / (dt * dt), c_limit = 2.0 * m_eff / dt;
      const std::string what =
          "restraint '" + m.restraint_name[r] + "' component " + std::to_string(k + 1);
      if (stiffness > k_limit) {
        diag.Warning(m.restraint_loc[r], what + ": stiffness " + Num(stiffness) +
                                             " is beyond the stability limit " + Num(k_limit) +
                                             " of the time step " + Num(dt) +
                                             " s for its effective mass " + Num(m_eff) +
                                             " (SI units); the run may become unstable");
      }
      if (damping > c_limit) {
        diag.Warning(m.restraint_loc[r], what + ": damping " + Num(damping) +
                                             " (with friction regularisation) is beyond the "
                                             "stability limit " +
                                             Num(c_limit) + " of the time step " + Num(dt) +
                                             " s for its effective mass " + Num(m_eff) +
                                             " (SI units)");
      }
    }
  }
}

}  // namespace manikin::sim
