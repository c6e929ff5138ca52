// Contact loads (docs/theory/contacts.md, "Contact force").

#include <algorithm>
#include <cmath>
#include <numbers>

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

}  // namespace

PlacedSurface PlaceSurface(const Kinematics& kin, const Surface& s) {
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

namespace {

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

// Conservative advancement (docs/theory/contacts.md, "Skipping separated pairs"): a pair
// measured apart by a gap g is not tested again until the bounds of its two surfaces' travel
// have grown by kSkipFraction g - kSkipSlack. The slack covers the round-off of the
// coordinates (1e-16 m a step against 1e-9 m); the fraction keeps a tenth of g in reserve.
constexpr double kSkipFraction = 0.9;
constexpr double kSkipSlack = 1e-9;  // [m]
constexpr double kInvSqrt2 = 1.0 / std::numbers::sqrt2;

void BuildCache(const Model& m, ContactCache& c) {
  const size_t npairs = m.contact_pairs.size(), nsurf = m.surfaces.size();
  c.warm.assign(npairs, EllipsoidPairCache{});
  c.warm_prev.assign(npairs, EllipsoidPairCache{});
  c.warm_time.assign(npairs, 0.0);
  c.warm_prev_time.assign(npairs, 0.0);
  c.pairs_of.assign(nsurf, {});
  c.boxes.assign(nsurf, AlignedBox{});
  for (size_t i = 0; i < npairs; ++i) {
    c.pairs_of[m.contact_pairs[i].surface_a].push_back(static_cast<int>(i));
    c.pairs_of[m.contact_pairs[i].surface_b].push_back(static_cast<int>(i));
  }
  c.surfaces.clear();
  c.links.clear();
  // Room for every pair, so that a step never grows a pair list (no allocation).
  c.due.reserve(npairs);
  c.candidates.reserve(npairs);
  c.powered.reserve(npairs);
  c.boundary_width.assign(nsurf, 0.0);
  c.bounding_radius.assign(nsurf, 0.0);
  c.reach.assign(nsurf, 0.0);
  c.travel.assign(nsurf, 0.0);
  c.placed_stamp.assign(nsurf, -1);
  c.due_travel.assign(npairs, -INFINITY);
  c.apart_in_composite.assign(npairs, -1);
  c.touched_stamp.assign(npairs, -1);
  c.X_prev.assign(m.nlink(), SpatialTransform{});
  c.moved_origin.assign(m.nlink(), 0.0);
  c.moved_turn.assign(m.nlink(), 0.0);
  c.have_prev = false;
  std::vector<char> link_used(m.nlink(), 0);
  for (size_t s = 0; s < nsurf; ++s) {
    if (c.pairs_of[s].empty()) continue;
    c.surfaces.push_back(static_cast<int>(s));
    const Surface& sf = m.surfaces[s];
    // The widest plane boundary of the contacts the surface is in.
    for (int p : c.pairs_of[s]) {
      c.boundary_width[s] =
          std::max(c.boundary_width[s], m.contacts[m.contact_pairs[p].contact].boundary_width);
    }
    // How far the surface reaches from its link's origin, for the bound of its travel.
    if (sf.kind == SurfaceKind::kEllipsoid) {
      c.bounding_radius[s] = CalcEllipsoidBoundingRadius(
          {Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), sf.semi_axes, sf.degree});
    } else if (sf.kind == SurfaceKind::kCylinder) {
      c.bounding_radius[s] = std::hypot(sf.radius, 0.5 * sf.length);
    }
    if (sf.frame.link == kWorld) continue;
    c.reach[s] =
        sf.kind == SurfaceKind::kPlane ? INFINITY : sf.frame.p_LoFo_L.norm() + c.bounding_radius[s];
    if (!link_used[sf.frame.link]) c.links.push_back(sf.frame.link);
    link_used[sf.frame.link] = 1;
  }
  c.correct_pairs.clear();
  for (const ContactPair& cp : m.contact_pairs) {
    if (m.contacts[cp.contact].correct_initial) {
      c.correct_pairs.push_back(static_cast<int>(&cp - m.contact_pairs.data()));
    }
  }
}

// Adds to each surface's travel a bound of how far any of its points moved since the last
// evaluation: a point p = o + R y (link origin o, rotation R, |y| <= reach) moved by at most
// |o - o'| + |R - R'| reach, where for two rotations |R - R'| (spectral) = 2 sin(theta / 2)
// = |R - R'|_F / sqrt(2). The bound rests on the poses alone, so it holds for any integrator,
// step size, restart or switch of the state between two evaluations.
void UpdateTravel(const Model& m, const Kinematics& kin, ContactCache& c) {
  for (int l : c.links) {
    const SpatialTransform& X = kin.X_link_world[l];
    SpatialTransform& P = c.X_prev[l];
    c.moved_origin[l] = c.have_prev ? (X.r - P.r).norm() : 0.0;
    c.moved_turn[l] = c.have_prev ? (X.E - P.E).norm() * kInvSqrt2 : 0.0;
    P = X;
  }
  c.have_prev = true;
  for (int sf : c.surfaces) {
    const LinkIndex l = m.surfaces[sf].frame.link;
    if (l == kWorld) continue;
    const double turn = c.moved_turn[l];
    c.travel[sf] += c.moved_origin[l] + (turn > 0.0 ? turn * c.reach[sf] : 0.0);
  }
}

// The pair is due again once its surfaces could have closed kSkipFraction of `gap`.
void ScheduleNextTest(const ContactPair& cp, double gap, ContactCache& c, int p) {
  const double allowed = std::max(0.0, kSkipFraction * gap - kSkipSlack);  // NaN -> 0
  c.due_travel[p] = c.travel[cp.surface_a] + c.travel[cp.surface_b] + allowed;
}

// The separation of two boxes (> 0 on an axis where they are apart): a lower bound of the
// distance between what they hold.
double BoxGap(const AlignedBox& a, const AlignedBox& b) {
  return std::max((a.min - b.max).cwiseMax(b.min - a.max).maxCoeff(), 0.0);
}

// A lower bound of the distance between the two surfaces of a pair that does not touch (0
// where none is known), from its query: for ellipsoid pairs the gap between the two
// projections onto the query's normal (the widths of any separating slab are lower bounds);
// for planes the height of the ellipsoid over the plane; for cylinders the gap between the
// bounding spheres.
double QueryGap(const ContactCache& c, const ContactPair& cp, const Surface& sb,
                const ContactGeometry& g) {
  const PlacedSurface& a = c.placed[cp.surface_a];
  const PlacedSurface& b = c.placed[cp.surface_b];
  switch (sb.kind) {
    case SurfaceKind::kEllipsoid: {
      const Eigen::Vector3d& u = g.normal;
      if (!(std::abs(u.squaredNorm() - 1.0) < 1e-12)) return 0.0;
      return u.dot(b.ellipsoid.center - a.ellipsoid.center) -
             CalcEllipsoidSupportValue(a.ellipsoid, u) - CalcEllipsoidSupportValue(b.ellipsoid, -u);
    }
    case SurfaceKind::kPlane:
      return -(g.point_a - g.point_b).dot(g.normal);  // minus the depth below the plane
    case SurfaceKind::kCylinder:
      return (b.cylinder.center - a.ellipsoid.center).norm() - c.bounding_radius[cp.surface_a] -
             c.bounding_radius[cp.surface_b];
  }
  return 0.0;
}

// Whether both surfaces of a pair are on one composite body (they cannot move apart or
// together while it lasts).
bool WithinComposite(const Model& m, const AbaWorkspace* composites, const ContactPair& cp) {
  return composites && SameComposite(*composites, m.surfaces[cp.surface_a].frame.link,
                                     m.surfaces[cp.surface_b].frame.link);
}

// The pairs to test in this evaluation, in pair order, and their surfaces placed in the
// reference space with their boxes; pairs whose boxes are apart are scheduled by the gap
// between the boxes and start cold when they come back.
void SelectCandidates(const Model& m, const Kinematics& kin, const AbaWorkspace* composites,
                      ContactCache& c) {
  const int generation = composites ? composites->composite_generation : -2;
  const int stamp = c.stamp;
  c.due.clear();
  // Plain pointers: the stores into placed_stamp cannot then make the compiler reload the
  // vectors' data in every iteration.
  const ContactPair* pairs = m.contact_pairs.data();
  const double* travel = c.travel.data();
  const double* due_travel = c.due_travel.data();
  int* placed_stamp = c.placed_stamp.data();
  const int npairs = static_cast<int>(m.contact_pairs.size());
  const int* apart_in_composite = c.apart_in_composite.data();
  const bool skip = c.skip_separated;
  for (int p = 0; p < npairs; ++p) {
    const int a = pairs[p].surface_a, b = pairs[p].surface_b;
    if (skip && (travel[a] + travel[b] < due_travel[p] || apart_in_composite[p] == generation))
      continue;
    c.due.push_back(p);
    placed_stamp[a] = stamp;
    placed_stamp[b] = stamp;
  }
  for (int sf : c.surfaces) {
    if (c.placed_stamp[sf] != stamp) continue;
    c.placed[sf] = PlaceSurface(kin, m.surfaces[sf]);
    c.boxes[sf] = Box(m.surfaces[sf], c.placed[sf], c.boundary_width[sf]);
  }
  c.candidates.clear();
  for (int p : c.due) {
    const ContactPair& cp = m.contact_pairs[p];
    const AlignedBox& ba = c.boxes[cp.surface_a];
    const AlignedBox& bb = c.boxes[cp.surface_b];
    if (ba.Overlaps(bb)) {
      c.candidates.push_back(p);
      continue;
    }
    c.warm[p].valid = false;
    double gap = BoxGap(ba, bb);
    if (m.surfaces[cp.surface_b].kind != SurfaceKind::kPlane) {
      const Eigen::Vector3d& ca = c.placed[cp.surface_a].ellipsoid.center;
      const Eigen::Vector3d& cb = m.surfaces[cp.surface_b].kind == SurfaceKind::kCylinder
                                      ? c.placed[cp.surface_b].cylinder.center
                                      : c.placed[cp.surface_b].ellipsoid.center;
      gap = std::max(gap, (cb - ca).norm() - c.bounding_radius[cp.surface_a] -
                              c.bounding_radius[cp.surface_b]);
    }
    ScheduleNextTest(cp, gap, c, p);
    if (c.skip_separated && WithinComposite(m, composites, cp))
      c.apart_in_composite[p] = generation;
  }
}

// The warm start of an ellipsoid pair at `time`: its last solution, or, when the pair was
// solved in the last two evaluations at comparable intervals, the solution extrapolated
// linearly along the pair's motion (in each body's local coordinates; the query projects the
// points onto the surfaces). The extrapolation is not used where it would move a point by
// more than a twentieth of the body's bounding radius (a jump between solution branches).
EllipsoidPairCache WarmStart(const ContactCache& c, const ContactPair& cp, int p, double time) {
  const EllipsoidPairCache& w = c.warm[p];
  const EllipsoidPairCache& w0 = c.warm_prev[p];
  if (!c.extrapolate_warm_start || !w.valid || !w0.valid) return w;
  const double h0 = c.warm_time[p] - c.warm_prev_time[p];
  const double h1 = time - c.warm_time[p];
  if (!(h0 > 0.0 && h1 >= 0.0 && h1 <= 2.0 * h0)) return w;
  const double f = h1 / h0;
  const Eigen::Vector3d da = f * (w.y_a - w0.y_a), db = f * (w.y_b - w0.y_b);
  if (da.norm() > 0.05 * c.bounding_radius[cp.surface_a] ||
      db.norm() > 0.05 * c.bounding_radius[cp.surface_b])
    return w;
  return {true, w.y_a + da, w.y_b + db};
}

// The geometry query of a candidate pair at `time`.
ContactGeometry QueryPair(const Model& m, ContactCache& c, int p, double time) {
  const ContactPair& cp = m.contact_pairs[p];
  const PlacedSurface& a = c.placed[cp.surface_a];
  const PlacedSurface& b = c.placed[cp.surface_b];
  switch (m.surfaces[cp.surface_b].kind) {
    case SurfaceKind::kEllipsoid: {
      EllipsoidPairCache start = WarmStart(c, cp, p, time);
      const ContactGeometry g = CalcEllipsoidEllipsoidContact(a.ellipsoid, b.ellipsoid, &start);
      // The last solution becomes the one before (or none, after a cold start).
      c.warm_prev[p] = c.warm[p];
      c.warm_prev_time[p] = c.warm_time[p];
      c.warm[p] = start;
      c.warm_time[p] = time;
      return g;
    }
    case SurfaceKind::kPlane:
      return CalcEllipsoidPlaneContact(a.ellipsoid, b.plane, m.contacts[cp.contact].boundary_width);
    case SurfaceKind::kCylinder:
      return CalcEllipsoidCylinderContact(a.ellipsoid, b.cylinder);
  }
  return {};
}

}  // namespace

