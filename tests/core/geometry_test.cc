// Contact geometry: closed forms, brute force over the surfaces, and invariants (symmetry,
// continuity, warm start = cold start, determinism).

#include "manikin/core/geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "manikin/core/rotation.h"

namespace manikin {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

Matrix3d RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

Ellipsoid Sphere(const Vector3d& c, double r) {
  return {c, Matrix3d::Identity(), Vector3d::Constant(r), 2.0};
}

// --- Brute force, independent of the library's formulas -------------------------------

Vector3d Direction(double th, double ph) {
  return {std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)};
}

// The surface point on the ray from the centre in local direction w, by its own formula.
Vector3d RayPoint(const Ellipsoid& e, const Vector3d& w) {
  double s = 0.0;
  for (int i = 0; i < 3; ++i) s += std::pow(std::abs(w[i]) / e.semi_axes[i], e.degree);
  return e.center + e.R * (w / std::pow(s, 1.0 / e.degree));
}

struct SurfaceMax {
  double value;
  Vector3d point;
};

// The maximum of f over the surface: a (th, ph) grid of the ray directions, then a compass
// search from the best grid point down to steps of 1e-13 rad.
SurfaceMax MaxOverSurface(const Ellipsoid& e, const std::function<double(const Vector3d&)>& f,
                          int n_th = 120) {
  double best_th = 0, best_ph = 0, best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n_th; ++i) {
    for (int j = 0; j < 2 * n_th; ++j) {
      const double th = (i + 0.5) * kPi / n_th, ph = j * kPi / n_th;
      const double v = f(RayPoint(e, Direction(th, ph)));
      if (v > best) best = v, best_th = th, best_ph = ph;
    }
  }
  for (double step = kPi / n_th; step > 1e-13;) {
    bool moved = false;
    const double cand[4][2] = {{step, 0}, {-step, 0}, {0, step}, {0, -step}};
    for (const auto& c : cand) {
      const double v = f(RayPoint(e, Direction(best_th + c[0], best_ph + c[1])));
      if (v > best) best = v, best_th += c[0], best_ph += c[1], moved = true;
    }
    if (!moved) step *= 0.5;
  }
  return {best, RayPoint(e, Direction(best_th, best_ph))};
}

// phi(u) = h_A(u) + h_B(-u) - u . (c_B - c_A): the overlap of the projections onto u.
double Overlap(const Ellipsoid& a, const Ellipsoid& b, const Vector3d& u) {
  return CalcEllipsoidSupportValue(a, u) + CalcEllipsoidSupportValue(b, -u) -
         u.dot(b.center - a.center);
}

// Brute-force minimum translational distance: the minimum of phi over a dense Fibonacci
// sphere, refined from the 4 best samples by shrinking local grid searches (11 x 11 points
// in the tangent plane, recentred on the best point, shrunk by 3 when the centre is best and
// by 1.5 when it moved).
double BruteForcePenetration(const Ellipsoid& a, const Ellipsoid& b, Vector3d* normal = nullptr) {
  constexpr int kN = 8000;
  std::vector<std::pair<double, Vector3d>> samples;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < kN; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / kN, r = std::sqrt(1.0 - z * z);
    const Vector3d u(r * std::cos(golden * k), r * std::sin(golden * k), z);
    samples.push_back({Overlap(a, b, u), u});
  }
  constexpr int kSeeds = 4;
  std::partial_sort(samples.begin(), samples.begin() + kSeeds, samples.end(),
                    [](const auto& x, const auto& y) { return x.first < y.first; });
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < kSeeds; ++s) {
    Vector3d u = samples[s].second;
    double v = samples[s].first;
    for (double step = 0.05; step > 1e-12;) {
      const Vector3d t1 = u.unitOrthogonal(), t2 = u.cross(t1);
      Vector3d best_w = u;
      for (int i = -5; i <= 5; ++i) {
        for (int j = -5; j <= 5; ++j) {
          const Vector3d w = (u + step / 5 * (i * t1 + j * t2)).normalized();
          const double vw = Overlap(a, b, w);
          if (vw < v) v = vw, best_w = w;
        }
      }
      step /= best_w == u ? 3.0 : 1.5;
      u = best_w;
    }
    if (v < best) {
      best = v;
      if (normal != nullptr) *normal = u;
    }
  }
  return best;
}

void ExpectFinite(const ContactGeometry& c) {
  EXPECT_TRUE(std::isfinite(c.penetration));
  EXPECT_TRUE(c.normal.allFinite());
  EXPECT_TRUE(c.point_a.allFinite());
  EXPECT_TRUE(c.point_b.allFinite());
  EXPECT_TRUE(c.point.allFinite());
}

// --- Hyper-ellipsoid helpers ------------------------------------------------------------

