// Contact geometry of hyper-ellipsoids, finite planes and cylinders
// (docs/theory/contacts.md, "Contact geometry").

#include "manikin/core/geometry.h"

#include "geometry_shape.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

namespace manikin {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Matrix2d = Eigen::Matrix2d;
using Matrix4d = Eigen::Matrix4d;
using Vector2d = Eigen::Vector2d;
using Vector4d = Eigen::Vector4d;

constexpr double kEps = std::numeric_limits<double>::epsilon();

using namespace geometry_detail;  // NOLINT(google-build-using-namespace): private helpers

// ---------------------------------------------------------------------------------------
// Ellipsoid pairs: the common-normal system.

// One ellipsoid of a pair, with what every iteration needs.
struct Body {
  Shape s;
  Matrix3d R;     // R_WS
  Vector3d c;     // [m] centre
  double radius;  // [m] a cheap bounding radius (exact for n = 2, the box diagonal else)
  double min_radius_of_curvature;  // [m] a_min^2 / a_max for n = 2, 0 (unknown) else
};

Body MakeBody(const Ellipsoid& e) {
  Body b{MakeShape(e), e.R, e.center, 0.0, 0.0};
  b.radius = b.s.n_int == 2 ? e.semi_axes.maxCoeff() : e.semi_axes.norm();
  if (b.s.n_int == 2) {
    const double amin = e.semi_axes.minCoeff();
    b.min_radius_of_curvature = amin * amin / b.radius;
  }
  return b;
}

// World support point and value of a body for a non-zero world direction.
Support WorldSupport(const Body& b, const Vector3d& d_W) {
  Support sp = LocalSupport(b.s, b.R.transpose() * d_W);
  sp.y = b.c + b.R * sp.y;  // now the world point
  return sp;
}

// phi(u) = h_A(u) + h_B(-u) - u . (c_B - c_A) with the two support points, for a unit u.
struct DirectionEval {
  Vector3d u, pa, pb;
  double phi;
};

DirectionEval EvalDirection(const Body& A, const Body& B, const Vector3d& u) {
  const Support sa = WorldSupport(A, u);
  const Support sb = WorldSupport(B, -u);
  return {u, sa.y, sb.y, sa.h + sb.h - u.dot(B.c - A.c)};
}

// The state of the Newton iteration: a surface point on each body and the residual of the
// common-normal conditions in the tangent basis (t1, t2) of u = normalize(N_a - N_b):
//   r1 = L T^T (N_a + N_b)   (antiparallel normals, scaled by the length L)
//   r2 = T^T (p_b - p_a)     (the connecting vector along the normal)
struct PairState {
  SurfacePoint sa, sb;
  Vector3d pa, pb;  // [m] world points
  Vector3d ga, gb;  // [1/m] world gradients
  double gna, gnb;  // [1/m] their norms
  Vector3d Na, Nb;  // unit outward normals
  Vector3d u;       // unit common normal from A towards B
  double m_norm;    // |N_a - N_b|
  Vector3d t1, t2;
  Vector4d r;
  double r_norm;  // |r|
  double rho;     // max |r_i| / L: the normal mismatch, and the gap mismatch over L
};

bool EvalPair(const Body& A, const Body& B, const SurfacePoint& sa, const SurfacePoint& sb,
              double L, PairState* st) {
  st->sa = sa;
  st->sb = sb;
  st->pa = A.c + A.R * sa.y;
  st->pb = B.c + B.R * sb.y;
  st->ga = A.R * sa.g;
  st->gb = B.R * sb.g;
  st->gna = st->ga.norm();
  st->gnb = st->gb.norm();
  st->Na = st->ga * (1.0 / st->gna);
  st->Nb = st->gb * (1.0 / st->gnb);
  // The normals must stay roughly antiparallel, otherwise u is meaningless.
  if (!(st->Na.dot(st->Nb) < 0.0)) return false;
  const Vector3d m = st->Na - st->Nb;
  st->m_norm = m.norm();
  st->u = m * (1.0 / st->m_norm);
  TangentBasis(st->u, &st->t1, &st->t2);
  const Vector3d s = st->Na + st->Nb;
  const Vector3d d = st->pb - st->pa;
  st->r << L * st->t1.dot(s), L * st->t2.dot(s), st->t1.dot(d), st->t2.dot(d);
  st->r_norm = st->r.norm();
  st->rho = st->r.cwiseAbs().maxCoeff() / L;
  return std::isfinite(st->r_norm);
}

// The tangent basis (t1, t2) of a pair state in one body's local coordinates, R^T t_i.
struct LocalTangents {
  std::array<Vector3d, 2> t;
};

LocalTangents ToLocal(const Body& b, const PairState& st) {
  const Matrix3d Rt = b.R.transpose();
  return {{Rt * st.t1, Rt * st.t2}};
}

// dp of the surface point for a tangential displacement t followed by the radial
// projection: the oblique projection Q t = t - y (g . t) / (g . y); and the change of the
// unit normal dN = (I - N N^T) H dp / |g|. All in the body's local coordinates (y, g, H of
// the surface point, t local), where H is diagonal; the Jacobian needs only dot products of
// these with the local tangents, which a rotation leaves unchanged.
void PointDerivatives(const SurfacePoint& sp, double gn, const LocalTangents& tl,
                      std::array<Vector3d, 2>* dp, std::array<Vector3d, 2>* dN) {
  const double inv_gy = 1.0 / sp.g.dot(sp.y);
  const Vector3d N = sp.g / gn;
  for (int j = 0; j < 2; ++j) {
    (*dp)[j] = tl.t[j] - sp.y * (sp.g.dot(tl.t[j]) * inv_gy);
    const Vector3d Hdp = sp.h.cwiseProduct((*dp)[j]);
    (*dN)[j] = (Hdp - N * N.dot(Hdp)) / gn;
  }
}

// The Jacobian of r with respect to the tangential displacements (delta_a, delta_b) of the
// two points in the basis (t1, t2). The basis turns with u: d t_i = -u (t_i . du), which
// adds the terms with alpha = u . (N_a + N_b) and beta = u . (p_b - p_a); its rotation about
// u is left out (it vanishes with the residual, so convergence stays quadratic).
Matrix4d PairJacobian(const PairState& st, const LocalTangents& ta, const LocalTangents& tb,
                      double L) {
  std::array<Vector3d, 2> dpa, dNa, dpb, dNb;
  PointDerivatives(st.sa, st.gna, ta, &dpa, &dNa);
  PointDerivatives(st.sb, st.gnb, tb, &dpb, &dNb);
  const double im = 1.0 / st.m_norm;
  const double alpha = st.u.dot(st.Na + st.Nb) * im;
  const double beta = st.u.dot(st.pb - st.pa) * im;
  Matrix4d J;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      const double tNa = ta.t[i].dot(dNa[j]), tNb = tb.t[i].dot(dNb[j]);
      J(i, j) = L * (1.0 - alpha) * tNa;
      J(i, 2 + j) = L * (1.0 + alpha) * tNb;
      J(2 + i, j) = -ta.t[i].dot(dpa[j]) - beta * tNa;
      J(2 + i, 2 + j) = tb.t[i].dot(dpb[j]) + beta * tNb;
    }
  }
  return J;
}