ContactPointForce CalcContactPointForce(const Contact& ct, const LoadCharacteristic& ch,
                                        HysteresisState& h, double pen, const Eigen::Vector3d& n,
                                        const Eigen::Vector3d& v_rel, double area) {
  const double rate = -v_rel.dot(n);  // > 0 while the penetration grows
  const CharacteristicLoad l = Evaluate(ch, h, pen, rate);
  const double amp = ct.damping_amplification ? ct.damping_amplification->Evaluate(pen) : 1.0;
  ContactPointForce out;
  out.elastic = area * l.elastic;
  const double damping = area * (l.damping + ct.damping_coefficient * amp * rate);
  // A contact pushes and never pulls.
  out.Fn = std::max(0.0, out.elastic + damping + area * l.friction);
  const Eigen::Vector3d v_t = v_rel - v_rel.dot(n) * n;
  const double slip = v_t.norm();
  out.F = out.Fn * n;
  double friction_power = 0.0;
  if (slip > 0.0 && (ct.friction_coefficient > 0.0 || ct.friction_function)) {
    const double mu =
        ct.friction_function ? ct.friction_function->Evaluate(slip) : ct.friction_coefficient;
    const double Ft = mu * out.Fn * std::tanh(slip / kFrictionVelocity);
    out.F -= Ft * (v_t / slip);
    friction_power = -Ft * slip;
  }
  // What the normal force carries beyond the elastic load is dissipated: the damping, or,
  // where a contact that never pulls cuts the force off, the elastic load it cut.
  out.dissipation = friction_power - (out.Fn - out.elastic) * rate;
  return out;
}