TEST(GeometryEllipsoid, SupportPointMatchesBruteForceMaximisationForEveryDegree) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n;
  double worst = 0.0;
  for (const double degree : {2.0, 2.5, 3.0, 4.0, 6.0, 8.0, 10.0}) {
    const Ellipsoid e{{0.3, -0.1, 0.8}, RandomRotation(rng), {0.09, 0.05, 0.02}, degree};
    for (int k = 0; k < 4; ++k) {
      const Vector3d d = Vector3d(n(rng), n(rng), n(rng)).normalized();
      const Vector3d p = CalcEllipsoidSupportPoint(e, d);
      const double h = CalcEllipsoidSupportValue(e, d);
      // On the surface, with the outward normal d, and h = d . (p - c).
      EXPECT_NEAR(CalcEllipsoidImplicit(e, p), 0.0, 1e-13) << degree;
      EXPECT_LT((CalcEllipsoidNormal(e, p) - d).norm(), 1e-12) << degree;
      EXPECT_NEAR(d.dot(p - e.center), h, 1e-15) << degree;
      // No surface point goes farther along d; the brute-force maximum agrees.
      const SurfaceMax m =
          MaxOverSurface(e, [&](const Vector3d& x) { return d.dot(x - e.center); });
      EXPECT_LE(m.value, h + 1e-15) << degree;
      EXPECT_NEAR(m.value, h, 1e-12) << degree;
      worst = std::max(worst, h - m.value);
    }
  }
  RecordProperty("worst_support_gap_m", std::to_string(worst));
}

TEST(GeometryEllipsoid, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(3);
  for (const double degree : {2.0, 3.5, 8.0}) {
    const Ellipsoid e{{0.1, 0.2, 0.3}, RandomRotation(rng), {0.08, 0.06, 0.04}, degree};
    const Vector3d p = e.center + Vector3d(0.03, -0.02, 0.025);
    const Vector3d g = CalcEllipsoidImplicitGradient(e, p);
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-7;
      const Vector3d dp = h * Vector3d::Unit(i);
      const double fd =
          (CalcEllipsoidImplicit(e, p + dp) - CalcEllipsoidImplicit(e, p - dp)) / (2 * h);
      EXPECT_NEAR(g[i], fd, 1e-6 * g.norm()) << degree;
    }
    EXPECT_LT((CalcEllipsoidNormal(e, p) - g.normalized()).norm(), 1e-15);
  }
  // At the centre the normal is the zero vector, not NaN.
  const Ellipsoid e = Sphere(Vector3d::Zero(), 0.1);
  EXPECT_EQ(CalcEllipsoidNormal(e, Vector3d::Zero()), Vector3d::Zero());
}

TEST(GeometryEllipsoid, BoundingRadiusAndBoxAreTight) {
  std::mt19937 rng(5);
  for (const double degree : {2.0, 2.2, 4.0, 10.0}) {
    const Ellipsoid e{{0.5, 0.1, -0.2}, RandomRotation(rng), {0.1, 0.04, 0.07}, degree};
    const double r = CalcEllipsoidBoundingRadius(e);
    const double brute =
        MaxOverSurface(e, [&](const Vector3d& x) { return (x - e.center).norm(); }).value;
    EXPECT_LE(brute, r + 1e-14) << degree;
    EXPECT_NEAR(brute, r, 1e-10) << degree;
    const AlignedBox box = CalcEllipsoidBoundingBox(e);
    for (int k = 0; k < 3; ++k) {
      const double hi = MaxOverSurface(e, [&](const Vector3d& x) { return x[k]; }).value;
      const double lo = -MaxOverSurface(e, [&](const Vector3d& x) { return -x[k]; }).value;
      EXPECT_NEAR(box.max[k], hi, 1e-12) << degree;
      EXPECT_NEAR(box.min[k], lo, 1e-12) << degree;
    }
  }
  // Closed forms: a sphere, and the box diagonal as the degree grows.
  EXPECT_DOUBLE_EQ(CalcEllipsoidBoundingRadius(Sphere(Vector3d::Zero(), 0.2)), 0.2);
  const Ellipsoid boxy{Vector3d::Zero(), Matrix3d::Identity(), {0.3, 0.2, 0.1}, 1e6};
  EXPECT_NEAR(CalcEllipsoidBoundingRadius(boxy), std::sqrt(0.14), 1e-5);
}

// --- Ellipsoid against plane --------------------------------------------------------------

TEST(GeometryPlane, SpherePenetrationClosedForm) {
  // A tilted square plane through the origin with normal n.
  const Matrix3d R = SuccessiveRotation({0, 1, 2}, {0.3, -0.2, 0.5});
  const Vector3d n = R.col(2);
  const FinitePlane plane{-R.col(0) - R.col(1), R.col(0) - R.col(1), -R.col(0) + R.col(1)};
  ASSERT_LT((CalcPlaneNormal(plane) - n).norm(), 1e-15);
  const Ellipsoid s = Sphere(0.2 * R.col(0) + 0.07 * n, 0.1);
  const ContactGeometry c = CalcEllipsoidPlaneContact(s, plane);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.penetration, 0.03, 1e-15);
  EXPECT_LT((c.normal + n).norm(), 1e-15);
  EXPECT_LT((c.point_a - (s.center - 0.1 * n)).norm(), 1e-15);
  EXPECT_LT((c.point_b - 0.2 * R.col(0)).norm(), 1e-15);
  EXPECT_LT((c.point_a - c.point_b - c.penetration * c.normal).norm(), 1e-15);
  // Just above the plane: no contact.
  EXPECT_FALSE(
      CalcEllipsoidPlaneContact(Sphere(0.2 * R.col(0) + 0.1000001 * n, 0.1), plane).touching);
}