// Second-order check at a solution: u is a local minimum of phi on the sphere when
// R_A + R_B - phi I is positive definite (R = radii-of-curvature tensors, the inverses of the
// curvature tensors K = T^T H T / |g|). With the parallel sum K_AB = K_A (K_A + K_B)^-1 K_B =
// (R_A + R_B)^-1 this reads phi * lambda_max(K_AB) < 1, which stays finite where a surface of
// degree > 2 is flat (K singular, R infinite).
bool IsLocalMinimum(const Body& A, const Body& B, const PairState& st, double phi) {
  // K_AB <= K_A and K_AB <= K_B: an overlap below the smallest radius of curvature of an
  // ellipsoid (n = 2) is always a minimum.
  if (phi < std::max(A.min_radius_of_curvature, B.min_radius_of_curvature)) return true;
  const std::array<Vector3d, 2> T = {st.t1, st.t2};
  Matrix2d Ka, Kb;
  for (int j = 0; j < 2; ++j) {
    const Vector3d Ha = A.R * st.sa.h.cwiseProduct(A.R.transpose() * T[j]);
    const Vector3d Hb = B.R * st.sb.h.cwiseProduct(B.R.transpose() * T[j]);
    for (int i = 0; i < 2; ++i) {
      Ka(i, j) = T[i].dot(Ha) / st.gna;
      Kb(i, j) = T[i].dot(Hb) / st.gnb;
    }
  }
  Matrix2d S = Ka + Kb;
  const double tr = S.trace();
  if (!(tr > 0.0)) return true;  // both flat in every direction: radii infinite
  S.diagonal().array() += 1e-12 * tr;
  Matrix2d Kab = Ka * S.inverse() * Kb;
  Kab = 0.5 * (Kab + Kab.transpose()).eval();
  const double mean = 0.5 * Kab.trace();
  const double dev = std::sqrt(std::max(
      0.0, 0.25 * (Kab(0, 0) - Kab(1, 1)) * (Kab(0, 0) - Kab(1, 1)) + Kab(0, 1) * Kab(0, 1)));
  return phi * (mean + dev) <= 1.0 + 1e-9;
}

struct NewtonResult {
  bool converged = false;
  int iterations = 0;
  PairState st;
};

