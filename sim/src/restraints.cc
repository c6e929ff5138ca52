// Restraint loads (docs/theory/restraints.md). Every restraint reads a few coordinates of
// the relative motion of its two frames, runs each component's characteristic, and applies
// the generalised loads -total as equal and opposite wrenches on the two links (or, for
// RESTRAINT.JOINT, as generalised forces on the joint's primitives). Each map from loads to
// wrenches is the transpose of the map from velocities to coordinate rates, so the power
// of the wrenches equals the sum of load times rate.

#include <algorithm>
#include <cmath>

#include "manikin/core/rotation.h"
#include "manikin/sim/forces.h"
#include "manikin/sim/joint_coordinates.h"

namespace manikin::sim {

FrameMotion CalcFrameMotion(const Kinematics& kin, const AttachedFrame& f) {
  FrameMotion m;
  if (f.link == kWorld) {
    m.R_WF = f.R_LF;
    m.p_WoFo_W = f.p_LoFo_L;
    return m;
  }
  const SpatialTransform& X = kin.X_link_world[f.link];
  const Eigen::Matrix3d R_WL = X.R();
  const Vector6d& v = kin.v_link[f.link];  // [w; v_Lo] in link axes
  m.R_WF = R_WL * f.R_LF;
  m.p_WoFo_W = X.r + R_WL * f.p_LoFo_L;
  m.w_WF_W = R_WL * v.head<3>();
  m.v_WFo_W = R_WL * (v.tail<3>() + v.head<3>().cross(f.p_LoFo_L));
  return m;
}

void ApplyForce(const Kinematics& kin, LinkIndex link, const Eigen::Vector3d& p_W,
                const Eigen::Vector3d& F_W, std::vector<Vector6d>& f_ext) {
  if (link == kWorld) return;
  // X.Force([p x F; F]) with the moment about the link origin taken at once,
  // p x F - r x F = (p - r) x F, without the 6-vector in between.
  const SpatialTransform& X = kin.X_link_world[link];
  Vector6d& f = f_ext[link];
  f.head<3>().noalias() += X.E * (p_W - X.r).cross(F_W);
  f.tail<3>().noalias() += X.E * F_W;
}

void ApplyTorque(const Kinematics& kin, LinkIndex link, const Eigen::Vector3d& tau_W,
                 std::vector<Vector6d>& f_ext) {
  if (link == kWorld) return;
  f_ext[link].head<3>() += kin.X_link_world[link].E * tau_W;
}

namespace {

// The smallest |det E| = |cos(phi2)| the Cardan load map uses: at 0.01 (phi2 within 0.6
// degrees of +-90) the torque stays bounded and the restraint is reported once.
constexpr double kMinCardanDet = 1e-2;

double RampFactor(const Restraint& r, double t) {
  if (!(r.ramp_end > r.ramp_start)) return 1.0;
  return std::clamp((t - r.ramp_start) / (r.ramp_end - r.ramp_start), 0.0, 1.0);
}

// Relative motion of frame 2 with respect to frame 1, in frame-1 axes.
struct Relative {
  FrameMotion m1, m2;
  Eigen::Matrix3d R_12;
  Eigen::Vector3d d_1, d_dot_1, w_12_1;
};

void CalcRelative(const Kinematics& kin, const Restraint& r, Relative& rel) {
  rel.m1 = CalcFrameMotion(kin, r.frame1);
  rel.m2 = CalcFrameMotion(kin, r.frame2);
  const Eigen::Matrix3d R1T = rel.m1.R_WF.transpose();
  const Eigen::Vector3d p12 = rel.m2.p_WoFo_W - rel.m1.p_WoFo_W;
  rel.R_12 = R1T * rel.m2.R_WF;
  rel.d_1 = R1T * p12;
  rel.d_dot_1 = R1T * (rel.m2.v_WFo_W - rel.m1.v_WFo_W - rel.m1.w_WF_W.cross(p12));
  rel.w_12_1 = R1T * (rel.m2.w_WF_W - rel.m1.w_WF_W);
}

}  // namespace

namespace {

// What the coordinates of one restraint leave for its load map: the relative motion, the
// Cardan load map, the FLEX_TORS axes, the KELVIN line and points.
struct RestraintGeometry {
  Relative rel;
  Eigen::Matrix3d cardan_map;  // E^-T, guarded at kMinCardanDet (loads)
  bool cardan_guarded = false;
  Eigen::Vector3d bend_axis_W = Eigen::Vector3d::UnitX(), z2_W = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d kelvin_u_W = Eigen::Vector3d::Zero();
  FrameMotion kelvin_a, kelvin_b;
  double bend_scale = 1.0;  // [-] FLEX_TORS bending direction factor
  JointBallMap ball;        // JOINT and SIX_DOF on a ball joint: its rotation and load map
};

// CARDAN, SIX_DOF and POINT: Cardan angles of frame 2 relative to frame 1 and their rates,
// with D1..D3 first for SIX_DOF and POINT.
void CalcCardanCoordinates(const Kinematics& kin, const Restraint& r, RestraintGeometry& g,
                           std::vector<double>& x, std::vector<double>& xd) {
  CalcRelative(kin, r, g.rel);
  Eigen::Vector3d phi, phi_dot;
  g.cardan_guarded = CardanAnglesAndLoadMap(g.rel.R_12, kMinCardanDet, phi, g.cardan_map);
  // The rates use the exact map unless it is near the singularity.
  if (g.cardan_guarded) {
    Eigen::Matrix3d exact;
    CardanLoadMap(phi, 1e-9, exact);
    phi_dot = exact.transpose() * g.rel.w_12_1;
  } else {
    phi_dot = g.cardan_map.transpose() * g.rel.w_12_1;
  }
  if (r.kind == RestraintKind::kCardan) {
    x = {phi[0], phi[1], phi[2]};
    xd = {phi_dot[0], phi_dot[1], phi_dot[2]};
  } else {
    const Relative& rel = g.rel;
    x = {rel.d_1[0], rel.d_1[1], rel.d_1[2], phi[0], phi[1], phi[2]};
    xd = {rel.d_dot_1[0], rel.d_dot_1[1], rel.d_dot_1[2], phi_dot[0], phi_dot[1], phi_dot[2]};
  }
}

// SIX_DOF on a joint of one spherical or free primitive, whose frames are the joint's: the
// coordinates are the joint's own degrees of freedom, computed once from its q and v (the
// same relative motion CalcRelative takes from the two frames' kinematics), translations
// zero for a spherical joint; the load map needs only frame 1's axes and frame 2's origin.
void CalcBallJointCoordinates(const Model& m, const State& s, const Kinematics& kin,
                              const Restraint& r, RestraintGeometry& g, std::vector<double>& x,
                              std::vector<double>& xd) {
  CalcJointDofs(m, s.q, s.v, r.joint, x, xd, g.ball);
  // A locked joint does not move, whatever its velocity coordinates hold.
  if (s.locked[r.joint]) std::fill(xd.begin(), xd.end(), 0.0);
  if (x.size() == 3) {
    x.insert(x.begin(), 3, 0.0);
    xd.insert(xd.begin(), 3, 0.0);
  }
  g.cardan_map = g.ball.E_inv_T;
  g.cardan_guarded = g.ball.guarded;
  const AttachedFrame &f1 = r.frame1, &f2 = r.frame2;
  g.rel.m1.R_WF =
      f1.link == kWorld ? f1.R_LF : Eigen::Matrix3d(kin.X_link_world[f1.link].R() * f1.R_LF);
  const SpatialTransform& X2 = kin.X_link_world[f2.link];
  g.rel.m2.p_WoFo_W = X2.r + X2.R() * f2.p_LoFo_L;
}

// FLEX_TORS: bending (angle between the z axes) and torsion (the twist about z of the
// swing-twist split of R_12), with the bending direction factor.
void CalcFlexTorsCoordinates(const Kinematics& kin, const Restraint& r, uint32_t& segment,
                             RestraintGeometry& g, std::vector<double>& x,
                             std::vector<double>& xd) {
  CalcRelative(kin, r, g.rel);
  const Relative& rel = g.rel;
  const Eigen::Vector3d z1 = rel.m1.R_WF.col(2);
  g.z2_W = rel.m2.R_WF.col(2);
  const Eigen::Vector3d c = z1.cross(g.z2_W);
  const double sin_b = c.norm();
  const double bend = std::atan2(sin_b, z1.dot(g.z2_W));
  g.bend_axis_W = sin_b > 1e-12 ? Eigen::Vector3d(c / sin_b) : Eigen::Vector3d(rel.m1.R_WF.col(0));
  const Eigen::Vector3d w_rel_W = rel.m2.w_WF_W - rel.m1.w_WF_W;
  // Bending direction (where z2 tilts to, in frame-1 axes), for the direction function only.
  if (r.bending_direction_scale) {
    const Eigen::Vector3d z2_1 = rel.m1.R_WF.transpose() * g.z2_W;
    const double direction = std::atan2(z2_1.y(), z2_1.x());
    g.bend_scale = r.bending_direction_scale->Evaluate(direction, segment);
  }
  const Eigen::Quaterniond q12(rel.R_12);
  const double twist = 2.0 * std::atan2(q12.z(), q12.w());
  const double torsion = std::remainder(twist, 2.0 * M_PI);
  x = {bend, torsion};
  xd = {g.bend_axis_W.dot(w_rel_W), g.z2_W.dot(w_rel_W)};
}

// The coordinates one restraint's components read (`x`) and their rates (`xd`).
void CalcRestraintCoordinates(const Model& m, const State& s, const Kinematics& kin, size_t ri,
                              RestraintGeometry& g, std::vector<double>& x, std::vector<double>& xd,
                              ElementLoads& loads) {
  const Restraint& r = m.restraints[ri];
  switch (r.kind) {
    case RestraintKind::kJoint:
      CalcJointDofs(m, s.q, s.v, r.joint, x, xd, g.ball);
      // A locked joint does not move, whatever its velocity coordinates hold.
      if (s.locked[r.joint]) std::fill(xd.begin(), xd.end(), 0.0);
      break;
    case RestraintKind::kSixDof:
      if (r.on_ball_joint) {
        CalcBallJointCoordinates(m, s, kin, r, g, x, xd);
        break;
      }
      [[fallthrough]];
    case RestraintKind::kCardan:
    case RestraintKind::kPoint:
      CalcCardanCoordinates(kin, r, g, x, xd);
      break;
    case RestraintKind::kFlexTors:
      CalcFlexTorsCoordinates(kin, r, loads.restraint_direction_segment[ri], g, x, xd);
      break;
    case RestraintKind::kKelvin: {
      g.kelvin_a = CalcFrameMotion(kin, r.frame1);
      g.kelvin_b = CalcFrameMotion(kin, r.frame2);
      const Eigen::Vector3d p12 = g.kelvin_b.p_WoFo_W - g.kelvin_a.p_WoFo_W;
      const double length = p12.norm();
      if (length > 1e-12) g.kelvin_u_W = p12 / length;
      x = {length - r.undeformed_length};
      xd = {g.kelvin_u_W.dot(g.kelvin_b.v_WFo_W - g.kelvin_a.v_WFo_W)};
      break;
    }
  }
}

// Runs each component's characteristic: the results into loads.component, the generalised
// loads -total on the load coordinates into Q, the dissipated power into loads.
void CalcComponentLoads(const Model& m, const State& s, size_t ri, const RestraintGeometry& g,
                        const std::vector<double>& x, const std::vector<double>& xd,
                        std::vector<double>& Q, ElementLoads& loads) {
  const Restraint& r = m.restraints[ri];
  const double ramp = RampFactor(r, s.time);
  Q.assign(x.size(), 0.0);
  for (int ci = r.first_component; ci < r.first_component + r.ncomponents; ++ci) {
    const RestraintComponent& c = m.restraint_components[ci];
    ComponentResult& res = loads.component[ci];
    res.deflection = x[c.dof];
    res.rate = xd[c.dof];
    HysteresisState h = loads.hysteresis[c.hysteresis];
    CharacteristicLoad l = Evaluate(m.characteristics[c.characteristic], h, res.deflection,
                                    res.rate, loads.restraint_segments[ci]);
    loads.hysteresis[c.hysteresis] = h;
    if (r.kind == RestraintKind::kFlexTors && c.dof == 0) {
      l.total += (g.bend_scale - 1.0) * l.elastic;
      l.elastic *= g.bend_scale;
    }
    if (!s.restraint_scale_rotational.empty()) {
      const double k =
          c.rotational ? s.restraint_scale_rotational[ri] : s.restraint_scale_translational[ri];
      l.total += (k - 1.0) * l.elastic;
      l.elastic *= k;
    }
    l.elastic *= ramp, l.damping *= ramp, l.friction *= ramp, l.total *= ramp;
    res.load = l;
    Q[c.load] -= l.total;
    loads.dissipation_power -= (l.damping + l.friction) * xd[c.load];
  }
}

// The generalised loads Q as equal and opposite wrenches on the two links (or generalised
// forces on a joint's primitives): each map is the transpose of the rate map.
void ApplyRestraintLoads(const Model& m, const Kinematics& kin, size_t ri,
                         const RestraintGeometry& g, const std::vector<double>& Q,
                         ElementLoads& loads) {
  const Restraint& r = m.restraints[ri];
  const LinkIndex l1 = r.frame1.link, l2 = r.frame2.link;
  auto couple = [&](const Eigen::Vector3d& tau_W) {
    ApplyTorque(kin, l2, tau_W, loads.f_ext);
    ApplyTorque(kin, l1, -tau_W, loads.f_ext);
  };
  auto cardan_couple = [&](int first) {
    const Eigen::Vector3d Qr(Q[first], Q[first + 1], Q[first + 2]);
    if (Qr.isZero(0.0)) return;
    if (g.cardan_guarded) loads.gimbal_guarded.push_back(static_cast<int>(ri));
    couple(g.rel.m1.R_WF * (g.cardan_map * Qr));
  };
  switch (r.kind) {
    case RestraintKind::kJoint:
      AddJointDofLoads(m, g.ball, r.joint, Q.data(), loads.tau);
      break;
    case RestraintKind::kCardan:
      cardan_couple(0);
      break;
    case RestraintKind::kSixDof:
    case RestraintKind::kPoint: {
      const Eigen::Vector3d F_W = g.rel.m1.R_WF * Eigen::Vector3d(Q[0], Q[1], Q[2]);
      // Both forces act at the origin of frame 2, so they form no spurious couple.
      ApplyForce(kin, l2, g.rel.m2.p_WoFo_W, F_W, loads.f_ext);
      ApplyForce(kin, l1, g.rel.m2.p_WoFo_W, -F_W, loads.f_ext);
      if (r.kind == RestraintKind::kSixDof) cardan_couple(3);
      break;
    }
    case RestraintKind::kFlexTors:
      couple(Q[0] * g.bend_axis_W + Q[1] * g.z2_W);
      break;
    case RestraintKind::kKelvin:
      ApplyForce(kin, l2, g.kelvin_b.p_WoFo_W, Q[0] * g.kelvin_u_W, loads.f_ext);
      ApplyForce(kin, l1, g.kelvin_a.p_WoFo_W, -Q[0] * g.kelvin_u_W, loads.f_ext);
      break;
  }
}

}  // namespace

namespace {

// Whether restraint r acts within one composite: its joint is locked (JOINT), or its two
// frames are on links of one composite body.
bool WithinComposite(const State& s, const AbaWorkspace& ws, const Restraint& r) {
  if (r.kind == RestraintKind::kJoint) return s.locked[r.joint];
  return SameComposite(ws, r.frame1.link, r.frame2.link);
}

// The velocity coordinates a JOINT restraint loads: those of its joint's primitives.
void JointVelocityRange(const Model& m, JointIndex j, int& first, int& count) {
  const LinkIndex l0 = m.joint_first_link[j], l1 = l0 + m.joint_nlinks[j] - 1;
  first = m.link_v[l0];
  count = m.link_v[l1] + PrimitiveNv(m.link_primitive[l1]) - first;
}

}  // namespace

void CalcRestraintLoads(const Model& m, const State& s, const Kinematics& kin, ElementLoads& loads,
                        const AbaWorkspace* composites) {
  loads.component.resize(m.restraint_components.size());
  loads.restraint_segments.resize(m.restraint_components.size());
  loads.restraint_direction_segment.resize(m.restraints.size());
  loads.frozen.resize(m.restraints.size());
  // The coordinates the components read, their rates and loads: reused across restraints
  // and evaluations (ElementLoads' workspace).
  std::vector<double>&x = loads.restraint_x, &xd = loads.restraint_xd, &Q = loads.restraint_Q;
  RestraintGeometry g;
  for (size_t ri = 0; ri < m.restraints.size(); ++ri) {
    const Restraint& r = m.restraints[ri];
    const LinkIndex l1 = r.frame1.link, l2 = r.frame2.link;
    FrozenRestraint* frozen = nullptr;
    if (composites && WithinComposite(s, *composites, r)) {
      frozen = &loads.frozen[ri];
      const double ramp = RampFactor(r, s.time);
      const bool scaled = !s.restraint_scale_rotational.empty();
      const double k_rot = scaled ? s.restraint_scale_rotational[ri] : 1.0;
      const double k_tra = scaled ? s.restraint_scale_translational[ri] : 1.0;
      if (frozen->generation == composites->composite_generation && frozen->ramp == ramp &&
          frozen->scale_rotational == k_rot && frozen->scale_translational == k_tra) {
        // Reused: loads.component and the hysteresis states keep what they were.
        if (r.kind == RestraintKind::kJoint) {
          for (int k = 0; k < frozen->tau_count; ++k)
            loads.tau[frozen->tau_first + k] += frozen->tau[k];
        } else {
          if (l1 != kWorld) loads.f_ext[l1] += frozen->f1;
          if (l2 != kWorld && l2 != l1) loads.f_ext[l2] += frozen->f2;
        }
        loads.dissipation_power += frozen->dissipation;
        if (frozen->guarded) loads.gimbal_guarded.push_back(static_cast<int>(ri));
        continue;
      }
      // Evaluated below with its own loads set apart, which are then kept.
      frozen->generation = composites->composite_generation;
      frozen->ramp = ramp, frozen->scale_rotational = k_rot, frozen->scale_translational = k_tra;
      if (r.kind == RestraintKind::kJoint) {
        JointVelocityRange(m, r.joint, frozen->tau_first, frozen->tau_count);
        for (int k = 0; k < frozen->tau_count; ++k) {
          std::swap(frozen->tau[k], loads.tau[frozen->tau_first + k]);
          loads.tau[frozen->tau_first + k] = 0.0;
        }
      } else {
        if (l1 != kWorld) frozen->f1 = loads.f_ext[l1], loads.f_ext[l1].setZero();
        if (l2 != kWorld && l2 != l1) frozen->f2 = loads.f_ext[l2], loads.f_ext[l2].setZero();
      }
      std::swap(frozen->dissipation, loads.dissipation_power);
      loads.dissipation_power = 0.0;
    }
    const size_t guarded_before = loads.gimbal_guarded.size();
    // The geometry is reused from restraint to restraint: every path sets what its load map
    // reads, and the fields read with their defaults are reset here.
    g.bend_scale = 1.0;
    g.kelvin_u_W.setZero();
    g.cardan_guarded = false;
    CalcRestraintCoordinates(m, s, kin, ri, g, x, xd, loads);
    CalcComponentLoads(m, s, ri, g, x, xd, Q, loads);
    ApplyRestraintLoads(m, kin, ri, g, Q, loads);
    if (!frozen) continue;
    // Keep this restraint's own loads (the set-apart sums were swapped into `frozen`) and
    // put the sums back.
    frozen->guarded = loads.gimbal_guarded.size() > guarded_before;
    if (r.kind == RestraintKind::kJoint) {
      for (int k = 0; k < frozen->tau_count; ++k) {
        std::swap(frozen->tau[k], loads.tau[frozen->tau_first + k]);
        loads.tau[frozen->tau_first + k] += frozen->tau[k];
      }
    } else {
      if (l1 != kWorld) std::swap(frozen->f1, loads.f_ext[l1]), loads.f_ext[l1] += frozen->f1;
      if (l2 != kWorld && l2 != l1)
        std::swap(frozen->f2, loads.f_ext[l2]), loads.f_ext[l2] += frozen->f2;
    }
    std::swap(frozen->dissipation, loads.dissipation_power);
    loads.dissipation_power += frozen->dissipation;
  }
}

}  // namespace manikin::sim