TEST(GeometryPlane, RotatedEllipsoidMatchesSurfaceSampling) {
  std::mt19937 rng(7);
  const FinitePlane plane{{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}};  // z = 0, normal +z
  for (const double degree : {2.0, 4.0, 6.0}) {
    for (int k = 0; k < 3; ++k) {
      const Ellipsoid e{{0.1, 0.05, 0.02}, RandomRotation(rng), {0.1, 0.06, 0.03}, degree};
      const ContactGeometry c = CalcEllipsoidPlaneContact(e, plane);
      const SurfaceMax m =
          MaxOverSurface(e, [](const Vector3d& x) { return -x.z(); });  // depth below z=0
      ASSERT_GT(m.value, 0.0);
      ASSERT_TRUE(c.touching) << degree;
      EXPECT_NEAR(c.penetration, m.value, 1e-12) << degree;
      EXPECT_LE(m.value, c.penetration + 1e-15);
      EXPECT_LT((c.point_a - m.point).norm(), degree == 2.0 ? 1e-6 : 1e-3) << degree;
      EXPECT_NEAR(c.point_b.z(), 0.0, 1e-15);
    }
  }
}

TEST(GeometryPlane, BoundaryJustInsideAndJustOutsideTheEdge) {
  // The unit square in z = 0; a sphere whose deepest point projects to (x, 0.5).
  const FinitePlane plane{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  auto touching = [&](double x, double width) {
    return CalcEllipsoidPlaneContact(Sphere({x, 0.5, 0.09}, 0.1), plane, width).touching;
  };
  EXPECT_TRUE(touching(1.0 - 1e-9, 0.0));
  EXPECT_FALSE(touching(1.0 + 1e-9, 0.0));
  EXPECT_TRUE(touching(1e-9, 0.0));
  EXPECT_FALSE(touching(-1e-9, 0.0));
  // A boundary width extends each edge outwards by that distance.
  EXPECT_TRUE(touching(1.05 - 1e-9, 0.05));
  EXPECT_FALSE(touching(1.05 + 1e-9, 0.05));
  EXPECT_TRUE(touching(-0.05 + 1e-9, 0.05));
  EXPECT_FALSE(touching(-0.05 - 1e-9, 0.05));
  EXPECT_TRUE(touching(1e6, kInfiniteBoundaryWidth));
  // A skewed parallelogram: the margin is a distance perpendicular to the edge, not a
  // fraction of the side. Edges along (1, 0) and (1, 1); the edge s = 1 is the line through
  // (1, 0) with direction (1, 1); its perpendicular distance from a point is |x - y - 1|/sqrt 2.
  const FinitePlane skew{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  const double w = 0.02;
  const double x_edge = 1.5 + w * std::sqrt(2.0);  // at y = 0.5
  EXPECT_TRUE(CalcEllipsoidPlaneContact(Sphere({x_edge - 1e-9, 0.5, 0.09}, 0.1), skew, w).touching);
  EXPECT_FALSE(
      CalcEllipsoidPlaneContact(Sphere({x_edge + 1e-9, 0.5, 0.09}, 0.1), skew, w).touching);
}

// The boundary test on its own: a skewed parallelogram, its edges moved out by w along
// their normals (w / height in the edge's coordinate), and the infinite plane.
TEST(GeometryPlane, PointOverTheExtendedParallelogram) {
  const FinitePlane p{{0, 0, 0}, {2, 0, 0}, {1, 1, 0}};  // e1 = (2, 0, 0), e2 = (1, 1, 0)
  EXPECT_TRUE(IsOverFinitePlane(p, {1.5, 0.5, 0}, 0.0));
  EXPECT_TRUE(IsOverFinitePlane(p, {1.5, 0.5, 0.3}, 0.0));  // off the plane: its projection counts
  EXPECT_FALSE(IsOverFinitePlane(p, {1.5, -0.01, 0}, 0.0));
  EXPECT_TRUE(IsOverFinitePlane(p, {1.5, -0.01, 0}, 0.0101));
  EXPECT_FALSE(IsOverFinitePlane(p, {1.5, -0.01, 0}, 0.0099));
  // Across the slanted edge from (0, 0) to (1, 1): 0.01 m out along its normal (-1, 1)/sqrt 2.
  const Eigen::Vector3d out =
      Eigen::Vector3d(0.5, 0.5, 0) + 0.01 * Eigen::Vector3d(-1, 1, 0) / std::sqrt(2.0);
  EXPECT_FALSE(IsOverFinitePlane(p, out, 0.0099));
  EXPECT_TRUE(IsOverFinitePlane(p, out, 0.0101));
  EXPECT_TRUE(IsOverFinitePlane(p, {1e6, -1e6, 0}, kInfiniteBoundaryWidth));
}

TEST(GeometryPlane, CentreBelowThePlaneNeverTouches) {
  const FinitePlane plane{{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}};
  const ContactGeometry deep = CalcEllipsoidPlaneContact(Sphere({0, 0, 1e-6}, 0.1), plane);
  EXPECT_TRUE(deep.touching);
  EXPECT_NEAR(deep.penetration, 0.1 - 1e-6, 1e-15);
  // The same sphere with its centre just below the plane (from the material side).
  EXPECT_FALSE(CalcEllipsoidPlaneContact(Sphere({0, 0, -1e-6}, 0.1), plane).touching);
  // The plane's orientation matters: swapping p2 and p3 flips the normal.
  const FinitePlane flipped{{-1, -1, 0}, {-1, 1, 0}, {1, -1, 0}};
  EXPECT_TRUE(CalcEllipsoidPlaneContact(Sphere({0, 0, -0.05}, 0.1), flipped).touching);
}

// --- Ellipsoid against ellipsoid ----------------------------------------------------------

TEST(GeometryEllipsoidPair, SpheresClosedForm) {
  const Vector3d ca(0.1, 0.2, 0.3), dir = Vector3d(1, -2, 0.5).normalized();
  const Ellipsoid a = Sphere(ca, 0.1), b = Sphere(ca + 0.17 * dir, 0.08);
  const ContactGeometry c = CalcEllipsoidEllipsoidContact(a, b);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.penetration, 0.01, 1e-15);
  EXPECT_LT((c.normal - dir).norm(), 1e-14);
  EXPECT_LT((c.point_a - (ca + 0.1 * dir)).norm(), 1e-15);
  EXPECT_LT((c.point_b - (ca + 0.09 * dir)).norm(), 1e-15);
  EXPECT_LT((c.point - (ca + 0.095 * dir)).norm(), 1e-15);
  // Apart: rejected by the bounding spheres.
  EXPECT_FALSE(CalcEllipsoidEllipsoidContact(a, Sphere(ca + 0.1801 * dir, 0.08)).touching);
}

TEST(GeometryEllipsoidPair, AxisAlignedEllipsoidsTouchingAlongAnAxis) {
  // Along x the overlap a1 + a2 - d is the smallest of all axes for these shapes.
  for (const double degree : {2.0, 4.0, 8.0}) {
    const Ellipsoid a{{0, 0, 0}, Matrix3d::Identity(), {0.10, 0.05, 0.07}, degree};
    // B turned 90 deg about z (exactly: for degree > 2 the points of flat faces move with
    // the 1/(n-1)th power of a tilt, 1e-16 rad moves them by 1e-5 m at n = 8): its local y
    // axis (semi-axis 0.03) lies along world -x.
    Matrix3d Rz90;
    Rz90 << 0, -1, 0, 1, 0, 0, 0, 0, 1;
    const Ellipsoid b{{0.125, 0, 0}, Rz90, {0.06, 0.03, 0.04}, degree};
    const ContactGeometry c = CalcEllipsoidEllipsoidContact(a, b);
    ASSERT_TRUE(c.touching) << degree;
    EXPECT_NEAR(c.penetration, 0.10 + 0.03 - 0.125, 1e-14) << degree;
    EXPECT_LT((c.normal - Vector3d::UnitX()).norm(), 1e-12) << degree;
    EXPECT_LT((c.point_a - Vector3d(0.10, 0, 0)).norm(), 1e-12) << degree;
    EXPECT_LT((c.point_b - Vector3d(0.095, 0, 0)).norm(), 1e-12) << degree;
  }
}

// Random pairs of shapes and poses, overlapping, touching and apart, deep and shallow.
struct RandomPair {
  Ellipsoid a, b;
};

std::vector<RandomPair> RandomPairs(unsigned seed, int count, const std::vector<double>& degrees) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> axis(0.01, 0.1), frac(0.2, 1.05);
  std::normal_distribution<double> n;
  std::vector<RandomPair> out;
  for (int k = 0; k < count; ++k) {
    const double da = degrees[k % degrees.size()],
                 db = degrees[(k / degrees.size()) % degrees.size()];
    Ellipsoid a{{n(rng) * 0.1, n(rng) * 0.1, n(rng) * 0.1},
                RandomRotation(rng),
                {axis(rng), axis(rng), axis(rng)},
                da};
    Ellipsoid b{Vector3d::Zero(), RandomRotation(rng), {axis(rng), axis(rng), axis(rng)}, db};
    const Vector3d dir = Vector3d(n(rng), n(rng), n(rng)).normalized();
    // Distance between the centres: a fraction of the sum of the projections' half-widths.
    const double reach = CalcEllipsoidSupportValue(a, dir) + CalcEllipsoidSupportValue(b, -dir);
    b.center = a.center + frac(rng) * reach * dir;
    out.push_back({a, b});
  }
  return out;
}