// Solves A x = b by Gaussian elimination with partial pivoting, unrolled for 4 x 4 (the
// general LU of Eigen cost more than the rest of a Newton step). A zero pivot gives a
// non-finite x, which the caller treats as a singular Jacobian.
Vector4d Solve4(Matrix4d A, Vector4d b) {
  for (int c = 0; c < 4; ++c) {
    int piv = c;
    for (int r = c + 1; r < 4; ++r) {
      if (std::abs(A(r, c)) > std::abs(A(piv, c))) piv = r;
    }
    if (A(piv, c) == 0.0) return Vector4d::Constant(std::numeric_limits<double>::quiet_NaN());
    if (piv != c) {
      A.row(c).swap(A.row(piv));
      std::swap(b[c], b[piv]);
    }
    for (int r = c + 1; r < 4; ++r) {
      const double f = A(r, c) / A(c, c);
      A.row(r).tail(3 - c) -= f * A.row(c).tail(3 - c);
      b[r] -= f * b[c];
    }
  }
  Vector4d x;
  for (int r = 3; r >= 0; --r) {
    double v = b[r];
    for (int k = r + 1; k < 4; ++k) v -= A(r, k) * x[k];
    x[r] = v / A(r, r);
  }
  return x;
}

// Damped Newton on the 4 x 4 common-normal system from the surface points (ya, yb) (local,
// projected onto the surfaces first). Each step is limited to half a bounding radius per
// point and backtracked until |r| decreases; the trial state of an accepted step is the next
// iterate, so the convergence test costs nothing extra.
NewtonResult SolveCommonNormal(const Body& A, const Body& B, const Vector3d& ya, const Vector3d& yb,
                               double L, double tol, int max_iterations) {
  NewtonResult res;
  SurfacePoint sa, sb;
  if (!ProjectAndEvaluate(A.s, ya, &sa) || !ProjectAndEvaluate(B.s, yb, &sb) ||
      !EvalPair(A, B, sa, sb, L, &res.st)) {
    return res;
  }
  if (res.st.rho <= tol) {
    res.converged = true;
    return res;
  }
  PairState trial;
  for (int k = 0; k < max_iterations; ++k) {
    res.iterations = k + 1;
    const PairState& st = res.st;
    const LocalTangents ta = ToLocal(A, st), tb = ToLocal(B, st);
    const Matrix4d J = PairJacobian(st, ta, tb, L);
    Vector4d delta = Solve4(J, -st.r);
    if (!delta.allFinite()) {
      // Singular Jacobian (flat against flat): a damped least-squares step.
      const Matrix4d JtJ = J.transpose() * J;
      const double mu = 1e-12 * std::max(JtJ.trace(), 1e-300);
      delta = (JtJ + mu * Matrix4d::Identity()).ldlt().solve(-J.transpose() * st.r);
      if (!delta.allFinite()) return res;
    }
    // The step in local coordinates (a rotation keeps its length).
    const Vector3d da = ta.t[0] * delta[0] + ta.t[1] * delta[1];
    const Vector3d db = tb.t[0] * delta[2] + tb.t[1] * delta[3];
    double lambda = 1.0;
    const double na = da.norm(), nb = db.norm();
    if (na > 0.5 * A.radius) lambda = std::min(lambda, 0.5 * A.radius / na);
    if (nb > 0.5 * B.radius) lambda = std::min(lambda, 0.5 * B.radius / nb);
    bool accepted = false;
    for (int ls = 0; ls < 12 && !accepted; ++ls, lambda *= 0.5) {
      const Vector3d xa = st.sa.y + lambda * da;
      const Vector3d xb = st.sb.y + lambda * db;
      accepted = ProjectAndEvaluate(A.s, xa, &sa) && ProjectAndEvaluate(B.s, xb, &sb) &&
                 EvalPair(A, B, sa, sb, L, &trial) &&
                 trial.r_norm < (1.0 - 1e-4 * lambda) * st.r_norm;
    }
    if (!accepted) return res;
    res.st = trial;
    if (res.st.rho <= tol) {
      res.converged = true;
      return res;
    }
  }
  return res;
}

// Projected gradient descent of phi on the unit sphere with Armijo backtracking, along great
// circles: the robust, slow fallback. The gradient of phi on the sphere is the tangential
// part of p_a - p_b.
DirectionEval DescendPhi(const Body& A, const Body& B, const DirectionEval& start, double L,
                         int max_iterations, int* iterations) {
  DirectionEval cur = start;
  double angle = 0.1;  // [rad] trial step
  for (int k = 0; k < max_iterations; ++k) {
    const Vector3d dp = cur.pa - cur.pb;
    const Vector3d G = dp - cur.u * cur.u.dot(dp);
    const double gn = G.norm();
    if (gn <= 1e-13 * L || angle < 1e-15) break;
    ++*iterations;
    const Vector3d dir = G / gn;
    const DirectionEval next =
        EvalDirection(A, B, (std::cos(angle) * cur.u - std::sin(angle) * dir).normalized());
    if (next.phi <= cur.phi - 1e-4 * angle * gn) {
      cur = next;
      angle = std::min(2.0 * angle, 0.5);
    } else {
      angle *= 0.25;
    }
  }
  return cur;
}

// The directions of a cold start: the centre line, the principal axes of both ellipsoids,
// the cross products of their axes, and a Fibonacci sphere of kFibonacci directions in A's
// frame (so that the choice turns with the bodies), each fixed direction with both signs.
constexpr int kFibonacci = 64;
constexpr int kSeeds = 3;

