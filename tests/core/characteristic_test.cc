#include "manikin/core/characteristic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace manikin {
namespace {

// f(d) = k d everywhere (two points, extrapolated linearly both ways).
PiecewiseLinear Linear(double k) { return PiecewiseLinear({0.0, 1.0}, {0.0, k}); }

// An odd, stiffening contact curve in the style of the reference decks: [N] of [m].
PiecewiseLinear Stiffening() {
  return PiecewiseLinear({-0.05, -0.025, -0.01, 0.0, 0.01, 0.025, 0.05},
                         {-1750.0, -750.0, -200.0, 0.0, 200.0, 750.0, 1750.0});
}

// A characteristic with load function f, the given model and slope.
LoadCharacteristic Hysteretic(PiecewiseLinear f, HysteresisModel model, double slope) {
  LoadCharacteristic c;
  c.load_function = std::move(f);
  c.hysteresis_model = model;
  c.hysteresis_slope = slope;
  return c;
}

// Deflections from `from` to `to` in `steps` equal steps, appended to `path` (without
// repeating `from` when the path already ends there).
void Ramp(std::vector<double>& path, double from, double to, int steps) {
  for (int i = path.empty() ? 0 : 1; i <= steps; ++i)
    path.push_back(from + (to - from) * i / steps);
}

// A path through the given turning points, `steps` per leg, starting at the first point.
std::vector<double> Path(const std::vector<double>& turns, int steps) {
  std::vector<double> path;
  for (size_t i = 0; i + 1 < turns.size(); ++i) Ramp(path, turns[i], turns[i + 1], steps);
  return path;
}

// Elastic loads along a path from a fresh state (quasi-static: rate 0).
std::vector<double> ElasticLoads(const LoadCharacteristic& c, const std::vector<double>& path) {
  HysteresisState state;
  std::vector<double> loads;
  for (double d : path) loads.push_back(Evaluate(c, state, d, 0.0).elastic);
  return loads;
}

// Work done on the element along the path, the integral of load * dd (trapezoidal rule).
// Over a path that ends at zero load, this is the energy the element dissipated.
double Work(const LoadCharacteristic& c, const std::vector<double>& path) {
  const std::vector<double> f = ElasticLoads(c, path);
  double w = 0.0;  // [J]
  for (size_t i = 1; i < path.size(); ++i) w += 0.5 * (f[i] + f[i - 1]) * (path[i] - path[i - 1]);
  return w;
}

constexpr double kK = 1e4;     // [N/m] loading stiffness
constexpr double kS = 4e4;     // [N/m] hysteresis slope
constexpr double kDm = 0.05;   // [m] maximum deflection
constexpr int kSteps = 20000;  // steps per leg of a path

// NONE: a closed cycle through both signs dissipates nothing, and unloading follows f.
TEST(CharacteristicTest, NoneModelCycleDissipatesNothing) {
  const LoadCharacteristic c = Hysteretic(Stiffening(), HysteresisModel::kNone, kS);
  const std::vector<double> path = Path({0.0, 0.06, -0.04, 0.03, 0.0}, kSteps);
  // Zero up to the quadrature error at the table's kinks: a billionth of the energy stored at
  // d = 0.06 (the integral of f from 0 to 0.06, 58.875 J).
  EXPECT_NEAR(Work(c, path), 0.0, 1e-9 * 58.875);
  HysteresisState state;
  Evaluate(c, state, 0.06, 0.0);
  EXPECT_DOUBLE_EQ(Evaluate(c, state, 0.02, 0.0).elastic, Stiffening().Evaluate(0.02));
}

// Model 1, f = k d, unloading slope s > k: the loop is the triangle between the loading
// line, the unloading line and the axis, 0.5 k d_m^2 (1 - k / s).
TEST(CharacteristicTest, Model1LinearLoopIsTheTriangle) {
  const LoadCharacteristic c = Hysteretic(Linear(kK), HysteresisModel::kModel1, kS);
  const double expected = 0.5 * kK * kDm * kDm * (1.0 - kK / kS);  // [J]
  EXPECT_NEAR(Work(c, Path({0.0, kDm, 0.0}, kSteps)), expected, 1e-6 * expected);

  // The load reaches zero at the permanent set d_p = d_m - k d_m / s and stays zero.
  HysteresisState state;
  Evaluate(c, state, kDm, 0.0);
  const double d_p = kDm - kK * kDm / kS;  // [m]
  EXPECT_NEAR(Evaluate(c, state, d_p + 0.001, 0.0).elastic, kS * 0.001, 1e-9);
  EXPECT_EQ(Evaluate(c, state, d_p - 0.001, 0.0).elastic, 0.0);
  EXPECT_EQ(Evaluate(c, state, 0.0, 0.0).elastic, 0.0);
}

// Model 2, f = k d: unloading along f_m (d / d_m)^n with n = s / k; the loop encloses
// 0.5 k d_m^2 (s - k) / (s + k), and the load is zero only at the origin.
TEST(CharacteristicTest, Model2LinearLoopClosedForm) {
  const LoadCharacteristic c = Hysteretic(Linear(kK), HysteresisModel::kModel2, kS);
  const double expected = 0.5 * kK * kDm * kDm * (kS - kK) / (kS + kK);  // [J]
  EXPECT_NEAR(Work(c, Path({0.0, kDm, 0.0}, kSteps)), expected, 1e-6 * expected);

  // No permanent set; the unloading curve leaves (d_m, f_m) with slope s.
  HysteresisState state;
  Evaluate(c, state, kDm, 0.0);
  EXPECT_GT(Evaluate(c, state, 0.1 * kDm, 0.0).elastic, 0.0);
  EXPECT_EQ(Evaluate(c, state, 0.0, 0.0).elastic, 0.0);
  const double h = 1e-7;  // [m]
  const double slope = (kK * kDm - Evaluate(c, state, kDm - h, 0.0).elastic) / h;
  EXPECT_NEAR(slope, kS, 1e-3 * kS);
}

// Below ELAS_LIMIT there is no hysteresis; beyond it the full loop of the extreme appears.
TEST(CharacteristicTest, ElasticLimitSuppressesHysteresisBelowIt) {
  for (HysteresisModel model : {HysteresisModel::kModel1, HysteresisModel::kModel2}) {
    LoadCharacteristic c = Hysteretic(Linear(kK), model, kS);
    c.elastic_limit = 0.02;  // [m]
    EXPECT_NEAR(Work(c, Path({0.0, 0.015, 0.0, -0.02, 0.0}, kSteps)), 0.0, 1e-12);
    const double loop = model == HysteresisModel::kModel1
                            ? 0.5 * kK * kDm * kDm * (1.0 - kK / kS)
                            : 0.5 * kK * kDm * kDm * (kS - kK) / (kS + kK);
    EXPECT_NEAR(Work(c, Path({0.0, 0.015, 0.0, kDm, 0.0}, kSteps)), loop, 1e-6 * loop);
  }
}

// Reloading retraces the unloading curve up to (d_m, f_m), then follows the loading curve;
// an inner cycle below d_m dissipates nothing.
TEST(CharacteristicTest, ReloadingReturnsToTheLoadingCurve) {
  for (HysteresisModel model : {HysteresisModel::kModel1, HysteresisModel::kModel2}) {
    const LoadCharacteristic c = Hysteretic(Stiffening(), model, 2e5);
    HysteresisState state;
    Evaluate(c, state, 0.04, 0.0);
    // Unload to 0.03 and record, reload and compare at the same deflections.
    std::vector<double> down;
    for (double d : {0.039, 0.037, 0.035, 0.03}) down.push_back(Evaluate(c, state, d, 0.0).elastic);
    std::vector<double> up;
    for (double d : {0.039, 0.037, 0.035, 0.03}) up.push_back(Evaluate(c, state, d, 0.0).elastic);
    EXPECT_EQ(down, up);
    EXPECT_LT(down.back(), Stiffening().Evaluate(0.03));
    EXPECT_EQ(Evaluate(c, state, 0.04, 0.0).elastic, Stiffening().Evaluate(0.04));
    EXPECT_EQ(Evaluate(c, state, 0.045, 0.0).elastic, Stiffening().Evaluate(0.045));
    EXPECT_EQ(state.max_deflection, 0.045);

    // Inner cycle.
    const LoadCharacteristic linear = Hysteretic(Linear(kK), model, kS);
    const double loop = Work(linear, Path({0.0, kDm, 0.0}, kSteps));
    EXPECT_NEAR(Work(linear, Path({0.0, kDm, 0.01, kDm, 0.02, kDm, 0.0}, kSteps)), loop,
                1e-6 * loop);
  }
}

// Negative deflections mirror positive ones (to the rounding of interpolating the odd table
// from the other end of a segment), and each sign keeps its own extreme.
TEST(CharacteristicTest, NegativeDeflectionsAreSymmetric) {
  for (HysteresisModel model : {HysteresisModel::kModel1, HysteresisModel::kModel2}) {
    const LoadCharacteristic c = Hysteretic(Stiffening(), model, 2e5);
    const std::vector<double> path = Path({0.0, 0.045, 0.01, 0.03, 0.0}, 1000);
    std::vector<double> mirrored;
    for (double d : path) mirrored.push_back(-d);
    const std::vector<double> f = ElasticLoads(c, path);
    const std::vector<double> g = ElasticLoads(c, mirrored);
    for (size_t i = 0; i < f.size(); ++i) ASSERT_NEAR(g[i], -f[i], 1e-9) << "at d = " << path[i];
    const double w = Work(c, path);  // [J]
    EXPECT_GT(w, 1.0);
    EXPECT_NEAR(Work(c, mirrored), w, 1e-12 * w);

    // A positive excursion leaves the negative side virgin, and the other way round.
    HysteresisState state;
    Evaluate(c, state, 0.04, 0.0);
    EXPECT_EQ(state.min_deflection, 0.0);
    EXPECT_EQ(Evaluate(c, state, -0.02, 0.0).elastic, Stiffening().Evaluate(-0.02));
    EXPECT_EQ(state.min_deflection, -0.02);
    EXPECT_EQ(state.max_deflection, 0.04);
    EXPECT_LT(Evaluate(c, state, 0.03, 0.0).elastic, Stiffening().Evaluate(0.03));
  }
}

// A HYS_SLOPE below the secant slope is clamped to it: model 1 then unloads along the
// secant to the origin (no permanent set), and dissipates the area between f and the secant.
TEST(CharacteristicTest, SlopeBelowSecantIsClampedToTheSecant) {
  const PiecewiseLinear f({0.0, 0.01, 0.05}, {0.0, 1000.0, 2000.0});  // softening
  const LoadCharacteristic c = Hysteretic(f, HysteresisModel::kModel1, 1.0);
  HysteresisState state;
  Evaluate(c, state, 0.05, 0.0);
  EXPECT_NEAR(Evaluate(c, state, 0.025, 0.0).elastic, 1000.0, 1e-9);  // on the secant
  EXPECT_GT(Evaluate(c, state, 1e-4, 0.0).elastic, 0.0);
  // Area under f (0.5*0.01*1000 + 0.04*1500) minus the secant triangle (0.5*0.05*2000).
  const double expected = 5.0 + 60.0 - 50.0;  // [J]
  EXPECT_NEAR(Work(c, Path({0.0, 0.05, 0.0}, kSteps)), expected, 1e-6 * expected);
}

// With an unload function, model 1 leaves the loading curve along the HYS_SLOPE line and
// follows the unload function once it reaches it; the load stays within [0, f(d)].
TEST(CharacteristicTest, Model1FollowsTheUnloadFunctionOnceReached) {
  LoadCharacteristic c = Hysteretic(Linear(kK), HysteresisModel::kModel1, 1e6);
  c.unload_function = PiecewiseLinear({0.0, 0.03, 0.05}, {0.0, 0.0, 100.0});
  HysteresisState state;
  Evaluate(c, state, kDm, 0.0);                                                    // f_m = 500 N
  EXPECT_NEAR(Evaluate(c, state, 0.0499, 0.0).elastic, 500.0 - 1e6 * 1e-4, 1e-6);  // the line
  EXPECT_NEAR(Evaluate(c, state, 0.04, 0.0).elastic, 50.0, 1e-9);  // the unload function
  EXPECT_EQ(Evaluate(c, state, 0.02, 0.0).elastic, 0.0);
  // An unload function above the loading curve is cut at the loading curve.
  c.unload_function = PiecewiseLinear::Constant(1e9);
  EXPECT_DOUBLE_EQ(Evaluate(c, state, 0.01, 0.0).elastic, kK * 0.01);
}

// The signs: positive deflection and rate give positive (resisting) loads, total is the sum.
TEST(CharacteristicTest, SignConventionAndTotal) {
  LoadCharacteristic c = Hysteretic(Linear(kK), HysteresisModel::kNone, 0.0);
  c.damping_coefficient = 100.0;  // [N*s/m]
  c.friction_load = 20.0;         // [N]
  HysteresisState state;
  const CharacteristicLoad l = Evaluate(c, state, 0.01, 0.5);
  EXPECT_DOUBLE_EQ(l.elastic, 100.0);
  EXPECT_DOUBLE_EQ(l.damping, 50.0);
  EXPECT_GT(l.friction, 0.0);
  EXPECT_EQ(l.total, l.elastic + l.damping + l.friction);
  const CharacteristicLoad m = Evaluate(c, state, -0.01, -0.5);
  EXPECT_DOUBLE_EQ(m.elastic, -100.0);
  EXPECT_DOUBLE_EQ(m.damping, -50.0);
  EXPECT_EQ(m.friction, -l.friction);
}

// No load function: zero elastic load at any deflection, whatever the model.
TEST(CharacteristicTest, AbsentLoadFunctionIsZero) {
  for (HysteresisModel model :
       {HysteresisModel::kNone, HysteresisModel::kModel1, HysteresisModel::kModel2}) {
    LoadCharacteristic c;
    c.hysteresis_model = model;
    c.hysteresis_slope = kS;
    HysteresisState state;
    for (double d : {0.0, 0.1, 0.05, -0.2, 0.0}) EXPECT_EQ(Evaluate(c, state, d, 0.0).elastic, 0.0);
  }
}

// Damping = a(d) * (c v + h(v)): linear in v, amplified by DAMP_AMP_FUNC, with the
// velocity function added; it does not depend on the hysteresis state.
TEST(CharacteristicTest, DampingIsLinearAmplifiedAndAddsTheVelocityFunction) {
  LoadCharacteristic c;
  c.damping_coefficient = 100.0;  // [N*s/m]
  HysteresisState state;
  EXPECT_DOUBLE_EQ(Evaluate(c, state, 0.0, 0.5).damping, 50.0);
  EXPECT_DOUBLE_EQ(Evaluate(c, state, 0.0, -0.25).damping, -25.0);

  // a(d) = 1 + 10 d: 2 at d = 0.1.
  c.damping_amplification_function = PiecewiseLinear({0.0, 0.1}, {1.0, 2.0});
  EXPECT_DOUBLE_EQ(Evaluate(c, state, 0.1, 0.5).damping, 100.0);
  EXPECT_DOUBLE_EQ(Evaluate(c, state, 0.0, 0.5).damping, 50.0);

  // h(v) = 30 v, added before amplification: 2 * (50 + 15).
  c.damping_velocity_function = PiecewiseLinear({0.0, 1.0}, {0.0, 30.0});
  EXPECT_DOUBLE_EQ(Evaluate(c, state, 0.1, 0.5).damping, 130.0);
  EXPECT_DOUBLE_EQ(Evaluate(c, state, 0.1, -0.5).damping, -130.0);
  EXPECT_EQ(Evaluate(c, state, 0.1, 0.0).damping, 0.0);
}

// Friction = F tanh(v / v_eps): odd, zero at rest, bounded by F, saturated far beyond v_eps.
TEST(CharacteristicTest, FrictionIsRegularisedCoulomb) {
  LoadCharacteristic c;
  c.friction_load = 20.0;      // [N]
  c.friction_velocity = 1e-3;  // [m/s]
  HysteresisState state;
  auto friction = [&](double v) { return Evaluate(c, state, 0.0, v).friction; };
  EXPECT_EQ(friction(0.0), 0.0);
  EXPECT_DOUBLE_EQ(friction(1e-3), 20.0 * std::tanh(1.0));
  EXPECT_EQ(friction(-1e-3), -friction(1e-3));
  EXPECT_NEAR(friction(1e-4), 20.0 * 0.1, 20.0 * 0.1 * 0.01);  // nearly linear inside v_eps
  EXPECT_NEAR(friction(0.05), 20.0, 1e-12);
  EXPECT_EQ(friction(-10.0), -20.0);
  for (double v : {-1.0, -1e-3, 1e-6, 1e-2, 3.0}) EXPECT_LE(std::abs(friction(v)), 20.0);
}

// The state is all that carries history: the same path from fresh states gives the same
// bits, and a copy of the state taken halfway reproduces the second half.
TEST(CharacteristicTest, StateCarriesAllHistory) {
  for (HysteresisModel model : {HysteresisModel::kModel1, HysteresisModel::kModel2}) {
    LoadCharacteristic c = Hysteretic(Stiffening(), model, 2e5);
    c.unload_function = PiecewiseLinear({0.0, 0.02, 0.05}, {0.0, 0.0, 800.0});
    c.damping_coefficient = 50.0;
    c.friction_load = 5.0;
    c.elastic_limit = 0.003;
    // A growing oscillation through both signs with its rate.
    std::vector<double> d;
    std::vector<double> v;
    for (int i = 0; i < 5000; ++i) {
      const double t = 1e-4 * i;  // [s]
      d.push_back(0.01 * t / 0.5 * std::sin(60.0 * t) + 0.005 * t);
      v.push_back(0.02 * std::sin(60.0 * t) + 1.2 * t * std::cos(60.0 * t) + 0.005);
    }
    auto run = [&](HysteresisState& state, size_t from) {
      std::vector<double> out;
      for (size_t i = from; i < d.size(); ++i) out.push_back(Evaluate(c, state, d[i], v[i]).total);
      return out;
    };
    HysteresisState a;
    HysteresisState b;
    const std::vector<double> first = run(a, 0);
    const std::vector<double> second = run(b, 0);
    ASSERT_EQ(first.size(), second.size());
    EXPECT_EQ(std::memcmp(first.data(), second.data(), first.size() * sizeof(double)), 0);

    // Halfway state.
    HysteresisState half;
    for (size_t i = 0; i < d.size() / 2; ++i) Evaluate(c, half, d[i], v[i]);
    const std::vector<double> tail = run(half, d.size() / 2);
    EXPECT_EQ(std::memcmp(tail.data(), first.data() + d.size() / 2, tail.size() * sizeof(double)),
              0);
  }
}

// With a segment record the loads are those of fresh lookups, bit for bit, part by part:
// every function in use (load at the deflection and at the extreme, unload, damping
// velocity and amplification) along a growing oscillation through both signs that moves
// within segments, across them and beyond both ends of the tables.
TEST(CharacteristicTest, SegmentRecordGivesTheSameLoads) {
  for (HysteresisModel model :
       {HysteresisModel::kNone, HysteresisModel::kModel1, HysteresisModel::kModel2}) {
    LoadCharacteristic c = Hysteretic(Stiffening(), model, 2e5);
    c.unload_function = PiecewiseLinear({0.0, 0.02, 0.05}, {0.0, 0.0, 800.0});
    c.damping_velocity_function = PiecewiseLinear({-0.5, 0.0, 0.3}, {-20.0, 0.0, 9.0});
    c.damping_amplification_function = PiecewiseLinear({-0.03, 0.0, 0.03}, {2.0, 1.0, 3.0});
    c.damping_coefficient = 50.0;
    HysteresisState fresh, recorded;
    CharacteristicSegments segments;
    for (int i = 0; i < 5000; ++i) {
      const double t = 1e-4 * i;  // [s]
      const double d = 0.14 * t * std::sin(60.0 * t) + 0.005 * t;
      const double v = 0.14 * std::sin(60.0 * t) + 8.4 * t * std::cos(60.0 * t) + 0.005;
      const CharacteristicLoad a = Evaluate(c, fresh, d, v);
      const CharacteristicLoad b = Evaluate(c, recorded, d, v, segments);
      ASSERT_EQ(a.elastic, b.elastic) << "t = " << t;
      ASSERT_EQ(a.damping, b.damping) << "t = " << t;
      ASSERT_EQ(a.total, b.total) << "t = " << t;
      ASSERT_EQ(fresh.max_deflection, recorded.max_deflection);
      ASSERT_EQ(fresh.min_deflection, recorded.min_deflection);
    }
    // The path went beyond the tables on both sides (the records saw both end segments).
    EXPECT_GT(fresh.max_deflection, 0.05);
    EXPECT_LT(fresh.min_deflection, -0.05);
  }
}

// Out-of-range numbers are API misuse, found by ValidateCharacteristic (once, where the
// characteristic is made); a non-finite deflection gives a non-finite load, not a throw.
TEST(CharacteristicTest, BadDataIsFoundByValidation) {
  LoadCharacteristic c;
  c.hysteresis_slope = -1.0;
  EXPECT_THROW(ValidateCharacteristic(c), std::invalid_argument);
  c = {};
  c.friction_velocity = 0.0;
  EXPECT_THROW(ValidateCharacteristic(c), std::invalid_argument);
  c = {};
  c.damping_coefficient = std::nan("");
  EXPECT_THROW(ValidateCharacteristic(c), std::invalid_argument);
  EXPECT_NO_THROW(ValidateCharacteristic(LoadCharacteristic{}));
  c = {};
  c.load_function = PiecewiseLinear({-1.0, 1.0}, {-10.0, 10.0});
  c.damping_coefficient = 2.0;
  HysteresisState state;
  CharacteristicLoad l;
  EXPECT_NO_THROW(l = Evaluate(c, state, std::nan(""), 0.0));
  EXPECT_FALSE(std::isfinite(l.total));
  EXPECT_NO_THROW(l = Evaluate(c, state, 0.1, INFINITY));
  EXPECT_FALSE(std::isfinite(l.total));
}

}  // namespace
}  // namespace manikin
