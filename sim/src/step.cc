// The step of a run (step.h) and the sensor and switch logic
// (docs/theory/dynamics.md, "Sensors and switches" and "Energy").

#include "manikin/sim/step.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <utility>

#include "manikin/core/rotation.h"
#include "manikin/sim/integrate.h"

namespace manikin::sim {

namespace {

bool HasVaryingField(const Model& m) {
  for (const AccelerationField& f : m.fields) {
    if (f.function[0] || f.function[1] || f.function[2]) return true;
  }
  return false;
}

// A sensor's component of a vector: x, y, z (0..2), the resultant (3) or the transverse
// resultant sqrt(x^2 + y^2) (4).
double Pick(const Eigen::Vector3d& v, int component) {
  if (component == 3) return v.norm();
  if (component == 4) return std::hypot(v.x(), v.y());
  return v[component];
}

// Whether every entry is finite, in one pass of integer operations that the compiler
// vectorises: a double is infinite or NaN exactly when its exponent bits are all set.
// (Eigen's allFinite stops at the first entry that is not and runs several times longer on
// the model's 200 coordinates, three times a step.)
bool AllFinite(const Eigen::VectorXd& x) {
  constexpr uint64_t kExponent = 0x7ff0000000000000ULL;
  uint64_t bad = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    bad |= (std::bit_cast<uint64_t>(x[i]) & kExponent) == kExponent;
  return bad == 0;
}

// Prescribed positions and velocities at time t override the integrated ones (accelerations
// are prescribed through the dynamics).
void ApplyPrescribedVelocities(const Model& m, double t, State& s) {
  for (const PrescribedMotion& p : m.prescribed) {
    if (s.locked[m.link_joint[p.link]]) continue;
    if (p.kind == 0) s.v[m.link_v[p.link]] = p.function.Slope(t);
    if (p.kind == 1) s.v[m.link_v[p.link]] = p.function.Evaluate(t);
  }
}

void ApplyPrescribedPositions(const Model& m, double t, State& s) {
  for (const PrescribedMotion& p : m.prescribed) {
    if (p.kind == 0 && !s.locked[m.link_joint[p.link]])
      s.q[m.link_q[p.link]] = p.function.Evaluate(t);
  }
}

}  // namespace

void CalcDynamics(const Model& m, const State& s, Data& d) {
  ForwardKinematics(m, s, d.kin);
  // The composite bodies first: the restraints within one are evaluated once (forces.h).
  UpdateComposites(m, s, d.kin, d.aba);
  ElementLoads& L = d.loads;
  L.f_ext.assign(m.nlink(), Vector6d::Zero());
  L.tau.setZero(m.nv);
  L.hysteresis = s.hysteresis;
  L.dissipation_power = 0.0;
  L.gimbal_guarded.clear();
  L.gimbal_guarded.reserve(m.restraints.size());  // never grown by a step
  CalcRestraintLoads(m, s, d.kin, L, d.aba.merge_locked ? &d.aba : nullptr);
  CalcContactLoads(m, s, d.kin, L, d.contact_cache, d.aba.merge_locked ? &d.aba : nullptr);
  if (!m.fe_contact_pairs.empty()) CalcFeContactLoads(m, s, d.kin, L);
  CalcFieldForces(m, d.kin, s.time, d.f_field);
  d.f_total.resize(m.nlink());
  for (LinkIndex i = 0; i < m.nlink(); ++i) d.f_total[i] = d.f_field[i] + L.f_ext[i];
  // The joint wrenches of roots are formed when a sensor or an output asks (JointWrench).
  ForwardDynamics(m, s, d.kin, L.tau, d.f_total, d.aba, d.qdd, &d.a_link, &d.f_joint,
                  /*every_wrench=*/false);
  CalcSensors(m, s, d);
}

Vector6d JointWrench(const Model& m, const Data& d, LinkIndex i) {
  const AbaWorkspace& ws = d.aba;
  const LinkIndex p = m.link_parent[i];
  if (ws.member[i] || (p != kWorld && ws.member[p])) return d.f_joint[i];
  return ws.IA[i] * d.a_link[i] + ws.pA[i];
}

Vector6d CalcJointConstraintLoad(const Model& m, const State& s, const Data& d, JointIndex j,
                                 bool child_side) {
  const LinkIndex first = m.joint_first_link[j];
  const LinkIndex last = first + m.joint_nlinks[j] - 1;
  Vector6d f = JointWrench(m, d, last);
  if (!s.locked[j]) {
    // Remove what the free directions of the joint's primitives carry (the applied
    // generalised forces), each carried to the last link's frame.
    for (LinkIndex k = first; k <= last; ++k) {
      const int nv = PrimitiveNv(m.link_primitive[k]);
      if (nv == 0) continue;
      const MotionSubspace S = PrimitiveSubspace(m.link_primitive[k]);
      Vector6d free = S * (S.transpose() * JointWrench(m, d, k));
      for (LinkIndex l = k + 1; l <= last; ++l) free = d.kin.X_link_parent[l].Force(free);
      f -= free;
    }
  }
  if (child_side) return f;
  // The reaction on the parent, in joint frame 1's axes (moment still about J2's origin).
  const LinkIndex parent = m.link_parent[first];
  const Eigen::Matrix3d R_WJ1 =
      (parent == kWorld ? Eigen::Matrix3d::Identity() : d.kin.X_link_world[parent].R()) *
      m.link_X_tree[first].R();
  const Eigen::Matrix3d R_J1J2 = R_WJ1.transpose() * d.kin.X_link_world[last].R();
  Vector6d out;
  out.head<3>() = -(R_J1J2 * f.head<3>());
  out.tail<3>() = -(R_J1J2 * f.tail<3>());
  return out;
}

double CalcJointConstraintSignal(const Sensor& sn, const Vector6d& f) {
  return Pick(sn.torque ? Eigen::Vector3d(f.head<3>()) : Eigen::Vector3d(f.tail<3>()),
              sn.component);
}

double CalcSensorValue(const Model& m, const State& s, const Data& d, const Sensor& sn) {
  switch (sn.kind) {
    case SensorKind::kJointConstraint:
      return CalcJointConstraintSignal(sn,
                                       CalcJointConstraintLoad(m, s, d, sn.joint, sn.child_side));
    case SensorKind::kBody: {
      const FrameMotion fm = CalcFrameMotion(d.kin, sn.frame1);
      if (sn.body_signal == BodySignal::kAngPos) {
        if (sn.component == 3) return Eigen::AngleAxisd(fm.R_WF).angle();
        const std::array<double, 3> a = SuccessiveAngles(fm.R_WF, {0, 1, 2});
        return a[sn.component];
      }
      Eigen::Vector3d alpha_W = Eigen::Vector3d::Zero(), acc_W = Eigen::Vector3d::Zero();
      if (sn.frame1.link != kWorld) {
        // Classical accelerations from the spatial ones: a_P = a_s + w x v_O + alpha x p + w x (w x
        // p).
        const LinkIndex l = sn.frame1.link;
        const Vector6d& a = d.a_link[l];
        const Vector6d& v = d.kin.v_link[l];
        const Eigen::Vector3d w = v.head<3>(), p = sn.frame1.p_LoFo_L;
        const Eigen::Vector3d acc_L =
            a.tail<3>() + w.cross(v.tail<3>()) + a.head<3>().cross(p) + w.cross(w.cross(p));
        const Eigen::Matrix3d R_WL = d.kin.X_link_world[l].R();
        acc_W = R_WL * acc_L;
        alpha_W = R_WL * a.head<3>();
        if (sn.correct_fields) {
          for (const AccelerationField& field : m.fields) {
            if (!field.on_link[l]) continue;
            const Eigen::Vector3d a_field = field.At(s.time);
            acc_W.x() -= a_field.x();
            acc_W.y() -= a_field.y();
          }
        }
      }
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      switch (sn.body_signal) {
        case BodySignal::kLinPos:
          x = fm.p_WoFo_W;
          break;
        case BodySignal::kLinDisp:
          x = fm.p_WoFo_W - sn.initial_position_W;
          break;
        case BodySignal::kLinVel:
          x = fm.v_WFo_W;
          break;
        case BodySignal::kLinAcc:
          x = acc_W;
          break;
        case BodySignal::kAngVel:
          x = fm.w_WF_W;
          break;
        case BodySignal::kAngAcc:
          x = alpha_W;
          break;
        case BodySignal::kAngPos:
          break;
      }
      if (sn.axes == 1) x = fm.R_WF.transpose() * x;
      if (sn.axes == 2) x = CalcFrameMotion(d.kin, sn.frame2).R_WF.transpose() * x;
      return Pick(x, sn.component);
    }
    case SensorKind::kBodyRel: {
      const FrameMotion a = CalcFrameMotion(d.kin, sn.frame1),
                        b = CalcFrameMotion(d.kin, sn.frame2);
      const Eigen::Vector3d r = b.p_WoFo_W - a.p_WoFo_W, rv = b.v_WFo_W - a.v_WFo_W;
      switch (sn.rel_signal) {
        case RelSignal::kDist:
          return r.norm();
        case RelSignal::kDistVel:
          return r.norm() > 0 ? r.dot(rv) / r.norm() : 0.0;
        case RelSignal::kRelPos:
          return Pick(r, sn.component);
        case RelSignal::kRelVel:
          return Pick(rv, sn.component);
      }
      return 0.0;
    }
  }
  return 0.0;
}

void CalcSensors(const Model& m, const State& s, Data& d) {
  d.sensor.resize(m.sensors.size());
  // The fracture sensors come in groups on one joint and side (a torque and a force
  // component each): their joint's constraint wrench is computed once per group.
  JointIndex joint = -1;
  bool child_side = false;
  Vector6d f = Vector6d::Zero();
  for (size_t i = 0; i < m.sensors.size(); ++i) {
    const Sensor& sn = m.sensors[i];
    if (sn.kind != SensorKind::kJointConstraint) {
      d.sensor[i] = CalcSensorValue(m, s, d, sn);
      continue;
    }
    if (sn.joint != joint || sn.child_side != child_side) {
      joint = sn.joint;
      child_side = sn.child_side;
      f = CalcJointConstraintLoad(m, s, d, joint, child_side);
    }
    d.sensor[i] = CalcJointConstraintSignal(sn, f);
  }
}

std::vector<JointIndex> UpdateSwitches(const Model& m, State& s, const Data& d) {
  const int n = static_cast<int>(m.switches.size());
  // Time and sensor switches latch; logic and multi-port switches follow their inputs.
  // Passes repeat until nothing changes, so chains of switches settle within one step.
  for (int pass = 0; pass <= n; ++pass) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      const Switch& sw = m.switches[i];
      bool on = s.switch_on[i];
      switch (sw.kind) {
        case SwitchKind::kTime:
          on = on || s.time >= sw.time;
          break;
        case SwitchKind::kSensor: {
          if (on) break;
          const double value = d.sensor[sw.sensor];
          const bool hit = sw.greater_equal ? value >= sw.level : value <= sw.level;
          if (hit && std::isnan(s.switch_armed[i])) s.switch_armed[i] = s.time;
          on = !std::isnan(s.switch_armed[i]) && s.time >= s.switch_armed[i] + sw.delay;
          break;
        }
        case SwitchKind::kLogic: {
          bool stack[64];
          int top = 0;
          for (const LogicToken& t : sw.logic) {
            if (t.op == LogicToken::kSwitch) {
              if (top < 64) stack[top++] = s.switch_on[t.sw];
            } else if (t.op == LogicToken::kNot) {
              if (top >= 1) stack[top - 1] = !stack[top - 1];
            } else if (top >= 2) {
              const bool b = stack[--top];
              stack[top - 1] =
                  t.op == LogicToken::kAnd ? (stack[top - 1] && b) : (stack[top - 1] || b);
            }
          }
          on = top == 1 && stack[0];
          break;
        }
        case SwitchKind::kMultiPort: {
          int& count = s.port_count[i];
          while (count < static_cast<int>(sw.ports.size()) && s.switch_on[sw.ports[count]]) ++count;
          on = count % 2 == 1;
          break;
        }
      }
      if (on != s.switch_on[i]) {
        s.switch_on[i] = on;
        changed = true;
      }
    }
    if (!changed) break;
  }
  // STATE.JOINT: unlock (once; a fractured joint stays free).
  std::vector<JointIndex> unlocked;
  for (const JointStateChange& c : m.joint_state_changes) {
    if (!s.switch_on[c.sw]) continue;
    for (JointIndex j : c.joints) {
      if (!s.locked[j]) continue;
      s.locked[j] = false;
      unlocked.push_back(j);
      if (!c.stiffness_scale_rotational && !c.stiffness_scale_translational) continue;
      // The restraints acting across the joint: on its coordinates, or between its two bodies.
      const BodyIndex parent = ParentBodyOfJoint(m, j), child = m.joint_child_body[j];
      for (size_t r = 0; r < m.restraints.size(); ++r) {
        const Restraint& rs = m.restraints[r];
        const BodyIndex b1 = rs.frame1.body, b2 = rs.frame2.body;
        const bool across =
            rs.joint == j ||
            (rs.joint < 0 && ((b1 == parent && b2 == child) || (b1 == child && b2 == parent)));
        if (!across) continue;
        if (c.stiffness_scale_rotational)
          s.restraint_scale_rotational[r] = *c.stiffness_scale_rotational;
        if (c.stiffness_scale_translational)
          s.restraint_scale_translational[r] = *c.stiffness_scale_translational;
      }
    }
  }
  return unlocked;
}