const std::array<Vector3d, kFibonacci>& FibonacciDirections() {
  static const std::array<Vector3d, kFibonacci> dirs = [] {
    std::array<Vector3d, kFibonacci> d;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < kFibonacci; ++k) {
      const double z = 1.0 - 2.0 * (k + 0.5) / kFibonacci, r = std::sqrt(1.0 - z * z);
      d[k] = Vector3d(r * std::cos(golden * k), r * std::sin(golden * k), z);
    }
    return d;
  }();
  return dirs;
}

// The kSeeds directions of smallest phi that are at least 0.3 rad apart, best first, from the
// fixed directions and, if asked, the Fibonacci directions; returns how many (at least 1).
int ColdStartSeeds(const Body& A, const Body& B, bool fibonacci,
                   std::array<DirectionEval, kSeeds>* seeds) {
  std::array<DirectionEval, kSeeds>& best = *seeds;
  int count = 0;
  auto offer = [&](const Vector3d& u) {
    const DirectionEval e = EvalDirection(A, B, u);
    // A candidate close to a kept seed replaces it only if it is better.
    for (int i = 0; i < count; ++i) {
      if (best[i].u.dot(u) > 0.955) {
        if (e.phi < best[i].phi) {
          best[i] = e;
          for (int j = i; j > 0 && best[j].phi < best[j - 1].phi; --j)
            std::swap(best[j], best[j - 1]);
        }
        return;
      }
    }
    if (count < kSeeds) {
      best[count++] = e;
    } else if (e.phi < best[kSeeds - 1].phi) {
      best[kSeeds - 1] = e;
    } else {
      return;
    }
    for (int j = count - 1; j > 0 && best[j].phi < best[j - 1].phi; --j)
      std::swap(best[j], best[j - 1]);
  };
  const Vector3d dc = B.c - A.c;
  const double ndc = dc.norm();
  if (ndc > 0.0) offer(dc / ndc);
  for (int i = 0; i < 3; ++i) {
    offer(A.R.col(i));
    offer(-A.R.col(i));
    offer(B.R.col(i));
    offer(-B.R.col(i));
    for (int j = 0; j < 3; ++j) {
      const Vector3d x = A.R.col(i).cross(B.R.col(j));
      const double nx = x.norm();
      if (nx > 1e-3) {
        offer(x / nx);
        offer(-x / nx);
      }
    }
  }
  if (fibonacci) {
    for (const Vector3d& d : FibonacciDirections()) offer(A.R * d);
  }
  return count;
}

ContactGeometry ResultFromPoints(const Vector3d& u, const Vector3d& pa, const Vector3d& pb,
                                 double phi, int iterations) {
  ContactGeometry c;
  c.touching = phi > 0.0;
  c.penetration = c.touching ? phi : 0.0;
  c.normal = u;
  c.point_a = pa;
  c.point_b = pb;
  c.point = 0.5 * (pa + pb);
  c.iterations = iterations;
  return c;
}

// ---------------------------------------------------------------------------------------
// Cylinder mantle: F(theta) = radius + h_E(-v) - v . (c_E - c_C) over radial directions v.

struct MantleEval {
  double theta, F, dF;
  Vector3d v, p;  // radial direction, deepest point of the ellipsoid towards the axis
};

MantleEval EvalMantle(const Body& E, const Cylinder& C, const Vector3d& ex, const Vector3d& ey,
                      double theta) {
  MantleEval m;
  m.theta = theta;
  const double ct = std::cos(theta), st = std::sin(theta);
  m.v = ct * ex + st * ey;
  const Vector3d dv = -st * ex + ct * ey;
  const Support sp = WorldSupport(E, -m.v);
  m.p = sp.y;
  m.F = C.radius + sp.h - m.v.dot(E.c - C.center);
  m.dF = -dv.dot(m.p - C.center);
  return m;
}

}  // namespace

// ---------------------------------------------------------------------------------------

ContactGeometry ReverseContact(const ContactGeometry& c) {
  ContactGeometry r = c;
  r.normal = -c.normal;
  r.point_a = c.point_b;
  r.point_b = c.point_a;
  return r;
}

double CalcEllipsoidImplicit(const Ellipsoid& e, const Eigen::Vector3d& p_W) {
  CheckEllipsoid(e, "CalcEllipsoidImplicit");
  return LocalImplicit(MakeShape(e), e.R.transpose() * (p_W - e.center), nullptr);
}

Eigen::Vector3d CalcEllipsoidImplicitGradient(const Ellipsoid& e, const Eigen::Vector3d& p_W) {
  CheckEllipsoid(e, "CalcEllipsoidImplicitGradient");
  Vector3d g;
  LocalImplicit(MakeShape(e), e.R.transpose() * (p_W - e.center), &g);
  return e.R * g;
}

