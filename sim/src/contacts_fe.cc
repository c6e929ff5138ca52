// CONTACT.MB_FE loads: FE nodes against multibody surfaces (docs/theory/facets.md).

#include <algorithm>
#include <cmath>

#include "manikin/sim/forces.h"

namespace manikin::sim {

namespace {

// As for MB contacts (contacts.cc): the slip speed over which friction turns.
constexpr double kFrictionVelocity = 1e-2;  // [m/s]

// The penetration of a node at x (its shell's half-thickness included) into the surface,
// and the outward normal of the surface there; false when the node is apart. `reach` is
// how far from the surface a node can touch (the largest half-thickness of the group).
bool NodePenetration(const Surface& sf, const PlacedSurface& ps, double boundary_width,
                     const Eigen::Vector3d& x, double half_thickness, double& pen,
                     Eigen::Vector3d& normal) {
  if (sf.kind == SurfaceKind::kPlane) {
    const FinitePlane& pl = ps.plane;
    normal = CalcPlaneNormal(pl);
    const double height = normal.dot(x - pl.p1);  // above the plane, on its free side
    pen = half_thickness - height;
    if (!(pen > 0.0)) return false;
    return IsOverFinitePlane(pl, x - height * normal, boundary_width);
  }
  const PointSurfaceDistance d = CalcEllipsoidPointDistance(ps.ellipsoid, x);
  pen = half_thickness - d.distance;
  normal = d.normal;
  return pen > 0.0 && normal.allFinite() && !normal.isZero(0.0);
}

}  // namespace

void CalcFeContactLoads(const Model& m, const State& /*s*/, const Kinematics& kin,
                        ElementLoads& loads) {
  for (const FeContactPair& p : m.fe_contact_pairs) {
    const Contact& ct = m.contacts[p.contact];
    const Surface& sf = m.surfaces[p.surface];
    const FeGroup& g = m.fe_groups[p.group];
    const PlacedSurface ps = PlaceSurface(kin, sf);
    // Quick reject by the surface's bounding sphere (planes: none).
    const bool ellipsoid = sf.kind == SurfaceKind::kEllipsoid;
    const double bound =
        ellipsoid ? CalcEllipsoidBoundingRadius(ps.ellipsoid) : std::numeric_limits<double>::max();
    const LoadCharacteristic& ch = m.characteristics[p.characteristic];
    for (size_t k = 0; k < g.nodes.size(); ++k) {
      const int nd = g.nodes[k];
      const FeNode& node = m.fe_nodes[nd];
      Eigen::Vector3d x = node.p_L;
      if (node.link != kWorld) {
        const SpatialTransform& X = kin.X_link_world[node.link];
        x = X.r + X.E.transpose() * node.p_L;
      }
      const double half = 0.5 * m.fe_node_thickness[nd];
      if (ellipsoid && (x - ps.ellipsoid.center).norm() > bound + half) continue;
      double pen = 0.0;
      Eigen::Vector3d n;
      if (!NodePenetration(sf, ps, ct.boundary_width, x, half, pen, n)) continue;
      // The node's velocity relative to the surface's body, at the node.
      const Eigen::Vector3d v_rel =
          CalcPointVelocity(kin, node.link, x) - CalcPointVelocity(kin, sf.frame.link, x);
      const double rate = -v_rel.dot(n);  // > 0 while the node goes deeper
      HysteresisState& h = loads.hysteresis[p.first_hysteresis + static_cast<int>(k)];
      CharacteristicLoad l = Evaluate(ch, h, pen, rate);
      // STRESS: the characteristic's loads are stresses over the node's area.
      const double area = p.stress ? m.fe_node_area[nd] : 1.0;
      const double amp = ct.damping_amplification ? ct.damping_amplification->Evaluate(pen) : 1.0;
      const double elastic = area * l.elastic;
      const double damping = area * (l.damping + ct.damping_coefficient * amp * rate);
      const double Fn = std::max(0.0, elastic + damping + area * l.friction);
      const Eigen::Vector3d v_t = v_rel - v_rel.dot(n) * n;
      const double slip = v_t.norm();
      Eigen::Vector3d F = Fn * n;  // on the node, out of the surface
      double friction_power = 0.0;
      if (slip > 0.0 && (ct.friction_coefficient > 0.0 || ct.friction_function)) {
        const double mu =
            ct.friction_function ? ct.friction_function->Evaluate(slip) : ct.friction_coefficient;
        const double Ft = mu * Fn * std::tanh(slip / kFrictionVelocity);
        F -= Ft * (v_t / slip);
        friction_power = -Ft * slip;
      }
      ApplyForce(kin, node.link, x, F, loads.f_ext);
      ApplyForce(kin, sf.frame.link, x, -F, loads.f_ext);
      loads.dissipation_power += friction_power - (Fn - elastic) * rate;
      // The force on the slave side.
      loads.contact_force[p.contact] += p.surface_is_master ? F : Eigen::Vector3d(-F);
      loads.contact_penetration[p.contact] = std::max(loads.contact_penetration[p.contact], pen);
      ++loads.active_fe_nodes;
    }
  }
}

}  // namespace manikin::sim
