#pragma once
// The shape of a hyper-ellipsoid and its local support, projection and implicit function, and
// the API-misuse checks of the contact geometry: private to geometry.cc, in a header so that
// the hot shape functions stay inline there.

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "manikin/core/geometry.h"

namespace manikin::geometry_detail {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// ---------------------------------------------------------------------------------------
// API misuse.

inline std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

inline std::string Vec(const Vector3d& v) {
  return "(" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + ")";
}

[[noreturn]] inline void Misuse(const char* function, const std::string& what) {
  throw std::invalid_argument(std::string(function) + ": " + what);
}

inline void CheckEllipsoid(const Ellipsoid& e, const char* function) {
  const Vector3d& a = e.semi_axes;
  if (!(a.x() > 0.0 && a.y() > 0.0 && a.z() > 0.0) || !a.allFinite()) {
    Misuse(function, "ellipsoid semi_axes must be finite and positive, got " + Vec(a));
  }
  if (!(e.degree >= 2.0) || !std::isfinite(e.degree)) {
    Misuse(function, "ellipsoid degree must be finite and >= 2, got " + Num(e.degree));
  }
}

inline void CheckCylinder(const Cylinder& c, const char* function) {
  if (!(c.radius > 0.0) || !std::isfinite(c.radius) || !(c.length > 0.0) ||
      !std::isfinite(c.length)) {
    Misuse(function, "cylinder radius and length must be finite and positive, got radius " +
                         Num(c.radius) + ", length " + Num(c.length));
  }
}

// ---------------------------------------------------------------------------------------
// The shape of a hyper-ellipsoid and the powers of its degree. Integer degrees, the ones real
// decks use, take exact multiplications and roots instead of std::pow.

struct Shape {
  Vector3d a;      // [m] semi-axes
  Vector3d inv_a;  // [1/m]
  double n;        // degree
  int n_int;       // n if n is an integer in [2, 32], else 0
};

inline Shape MakeShape(const Ellipsoid& e) {
  Shape s;
  s.a = e.semi_axes;
  s.inv_a = e.semi_axes.cwiseInverse();
  s.n = e.degree;
  s.n_int = (e.degree <= 32.0 && e.degree == std::floor(e.degree)) ? static_cast<int>(e.degree) : 0;
  return s;
}

// x^(n-2) for x >= 0.
inline double PowNm2(double x, const Shape& s) {
  if (s.n_int != 0) {
    double r = 1.0;
    for (int i = 2; i < s.n_int; ++i) r *= x;
    return r;
  }
  return std::pow(x, s.n - 2.0);
}

// x^(1/n) for x >= 0.
inline double RootN(double x, const Shape& s) {
  switch (s.n_int) {
    case 2:
      return std::sqrt(x);
    case 3:
      return std::cbrt(x);
    case 4:
      return std::sqrt(std::sqrt(x));
    case 6:
      return std::cbrt(std::sqrt(x));
    case 8:
      return std::sqrt(std::sqrt(std::sqrt(x)));
    default:
      return std::pow(x, 1.0 / s.n);
  }
}

// x^(1/(n-1)) for x >= 0.
inline double RootNm1(double x, const Shape& s) {
  switch (s.n_int) {
    case 2:
      return x;
    case 3:
      return std::sqrt(x);
    case 4:
      return std::cbrt(x);
    case 5:
      return std::sqrt(std::sqrt(x));
    case 7:
      return std::cbrt(std::sqrt(x));
    case 9:
      return std::sqrt(std::sqrt(std::sqrt(x)));
    case 10:
      return std::cbrt(std::cbrt(x));
    default:
      return std::pow(x, 1.0 / (s.n - 1.0));
  }
}

// The support point y (local, relative to the centre) and support value h = d . y of the
// hyper-ellipsoid for a non-zero local direction d. Maximising d . y subject to
// sum |y_i / a_i|^n = 1 is Hölder's inequality with exponents n and q = n / (n - 1): with
// w_i = a_i d_i the maximiser is u_i = y_i / a_i = sign(w_i) |w_i|^(1/(n-1)) / N, where
// N = (sum |w_j|^q)^(1/n), and h = ||w||_q. The components are scaled by max |w_i| first so
// that no power under- or overflows.
struct Support {
  Vector3d y;
  double h;
};

inline Support LocalSupport(const Shape& s, const Vector3d& d) {
  const Vector3d w = s.a.cwiseProduct(d);
  if (s.n_int == 2) {
    const double nw = w.norm();
    return {s.a.cwiseProduct(w) / nw, nw};
  }
  const double m = w.cwiseAbs().maxCoeff();
  Vector3d z;
  double sum = 0.0;  // sum |w_i / m|^q
  for (int i = 0; i < 3; ++i) {
    const double wi = std::abs(w[i]) / m;
    z[i] = RootNm1(wi, s);
    sum += z[i] * wi;
  }
  const double N = RootN(sum, s);
  Vector3d y;
  for (int i = 0; i < 3; ++i) y[i] = s.a[i] * std::copysign(z[i], w[i]) / N;
  return {y, m * sum / N};
}

// A point on the surface in local coordinates with the local gradient and (diagonal)
// Hessian of f(y) = sum |y_i / a_i|^n - 1 there:
//   g_i = n / a_i * u_i |u_i|^(n-2),  H_ii = n (n - 1) / a_i^2 |u_i|^(n-2),  u = y / a.
struct SurfacePoint {
  Vector3d y;  // [m]
  Vector3d g;  // [1/m]
  Vector3d h;  // [1/m^2]
};

// Projects the local point x radially (along the ray from the centre) onto the surface and
// evaluates the gradient and Hessian there. False when x is (numerically) the centre.
inline bool ProjectAndEvaluate(const Shape& s, const Vector3d& x, SurfacePoint* out) {
  Vector3d u = x.cwiseProduct(s.inv_a);
  Vector3d t;        // |u_i|^(n-2)
  double sum = 0.0;  // sum |u_i|^n
  for (int i = 0; i < 3; ++i) {
    const double au = std::abs(u[i]);
    t[i] = PowNm2(au, s);
    sum += au * au * t[i];
  }
  if (!(sum > 1e-280) || !std::isfinite(sum)) return false;
  // On the ray, F(x) = sum^(1/n) is 1-homogeneous: x / F is on the surface.
  const double F = RootN(sum, s);
  // u / F and t / F^(n-2), by reciprocals (one division instead of six).
  const double inv_F = 1.0 / F;
  u *= inv_F;
  if (s.n_int != 2) t *= (F * F) / sum;  // 1 / F^(n-2); F^(n-2) = 1 for n = 2
  out->y = u.cwiseProduct(s.a);
  out->g = s.n * u.cwiseProduct(t).cwiseProduct(s.inv_a);
  out->h = s.n * (s.n - 1.0) * t.cwiseProduct(s.inv_a).cwiseProduct(s.inv_a);
  return true;
}

// f and its local gradient at an arbitrary local point.
inline double LocalImplicit(const Shape& s, const Vector3d& y, Vector3d* grad) {
  double f = -1.0;
  for (int i = 0; i < 3; ++i) {
    const double u = y[i] * s.inv_a[i];
    const double au = std::abs(u);
    const double t = PowNm2(au, s);
    f += au * au * t;
    if (grad != nullptr) (*grad)[i] = s.n * u * t * s.inv_a[i];
  }
  return f;
}

// A right-handed orthonormal basis (t1, t2) of the plane perpendicular to the unit vector u
// (Duff et al., "Building an orthonormal basis, revisited", JCGT 6(1), 2017). It jumps where
// u_z changes sign; the Newton iteration accepts any basis.
inline void TangentBasis(const Vector3d& u, Vector3d* t1, Vector3d* t2) {
  const double sign = std::copysign(1.0, u.z());
  const double a = -1.0 / (sign + u.z());
  const double b = u.x() * u.y() * a;
  *t1 = Vector3d(1.0 + sign * u.x() * u.x() * a, sign * b, -sign * u.x());
  *t2 = Vector3d(b, sign + u.y() * u.y() * a, -u.y());
}

}  // namespace manikin::geometry_detail