Eigen::Vector3d CalcEllipsoidNormal(const Ellipsoid& e, const Eigen::Vector3d& p_W) {
  CheckEllipsoid(e, "CalcEllipsoidNormal");
  Vector3d g;
  LocalImplicit(MakeShape(e), e.R.transpose() * (p_W - e.center), &g);
  const double gn = g.norm();
  if (!(gn > 0.0)) return Vector3d::Zero();
  return e.R * (g / gn);
}

Eigen::Vector3d CalcEllipsoidSupportPoint(const Ellipsoid& e, const Eigen::Vector3d& d_W) {
  CheckEllipsoid(e, "CalcEllipsoidSupportPoint");
  if (!(d_W.norm() > 0.0) || !d_W.allFinite()) {
    Misuse("CalcEllipsoidSupportPoint", "direction must be finite and non-zero, got " + Vec(d_W));
  }
  return e.center + e.R * LocalSupport(MakeShape(e), e.R.transpose() * d_W).y;
}

double CalcEllipsoidSupportValue(const Ellipsoid& e, const Eigen::Vector3d& d_W) {
  CheckEllipsoid(e, "CalcEllipsoidSupportValue");
  const double nd = d_W.norm();
  if (!(nd > 0.0) || !d_W.allFinite()) {
    Misuse("CalcEllipsoidSupportValue", "direction must be finite and non-zero, got " + Vec(d_W));
  }
  return LocalSupport(MakeShape(e), e.R.transpose() * (d_W / nd)).h;
}

Eigen::Vector3d CalcEllipsoidRadialPoint(const Ellipsoid& e, const Eigen::Vector3d& p_W) {
  CheckEllipsoid(e, "CalcEllipsoidRadialPoint");
  SurfacePoint sp;
  if (!ProjectAndEvaluate(MakeShape(e), e.R.transpose() * (p_W - e.center), &sp)) {
    Misuse("CalcEllipsoidRadialPoint", "point " + Vec(p_W) + " is the ellipsoid centre");
  }
  return e.center + e.R * sp.y;
}

PointSurfaceDistance CalcEllipsoidPointDistance(const Ellipsoid& e, const Eigen::Vector3d& p_W) {
  CheckEllipsoid(e, "CalcEllipsoidPointDistance");
  PointSurfaceDistance out;
  const Shape shape = MakeShape(e);
  const Vector3d p = e.R.transpose() * (p_W - e.center);  // local
  SurfacePoint sp;
  if (!ProjectAndEvaluate(shape, p, &sp)) return out;  // the centre: no direction
  auto finish = [&](const SurfacePoint& x, bool converged) {
    const Vector3d n = x.g.normalized();
    out.converged = converged;
    out.distance = n.dot(p - x.y);
    out.point = e.center + e.R * x.y;
    out.normal = e.R * n;
    return out;
  };
  // The residual r_i = t_i . (p - x) in the tangent basis of the normal at x; with
  // s = N . (p - x), its Jacobian for a tangential step delta_j followed by the radial
  // projection is J_ij = -t_i . dp_j - s t_i . dN_j (dp, dN as in PointDerivatives).
  const double scale = shape.a.maxCoeff();
  for (int k = 0; k < 30; ++k) {
    const double gn = sp.g.norm();
    const Vector3d N = sp.g / gn;
    Vector3d t1, t2;
    TangentBasis(N, &t1, &t2);
    const Vector3d d = p - sp.y;
    const Eigen::Vector2d r(t1.dot(d), t2.dot(d));
    if (r.norm() <= 1e-12 * scale) return finish(sp, true);
    const double s = N.dot(d);
    const double inv_gy = 1.0 / sp.g.dot(sp.y);
    const std::array<Vector3d, 2> t = {t1, t2};
    Eigen::Matrix2d J;
    for (int j = 0; j < 2; ++j) {
      const Vector3d dp = t[j] - sp.y * (sp.g.dot(t[j]) * inv_gy);
      const Vector3d Hdp = sp.h.cwiseProduct(dp);
      const Vector3d dN = (Hdp - N * N.dot(Hdp)) / gn;
      for (int i = 0; i < 2; ++i) J(i, j) = -t[i].dot(dp) - s * t[i].dot(dN);
    }
    const Eigen::Vector2d delta = J.partialPivLu().solve(-r);
    if (!delta.allFinite()) break;
    // Backtrack until the residual decreases (a step at most half the largest semi-axis).
    double lambda = std::min(1.0, 0.5 * scale / std::max(delta.norm(), 1e-300));
    bool accepted = false;
    SurfacePoint trial;
    for (int ls = 0; ls < 20 && !accepted; ++ls, lambda *= 0.5) {
      if (!ProjectAndEvaluate(shape, sp.y + lambda * (delta[0] * t1 + delta[1] * t2), &trial))
        continue;
      const Vector3d Nt = trial.g.normalized();
      Vector3d u1, u2;
      TangentBasis(Nt, &u1, &u2);
      const Vector3d dt = p - trial.y;
      accepted = Eigen::Vector2d(u1.dot(dt), u2.dot(dt)).norm() < r.norm();
    }
    if (!accepted) break;
    sp = trial;
    out.iterations = k + 1;
  }
  // Not settled: the radial point (its distance bounds the true one's size from above).
  SurfacePoint radial;
  ProjectAndEvaluate(shape, p, &radial);
  PointSurfaceDistance fallback = finish(radial, false);
  fallback.distance = (p.norm() >= radial.y.norm() ? 1.0 : -1.0) * (p - radial.y).norm();
  return fallback;
}