TEST(GeometryEllipsoidPair, MatchesBruteForceForRandomConfigurations) {
  const std::vector<RandomPair> pairs = RandomPairs(2024, 120, {2.0, 3.0, 4.0, 8.0});
  double worst_above = 0.0, worst_below = 0.0;
  int touching = 0;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto& [a, b] = pairs[k];
    const ContactGeometry c = CalcEllipsoidEllipsoidContact(a, b);
    ExpectFinite(c);
    const double brute = BruteForcePenetration(a, b);
    if (std::abs(brute) < 1e-9) continue;  // grazing: either answer is right
    ASSERT_EQ(c.touching, brute > 0.0)
        << "pair " << k << " brute " << brute << " got " << c.penetration;
    if (!c.touching) continue;
    ++touching;
    // The penetration is the overlap along the reported normal, so, like every brute-force
    // sample, it is an upper bound of the true minimum: it must not exceed the brute-force
    // minimum. It may lie below it by the brute force's own convergence error, which reaches
    // 2e-7 m where a degree-8 face makes phi very flat along a curved valley.
    EXPECT_NEAR(Overlap(a, b, c.normal), c.penetration, 1e-13) << k;
    EXPECT_LE(c.penetration, brute + 1e-12)
        << "pair " << k << " degrees " << a.degree << " " << b.degree;
    EXPECT_GE(c.penetration, brute - 1e-6)
        << "pair " << k << " degrees " << a.degree << " " << b.degree;
    worst_above = std::max(worst_above, c.penetration - brute);
    worst_below = std::max(worst_below, brute - c.penetration);
    EXPECT_LT((c.point_a - c.point_b - c.penetration * c.normal).norm(), 1e-11) << k;
    EXPECT_NEAR(CalcEllipsoidImplicit(a, c.point_a), 0.0, 1e-12) << k;
    EXPECT_NEAR(CalcEllipsoidImplicit(b, c.point_b), 0.0, 1e-12) << k;
    EXPECT_LT((CalcEllipsoidNormal(a, c.point_a) - c.normal).norm(), 1e-9) << k;
    EXPECT_LT((CalcEllipsoidNormal(b, c.point_b) + c.normal).norm(), 1e-9) << k;
  }
  EXPECT_GT(touching, 60);
  RecordProperty("worst_above_brute_force_m", std::to_string(worst_above));
  RecordProperty("worst_below_brute_force_m", std::to_string(worst_below));
  std::printf("penetration - brute force: max %.3g above, %.3g below (%d touching pairs)\n",
              worst_above, worst_below, touching);
}