Energy CalcEnergy(const Model& m, const Data& d) {
  return {KineticEnergy(m, d.kin), FieldPotentialEnergy(m, d.kin)};
}

namespace {

// Describes a failed step: the time, the element with the largest power with its deck
// location (DescribeEnergyCarriers), then the first non-finite restraint load or joint
// acceleration of the evaluation `d`. `stage` is the RK4 stage (2..4) that failed, or 0.
std::string DescribeBlowUp(const Model& m, const Data& d, double t, int stage) {
  std::ostringstream out;
  out << "the solution became non-finite at t = " << t << " s";
  if (stage > 0) out << " (RUNGE_KUTTA stage " << stage << ")";
  SourceLoc lead;
  out << DescribeEnergyCarriers(m, d, &lead);
  const bool components = d.loads.component.size() == m.restraint_components.size();
  for (size_t r = 0; r < m.restraints.size() && components; ++r) {
    const Restraint& rs = m.restraints[r];
    for (int k = rs.first_component; k < rs.first_component + rs.ncomponents; ++k) {
      const ComponentResult& c = d.loads.component[k];
      if (std::isfinite(c.load.total) && std::isfinite(c.deflection)) continue;
      const SourceLoc& loc = m.restraint_loc[r];
      if (loc.file == lead.file && loc.line == lead.line)
        out << "; its load is ";
      else
        out << "; restraint '" << m.restraint_name[r] << "' (" << FormatLoc(loc) << ") has load ";
      out << c.load.total << " at deflection " << c.deflection;
      return out.str();
    }
  }
  for (LinkIndex i = 0; i < m.nlink() && d.qdd.size() == m.nv; ++i) {
    const int nv = PrimitiveNv(m.link_primitive[i]);
    if (nv && !d.qdd.segment(m.link_v[i], nv).allFinite()) {
      const JointIndex j = m.link_joint[i];
      out << "; the acceleration of joint '" << m.joint_name[j] << "' ("
          << FormatLoc(m.joint_loc[j]) << ") moving body '" << m.body_name[m.joint_child_body[j]]
          << "' is not finite";
      break;
    }
  }
  return out.str();
}

}  // namespace