double CalcEllipsoidBoundingRadius(const Ellipsoid& e) {
  CheckEllipsoid(e, "CalcEllipsoidBoundingRadius");
  // max |y|^2 subject to sum |y_i / a_i|^n = 1 is, by Hölder with exponents n/2 and
  // r = n / (n - 2), ||(a_i^2)||_r; scaled by the largest a_i^2 against overflow.
  const Vector3d a2 = e.semi_axes.cwiseProduct(e.semi_axes);
  const double m = a2.maxCoeff();
  if (e.degree == 2.0) return std::sqrt(m);
  const double r = e.degree / (e.degree - 2.0);
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) sum += std::pow(a2[i] / m, r);
  return std::sqrt(m * std::pow(sum, 1.0 / r));
}

AlignedBox CalcEllipsoidBoundingBox(const Ellipsoid& e) {
  CheckEllipsoid(e, "CalcEllipsoidBoundingBox");
  const Shape s = MakeShape(e);
  Vector3d half;
  // The half-extent along world axis k is the support value for e_k, whose local
  // coordinates are row k of R.
  for (int k = 0; k < 3; ++k) half[k] = LocalSupport(s, e.R.row(k).transpose()).h;
  return {e.center - half, e.center + half};
}

Eigen::Vector3d CalcPlaneNormal(const FinitePlane& plane) {
  const Vector3d e1 = plane.p2 - plane.p1, e2 = plane.p3 - plane.p1;
  const Vector3d cr = e1.cross(e2);
  const double area = cr.norm();
  if (!(area > 1e-14 * e1.norm() * e2.norm()) || !cr.allFinite()) {
    Misuse("CalcPlaneNormal", "plane points " + Vec(plane.p1) + ", " + Vec(plane.p2) + ", " +
                                  Vec(plane.p3) + " are collinear or not finite");
  }
  return cr / area;
}

double CalcCylinderBoundingRadius(const Cylinder& c) {
  CheckCylinder(c, "CalcCylinderBoundingRadius");
  return std::hypot(c.radius, 0.5 * c.length);
}

AlignedBox CalcCylinderBoundingBox(const Cylinder& c) {
  CheckCylinder(c, "CalcCylinderBoundingBox");
  Vector3d half;
  for (int k = 0; k < 3; ++k) {
    // Support of the cylinder along e_k: radius |P e_k| + length/2 |z . e_k|.
    const double zk = c.R(k, 2);
    half[k] = c.radius * std::sqrt(std::max(0.0, 1.0 - zk * zk)) + 0.5 * c.length * std::abs(zk);
  }
  return {c.center - half, c.center + half};
}

// ---------------------------------------------------------------------------------------

bool IsOverFinitePlane(const FinitePlane& b, const Vector3d& q, double boundary_width) {
  if (std::isinf(boundary_width)) return true;
  // Parallelogram coordinates of q, and the margins: an edge moved out by a distance w moves
  // s (or t) by w / height, with heights area / |e2| (across s) and area / |e1| (across t).
  const Vector3d e1 = b.p2 - b.p1, e2 = b.p3 - b.p1;
  const double area = e1.cross(e2).norm();
  const Vector3d v = q - b.p1;
  const double e11 = e1.dot(e1), e12 = e1.dot(e2), e22 = e2.dot(e2);
  const double det = e11 * e22 - e12 * e12;
  const double s_coord = (e22 * e1.dot(v) - e12 * e2.dot(v)) / det;
  const double t_coord = (e11 * e2.dot(v) - e12 * e1.dot(v)) / det;
  const double ms = boundary_width * std::sqrt(e22) / area;
  const double mt = boundary_width * std::sqrt(e11) / area;
  return s_coord >= -ms && s_coord <= 1.0 + ms && t_coord >= -mt && t_coord <= 1.0 + mt;
}

