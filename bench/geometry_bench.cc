// Contact geometry speed, per pair: ellipsoid-plane, ellipsoid-ellipsoid cold and
// warm-started along a time-stepping sequence (dt = 1e-5 s; from the last solution and
// extrapolated from the last two), ellipsoid-cylinder; degree 2 and higher degrees. The
// `iterations` counter is the mean solver iterations per pair.

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "manikin/core/geometry.h"
#include "manikin/core/rotation.h"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using manikin::Ellipsoid;

// A head-sized ellipsoid A and a smaller B (a hand) at a pose s along a smooth periodic
// relative motion: B slides over A's surface, turns, and overlaps it by 2 to 12 mm.
Ellipsoid BodyA(double degree) {
  return {{0.0, 0.0, 0.0},
          manikin::SuccessiveRotation({0, 1, 2}, {0.1, 0.2, 0.3}),
          {0.0965, 0.0743, 0.0991},
          degree};
}

Ellipsoid BodyB(double degree, double s) {
  const double ang = 2.0 * std::numbers::pi * s;
  const Vector3d dir(std::cos(0.3 * std::sin(ang)), std::sin(0.3 * std::sin(ang)),
                     0.2 * std::sin(2 * ang));
  const Ellipsoid a = BodyA(degree);
  Ellipsoid b{
      Vector3d::Zero(),
      manikin::SuccessiveRotation({2, 1, 0}, {0.5 * std::sin(ang), 0.4 * std::cos(ang), ang}),
      {0.05, 0.035, 0.02},
      degree};
  const Vector3d u = dir.normalized();
  const double reach =
      manikin::CalcEllipsoidSupportValue(a, u) + manikin::CalcEllipsoidSupportValue(b, -u);
  b.center = (reach - 0.007 - 0.005 * std::sin(3 * ang)) * u;
  return b;
}

// Poses of B at dt = 1e-5 s along one period of the motion (1 s at the given steps).
std::vector<Ellipsoid> Sequence(double degree, int steps) {
  std::vector<Ellipsoid> out;
  out.reserve(steps);
  for (int k = 0; k < steps; ++k) out.push_back(BodyB(degree, static_cast<double>(k) / steps));
  return out;
}

void BM_EllipsoidPlane(benchmark::State& state) {
  const double degree = static_cast<double>(state.range(0));
  const manikin::FinitePlane plane{{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}};
  std::vector<Ellipsoid> es;
  for (int k = 0; k < 64; ++k) {
    es.push_back({{0.01 * k, 0.0, 0.05},
                  manikin::SuccessiveRotation({0, 1, 2}, {0.1 * k, 0.05 * k, 0.0}),
                  {0.1, 0.07, 0.06},
                  degree});
  }
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(manikin::CalcEllipsoidPlaneContact(es[i], plane, 0.01));
    i = (i + 1) & 63;
  }
}
BENCHMARK(BM_EllipsoidPlane)->Arg(2)->Arg(6)->Unit(benchmark::kNanosecond);

void BM_EllipsoidEllipsoidCold(benchmark::State& state) {
  const double degree = static_cast<double>(state.range(0));
  const Ellipsoid a = BodyA(degree);
  const std::vector<Ellipsoid> seq = Sequence(degree, 1000);
  size_t i = 0;
  double iterations = 0;
  for (auto _ : state) {
    const manikin::ContactGeometry c = manikin::CalcEllipsoidEllipsoidContact(a, seq[i]);
    benchmark::DoNotOptimize(c);
    iterations += c.iterations;
    i = (i + 1) % seq.size();
  }
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_EllipsoidEllipsoidCold)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kNanosecond);

void BM_EllipsoidEllipsoidWarm(benchmark::State& state) {
  const double degree = static_cast<double>(state.range(0));
  const Ellipsoid a = BodyA(degree);
  // 20000 steps of 1e-5 s: one period of the motion in 0.2 s of simulated time (B slides at
  // up to about 1 m/s and turns at up to about 35 rad/s).
  const std::vector<Ellipsoid> seq = Sequence(degree, 20000);
  manikin::EllipsoidPairCache cache;
  size_t i = 0;
  double iterations = 0;
  for (auto _ : state) {
    const manikin::ContactGeometry c = manikin::CalcEllipsoidEllipsoidContact(a, seq[i], &cache);
    benchmark::DoNotOptimize(c);
    iterations += c.iterations;
    i = (i + 1) % seq.size();
  }
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_EllipsoidEllipsoidWarm)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kNanosecond);

// The same sequence with the warm start extrapolated from the last two solutions, as the
// step's contact loop does (sim/src/contacts.cc): one Newton iteration instead of two.
void BM_EllipsoidEllipsoidWarmExtrapolated(benchmark::State& state) {
  const double degree = static_cast<double>(state.range(0));
  const Ellipsoid a = BodyA(degree);
  const std::vector<Ellipsoid> seq = Sequence(degree, 20000);
  manikin::EllipsoidPairCache cache, last, before;
  size_t i = 0;
  double iterations = 0;
  for (auto _ : state) {
    cache = last;
    if (last.valid && before.valid) {
      cache.y_a = 2.0 * last.y_a - before.y_a;
      cache.y_b = 2.0 * last.y_b - before.y_b;
    }
    const manikin::ContactGeometry c = manikin::CalcEllipsoidEllipsoidContact(a, seq[i], &cache);
    benchmark::DoNotOptimize(c);
    before = last;
    last = cache;
    iterations += c.iterations;
    i = (i + 1) % seq.size();
    if (i == 0) before.valid = false;  // the sequence starts again: no motion to follow
  }
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_EllipsoidEllipsoidWarmExtrapolated)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Unit(benchmark::kNanosecond);

// The broad-phase reject: bounding spheres apart.
void BM_EllipsoidEllipsoidApart(benchmark::State& state) {
  const Ellipsoid a = BodyA(2.0);
  Ellipsoid b = BodyB(2.0, 0.0);
  b.center *= 3.0;
  manikin::EllipsoidPairCache cache;
  for (auto _ : state)
    benchmark::DoNotOptimize(manikin::CalcEllipsoidEllipsoidContact(a, b, &cache));
}
BENCHMARK(BM_EllipsoidEllipsoidApart)->Unit(benchmark::kNanosecond);

void BM_EllipsoidCylinder(benchmark::State& state) {
  const double degree = static_cast<double>(state.range(0));
  const manikin::Cylinder cyl{
      {0.0, 0.0, 0.0}, manikin::SuccessiveRotation({0, 1, 2}, {0.3, 0.0, 0.0}), 0.02, 0.4};
  std::vector<Ellipsoid> es;
  for (int k = 0; k < 64; ++k) {
    es.push_back(
        {cyl.R * Vector3d(0.07 * std::cos(0.1 * k), 0.07 * std::sin(0.1 * k), 0.002 * k - 0.06),
         manikin::SuccessiveRotation({0, 1, 2}, {0.1 * k, 0.05 * k, 0.0}),
         {0.06, 0.05, 0.04},
         degree});
  }
  size_t i = 0;
  double iterations = 0;
  for (auto _ : state) {
    const manikin::ContactGeometry c = manikin::CalcEllipsoidCylinderContact(es[i], cyl);
    benchmark::DoNotOptimize(c);
    iterations += c.iterations;
    i = (i + 1) & 63;
  }
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_EllipsoidCylinder)->Arg(2)->Arg(4)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