std::string DescribeEnergyCarriers(const Model& m, const Data& d, SourceLoc* largest_power) {
  auto body = [&](BodyIndex b) {
    return b < 0 ? std::string("the reference space") : "'" + m.body_name[b] + "'";
  };
  auto surface = [&](int sf) {
    const BodyIndex b = m.surfaces[sf].frame.body;
    return "'" + m.surfaces[sf].name + "' of " + (b < 0 ? "" : "body ") + body(b);
  };
  auto flow = [](double power) {
    std::ostringstream o;
    o << "power " << std::abs(power) << " W " << (power >= 0.0 ? "into" : "out of")
      << " the bodies";
    return o.str();
  };
  // The restraint component with the largest power |load x rate|.
  int best_r = -1;
  double best_power = 0.0, best_load = 0.0, best_flow = 0.0;
  for (size_t r = 0;
       r < m.restraints.size() && d.loads.component.size() == m.restraint_components.size(); ++r) {
    const Restraint& rs = m.restraints[r];
    for (int k = rs.first_component; k < rs.first_component + rs.ncomponents; ++k) {
      const ComponentResult& c = d.loads.component[k];
      const double power = std::abs(c.load.total * c.rate);
      if (power > best_power || !std::isfinite(power)) {
        best_r = static_cast<int>(r), best_power = power, best_load = c.load.total,
        best_flow = -c.load.total * c.rate;
        if (!std::isfinite(power)) break;
      }
    }
  }
  std::string restraint;
  if (best_r >= 0) {
    const Restraint& r = m.restraints[best_r];
    BodyIndex b1 = r.frame1.body, b2 = r.frame2.body;
    if (r.joint >= 0) b1 = ParentBodyOfJoint(m, r.joint), b2 = m.joint_child_body[r.joint];
    std::ostringstream o;
    o << "'" << m.restraint_name[best_r] << "' (" << FormatLoc(m.restraint_loc[best_r])
      << ") between " << body(b1) << " and " << body(b2) << ": load " << best_load;
    restraint = o.str();
  }
  // The contact with the largest power |sum of its pairs' power|, and its strongest pair.
  int power_c = -1, power_pair = -1;
  double power_best = 0.0, power_flow = 0.0;
  for (size_t c = 0;
       c < m.contacts.size() && d.loads.contact_pair_power.size() == m.contact_pairs.size(); ++c) {
    const Contact& ct = m.contacts[c];
    double sum = 0.0, pair_best = -1.0;
    int pair = -1;
    for (int p = ct.first_pair; p < ct.first_pair + ct.npairs; ++p) {
      const double pp = d.loads.contact_pair_power[p];
      sum += pp;
      if (std::abs(pp) > pair_best || !std::isfinite(pp)) pair = p, pair_best = std::abs(pp);
    }
    if (std::abs(sum) > power_best || !std::isfinite(sum)) {
      power_c = static_cast<int>(c), power_pair = pair, power_best = std::abs(sum),
      power_flow = sum;
    }
  }
  std::ostringstream out;
  // The element with the largest power leads, with where it is written.
  const bool contact_leads =
      power_c >= 0 && (best_r < 0 || power_best > best_power || !std::isfinite(power_best));
  if (contact_leads) {
    const Contact& ct = m.contacts[power_c];
    const ContactPair& cp = m.contact_pairs[power_pair];
    out << "; the element with the largest power is the contact '" << ct.name << "' ("
        << FormatLoc(ct.loc) << "), " << surface(cp.master()) << " against " << surface(cp.slave())
        << ": " << flow(power_flow) << ", force " << d.loads.contact_force[power_c].norm() << " N";
    if (largest_power) *largest_power = ct.loc;
    if (best_r >= 0) {
      out << "; the restraint with the largest power is " << restraint << ", power " << best_power
          << " W";
    }
  } else {
    if (best_r >= 0) {
      out << "; the element with the largest power is the restraint " << restraint << ", "
          << flow(best_flow);
      if (largest_power) *largest_power = m.restraint_loc[best_r];
    }
    // The contact with the largest force.
    int best_c = -1;
    double best_force = 0.0;
    for (size_t c = 0; c < m.contacts.size() && c < d.loads.contact_force.size(); ++c) {
      const double f = d.loads.contact_force[c].norm();
      if (f > best_force || !std::isfinite(f)) best_c = static_cast<int>(c), best_force = f;
    }
    if (best_c >= 0) {
      out << "; the contact with the largest force is '" << m.contacts[best_c].name << "' ("
          << FormatLoc(m.contacts[best_c].loc) << "): " << best_force << " N";
    }
  }
  // The body with the most kinetic energy.
  BodyIndex fastest = -1;
  double best_kinetic = 0.0;
  for (LinkIndex i = 0; i < m.nlink() && i < static_cast<int>(d.kin.v_link.size()); ++i) {
    if (m.link_body[i] < 0) continue;
    const double T = 0.5 * d.kin.v_link[i].dot(m.link_inertia[i] * d.kin.v_link[i]);
    if (T > best_kinetic || !std::isfinite(T)) fastest = m.link_body[i], best_kinetic = T;
  }
  if (fastest >= 0)
    out << "; the body with the most kinetic energy is " << body(fastest) << " (" << best_kinetic
        << " J)";
  return out.str();
}