TEST(GeometryEllipsoidPair, TranslatingByThePenetrationSeparatesTheBodies) {
  // Independent of support functions: move B along the normal by (1 -+ 1e-3) times the
  // penetration and look for points of B's surface inside A (f_A < 0) by brute force.
  const std::vector<RandomPair> pairs = RandomPairs(77, 12, {2.0, 4.0});
  int checked = 0;
  for (const auto& [a, b0] : pairs) {
    const ContactGeometry c = CalcEllipsoidEllipsoidContact(a, b0);
    if (!c.touching || c.penetration < 1e-4) continue;
    ++checked;
    for (const double f : {1.0 - 1e-3, 1.0 + 1e-3}) {
      Ellipsoid b = b0;
      b.center += f * c.penetration * c.normal;
      const double deepest =
          MaxOverSurface(b, [&](const Vector3d& x) { return -CalcEllipsoidImplicit(a, x); }).value;
      if (f < 1.0) {
        EXPECT_GT(deepest, 0.0) << "still overlapping";
      } else {
        EXPECT_LT(deepest, 0.0) << "separated";
      }
    }
  }
  EXPECT_GE(checked, 5);
}

TEST(GeometryEllipsoidPair, SwappingAAndBFlipsTheNormal) {
  const std::vector<RandomPair> pairs = RandomPairs(99, 60, {2.0, 2.5, 6.0});
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto& [a, b] = pairs[k];
    const ContactGeometry ab = CalcEllipsoidEllipsoidContact(a, b);
    const ContactGeometry ba = CalcEllipsoidEllipsoidContact(b, a);
    ASSERT_EQ(ab.touching, ba.touching) << k;
    if (!ab.touching) continue;
    EXPECT_NEAR(ab.penetration, ba.penetration, 1e-12) << k;
    EXPECT_LT((ab.normal + ba.normal).norm(), 1e-8) << k;
    const ContactGeometry rev = ReverseContact(ba);
    EXPECT_LT((ab.point_a - rev.point_a).norm(), 1e-8) << k;
    EXPECT_LT((ab.point_b - rev.point_b).norm(), 1e-8) << k;
  }
}

// A slowly moving pose of B relative to A: approach, rotate, pass deep through A's centre.
Ellipsoid PoseAlongPath(const Ellipsoid& b, double s) {
  Ellipsoid out = b;
  out.center = Vector3d(0.16 - 0.2 * s, 0.02 * std::sin(3 * s), 0.01 * s);
  out.R = SuccessiveRotation({0, 1, 2}, {0.8 * s, 0.3 * std::sin(2 * s), -0.5 * s}) * b.R;
  return out;
}