Eigen::Vector3d CalcPointVelocity(const Kinematics& kin, LinkIndex link,
                                  const Eigen::Vector3d& p_W) {
  if (link == kWorld) return Eigen::Vector3d::Zero();
  const SpatialTransform& X = kin.X_link_world[link];
  const Vector6d& v = kin.v_link[link];
  const Eigen::Vector3d p_L = X.E * (p_W - X.r);
  return X.R() * (v.tail<3>() + v.head<3>().cross(p_L));
}

void CalcContactLoads(const Model& m, const State& s, const Kinematics& kin, ElementLoads& loads,
                      ContactCache& cache, const AbaWorkspace* composites) {
  loads.contact_force.assign(m.contacts.size(), Eigen::Vector3d::Zero());
  loads.contact_penetration.assign(m.contacts.size(), 0.0);
  // The pair powers: only the entries the last evaluation set go back to zero.
  if (loads.contact_pair_power.size() != m.contact_pairs.size() ||
      cache.warm.size() != m.contact_pairs.size()) {
    loads.contact_pair_power.assign(m.contact_pairs.size(), 0.0);
  } else {
    for (int p : cache.powered) loads.contact_pair_power[p] = 0.0;
  }
  cache.powered.clear();
  loads.contact_offset = s.contact_offset;
  loads.active_pairs = 0;
  loads.active_fe_nodes = 0;
  loads.deep_pair = -1;
  if (m.contact_pairs.empty()) return;
  if (cache.warm.size() != m.contact_pairs.size()) BuildCache(m, cache);

  // Broad phase: the pairs due (all without skipping), the boxes of their surfaces, then
  // each due pair's two boxes tested (a few ns a pair, in pair order so that the sums are
  // bit-identical). A sweep and prune cost more in sorting and list searches than it saved
  // at the pedestrian's 452 pairs.
  cache.placed.resize(m.surfaces.size());
  ++cache.stamp;
  if (cache.skip_separated) {
    UpdateTravel(m, kin, cache);
  } else {
    cache.have_prev = false;  // switched on again, the travel starts anew
    std::fill(cache.due_travel.begin(), cache.due_travel.end(), -INFINITY);
  }
  SelectCandidates(m, kin, composites, cache);

  for (int p : cache.candidates) {
    const ContactPair& cp = m.contact_pairs[p];
    const Contact& ct = m.contacts[cp.contact];
    const Surface& sa = m.surfaces[cp.surface_a];
    const Surface& sb = m.surfaces[cp.surface_b];
    const ContactGeometry g = QueryPair(m, cache, p, s.time);
    cache.iterations += g.iterations;
    if (!g.touching) {
      if (cache.skip_separated) {
        ScheduleNextTest(cp, QueryGap(cache, cp, sb, g), cache, p);
        // Apart within one composite: apart while the composites last.
        if (WithinComposite(m, composites, cp))
          cache.apart_in_composite[p] = composites->composite_generation;
      }
      continue;
    }
    cache.touched_stamp[p] = cache.stamp;
    cache.due_travel[p] = -INFINITY;  // a touching pair is tested again in the next evaluation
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
    const ContactPointForce cf = CalcContactPointForce(
        ct, m.characteristics[cp.characteristic], loads.hysteresis[cp.hysteresis], pen, n, v_rel);
    const Eigen::Vector3d& F_B = cf.F;
    ApplyForce(kin, sb.frame.link, g.point, F_B, loads.f_ext);
    ApplyForce(kin, sa.frame.link, g.point, -F_B, loads.f_ext);
    loads.dissipation_power += cf.dissipation;
    loads.contact_pair_power[p] = F_B.dot(v_rel);
    cache.powered.push_back(p);
    ++loads.active_pairs;
    loads.contact_force[cp.contact] += cp.a_is_master ? F_B : Eigen::Vector3d(-F_B);
    loads.contact_penetration[cp.contact] = std::max(loads.contact_penetration[cp.contact], pen);
  }
  // Pairs apart: INITIAL_TYPE="CORRECT" forgets what was there at the start.
  for (int p : cache.correct_pairs) {
    double& off = loads.contact_offset[p];
    if (cache.touched_stamp[p] != cache.stamp && !std::isnan(off)) off = 0.0;
  }
}

std::vector<PairDistance> CalcContactPairDistances(const Model& m, const Kinematics& kin) {
  std::vector<PairDistance> out;
  out.reserve(m.contact_pairs.size());
  for (size_t p = 0; p < m.contact_pairs.size(); ++p) {
    const ContactPair& cp = m.contact_pairs[p];
    const Surface& sa = m.surfaces[cp.surface_a];
    const Surface& sb = m.surfaces[cp.surface_b];
    const PlacedSurface a = PlaceSurface(kin, sa), b = PlaceSurface(kin, sb);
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
