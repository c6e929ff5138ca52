// Contact loads (docs/theory/contacts.md, "Contact force").

#include <algorithm>
#include <cmath>

#include "manikin/sim/forces.h"

namespace manikin::sim {

namespace {
// The depth at which surface A (an ellipsoid) has passed wholly into or through B.
double ThroughDepth(const Surface& a, const Surface& b) {
  double t = 2.0 * a.semi_axes.minCoeff();
  if (b.kind == SurfaceKind::kEllipsoid) t = std::min(t, 2.0 * b.semi_axes.minCoeff());
  if (b.kind == SurfaceKind::kCylinder) t = std::min(t, 2.0 * b.radius);
  return t;
}

// Slip speed over which Coulomb friction changes direction: 10 mm/s, small against impact
// sliding speeds (m/s) and wide enough to stay stable at the models' 1e-5 s step.
constexpr double kFrictionVelocity = 1e-2;  // [m/s]

PlacedSurface Place(const Kinematics& kin, const Surface& s) {
  PlacedSurface p;
  Eigen::Matrix3d R_WL = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WL = Eigen::Vector3d::Zero();
  if (s.frame.link != kWorld) {
    R_WL = kin.X_link_world[s.frame.link].R();
    p_WL = kin.X_link_world[s.frame.link].r;
  }
  const Eigen::Matrix3d R = R_WL * s.frame.R_LF;
  const Eigen::Vector3d c = p_WL + R_WL * s.frame.p_LoFo_L;
  switch (s.kind) {
    case SurfaceKind::kEllipsoid:
      p.ellipsoid = {c, R, s.semi_axes, s.degree};
      break;
    case SurfaceKind::kCylinder:
      p.cylinder = {c, R, s.radius, s.length};
      break;
    case SurfaceKind::kPlane:
      p.plane = {p_WL + R_WL * s.points[0], p_WL + R_WL * s.points[1], p_WL + R_WL * s.points[2]};
      break;
  }
  return p;
}

AlignedBox Box(const Surface& s, const PlacedSurface& p, double boundary_width) {
  switch (s.kind) {
    case SurfaceKind::kEllipsoid:
      return CalcEllipsoidBoundingBox(p.ellipsoid);
    case SurfaceKind::kCylinder:
      return CalcCylinderBoundingBox(p.cylinder);
    case SurfaceKind::kPlane: {
      if (std::isinf(boundary_width)) {
        const double big = std::numeric_limits<double>::max();
        return {Eigen::Vector3d::Constant(-big), Eigen::Vector3d::Constant(big)};
      }
      const Eigen::Vector3d p4 = p.plane.p2 + p.plane.p3 - p.plane.p1;
      AlignedBox b{p.plane.p1, p.plane.p1};
      for (const Eigen::Vector3d& q : {p.plane.p2, p.plane.p3, p4}) {
        b.min = b.min.cwiseMin(q);
        b.max = b.max.cwiseMax(q);
      }
      b.min.array() -= boundary_width;
      b.max.array() += boundary_width;
      return b;
    }
  }
  return {};
}

void BuildCache(const Model& m, ContactCache& c) {
  c.warm.assign(m.contact_pairs.size(), EllipsoidPairCache{});
  c.pairs_of.assign(m.surfaces.size(), {});
  c.last_checked.assign(m.contact_pairs.size(), -1);
  c.boxes.assign(m.surfaces.size(), AlignedBox{});
  for (size_t i = 0; i < m.contact_pairs.size(); ++i) {
    c.pairs_of[m.contact_pairs[i].surface_a].push_back(static_cast<int>(i));
    c.pairs_of[m.contact_pairs[i].surface_b].push_back(static_cast<int>(i));
  }
  c.surfaces.clear();
  // Room for every pair, so that a step never grows the candidate list (no allocation).
  c.candidates.reserve(m.contact_pairs.size());
  c.boundary_width.assign(m.surfaces.size(), 0.0);
  for (size_t s = 0; s < m.surfaces.size(); ++s) {
    if (!c.pairs_of[s].empty()) c.surfaces.push_back(static_cast<int>(s));
    // The widest plane boundary of the contacts the surface is in.
    for (int p : c.pairs_of[s]) {
      c.boundary_width[s] =
          std::max(c.boundary_width[s], m.contacts[m.contact_pairs[p].contact].boundary_width);
    }
  }
}

}  // namespace

Eigen::Vector3d CalcPointVelocity(const Kinematics& kin, LinkIndex link,
                                  const Eigen::Vector3d& p_W) {
  if (link == kWorld) return Eigen::Vector3d::Zero();
  const SpatialTransform& X = kin.X_link_world[link];
  const Vector6d& v = kin.v_link[link];
  const Eigen::Vector3d p_L = X.E * (p_W - X.r);
  return X.R() * (v.tail<3>() + v.head<3>().cross(p_L));
}

void CalcContactLoads(const Model& m, const State& s, const Kinematics& kin, ElementLoads& loads,
                      ContactCache& cache) {
  loads.contact_force.assign(m.contacts.size(), Eigen::Vector3d::Zero());
  loads.contact_penetration.assign(m.contacts.size(), 0.0);
  loads.contact_pair_power.assign(m.contact_pairs.size(), 0.0);
  loads.contact_offset = s.contact_offset;
  loads.active_pairs = 0;
  loads.deep_pair = -1;
  if (m.contact_pairs.empty()) return;
  if (cache.warm.size() != m.contact_pairs.size()) BuildCache(m, cache);

  // Broad phase: the boxes of every surface in a pair, then every pair's two boxes tested
  // (a few ns a pair, in pair order so that the sums are bit-identical). A sweep and prune
  // cost more in sorting and list searches than it saved at the pedestrian's 452 pairs.
  std::vector<PlacedSurface>& placed = cache.placed;
  placed.resize(m.surfaces.size());
  for (int sf : cache.surfaces) {
    placed[sf] = Place(kin, m.surfaces[sf]);
    cache.boxes[sf] = Box(m.surfaces[sf], placed[sf], cache.boundary_width[sf]);
  }
  ++cache.stamp;
  std::vector<int>& candidates = cache.candidates;
  candidates.clear();
  for (size_t p = 0; p < m.contact_pairs.size(); ++p) {
    const ContactPair& cp = m.contact_pairs[p];
    if (cache.boxes[cp.surface_a].Overlaps(cache.boxes[cp.surface_b])) {
      cache.last_checked[p] = cache.stamp;
      candidates.push_back(static_cast<int>(p));
    }
  }
  std::vector<char>& touched = cache.touched;
  touched.assign(m.contact_pairs.size(), 0);

  for (int p : candidates) {
    const ContactPair& cp = m.contact_pairs[p];
    const Contact& ct = m.contacts[cp.contact];
    const Surface& sa = m.surfaces[cp.surface_a];
    const Surface& sb = m.surfaces[cp.surface_b];
    ContactGeometry g;
    switch (sb.kind) {
      case SurfaceKind::kEllipsoid:
        g = CalcEllipsoidEllipsoidContact(placed[cp.surface_a].ellipsoid,
                                          placed[cp.surface_b].ellipsoid, &cache.warm[p]);
        break;
      case SurfaceKind::kPlane:
        g = CalcEllipsoidPlaneContact(placed[cp.surface_a].ellipsoid, placed[cp.surface_b].plane,
                                      ct.boundary_width);
        break;
      case SurfaceKind::kCylinder:
        g = CalcEllipsoidCylinderContact(placed[cp.surface_a].ellipsoid,
                                         placed[cp.surface_b].cylinder);
        break;
    }
    if (!g.touching) continue;
    touched[p] = 1;
    double pen = g.penetration;
    if (ct.correct_initial) {
      double& off = loads.contact_offset[p];
      if (std::isnan(off)) off = s.time <= m.time_start ? pen : 0.0;
      off = std::min(off, pen);
      pen -= off;
    }
    // A penetration beyond the thinner solid's full thickness (twice its smallest semi-axis,
    // or the cylinder's diameter) means one passed through the other; with
    // INITIAL_TYPE="CORRECT" only the penetration beyond the one forgiven counts.
    if (pen > ThroughDepth(sa, sb) && loads.deep_pair < 0) loads.deep_pair = p;
    if (pen <= 0.0) continue;

    const Eigen::Vector3d& n = g.normal;  // from A towards B: the force on B
    const Eigen::Vector3d v_rel = CalcPointVelocity(kin, sb.frame.link, g.point) -
                                  CalcPointVelocity(kin, sa.frame.link, g.point);
    const double rate = -v_rel.dot(n);
    HysteresisState h = loads.hysteresis[cp.hysteresis];
    const CharacteristicLoad l = Evaluate(m.characteristics[cp.characteristic], h, pen, rate);
    loads.hysteresis[cp.hysteresis] = h;
    const double amp = ct.damping_amplification ? ct.damping_amplification->Evaluate(pen) : 1.0;
    const double damping = l.damping + ct.damping_coefficient * amp * rate;
    // A contact pushes and never pulls.
    const double Fn = std::max(0.0, l.elastic + damping + l.friction);
    const Eigen::Vector3d v_t = v_rel - v_rel.dot(n) * n;
    const double slip = v_t.norm();
    Eigen::Vector3d F_B = Fn * n;
    double friction_power = 0.0;
    if (slip > 0.0 && (ct.friction_coefficient > 0.0 || ct.friction_function)) {
      const double mu =
          ct.friction_function ? ct.friction_function->Evaluate(slip) : ct.friction_coefficient;
      const double Ft = mu * Fn * std::tanh(slip / kFrictionVelocity);
      F_B -= Ft * (v_t / slip);
      friction_power = -Ft * slip;
    }
    ApplyForce(kin, sb.frame.link, g.point, F_B, loads.f_ext);
    ApplyForce(kin, sa.frame.link, g.point, -F_B, loads.f_ext);
    // What the normal force carries beyond the elastic load is dissipated: the damping, or,
    // where a contact that never pulls cuts the force off, the elastic load it cut.
    loads.dissipation_power += friction_power - (Fn - l.elastic) * rate;
    loads.contact_pair_power[p] = F_B.dot(v_rel);
    ++loads.active_pairs;
    loads.contact_force[cp.contact] += cp.a_is_master ? F_B : Eigen::Vector3d(-F_B);
    loads.contact_penetration[cp.contact] = std::max(loads.contact_penetration[cp.contact], pen);
  }
  for (size_t p = 0; p < m.contact_pairs.size(); ++p) {
    // Pairs apart: INITIAL_TYPE="CORRECT" forgets what was there at the start.
    if (!touched[p] && !std::isnan(loads.contact_offset[p])) loads.contact_offset[p] = 0.0;
    // A pair the broad phase dropped starts cold when it comes back.
    if (cache.last_checked[p] != cache.stamp) cache.warm[p].valid = false;
  }
}

std::vector<PairDistance> CalcContactPairDistances(const Model& m, const Kinematics& kin) {
  std::vector<PairDistance> out;
  out.reserve(m.contact_pairs.size());
  for (size_t p = 0; p < m.contact_pairs.size(); ++p) {
    const ContactPair& cp = m.contact_pairs[p];
    const Surface& sa = m.surfaces[cp.surface_a];
    const Surface& sb = m.surfaces[cp.surface_b];
    const PlacedSurface a = Place(kin, sa), b = Place(kin, sb);
    PairDistance r;
    r.pair = static_cast<int>(p);
    // The thinner surface: A is always an ellipsoid; B an ellipsoid, a cylinder or a plane.
    r.thickness = sa.semi_axes.minCoeff();
    r.thinner = cp.surface_a;
    const double tb = sb.kind == SurfaceKind::kEllipsoid  ? sb.semi_axes.minCoeff()
                      : sb.kind == SurfaceKind::kCylinder ? sb.radius
                                                          : INFINITY;
    if (tb < r.thickness) r.thickness = tb, r.thinner = cp.surface_b;

    switch (sb.kind) {
      case SurfaceKind::kPlane: {
        const double w = m.contacts[cp.contact].boundary_width;
        const ContactGeometry g = CalcEllipsoidPlaneContact(a.ellipsoid, b.plane, w);
        // The query fills its points also when not touching: the depth of the deepest
        // point below the plane (negative above it).
        const double depth = (g.point_a - g.point_b).dot(g.normal);
        r.distance = -depth + 0.0;  // + 0.0: a resting ellipsoid is at 0, not -0
        if (g.touching) {
          r.proximity = PairProximity::kTouching;
        } else if (!IsOverFinitePlane(b.plane, g.point_b, w)) {
          r.proximity = PairProximity::kOutside;
          r.distance = std::max(0.0, -depth);
        } else if (depth > 0.0) {
          // Over the plane and below it, yet not touching: the centre is behind it.
          r.proximity = PairProximity::kBehind;
        }
        break;
      }
      case SurfaceKind::kEllipsoid: {
        const ContactGeometry g = CalcEllipsoidEllipsoidContact(a.ellipsoid, b.ellipsoid);
        if (g.touching) {
          r.proximity = PairProximity::kTouching;
          r.distance = -g.penetration;
        } else if (g.iterations > 0 || !g.point_a.isZero(0.0) || !g.point_b.isZero(0.0)) {
          // Apart within reach of the query: its closest points.
          r.distance = g.normal.dot(g.point_b - g.point_a);
        } else {
          // Beyond the quick reject (normal = the centre line u): the gap between the two
          // projections onto u, a lower bound of the distance (exact for spheres).
          r.proximity = PairProximity::kFar;
          const Eigen::Vector3d& u = g.normal;
          r.distance = u.dot(b.ellipsoid.center - a.ellipsoid.center) -
                       CalcEllipsoidSupportValue(a.ellipsoid, u) -
                       CalcEllipsoidSupportValue(b.ellipsoid, -u);
        }
        break;
      }
      case SurfaceKind::kCylinder: {
        const ContactGeometry g = CalcEllipsoidCylinderContact(a.ellipsoid, b.cylinder);
        if (g.touching) {
          r.proximity = PairProximity::kTouching;
          r.distance = -g.penetration;
        } else {
          // The query gives nothing when apart: the gap between the bounding spheres.
          r.proximity = PairProximity::kFar;
          const double gap = (b.cylinder.center - a.ellipsoid.center).norm() -
                             CalcEllipsoidBoundingRadius(a.ellipsoid) -
                             CalcCylinderBoundingRadius(b.cylinder);
          r.distance = std::max(0.0, gap);
        }
        break;
      }
    }
    r.fraction = r.distance < 0.0 ? -r.distance / r.thickness : 0.0;
    out.push_back(r);
  }
  return out;
}

}  // namespace manikin::sim