TEST(GeometryEllipsoidPair, PenetrationIsContinuousAlongAPathOfPoses) {
  for (const double degree : {2.0, 4.0}) {
    const Ellipsoid a{Vector3d::Zero(), Matrix3d::Identity(), {0.1, 0.06, 0.05}, degree};
    const Ellipsoid b0{
        Vector3d::Zero(), SuccessiveRotation({0, 1, 2}, {0.2, 0.4, 0.1}), {0.07, 0.04, 0.03}, 2.0};
    EllipsoidPairCache cache;
    constexpr int kSteps = 2000;
    double prev = -1.0, max_jump = 0.0;
    Ellipsoid prev_b = PoseAlongPath(b0, 0.0);
    for (int k = 0; k <= kSteps; ++k) {
      const Ellipsoid b = PoseAlongPath(b0, static_cast<double>(k) / kSteps);
      const ContactGeometry c = CalcEllipsoidEllipsoidContact(a, b, &cache);
      ExpectFinite(c);
      if (prev >= 0.0) {
        // phi is 1-Lipschitz in translation and r_B-Lipschitz in rotation angle.
        const double dx = (b.center - prev_b.center).norm();
        const double dang = Eigen::AngleAxisd(b.R * prev_b.R.transpose()).angle();
        const double bound = dx + 0.07 * dang + 1e-12;
        EXPECT_LE(std::abs(c.penetration - prev), bound) << "step " << k;
        max_jump = std::max(max_jump, std::abs(c.penetration - prev) / bound);
      }
      prev = c.penetration;
      prev_b = b;
    }
    // The path ends deep inside A.
    EXPECT_GT(prev, 0.05);
  }
}

TEST(GeometryEllipsoidPair, WarmStartGivesTheColdAnswerWithFewerIterations) {
  // A time-stepping sequence: dt = 1e-5 s, 5 m/s approach and 20 rad/s spin. Degree 2, 6,
  // and a thin degree-8 plate like the model's neck ellipsoids (40 x 25 x 4.5 mm).
  for (const double degree : {2.0, 6.0, 8.0}) {
    const Ellipsoid a{
        {0, 0, 0}, SuccessiveRotation({0, 1, 2}, {0.1, 0.2, 0.3}), {0.1, 0.07, 0.05}, degree};
    Ellipsoid b{{0.13, 0.02, 0.01}, Matrix3d::Identity(), {0.06, 0.05, 0.04}, degree};
    if (degree == 8.0) {
      b.semi_axes = {0.04, 0.025, 0.0045};
      b.center = {0.1, 0.02, 0.01};
    }
    EllipsoidPairCache cache;
    const double dt = 1e-5;
    int warm_iterations = 0, cold_iterations = 0, steps = 0;
    for (int k = 0; k < 400; ++k) {
      b.center.x() -= 5.0 * dt;
      b.R = ElementaryRotation(1, 20.0 * dt) * b.R;
      const ContactGeometry warm = CalcEllipsoidEllipsoidContact(a, b, &cache);
      const ContactGeometry cold = CalcEllipsoidEllipsoidContact(a, b);
      ASSERT_EQ(warm.touching, cold.touching);
      if (!cold.touching) continue;
      EXPECT_NEAR(warm.penetration, cold.penetration, 1e-13) << k;
      EXPECT_LT((warm.normal - cold.normal).norm(), 1e-9) << k;
      EXPECT_LT((warm.point - cold.point).norm(), 1e-9) << k;
      if (k > 0) {
        ++steps;
        warm_iterations += warm.iterations;
        cold_iterations += cold.iterations;
        EXPECT_LE(warm.iterations, 3) << k;
      }
    }
    ASSERT_GT(steps, 100);
    EXPECT_LT(warm_iterations * 2, cold_iterations) << degree;
    RecordProperty("warm_iterations_per_step_deg" + std::to_string(static_cast<int>(degree)),
                   std::to_string(static_cast<double>(warm_iterations) / steps));
  }
}

TEST(GeometryEllipsoidPair, SeparatedBodiesGiveTheirClosestPoints) {
  // Two long thin ellipsoids side by side: bounding spheres overlap, bodies do not.
  const Ellipsoid a{{0, 0, 0}, Matrix3d::Identity(), {0.2, 0.02, 0.02}, 2.0};
  const Ellipsoid b{{0.05, 0.05, 0}, Matrix3d::Identity(), {0.2, 0.02, 0.02}, 2.0};
  EllipsoidPairCache cache;
  const ContactGeometry c = CalcEllipsoidEllipsoidContact(a, b, &cache);
  EXPECT_FALSE(c.touching);
  EXPECT_EQ(c.penetration, 0.0);
  EXPECT_TRUE(cache.valid);
  // The distance between the points is the separation -min phi.
  const double brute = BruteForcePenetration(a, b);
  EXPECT_LT(brute, 0.0);
  EXPECT_NEAR((c.point_b - c.point_a).norm(), -brute, 1e-12);
  EXPECT_LT(((c.point_b - c.point_a).normalized() - c.normal).norm(), 1e-9);
}