std::vector<JointIndex> BeginStep(const Model& m, State& s, Data& d) {
  CalcDynamics(m, s, d);
  if (m.switches.empty()) return {};
  // A joint a switch unlocked is evaluated again, free, before the step is taken.
  std::vector<JointIndex> released = UpdateSwitches(m, s, d);
  if (!released.empty()) CalcDynamics(m, s, d);
  return released;
}

std::string Step(const Model& m, State& s, Data& d) {
  BeginStep(m, s, d);
  return FinishStep(m, s, d);
}

namespace {

// The generalised loads of the energy balance at the step's start: the element loads, the
// time-varying field parts and the loads that drive prescribed coordinates (what the
// joint transmits along its axis beyond the applied generalised force).
void CalcBalanceLoads(const Model& m, const State& s, Data& d, bool varying) {
  IntegratorWorkspace& w = d.integrator;
  GeneralisedForces(m, s, d.kin, d.loads.f_ext, w.Q_el, w.subtree);
  w.Q_el += d.loads.tau;
  if (varying) {
    CalcFieldForces(m, d.kin, s.time, w.f_varying, /*varying_only=*/true);
    GeneralisedForces(m, s, d.kin, w.f_varying, w.Q_field, w.subtree);
  }
  w.Q_presc.clear();
  w.Q_presc.reserve(m.prescribed.size());
  for (const PrescribedMotion& p : m.prescribed) {
    if (s.locked[m.link_joint[p.link]]) continue;
    const int iv = m.link_v[p.link];
    w.Q_presc.emplace_back(
        iv, PrimitiveSubspace(m.link_primitive[p.link]).col(0).dot(JointWrench(m, d, p.link)) -
                d.loads.tau[iv]);
  }
}

// INT_MTH="EULER": semi-implicit Euler, v first, then q with the new v.
void IntegrateEuler(const Model& m, State& s, const Data& d, double t0) {
  const double dt = m.time_step;
  s.v += dt * d.qdd;
  ZeroLockedVelocities(m, s.locked, s.v);
  ApplyPrescribedVelocities(m, t0 + dt, s);
  IntegratePositions(m, s.v, dt, s.q);
  ApplyPrescribedPositions(m, t0 + dt, s);
}

// INT_MTH="RUNGE_KUTTA": classical RK4 on (q, v). Stage 1 is the evaluation of BeginStep
// in `d`; stages 2 to 4 are evaluated in the persistent stage Data (its contact cache warm
// from the last step), so that `d` keeps describing the step's start. Every stage is
// checked: a non-finite stage state or acceleration stops the step with the report of
// DescribeBlowUp. Returns "" when the step is sound.
std::string IntegrateRungeKutta4(const Model& m, State& s, Data& d, double t0) {
  const double dt = m.time_step;
  IntegratorWorkspace& w = d.integrator;
  Data& stage = d.rk4_stage.Get();
  stage.aba.merge_locked = d.aba.merge_locked;
  w.s0 = s;
  w.stage = s;
  PositionDerivative(m, s.q, s.v, w.dq[0]);
  w.dv[0] = d.qdd;
  ZeroLockedVelocities(m, s.locked, w.dv[0]);
  const double h[3] = {0.5 * dt, 0.5 * dt, dt};
  for (int k = 1; k < 4; ++k) {
    State& x = w.stage;
    x.q = w.s0.q + h[k - 1] * w.dq[k - 1];
    NormalizeQuaternions(m, x.q);
    x.v = w.s0.v + h[k - 1] * w.dv[k - 1];
    x.time = t0 + h[k - 1];
    const Data& last = k == 1 ? d : stage;
    if (!AllFinite(x.q) || !AllFinite(x.v)) return DescribeBlowUp(m, last, x.time, k + 1);
    CalcDynamics(m, x, stage);
    if (!AllFinite(stage.qdd)) return DescribeBlowUp(m, stage, x.time, k + 1);
    w.dv[k] = stage.qdd;
    ZeroLockedVelocities(m, x.locked, w.dv[k]);
    PositionDerivative(m, x.q, x.v, w.dq[k]);
  }
  s.q = w.s0.q + dt / 6.0 * (w.dq[0] + 2 * w.dq[1] + 2 * w.dq[2] + w.dq[3]);
  s.v = w.s0.v + dt / 6.0 * (w.dv[0] + 2 * w.dv[1] + 2 * w.dv[2] + w.dv[3]);
  NormalizeQuaternions(m, s.q);
  ZeroLockedVelocities(m, s.locked, s.v);
  ApplyPrescribedVelocities(m, t0 + dt, s);
  ApplyPrescribedPositions(m, t0 + dt, s);
  return "";
}

// Work of the loads over the step at the mean velocity (exact for the kinetic energy
// change of semi-implicit Euler at constant mass matrix).
void AccumulateWork(const Model& m, State& s, Data& d, bool varying, double dissipation) {
  const double dt = m.time_step;
  IntegratorWorkspace& w = d.integrator;
  w.v_mean = 0.5 * (w.v_old + s.v);
  s.work_elements += dt * w.Q_el.dot(w.v_mean);
  if (varying) {
    const double work = dt * w.Q_field.dot(w.v_mean);
    s.work_fields += work;
    s.work_external_gross += std::abs(work);
  }
  s.work_dissipated += dt * dissipation;
  for (const auto& [iv, Q] : w.Q_presc) {
    const double work = dt * Q * w.v_mean[iv];
    s.work_prescribed += work;
    s.work_external_gross += std::abs(work);
  }
}

// The report of a pair that went through the other solid (ContactLoads' deep_pair).
std::string DescribeDeepPair(const Model& m, int pair, double t) {
  const ContactPair& p = m.contact_pairs[pair];
  const Contact& c = m.contacts[p.contact];
  auto body = [&](int sf) {
    const int b = m.surfaces[sf].frame.body;
    return b < 0 ? std::string("the reference space") : "body '" + m.body_name[b] + "'";
  };
  std::ostringstream out;
  out << "unbounded penetration at t = " << t << " s: contact '" << c.name << "' ("
      << FormatLoc(c.loc) << "), surface '" << m.surfaces[p.surface_a].name << "' of "
      << body(p.surface_a) << " against '" << m.surfaces[p.surface_b].name << "' of "
      << body(p.surface_b)
      << " penetrates deeper than the thinner solid is thick (one passed through the other)";
  return out.str();
}

}  // namespace

