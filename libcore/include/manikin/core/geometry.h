#pragma once
// Contact geometry of the analytic surfaces of multibody models: hyper-ellipsoids, finite
// planes and cylinders (docs/theory/contacts.md, "Contact geometry").
//
// Everything is in world (reference-space) coordinates W and SI units [m]. A surface's
// local frame S has its origin at the surface's centre and the columns of R = R_WS as its
// axes expressed in W, so a world point p_W has local coordinates y_S = R^T (p_W - center).
//
// A contact query answers: do two solids overlap, by how much, along which normal, and where
// do the equal and opposite forces act. It is a pure function of its arguments (plus, for
// ellipsoid pairs, an optional warm-start cache that only changes how fast the answer is
// found): the same input gives a bit-identical output.
//
// Preconditions on the data are API contracts: semi-axes, radius and length must be finite
// and positive, the degree finite and >= 2, plane points not collinear, the boundary width
// >= 0 (+inf allowed). Violations throw std::invalid_argument naming the function and the
// values. R must be a rotation matrix (orthonormal, det +1); this is not checked.

#include <Eigen/Dense>
#include <limits>

namespace manikin {

// A hyper-ellipsoid |y_x/a|^n + |y_y/b|^n + |y_z/c|^n = 1 in its local coordinates y_S,
// with n = degree >= 2 (real; n = 2 is the ellipsoid, large n approaches a box, Barr 1981).
// The solid is the inside (<= 1). Strictly convex for every n >= 2.
struct Ellipsoid {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();     // [m] p_WoSo_W
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();      // [-] R_WS, columns = local axes in W
  Eigen::Vector3d semi_axes = Eigen::Vector3d::Zero();  // [m] (a, b, c), all > 0
  double degree = 2.0;                                  // [-] n >= 2
};

// The parallelogram p1 + s (p2 - p1) + t (p3 - p1), s, t in [0, 1]. Its outward normal is
// n = normalize((p2 - p1) x (p3 - p1)); the material is on the -n side, so a surface touches
// the plane when it reaches below it from the +n side.
struct FinitePlane {
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();  // [m] POINT_1
  Eigen::Vector3d p2 = Eigen::Vector3d::Zero();  // [m] POINT_2
  Eigen::Vector3d p3 = Eigen::Vector3d::Zero();  // [m] POINT_3
};

// A solid circular cylinder with flat end caps: axis along local z, centred at `center`,
// occupying |y_z| <= length / 2 and y_x^2 + y_y^2 <= radius^2 in local coordinates.
struct Cylinder {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // [m] p_WoSo_W
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();   // [-] R_WS, column 2 = axis
  double radius = 0.0;                               // [m] > 0
  double length = 0.0;                               // [m] > 0, cap to cap
};

// An axis-aligned box in W, for a broad phase.
struct AlignedBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d max = Eigen::Vector3d::Zero();  // [m]
  bool Overlaps(const AlignedBox& o) const {
    return (min.array() <= o.max.array()).all() && (o.min.array() <= max.array()).all();
  }
};

// The result of a contact query between surface A (the first argument) and surface B.
//
// When touching: penetration > 0 is the overlap along `normal` (what B must be moved along
// `normal`, or A against it, to separate them); point_a is the deepest point of A (on A's
// surface, inside B), point_b the deepest point of B (on B's surface, inside A), with
// point_a - point_b = penetration * normal; `point` is their midpoint, where the equal and
// opposite contact forces act (the force on B is along +normal, the force on A along
// -normal).
//
// When not touching: penetration = 0. Each function states which of the other fields it
// still fills (e.g. the closest points of a separated ellipsoid pair); the others are zero.
// No field is ever NaN for valid input.
struct ContactGeometry {
  bool touching = false;
  double penetration = 0.0;                           // [m] >= 0
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();   // [-] unit, from A towards B
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  // [m] deepest point on A
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  // [m] deepest point on B
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // [m] midpoint, force application
  int iterations = 0;                                 // [-] solver iterations spent
};

// The same contact seen with A and B swapped: normal negated, point_a and point_b swapped.
ContactGeometry ReverseContact(const ContactGeometry& c);

// ---------------------------------------------------------------------------------------
// Hyper-ellipsoid helpers.

