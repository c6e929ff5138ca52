// CONTACT.MB_FE loads: FE nodes against multibody surfaces (docs/theory/facets.md).

#include <algorithm>
#include <cmath>

#include "manikin/core/assert.h"
#include "manikin/sim/forces.h"

namespace manikin::sim {

namespace {

// The penetration of a node at x (its shell's half-thickness included) into the surface,
// and the outward normal of the surface there; false when the node is apart. `n_plane` is
// a plane's outward normal, computed once for the pair.
bool NodePenetration(const Surface& sf, const PlacedSurface& ps, const Eigen::Vector3d& n_plane,
                     double boundary_width, const Eigen::Vector3d& x, double half_thickness,
                     double& pen, Eigen::Vector3d& normal) {
  if (sf.kind == SurfaceKind::kPlane) {
    const FinitePlane& pl = ps.plane;
    normal = n_plane;
    const double height = normal.dot(x - pl.p1);  // above the plane, on its free side
    pen = half_thickness - height;
    if (!(pen > 0.0)) return false;
    return IsOverFinitePlane(pl, x - height * normal, boundary_width);
  }
  // A cheap lower bound first: with u = y / a (local y), the unit ball of the degree's norm
  // is the ellipsoid, and |dy| >= a_min |du| >= a_min (||u||_n - 1) outside it; a node
  // farther than its half-thickness cannot touch, and most candidates of a tree's leaf are.
  const Ellipsoid& e = ps.ellipsoid;
  const double f = CalcEllipsoidImplicit(e, x);  // ||u||_n^n - 1
  if (f > 0.0) {
    const double norm = e.degree == 2.0 ? std::sqrt(f + 1.0) : std::pow(f + 1.0, 1.0 / e.degree);
    if (e.semi_axes.minCoeff() * (norm - 1.0) > half_thickness) return false;
  }
  const PointSurfaceDistance d = CalcEllipsoidPointDistance(e, x);
  pen = half_thickness - d.distance;
  normal = d.normal;
  return pen > 0.0 && normal.allFinite() && !normal.isZero(0.0);
}

// The bound of a surface the nodes are tested against, in a section's link frame: a sphere
// (centre, radius) for an ellipsoid, a half-space (normal, offset) for a plane.
struct SurfaceBound {
  bool plane = false;
  Eigen::Vector3d c_or_n = Eigen::Vector3d::Zero();
  double r_or_d = 0.0;
};

// Whether box b can hold a node within `reach` of the surface's bound.
bool BoxNear(const FeNodeBox& b, const SurfaceBound& s, double reach) {
  const Eigen::Vector3d lo = b.min.cast<double>(), hi = b.max.cast<double>();
  if (s.plane) {
    // The lowest point of the box over the plane (normal n, n . x = d on the plane).
    double h = -s.r_or_d;
    for (int i = 0; i < 3; ++i) h += s.c_or_n[i] * (s.c_or_n[i] > 0 ? lo[i] : hi[i]);
    return h <= reach;
  }
  const Eigen::Vector3d q = s.c_or_n.cwiseMax(lo).cwiseMin(hi);
  const double r = s.r_or_d + reach;
  return (q - s.c_or_n).squaredNorm() <= r * r;
}

// One node of pair p (the k-th of its group) against the placed surface: its loads.
void NodeLoads(const Model& m, const Kinematics& kin, const FeContactPair& p,
               const PlacedSurface& ps, const Eigen::Vector3d& n_plane, int k,
               ElementLoads& loads) {
  const Contact& ct = m.contacts[p.contact];
  const Surface& sf = m.surfaces[p.surface];
  const int nd = m.fe_groups[p.group].nodes[k];
  const FeNode& node = m.fe_nodes[nd];
  Eigen::Vector3d x = node.p_L;
  if (node.link != kWorld) {
    const SpatialTransform& X = kin.X_link_world[node.link];
    x = X.r + X.E.transpose() * node.p_L;
  }
  double pen = 0.0;
  Eigen::Vector3d n;
  if (!NodePenetration(sf, ps, n_plane, ct.boundary_width, x, 0.5 * m.fe_node_thickness[nd], pen,
                       n))
    return;
  // The node's velocity relative to the surface's body, at the node; the node is side B.
  const Eigen::Vector3d v_rel =
      CalcPointVelocity(kin, node.link, x) - CalcPointVelocity(kin, sf.frame.link, x);
  // STRESS: the characteristic's loads are stresses over the node's area.
  const ContactPointForce cf = CalcContactPointForce(ct, m.characteristics[p.characteristic],
                                                     loads.hysteresis[p.first_hysteresis + k], pen,
                                                     n, v_rel, p.stress ? m.fe_node_area[nd] : 1.0);
  ApplyForce(kin, node.link, x, cf.F, loads.f_ext);
  ApplyForce(kin, sf.frame.link, x, -cf.F, loads.f_ext);
  loads.dissipation_power += cf.dissipation;
  // The force on the slave side.
  loads.contact_force[p.contact] += p.surface_is_master ? cf.F : Eigen::Vector3d(-cf.F);
  loads.contact_penetration[p.contact] = std::max(loads.contact_penetration[p.contact], pen);
  ++loads.active_fe_nodes;
}

}  // namespace

void CalcFeContactLoads(const Model& m, const State& /*s*/, const Kinematics& kin,
                        ElementLoads& loads) {
  for (const FeContactPair& p : m.fe_contact_pairs) {
    const Surface& sf = m.surfaces[p.surface];
    const FeGroup& g = m.fe_groups[p.group];
    const PlacedSurface ps = PlaceSurface(kin, sf);
    const bool plane = sf.kind == SurfaceKind::kPlane;
    const Eigen::Vector3d n_W = plane ? CalcPlaneNormal(ps.plane) : Eigen::Vector3d::Zero();
    const double radius = plane ? 0.0 : CalcEllipsoidBoundingRadius(ps.ellipsoid);
    for (const FeSection& sec : g.sections) {
      // The surface's bound in the section's link frame, where its box tree is.
      SurfaceBound b;
      b.plane = plane;
      Eigen::Matrix3d E = Eigen::Matrix3d::Identity();
      Eigen::Vector3d r = Eigen::Vector3d::Zero();
      if (sec.link != kWorld) E = kin.X_link_world[sec.link].E, r = kin.X_link_world[sec.link].r;
      if (plane) {
        b.c_or_n = E * n_W;
        b.r_or_d = n_W.dot(ps.plane.p1 - r);
      } else {
        b.c_or_n = E * (ps.ellipsoid.center - r);
        b.r_or_d = radius;
      }
      // The tree, depth first, with a fixed stack (no allocation in the step).
      int stack[64];
      int top = 0;
      stack[top++] = sec.root;
      while (top > 0) {
        const FeNodeBox& box = g.boxes[stack[--top]];
        if (!BoxNear(box, b, g.max_half_thickness)) continue;
        if (box.count > 0) {
          for (int k = box.first; k < box.first + box.count; ++k)
            NodeLoads(m, kin, p, ps, n_W, k, loads);
        } else {
          // A median-split tree is at most log2(nodes) + 1 deep; the stack holds one more.
          MANIKIN_ASSERT(top + 2 <= 64, "CalcFeContactLoads: a node tree deeper than 62");
          stack[top++] = box.first;
          stack[top++] = box.first + 1;
        }
      }
    }
  }
}

}  // namespace manikin::sim