std::string FinishStep(const Model& m, State& s, Data& d) {
  const double t0 = s.time;
  const bool varying = HasVaryingField(m);
  CalcBalanceLoads(m, s, d, varying);
  d.integrator.v_old = s.v;
  const int deep_pair = d.loads.deep_pair;
  const double dissipation = d.loads.dissipation_power;

  if (!m.runge_kutta) {
    if (!AllFinite(d.qdd)) return DescribeBlowUp(m, d, t0, 0);
    IntegrateEuler(m, s, d, t0);
  } else if (std::string err = IntegrateRungeKutta4(m, s, d, t0); !err.empty()) {
    return err;
  }
  s.time = t0 + m.time_step;
  AccumulateWork(m, s, d, varying, dissipation);
  // The element states of the evaluation at the step's start (RK4 stages work on their
  // own Data, so `d` still holds it). Swapped, not copied: the next evaluation starts by
  // copying the committed states back into d.loads, and nothing reads d.loads' old states
  // in between.
  s.hysteresis.swap(d.loads.hysteresis);
  s.contact_offset.swap(d.loads.contact_offset);

  if (deep_pair >= 0) return DescribeDeepPair(m, deep_pair, t0);
  if (!AllFinite(s.q) || !AllFinite(s.v)) return DescribeBlowUp(m, d, t0, 0);
  return "";
}

// ---- StageData: a deep-copying owner of one Data.

StageData::StageData() = default;
StageData::~StageData() = default;
StageData::StageData(const StageData& o)
    : data_(o.data_ ? std::make_unique<Data>(*o.data_) : nullptr) {}
StageData& StageData::operator=(const StageData& o) {
  if (this == &o) return *this;
  if (!o.data_) {
    data_.reset();
  } else if (data_) {
    *data_ = *o.data_;
  } else {
    data_ = std::make_unique<Data>(*o.data_);
  }
  return *this;
}
StageData::StageData(StageData&&) noexcept = default;
StageData& StageData::operator=(StageData&&) noexcept = default;
Data& StageData::Get() {
  if (!data_) data_ = std::make_unique<Data>();
  return *data_;
}

}  // namespace manikin::sim