ContactGeometry CalcEllipsoidPlaneContact(const Ellipsoid& a, const FinitePlane& b,
                                          double boundary_width) {
  CheckEllipsoid(a, "CalcEllipsoidPlaneContact");
  if (!(boundary_width >= 0.0)) {
    Misuse("CalcEllipsoidPlaneContact",
           "boundary_width must be >= 0 (or +inf), got " + Num(boundary_width));
  }
  const Vector3d e1 = b.p2 - b.p1, e2 = b.p3 - b.p1;
  const Vector3d cr = e1.cross(e2);
  const double area = cr.norm();
  if (!(area > 1e-14 * e1.norm() * e2.norm()) || !cr.allFinite()) {
    Misuse("CalcEllipsoidPlaneContact", "plane points " + Vec(b.p1) + ", " + Vec(b.p2) + ", " +
                                            Vec(b.p3) + " are collinear or not finite");
  }
  const Vector3d n = cr / area;

  // The deepest point is the support point in -n; its depth below the plane.
  const Shape s = MakeShape(a);
  const Support sp = LocalSupport(s, a.R.transpose() * (-n));
  const Vector3d p = a.center + a.R * sp.y;
  const double centre_height = (a.center - b.p1).dot(n);
  const double depth = sp.h - centre_height;
  const Vector3d q = p + depth * n;  // projection onto the plane
  const bool inside = IsOverFinitePlane(b, q, boundary_width);

  ContactGeometry c;
  c.touching = depth > 0.0 && centre_height > 0.0 && inside;
  c.penetration = c.touching ? depth : 0.0;
  c.normal = -n;
  c.point_a = p;
  c.point_b = q;
  c.point = 0.5 * (p + q);
  c.iterations = 0;
  return c;
}

ContactGeometry CalcEllipsoidEllipsoidContact(const Ellipsoid& a, const Ellipsoid& b,
                                              EllipsoidPairCache* warm_start) {
  CheckEllipsoid(a, "CalcEllipsoidEllipsoidContact");
  CheckEllipsoid(b, "CalcEllipsoidEllipsoidContact");
  const Body A = MakeBody(a), B = MakeBody(b);

  // Broad test: bounding spheres apart.
  const Vector3d dc = B.c - A.c;
  const double dist = dc.norm();
  if (dist > A.radius + B.radius) {
    if (warm_start != nullptr) warm_start->valid = false;
    ContactGeometry c;
    c.normal = dc / dist;
    return c;
  }

  // L scales the normal residual to a length; the tolerance sits above the round-off of
  // world coordinates.
  const double L = A.radius + B.radius;
  const double tol = std::max(1e-12, 64.0 * kEps * (A.c.norm() + B.c.norm() + L) / L);
  constexpr int kMaxNewton = 30;
  constexpr int kMaxNewtonExtra = 12;
  constexpr int kMaxDescent = 400;
  int iterations = 0;

  // A solution: the common normal, the points (world and local) and phi.
  struct Candidate {
    Vector3d u, pa, pb, ya, yb;
    double phi;
  };
  auto from_state = [](const PairState& st) {
    return Candidate{st.u, st.pa, st.pb, st.sa.y, st.sb.y, st.u.dot(st.pa - st.pb)};
  };
  auto finish = [&](const Candidate& c) {
    if (warm_start != nullptr) *warm_start = {true, c.ya, c.yb};
    return ResultFromPoints(c.u, c.pa, c.pb, c.phi, iterations);
  };
  // Newton from the support points of a direction; accepted when it converges to a local
  // minimum of phi no higher than the start.
  auto newton_from = [&](const DirectionEval& u0, int max_iterations) -> std::optional<Candidate> {
    const NewtonResult r =
        SolveCommonNormal(A, B, A.R.transpose() * (u0.pa - A.c), B.R.transpose() * (u0.pb - B.c), L,
                          tol, max_iterations);
    iterations += r.iterations;
    const double phi = r.st.u.dot(r.st.pa - r.st.pb);
    if (r.converged && phi <= u0.phi + 1e-9 * L && IsLocalMinimum(A, B, r.st, phi))
      return from_state(r.st);
    return std::nullopt;
  };

  // Warm start from the previous solution.
  if (warm_start != nullptr && warm_start->valid) {
    const NewtonResult r =
        SolveCommonNormal(A, B, warm_start->y_a, warm_start->y_b, L, tol, kMaxNewton);
    iterations += r.iterations;
    if (r.converged && IsLocalMinimum(A, B, r.st, r.st.u.dot(r.st.pa - r.st.pb)))
      return finish(from_state(r.st));
  }

  // Cold start from the best seed direction, falling back to a descent of phi when Newton
  // fails or ends on a saddle. If Newton fails from there too, the descent's direction with
  // its support points is the answer (phi there is an upper bound of the overlap).
  std::array<DirectionEval, kSeeds> seeds;
  ColdStartSeeds(A, B, false, &seeds);
  std::optional<Candidate> best = newton_from(seeds[0], kMaxNewton);
  if (!best) {
    const DirectionEval ud = DescendPhi(A, B, seeds[0], L, kMaxDescent, &iterations);
    best = newton_from(ud, kMaxNewton);
    if (!best) {
      best = Candidate{
          ud.u,  ud.pa, ud.pb, A.R.transpose() * (ud.pa - A.c), B.R.transpose() * (ud.pb - B.c),
          ud.phi};
    }
  }
  // A deep overlap (more than the thinnest semi-axis) can have several local minima of phi:
  // Newton also from the best seeds of the fixed and the Fibonacci directions, and the
  // lowest minimum wins.
  if (best->phi > std::min(a.semi_axes.minCoeff(), b.semi_axes.minCoeff())) {
    const int n_seeds = ColdStartSeeds(A, B, true, &seeds);
    for (int k = 0; k < n_seeds; ++k) {
      const std::optional<Candidate> c = newton_from(seeds[k], kMaxNewtonExtra);
      if (c && c->phi < best->phi - 1e-9 * L) best = c;
    }
  }
  return finish(*best);
}