TEST(GeometryEllipsoidPair, CoincidentCentresAreWellDefined) {
  std::mt19937 rng(8);
  // Identical spheres: every direction is a minimum; the penetration is the diameter.
  const ContactGeometry s =
      CalcEllipsoidEllipsoidContact(Sphere({1, 2, 3}, 0.1), Sphere({1, 2, 3}, 0.1));
  ExpectFinite(s);
  EXPECT_TRUE(s.touching);
  EXPECT_NEAR(s.penetration, 0.2, 1e-15);
  EXPECT_NEAR(s.normal.norm(), 1.0, 1e-15);
  for (const double degree : {2.0, 3.0, 8.0}) {
    const Ellipsoid a{{0.2, 0.2, 0.2}, RandomRotation(rng), {0.1, 0.05, 0.03}, degree};
    Ellipsoid b{{0.2, 0.2, 0.2}, RandomRotation(rng), {0.08, 0.06, 0.02}, degree};
    for (const Ellipsoid& bb : {a, b}) {
      const ContactGeometry c = CalcEllipsoidEllipsoidContact(a, bb);
      ExpectFinite(c);
      EXPECT_TRUE(c.touching);
      EXPECT_NEAR(c.penetration, BruteForcePenetration(a, bb), 1e-10) << degree;
    }
  }
}

TEST(GeometryEllipsoidPair, SameInputGivesBitIdenticalOutput) {
  const std::vector<RandomPair> pairs = RandomPairs(5, 20, {2.0, 5.0});
  for (const auto& [a, b] : pairs) {
    EllipsoidPairCache c1, c2;
    const ContactGeometry x = CalcEllipsoidEllipsoidContact(a, b, &c1);
    const ContactGeometry y = CalcEllipsoidEllipsoidContact(a, b, &c2);
    EXPECT_EQ(x.touching, y.touching);
    EXPECT_EQ(std::memcmp(&x.penetration, &y.penetration, sizeof(double)), 0);
    EXPECT_EQ(x.normal, y.normal);
    EXPECT_EQ(x.point, y.point);
    EXPECT_EQ(x.iterations, y.iterations);
    EXPECT_EQ(c1.y_a, c2.y_a);
    EXPECT_EQ(c1.y_b, c2.y_b);
  }
}

// --- Ellipsoid against cylinder -----------------------------------------------------------

Cylinder TiltedCylinder() {
  return {{0.1, -0.2, 0.3}, SuccessiveRotation({0, 1, 2}, {0.4, -0.3, 0.2}), 0.05, 0.4};
}

TEST(GeometryCylinder, SphereAgainstTheMantleClosedForm) {
  const Cylinder cyl = TiltedCylinder();
  const Vector3d radial = (0.6 * cyl.R.col(0) + 0.8 * cyl.R.col(1));
  const Ellipsoid s = Sphere(cyl.center + 0.1 * cyl.R.col(2) + 0.12 * radial, 0.08);
  const ContactGeometry c = CalcEllipsoidCylinderContact(s, cyl);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.penetration, 0.05 + 0.08 - 0.12, 1e-14);
  EXPECT_LT((c.normal + radial).norm(), 1e-12);
  EXPECT_LT((c.point_b - (cyl.center + 0.1 * cyl.R.col(2) + 0.05 * radial)).norm(), 1e-12);
  EXPECT_LT((c.point_a - (cyl.center + 0.1 * cyl.R.col(2) + 0.04 * radial)).norm(), 1e-12);
}

TEST(GeometryCylinder, RotatedEllipsoidAgainstTheMantleMatchesSampling) {
  std::mt19937 rng(21);
  const Cylinder cyl = TiltedCylinder();
  for (const double degree : {2.0, 4.0}) {
    for (int k = 0; k < 3; ++k) {
      const Ellipsoid e{cyl.center + 0.09 * cyl.R.col(0) - 0.05 * cyl.R.col(2),
                        RandomRotation(rng),
                        {0.07, 0.05, 0.03},
                        degree};
      const ContactGeometry c = CalcEllipsoidCylinderContact(e, cyl);
      // Brute force: the overlap along radial v, minimised over a fine angle grid and refined.
      auto F = [&](double th) {
        const Vector3d v = std::cos(th) * cyl.R.col(0) + std::sin(th) * cyl.R.col(1);
        return cyl.radius + CalcEllipsoidSupportValue(e, -v) - v.dot(e.center - cyl.center);
      };
      double best_th = 0, best = 1e9;
      for (int i = 0; i < 3600; ++i) {
        if (F(i * kPi / 1800) < best) best = F(i * kPi / 1800), best_th = i * kPi / 1800;
      }
      for (double step = kPi / 1800; step > 1e-14; step *= 0.5) {
        for (const double d : {step, -step}) {
          if (F(best_th + d) < best) best = F(best_th + d), best_th += d;
        }
      }
      ASSERT_TRUE(c.touching) << degree;
      EXPECT_NEAR(c.penetration, best, 1e-12) << degree;
      EXPECT_NEAR(c.normal.dot(cyl.R.col(2)), 0.0, 1e-15);  // a mantle contact
    }
  }
}