// The implicit function f(p) = sum_i |y_i / a_i|^n - 1 at the world point p: negative
// inside, zero on the surface, positive outside.
double CalcEllipsoidImplicit(const Ellipsoid& e, const Eigen::Vector3d& p_W);

// The gradient of f at p, expressed in W [1/m]. Zero only at the centre.
Eigen::Vector3d CalcEllipsoidImplicitGradient(const Ellipsoid& e, const Eigen::Vector3d& p_W);

// The outward unit normal at a surface point p (the normalised gradient of f; for a point
// off the surface, the normal of the level set through it). The zero vector at the centre.
Eigen::Vector3d CalcEllipsoidNormal(const Ellipsoid& e, const Eigen::Vector3d& p_W);

// The support point: the point of the ellipsoid farthest in direction d (any non-zero
// length), closed form for any degree (Hölder's inequality, docs/theory/contacts.md):
// with w_i = a_i d_i (d in local coordinates) and q = n / (n - 1),
//   y_i = a_i sign(w_i) |w_i|^(1/(n-1)) / (sum_j |w_j|^q)^(1/n).
// Its outward normal is d / |d|. Throws std::invalid_argument for d = 0.
Eigen::Vector3d CalcEllipsoidSupportPoint(const Ellipsoid& e, const Eigen::Vector3d& d_W);

// The support value h(d) = max over the ellipsoid of d . (x - center) = ||(a_i d_i)||_q for
// a unit d: the half-width of the ellipsoid's projection onto d [m]. Throws for d = 0.
double CalcEllipsoidSupportValue(const Ellipsoid& e, const Eigen::Vector3d& d_W);

// The point where the ray from the centre through p meets the surface (p != center).
Eigen::Vector3d CalcEllipsoidRadialPoint(const Ellipsoid& e, const Eigen::Vector3d& p_W);

// The nearest point of the ellipsoid's surface to p and the signed distance to it (positive
// outside, negative inside), for any degree: Newton on the two tangential conditions of the
// nearest point, started from the radial point, each iterate projected radially onto the
// surface (docs/theory/facets.md). `converged` is false at the centre or when the iteration
// does not settle (a point deeper than the surface's radius of curvature); the distance is
// then the radial one, an upper bound of the depth's size.
struct PointSurfaceDistance {
  bool converged = false;
  double distance = 0.0;                             // [m] signed, < 0 inside
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // [m] nearest surface point, world
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // outward unit normal there
  int iterations = 0;
};
PointSurfaceDistance CalcEllipsoidPointDistance(const Ellipsoid& e, const Eigen::Vector3d& p_W);

// The radius of the smallest sphere about the centre that holds the ellipsoid, exact for
// every degree: sqrt(||(a_i^2)||_r) with r = n / (n - 2) (max a_i for n = 2, sqrt(a^2 +
// b^2 + c^2) as n -> infinity).
double CalcEllipsoidBoundingRadius(const Ellipsoid& e);

// The tight axis-aligned box of the ellipsoid: half-extent h(e_k) along world axis k.
AlignedBox CalcEllipsoidBoundingBox(const Ellipsoid& e);

// ---------------------------------------------------------------------------------------
// Plane and cylinder helpers.

// The outward unit normal n = normalize((p2 - p1) x (p3 - p1)). Throws for collinear points.
Eigen::Vector3d CalcPlaneNormal(const FinitePlane& plane);

// The radius of the smallest sphere about the centre that holds the cylinder.
double CalcCylinderBoundingRadius(const Cylinder& c);

// The tight axis-aligned box of the cylinder.
AlignedBox CalcCylinderBoundingBox(const Cylinder& c);

// ---------------------------------------------------------------------------------------
// Contact queries.

// Boundary width of an infinite plane (BOUNDARY_WIDTH="INF" in a deck).
inline constexpr double kInfiniteBoundaryWidth = std::numeric_limits<double>::infinity();

// Whether the point q (on the plane or projected onto it) lies over the parallelogram of
// `plane` extended outwards by `boundary_width` [m] across each of its four edges
// (kInfiniteBoundaryWidth: everywhere). The boundary test of CalcEllipsoidPlaneContact.
bool IsOverFinitePlane(const FinitePlane& plane, const Eigen::Vector3d& q, double boundary_width);