ContactGeometry CalcEllipsoidCylinderContact(const Ellipsoid& a, const Cylinder& b) {
  CheckEllipsoid(a, "CalcEllipsoidCylinderContact");
  CheckCylinder(b, "CalcEllipsoidCylinderContact");
  const Body E = MakeBody(a);
  const Vector3d delta = E.c - b.center;
  ContactGeometry none;
  if (delta.norm() > E.radius + std::hypot(b.radius, 0.5 * b.length)) return none;

  const Vector3d ex = b.R.col(0), ey = b.R.col(1), ez = b.R.col(2);
  const double half = 0.5 * b.length;
  auto radial_distance = [&](const Vector3d& p) {
    const Vector3d r = p - b.center;
    return (r - ez * ez.dot(r)).norm();
  };

  // Caps: the plane case with outward normals +ez and -ez.
  const Support top = WorldSupport(E, -ez);
  const double pen_top = half + top.h - ez.dot(delta);
  const Support bottom = WorldSupport(E, ez);
  const double pen_bottom = half + bottom.h + ez.dot(delta);
  if (!(pen_top > 0.0) || !(pen_bottom > 0.0)) return none;

  // Mantle: sample F(theta) at 16 angles and at the centre's own azimuth, then find the
  // root of F' in the bracket around the best sample (Illinois regula falsi).
  constexpr int kSamples = 16;
  constexpr double kStep = 2.0 * std::numbers::pi / kSamples;
  int evals = 0;
  MantleEval best = EvalMantle(E, b, ex, ey, 0.0);
  ++evals;
  for (int k = 1; k < kSamples; ++k) {
    const MantleEval m = EvalMantle(E, b, ex, ey, k * kStep);
    ++evals;
    if (m.F < best.F) best = m;
  }
  const double dx = ex.dot(delta), dy = ey.dot(delta);
  if (std::hypot(dx, dy) > 1e-12 * E.radius) {
    const MantleEval m = EvalMantle(E, b, ex, ey, std::atan2(dy, dx));
    ++evals;
    if (m.F < best.F) best = m;
  }
  if (best.dF != 0.0) {
    // The minimum lies on the side where F decreases.
    MantleEval lo = best, hi = best;
    if (best.dF > 0.0) {
      lo = EvalMantle(E, b, ex, ey, best.theta - kStep);
    } else {
      hi = EvalMantle(E, b, ex, ey, best.theta + kStep);
    }
    ++evals;
    if (lo.dF < 0.0 && hi.dF > 0.0) {
      double flo = lo.dF, fhi = hi.dF;
      int side = 0;  // which end moved last: -1 lo, +1 hi
      for (int it = 0; it < 60 && hi.theta - lo.theta > 1e-13; ++it) {
        const MantleEval m =
            EvalMantle(E, b, ex, ey, (lo.theta * fhi - hi.theta * flo) / (fhi - flo));
        ++evals;
        if (std::abs(m.dF) < std::abs(best.dF)) best = m;
        if (m.dF == 0.0) break;
        // Illinois: an end that stays twice in a row has its value halved.
        if (m.dF < 0.0) {
          lo = m;
          flo = m.dF;
          if (side == -1) fhi *= 0.5;
          side = -1;
        } else {
          hi = m;
          fhi = m.dF;
          if (side == +1) flo *= 0.5;
          side = +1;
        }
      }
    }
  }
  if (!(best.F > 0.0)) return none;

  // The valid face with the smallest penetration.
  struct Face {
    bool valid;
    double pen;
    Vector3d w, p;  // outward face normal of the cylinder, deepest point of the ellipsoid
  };
  const std::array<Face, 3> faces = {{
      {radial_distance(top.y) <= b.radius, pen_top, ez, top.y},
      {radial_distance(bottom.y) <= b.radius, pen_bottom, -ez, bottom.y},
      {std::abs(ez.dot(best.p - b.center)) <= half, best.F, best.v, best.p},
  }};
  const Face* chosen = nullptr;
  for (const Face& f : faces) {
    if (f.valid && (chosen == nullptr || f.pen < chosen->pen)) chosen = &f;
  }
  if (chosen == nullptr) return none;
  ContactGeometry c;
  c.touching = true;
  c.penetration = chosen->pen;
  c.normal = -chosen->w;
  c.point_a = chosen->p;
  c.point_b = chosen->p + chosen->pen * chosen->w;
  c.point = 0.5 * (c.point_a + c.point_b);
  c.iterations = evals;
  return c;
}

}  // namespace manikin