TEST(GeometryCylinder, SphereAgainstTheCapsClosedForm) {
  const Cylinder cyl = TiltedCylinder();
  const Vector3d z = cyl.R.col(2), x = cyl.R.col(0);
  // Above the top cap, off the axis but within the radius.
  const ContactGeometry top =
      CalcEllipsoidCylinderContact(Sphere(cyl.center + 0.27 * z + 0.03 * x, 0.1), cyl);
  ASSERT_TRUE(top.touching);
  EXPECT_NEAR(top.penetration, 0.2 + 0.1 - 0.27, 1e-14);
  EXPECT_LT((top.normal + z).norm(), 1e-15);
  EXPECT_LT((top.point_b - (cyl.center + 0.2 * z + 0.03 * x)).norm(), 1e-14);
  // Below the bottom cap.
  const ContactGeometry bottom =
      CalcEllipsoidCylinderContact(Sphere(cyl.center - 0.28 * z, 0.1), cyl);
  ASSERT_TRUE(bottom.touching);
  EXPECT_NEAR(bottom.penetration, 0.02, 1e-14);
  EXPECT_LT((bottom.normal - z).norm(), 1e-15);
  // Just clear of the top cap.
  EXPECT_FALSE(CalcEllipsoidCylinderContact(Sphere(cyl.center + 0.3000001 * z, 0.1), cyl).touching);
}

TEST(GeometryCylinder, NearTheRimOnlyFacesCount) {
  const Cylinder cyl = TiltedCylinder();
  const Vector3d z = cyl.R.col(2), x = cyl.R.col(0);
  const double r = 0.02;
  // Deepest point just inside / outside the cap disc.
  EXPECT_TRUE(
      CalcEllipsoidCylinderContact(Sphere(cyl.center + 0.21 * z + (0.05 - 1e-9) * x, r), cyl)
          .touching);
  EXPECT_FALSE(
      CalcEllipsoidCylinderContact(Sphere(cyl.center + 0.21 * z + (0.05 + 1e-9) * x, r), cyl)
          .touching);
  // Diagonally beyond the rim and truly apart: no contact.
  EXPECT_FALSE(CalcEllipsoidCylinderContact(
                   Sphere(cyl.center + (0.2 + 0.75 * r) * z + (0.05 + 0.75 * r) * x, r), cyl)
                   .touching);
  // A sphere resting on the mantle just below the cap edge is a mantle contact.
  const ContactGeometry m =
      CalcEllipsoidCylinderContact(Sphere(cyl.center + 0.199 * z + 0.065 * x, r), cyl);
  ASSERT_TRUE(m.touching);
  EXPECT_NEAR(m.penetration, 0.005, 1e-14);
  EXPECT_LT((m.normal + x).norm(), 1e-12);
}

TEST(GeometryCylinder, EllipsoidInsideChoosesTheNearestFace) {
  const Cylinder cyl = TiltedCylinder();
  const Vector3d z = cyl.R.col(2), y = cyl.R.col(1);
  // Centre inside, nearer to the mantle (0.05 - 0.03 = 0.02 to go) than to a cap.
  const ContactGeometry c =
      CalcEllipsoidCylinderContact(Sphere(cyl.center + 0.03 * y + 0.05 * z, 0.01), cyl);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.penetration, 0.05 - 0.03 + 0.01, 1e-14);
  EXPECT_LT((c.normal + y).norm(), 1e-12);
  // Centre on the axis, 0.03 below the top cap: the cap is nearer than the mantle (0.05).
  const ContactGeometry axis =
      CalcEllipsoidCylinderContact(Sphere(cyl.center + 0.17 * z, 0.01), cyl);
  ExpectFinite(axis);
  ASSERT_TRUE(axis.touching);
  EXPECT_NEAR(axis.penetration, 0.03 + 0.01, 1e-14);
  EXPECT_LT((axis.normal + z).norm(), 1e-15);
  const ContactGeometry centre = CalcEllipsoidCylinderContact(Sphere(cyl.center, 0.01), cyl);
  ExpectFinite(centre);
  EXPECT_NEAR(centre.penetration, 0.06, 1e-14);
}

// --- API misuse ---------------------------------------------------------------------------

TEST(GeometryApi, InvalidInputThrowsNamingTheFunction) {
  const Ellipsoid good = Sphere(Vector3d::Zero(), 0.1);
  Ellipsoid bad = good;
  bad.degree = 1.5;
  const FinitePlane plane{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  try {
    CalcEllipsoidPlaneContact(bad, plane);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("CalcEllipsoidPlaneContact"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos);
  }
  EXPECT_THROW(CalcEllipsoidEllipsoidContact(good, Ellipsoid{}),
               std::invalid_argument);  // zero semi-axes
  EXPECT_THROW(CalcEllipsoidPlaneContact(good, FinitePlane{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}),
               std::invalid_argument);
  EXPECT_THROW(CalcEllipsoidPlaneContact(good, plane, -1.0), std::invalid_argument);
  EXPECT_THROW(CalcEllipsoidPlaneContact(good, plane, std::nan("")), std::invalid_argument);
  EXPECT_THROW(CalcEllipsoidCylinderContact(good, Cylinder{}), std::invalid_argument);
  EXPECT_THROW(CalcEllipsoidSupportPoint(good, Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(CalcEllipsoidRadialPoint(good, Vector3d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace manikin