// Ellipsoid A against finite plane B, closed form for any degree. The deepest point of the
// ellipsoid is its support point in direction -n; penetration is that point's depth below
// the plane; point_b is its orthogonal projection onto the plane; normal = -n (the force on
// the plane pushes into its material).
//
// Touching requires all of: depth > 0; the ellipsoid centre strictly on the +n side of the
// plane (so a plane can never pull an ellipsoid through itself); and point_b inside the
// parallelogram extended outwards by `boundary_width` [m] across each of its four edges
// (0 = the exact edges, kInfiniteBoundaryWidth = an infinite plane; the extended region is
// again a parallelogram, so its corners are extended along the edge directions). Only the
// deepest point is tested: an ellipsoid that still overlaps the parallelogram's edge while its
// deepest point's projection lies outside the extended region is not in contact.
//
// When not touching, normal, point_a, point_b and point are still filled (penetration 0).
ContactGeometry CalcEllipsoidPlaneContact(const Ellipsoid& a, const FinitePlane& b,
                                          double boundary_width = 0.0);

// Warm-start memory of one ordered ellipsoid pair (A, B) between calls, typically between
// time steps: the last common-normal points in each ellipsoid's local coordinates, so they
// move with the bodies. Keep one cache per pair and per order; a default cache means "cold".
struct EllipsoidPairCache {
  bool valid = false;
  Eigen::Vector3d y_a = Eigen::Vector3d::Zero();  // [m] point on A, A's local coordinates
  Eigen::Vector3d y_b = Eigen::Vector3d::Zero();  // [m] point on B, B's local coordinates
};

// Ellipsoid A against ellipsoid B (any degrees). Common-normal method: finds the points p_a
// on A and p_b on B with antiparallel outward normals and p_b - p_a along them, which are the
// stationary points of the overlap of the two bodies' projections onto an axis u,
//   phi(u) = h_A(u) + h_B(-u) - u . (c_B - c_A),
// and returns the one that minimises phi: the penetration (minimum translational distance)
// is phi(u*) = u* . (p_a - p_b) and normal = u*. The system is solved by Newton's method on
// the two surface points (4 unknowns, analytic Jacobian from the implicit functions'
// gradients and Hessians), warm-started from `warm_start` when it is valid, cold-started from
// the best of a fixed set of directions otherwise (with more seeds when the overlap is deeper
// than the thinnest semi-axis), with a projected-gradient descent on phi as fallback when
// Newton fails (docs/theory/contacts.md).
//
// A warm start follows the previous solution continuously; when two separate local minima
// of phi exchange order (deep overlaps) it keeps the one it followed, i.e. it keeps pushing
// B out the way it came in, while a cold start picks the lower one. A caller that stops
// querying a pair (e.g. because a broad phase dropped it) should reset its cache
// (valid = false), so that the next contact starts cold.
//
// Typical cost (Release, 2.1 GHz): 0.8-1 us warm (2 Newton iterations at dt = 1e-5 s),
// 3-8 us cold, 50 ns for the bounding-sphere reject.
//
// Returns touching = false without further work when the bounding spheres are apart (the
// cache is then invalidated; normal = the centre line, points zero). When the spheres overlap
// but the bodies do not, point_a and point_b are the closest points and normal the direction
// from A to B between them (penetration 0). `warm_start` may be null; if given it is updated.
ContactGeometry CalcEllipsoidEllipsoidContact(const Ellipsoid& a, const Ellipsoid& b,
                                              EllipsoidPairCache* warm_start = nullptr);

// Ellipsoid A against solid cylinder B. Three candidate faces, each a closed form or a 1-D
// minimisation over support points:
//   top / bottom cap: the plane case with outward normal +-axis, valid while the deepest
//     point's distance from the axis is <= radius;
//   mantle: the radial direction v (perpendicular to the axis) that minimises
//     radius + h_A(-v) - v . (c_A - c_B), found by sampling and a bracketed root search on its
//     derivative; valid while the deepest point's axial coordinate is within the caps.
// Touching requires a positive overlap on all three and at least one valid face; the valid
// face with the smallest penetration is the contact. Near the rim (the deepest point beyond
// both faces' extents) there is no contact: like a plane of zero boundary width, the rim
// itself is not a contact feature. normal = minus the cylinder face's outward normal.
// When not touching, the fields are zero apart from penetration 0.
ContactGeometry CalcEllipsoidCylinderContact(const Ellipsoid& a, const Cylinder& b);

}  // namespace manikin
