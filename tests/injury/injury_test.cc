// Filters and injury criteria against closed forms (issue 5; docs/theory/injury.md):
// the CFC filter's gain at the class frequency and the -3 dB point (SAE J211/1 Appendix C,
// the corridor of its Figure 1), a filtered half-sine, HIC of constant and half-sine pulses
// computed analytically, the 3 ms criteria on a signal where contiguous and cumulative
// differ, and bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "manikin/injury/criteria.h"
#include "manikin/injury/filter.h"
#include "manikin/injury/injury.h"

namespace manikin::injury {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<double> Grid(double t_end, double dt) {
  std::vector<double> t;
  for (int i = 0; i * dt <= t_end + 1e-12; ++i) t.push_back(i * dt);
  return t;
}

// The amplitude of a filtered long sine at frequency f, measured in its middle (away from
// the ends), against the closed-form gain 1 / (1 + (tan(pi f T) / tan(pi f0 T))^4).
double MeasuredGain(double f, double cfc, double dt) {
  const std::vector<double> t = Grid(2.0, dt);
  std::vector<double> x;
  for (double ti : t) x.push_back(std::sin(2 * kPi * f * ti));
  const std::vector<double> y = FilterCfc(x, dt, cfc);
  double peak = 0.0;
  for (size_t i = t.size() / 3; i < 2 * t.size() / 3; ++i) peak = std::max(peak, std::abs(y[i]));
  return peak;
}

TEST(CfcFilterTest, GainFollowsTheClosedFormAndJ211sCorridor) {
  const double dt = 1e-4;  // the models' output step
  for (double cfc : {60.0, 180.0, 600.0}) {
    for (double f : {0.1 * cfc, 0.5 * cfc, cfc, 1.667 * cfc}) {
      EXPECT_NEAR(MeasuredGain(f, cfc, dt), CfcGain(f, cfc, dt), 2e-3)
          << "CFC" << cfc << " at " << f << " Hz";
    }
    // J211/1: within +0.5/-1 dB up to the class frequency, -3 dB near 1.667 CFC.
    const double at_cfc = 20 * std::log10(CfcGain(cfc, cfc, dt));
    EXPECT_LT(at_cfc, 0.0);
    EXPECT_GT(at_cfc, -1.0) << "CFC" << cfc;
    EXPECT_NEAR(20 * std::log10(CfcGain(1.667 * cfc, cfc, dt)), -3.0, 0.3) << "CFC" << cfc;
  }
  // The ISO 6487 constant designs a slightly higher corner.
  EXPECT_GT(CfcGain(1000.0, 1000.0, 1e-5, kCfcDesignConstantIso6487),
            CfcGain(1000.0, 1000.0, 1e-5));
}

// A slow half-sine (100 ms, 5 Hz content) passes a CFC180 filter unchanged to within the
// gain at its frequency, and the filter has no phase lag: the peak stays at 50 ms.
TEST(CfcFilterTest, HalfSinePassesWithoutPhaseShift) {
  const double dt = 1e-4, T = 0.1;
  const std::vector<double> t = Grid(0.3, dt);
  std::vector<double> x;
  for (double ti : t) x.push_back(ti < T ? 50.0 * std::sin(kPi * ti / T) : 0.0);
  const std::vector<double> y = FilterCfc(x, dt, 180.0);
  size_t peak = 0;
  for (size_t i = 0; i < y.size(); ++i) {
    if (y[i] > y[peak]) peak = i;
  }
  EXPECT_NEAR(t[peak], 0.05, 2 * dt);
  EXPECT_NEAR(y[peak], 50.0, 0.05);
  // Away from the kinks at 0 and T the signal is unchanged to 0.1 (0.2 % of the peak); the
  // kinks themselves are rounded by at most 0.5.
  for (size_t i = 0; i < t.size(); ++i) {
    const bool kink = std::abs(t[i]) < 0.003 || std::abs(t[i] - T) < 0.003;
    EXPECT_NEAR(y[i], x[i], kink ? 0.5 : 0.1) << t[i];
  }
}

// The end treatment keeps a signal that starts at a level (a ramp from 10) from being
// pulled towards zero at the start, as a filter started from rest at zero would (it would
// read 0 there): the ramp comes through to 1e-3.
TEST(CfcFilterTest, EndsOfARampStayOnTheRamp) {
  const double dt = 1e-4;
  const std::vector<double> t = Grid(0.1, dt);
  std::vector<double> x;
  for (double ti : t) x.push_back(10.0 + 100.0 * ti);
  const std::vector<double> y = FilterCfc(x, dt, 60.0);
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(y[i], x[i], 1e-3) << t[i];
}

TEST(CfcFilterTest, BadInputIsRejected) {
  std::vector<double> x = {0, 1, NAN, 3};
  try {
    FilterCfc(x, 1e-4, 180.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "FilterCfc: sample 2 is nan; a filtered signal must be finite");
  }
  x = {0, 1, 2, 3};
  EXPECT_THROW(FilterCfc(x, 0.0, 180.0), std::invalid_argument);
  EXPECT_THROW(FilterCfc(x, 1e-3, 1000.0),
               std::invalid_argument);  // design frequency beyond Nyquist
  EXPECT_EQ(CfcClassOf("CFC600"), 600);
  EXPECT_EQ(CfcClassOf("NONE"), 0);
  EXPECT_EQ(CfcClassOf("CFC100"), -1);
}

// A constant pulse of A g longer than the window: every window of the full length has mean
// A, so HIC = window * A^2.5, exactly.
TEST(HicTest, ConstantPulse) {
  const double dt = 1e-4;
  const std::vector<double> t = Grid(0.05, dt);
  std::vector<double> a;
  for (double ti : t) a.push_back(ti >= 0.01 && ti <= 0.04 ? 60.0 : 0.0);
  const CriterionResult hic15 = CalcHic(t, a, 0.015);
  EXPECT_NEAR(hic15.value, 0.015 * std::pow(60.0, 2.5), 1e-9 * hic15.value);
  EXPECT_NEAR(hic15.t2 - hic15.t1, 0.015, 1e-12);
  EXPECT_GE(hic15.t1, 0.01 - 1e-12);
  EXPECT_LE(hic15.t2, 0.04 + 1e-12);
}

// Published worked example: Altair Activate's documentation of its hic block computes
// hic(time, sin(20 pi t), 0.03) on t = 0 : 0.1 ms : 50 ms (a 1 g half-sine of 50 ms, 30 ms
// window) as 0.02048 with t1 = 10 ms and t2 = 40 ms (the printed figures, four digits).
TEST(HicTest, PublishedHalfSineExample) {
  const std::vector<double> t = Grid(0.05, 1e-4);
  std::vector<double> a;
  for (double ti : t) a.push_back(std::sin(20 * kPi * ti));
  const CriterionResult hic = CalcHic(t, a, 0.03);
  EXPECT_NEAR(hic.value, 0.02048, 0.000005);
  EXPECT_NEAR(hic.t1, 0.010, 1e-9);
  EXPECT_NEAR(hic.t2, 0.040, 1e-9);
}

// Published worked examples read off graphs (so to 2 %): the tutorial "Head injury
// criterion" of intmath.com (Bourne, Interactive Mathematics, section "Integration:
// applications") gives a(t) [g, t in ms] = 16400 / ((t - 68)^2 + 400) + 1480 / ((t - 93)^2 +
// 18) without an air bag, HIC "approximately 725", and 22000 / ((t - 74)^2 + 500) with one,
// HIC "around 310", both with a 50 ms window.
TEST(HicTest, PublishedAirbagExamples) {
  const std::vector<double> t = Grid(0.2, 1e-4);
  std::vector<double> none, bag;
  for (double ti : t) {
    const double ms = 1e3 * ti;
    none.push_back(16400 / ((ms - 68) * (ms - 68) + 400) + 1480 / ((ms - 93) * (ms - 93) + 18));
    bag.push_back(22000 / ((ms - 74) * (ms - 74) + 500));
  }
  EXPECT_NEAR(CalcHic(t, none, 0.05).value, 725, 0.02 * 725);
  EXPECT_NEAR(CalcHic(t, bag, 0.05).value, 310, 0.02 * 310);
}

// A half-sine A sin(pi t / T): by symmetry and concavity the best window is centred, of
// half-width h with HIC(h) = 2h (A T sin(pi h / T) / (pi h))^2.5, at x = pi h / T solving
// x cot x = 0.6 (x = 1.0499...) when the window allows, else at the window. The discrete
// HIC on a 1e-5 s grid agrees to 1e-4.
TEST(HicTest, HalfSineAgainstTheClosedForm) {
  const double A = 80.0, T = 0.02, dt = 1e-5;
  const std::vector<double> t = Grid(0.03, dt);
  std::vector<double> a;
  for (double ti : t) a.push_back(ti <= T ? A * std::sin(kPi * ti / T) : 0.0);
  auto hic_of = [&](double h) {
    return 2 * h * std::pow(A * T * std::sin(kPi * h / T) / (kPi * h), 2.5);
  };
  // x cot x = 0.6 by bisection.
  double lo = 0.5, hi = 1.5;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (mid / std::tan(mid) > 0.6 ? lo : hi) = mid;
  }
  const double h_opt = lo * T / kPi;
  const CriterionResult hic36 = CalcHic(t, a, 0.036);
  EXPECT_NEAR(hic36.value / hic_of(h_opt), 1.0, 1e-4);
  EXPECT_NEAR(0.5 * (hic36.t1 + hic36.t2), T / 2, 2 * dt);
  // A 10 ms window is shorter than the optimum (13.4 ms): the best window is the window.
  const CriterionResult hic10 = CalcHic(t, a, 0.010);
  EXPECT_NEAR(hic10.value / hic_of(0.005), 1.0, 1e-4);
  EXPECT_NEAR(hic10.t2 - hic10.t1, 0.010, 1e-9);
}

TEST(HicTest, BadInputIsRejected) {
  const std::vector<double> t = {0, 0.001, 0.001, 0.002}, a = {0, 10, 20, 0};
  try {
    CalcHic(t, a, 0.015);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "CalcHic: time 0.001 s of sample 2 does not follow 0.001 s; the times must increase");
  }
  EXPECT_THROW(CalcHic(std::vector<double>{0, 0.001}, std::vector<double>{0, NAN}, 0.015),
               std::invalid_argument);
  EXPECT_THROW(CalcHic(std::vector<double>{0}, std::vector<double>{1}, 0.015),
               std::invalid_argument);
  EXPECT_THROW(CalcHic(std::vector<double>{0, 1e-3}, std::vector<double>{1, 1}, 0.0),
               std::invalid_argument);
}

// Two 2 ms plateaus at 80 g on a 40 g base: no 3 ms stretch stays at 80 g (contiguous = 40 g),
// but the signal is at 80 g for 4 ms in all (cumulative = 80 g).
TEST(ThreeMsTest, ContiguousAndCumulativeDiffer) {
  const double dt = 1e-4;
  const std::vector<double> t = Grid(0.05, dt);
  std::vector<double> a;
  for (size_t i = 0; i < t.size(); ++i) {
    const bool plateau = (i >= 100 && i < 120) || (i >= 300 && i < 320);
    a.push_back(plateau ? 80.0 : 40.0);
  }
  const CriterionResult con = CalcContiguous3ms(t, a);
  const CriterionResult cum = CalcCumulative3ms(t, a);
  EXPECT_DOUBLE_EQ(con.value, 40.0);
  EXPECT_DOUBLE_EQ(cum.value, 80.0);
  EXPECT_NEAR(con.t2 - con.t1, 0.003, 1e-12);
  // A single 5 ms plateau: both see it.
  for (size_t i = 0; i < t.size(); ++i) a[i] = (i >= 200 && i < 250) ? 70.0 : 10.0;
  EXPECT_DOUBLE_EQ(CalcContiguous3ms(t, a).value, 70.0);
  EXPECT_DOUBLE_EQ(CalcCumulative3ms(t, a).value, 70.0);
  EXPECT_GE(CalcContiguous3ms(t, a).t1, t[200] - 1e-12);
  EXPECT_LE(CalcContiguous3ms(t, a).t2, t[250] + 1e-12);
}

TEST(ThreeMsTest, BadInputIsRejected) {
  const std::vector<double> t = {0, 1e-4, 2e-4}, a = {1, 2, 3};
  try {
    CalcContiguous3ms(t, a);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "CalcContiguous3ms: the signal's 3 samples of 1e-04 s are shorter than 0.003 s");
  }
  const std::vector<double> uneven = {0, 1e-4, 3e-4, 4e-4};
  EXPECT_THROW(CalcCumulative3ms(uneven, std::vector<double>{1, 2, 3, 4}, 2e-4),
               std::invalid_argument);
}

// VC of D(t) = D0 sin(w t): V = D0 w cos(w t), so VC(t) = s D0^2 w sin(2 w t) / (2 b),
// largest at w t = pi/4 with s D0^2 w / (2 b). The 5-point difference is 4th-order exact.
TEST(ViscousCriterionTest, SineDeflectionAgainstTheClosedForm) {
  const double D0 = 0.05, w = 2 * kPi * 10.0, b = 0.24, s = 1.3, dt = 1e-4;
  const std::vector<double> t = Grid(0.05, dt);
  std::vector<double> D;
  for (double ti : t) D.push_back(D0 * std::sin(w * ti));
  const CriterionResult vc = CalcViscousCriterion(t, D, s, b);
  EXPECT_NEAR(vc.value, s * D0 * D0 * w / (2 * b), 1e-6);
  EXPECT_NEAR(vc.t1, kPi / 4 / w, dt / 2 + 1e-12);
  // Scale and constant enter linearly.
  EXPECT_NEAR(CalcViscousCriterion(t, D, 1.0, 0.14).value, D0 * D0 * w / (2 * 0.14), 1e-6);
  EXPECT_THROW(CalcViscousCriterion(t, D, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(CalcViscousCriterion(std::vector<double>{0, 1e-4, 2e-4, 3e-4},
                                    std::vector<double>{0, 0, 0, 0}, 1, 1),
               std::invalid_argument);
}

// Nij at each intercept alone is exactly 1 in its load case (FMVSS 208 S6.6 definition),
// half of two intercepts together is 1, and the occipital-condyle correction moves a
// shear force into the moment: My_oc = My - e Fx.
TEST(NijTest, InterceptsGiveOneAndCasesCombine) {
  const NijIntercepts& c = FindNijIntercepts("hybrid3_50m");
  EXPECT_DOUBLE_EQ(c.force_positive, 6806.0);
  EXPECT_DOUBLE_EQ(c.extension, 135.0);
  const std::vector<double> t = {0, 1e-4, 2e-4, 3e-4, 4e-4, 5e-4};
  const std::vector<double> fz = {c.force_positive,       -c.force_negative,       0, 0,
                                  0.5 * c.force_positive, -0.25 * c.force_negative};
  const std::vector<double> my = {
      0, 0, c.flexion, -c.extension, 0.5 * c.flexion, -0.75 * c.extension};
  const std::vector<double> fx(t.size(), 0.0);
  const NijResult n = CalcNij(t, fz, fx, my, c, 0.01778);
  EXPECT_DOUBLE_EQ(n.ntf.value, 1.0);  // pure tension (My = 0 counts as flexion) and 0.5 + 0.5
  EXPECT_DOUBLE_EQ(n.ncf.value, 1.0);  // pure compression
  EXPECT_DOUBLE_EQ(n.nte.value, 1.0);  // pure extension (Fz = 0 counts as tension)
  EXPECT_DOUBLE_EQ(n.nce.value, 1.0);  // 0.25 + 0.75
  EXPECT_DOUBLE_EQ(n.nce.t1, 5e-4);
  // A shear of Fx = -M / e alone gives a flexion moment M at the condyles.
  const std::vector<double> one = {0}, zero = {0}, shear = {-0.5 * c.flexion / 0.01778};
  EXPECT_NEAR(CalcNij(one, zero, shear, zero, c, 0.01778).ntf.value, 0.5, 1e-12);
  // Every row of the table is complete, and an unknown occupant is named.
  EXPECT_GE(NijInterceptTable().size(), 6u);
  for (const NijIntercepts& r : NijInterceptTable()) {
    EXPECT_GT(r.force_positive * r.force_negative * r.flexion * r.extension, 0.0) << r.occupant;
    EXPECT_FALSE(r.source.empty()) << r.occupant;
  }
  try {
    FindNijIntercepts("hybrid3_7y");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no intercepts for 'hybrid3_7y' (known: hybrid3_50m"),
              std::string::npos)
        << e.what();
  }
}

// Nkm: each intercept alone gives 1 in its quadrant (Schmitt et al. 2002's definition).
TEST(NkmTest, InterceptsGiveOne) {
  const NeckIntercepts& c = FindNkmIntercepts("human_50m");
  EXPECT_DOUBLE_EQ(c.force_positive, 845.0);
  const std::vector<double> t = {0, 1e-4, 2e-4, 3e-4};
  const std::vector<double> fx = {c.force_positive, -c.force_negative, 0.5 * c.force_positive, 0};
  const std::vector<double> my = {0, 0, -0.5 * c.extension, c.flexion};
  const NkmResult n = CalcNkm(t, fx, my, c);
  EXPECT_DOUBLE_EQ(n.nfa.value, 1.0);  // anterior shear alone (and pure flexion)
  EXPECT_DOUBLE_EQ(n.nfp.value, 1.0);  // posterior shear alone
  EXPECT_DOUBLE_EQ(n.nea.value, 1.0);  // half anterior, half extension
  EXPECT_DOUBLE_EQ(n.nep.value, 0.0);  // never occurs
  EXPECT_THROW(FindNkmIntercepts("dummy"), std::invalid_argument);
}

// The embedded limit curves: R94's neck tension curve is 3.3 kN up to a touch at 0 ms and
// 1.1 kN from 60 ms; a femur load of 8 kN held 20 ms passes R94's curve (7.58 kN beyond
// 10 ms) by 8/7.58; every curve's durations increase and its levels are positive.
TEST(TimeAtLevelTest, EmbeddedRegulationCurves) {
  const LimitCurve& tension = FindLimitCurve("r94_neck_tension");
  ASSERT_EQ(tension.points.size(), 3u);
  EXPECT_DOUBLE_EQ(tension.points.front().second, 3300.0);
  EXPECT_DOUBLE_EQ(tension.points.back().first, 0.060);
  const double dt = 1e-4;
  const std::vector<double> t = Grid(0.1, dt);
  std::vector<double> f(t.size(), 0.0);
  for (size_t i = 100; i < 300; ++i) f[i] = 8000.0;
  EXPECT_NEAR(CalcTimeAtLevel(t, f, FindLimitCurve("r94_femur_compression").points).value,
              8000.0 / 7580.0, 1e-9);
  for (const LimitCurve& c : LimitCurveTable()) {
    EXPECT_FALSE(c.source.empty()) << c.name;
    for (size_t k = 0; k < c.points.size(); ++k) {
      EXPECT_GT(c.points[k].second, 0.0) << c.name;
      if (k > 0) {
        EXPECT_GT(c.points[k].first, c.points[k - 1].first) << c.name;
      }
    }
    EXPECT_TRUE(c.unit == "N" || c.unit == "N*m") << c.name << ": " << c.unit;
  }
  EXPECT_THROW(FindLimitCurve("r94_neck_torsion"), std::invalid_argument);
}

// NIC of a constant relative acceleration A from t = 0: v_rel = A t, so NIC(t) = 0.2 A +
// A^2 t^2, largest at the last sample counted (t_end).
TEST(NicTest, ConstantRelativeAcceleration) {
  const double A = 50.0, dt = 1e-4;
  const std::vector<double> t = Grid(0.2, dt);
  const std::vector<double> t1(t.size(), A + 5.0), head(t.size(), 5.0);
  const CriterionResult nic = CalcNic(t, t1, head, 0.15);
  EXPECT_NEAR(nic.value, 0.2 * A + A * A * 0.15 * 0.15, 1e-9);
  EXPECT_NEAR(nic.t1, 0.15, 1e-12);
  EXPECT_NEAR(CalcNic(t, t1, head, INFINITY).value, 0.2 * A + A * A * 0.2 * 0.2, 1e-9);
  EXPECT_THROW(CalcNic(t, t1, head, 0.15, 0.0), std::invalid_argument);
}

// Time at level on steps: 2 kN held for 20 ms against a curve of 3 kN up to 10 ms falling
// to 1 kN at 30 ms. At a duration T <= 20 ms the level is 2 kN; the curve at 20 ms is 2 kN,
// so the ratio peaks at 1 at T = 20 ms. Doubling the step's length raises it: at 40 ms the
// level 2 kN meets a limit of 1 kN.
TEST(TimeAtLevelTest, StepsAgainstALimitCurve) {
  const double dt = 1e-4;
  const std::vector<double> t = Grid(0.1, dt);
  const std::vector<std::pair<double, double>> curve = {
      {0.0, 3000.0}, {0.010, 3000.0}, {0.030, 1000.0}};
  std::vector<double> f(t.size(), 0.0);
  for (size_t i = 100; i < 300; ++i) f[i] = 2000.0;  // 20 ms
  const CriterionResult r = CalcTimeAtLevel(t, f, curve);
  EXPECT_NEAR(r.value, 1.0, 1e-9);
  EXPECT_NEAR(r.t1, 0.020, 1e-9);
  for (size_t i = 300; i < 500; ++i) f[i] = 2000.0;  // 40 ms in all
  EXPECT_NEAR(CalcTimeAtLevel(t, f, curve).value, 2.0, 1e-9);
  // A short spike above the first limit: 4 kN for 1 ms on top of nothing.
  std::vector<double> spike(t.size(), 0.0);
  for (size_t i = 100; i < 110; ++i) spike[i] = 4000.0;
  EXPECT_NEAR(CalcTimeAtLevel(t, spike, curve).value, 4.0 / 3.0, 1e-9);
  EXPECT_THROW(CalcTimeAtLevel(t, f, {{0.01, 1.0}, {0.005, 2.0}}), std::invalid_argument);
  EXPECT_THROW(CalcTimeAtLevel(t, f, {}), std::invalid_argument);
}

// Components are filtered before the resultant (SAE J211/1): the filtered R is the norm of
// the filtered X, Y, Z, not the filtered norm; unfiltered channels pass unchanged.
TEST(FilterChannelsTest, ResultantOfFilteredComponents) {
  const double dt = 1e-4;
  const std::vector<double> t = Grid(0.05, dt);
  std::vector<std::vector<double>> raw(5);
  for (double ti : t) {
    const double x = std::sin(2 * kPi * 50 * ti) + 0.3 * std::sin(2 * kPi * 900 * ti),
                 y = std::cos(2 * kPi * 30 * ti);
    raw[0].push_back(x), raw[1].push_back(y), raw[2].push_back(0.0),
        raw[3].push_back(std::hypot(x, y));
    raw[4].push_back(x);
  }
  std::vector<ChannelFilter> ch(5);
  const char* comp[4] = {"X", "Y", "Z", "R"};
  for (int k = 0; k < 4; ++k) ch[k].column = {"a", comp[k], "m/s^2", "CFC180"}, ch[k].cfc = 180;
  ch[3].resultant_of_previous = true;
  ch[4].column = {"raw", "", "m/s^2", "NONE"};
  const auto f = FilterChannels(ch, raw, t, {});
  const std::vector<double> fx = FilterCfc(raw[0], dt, 180), fy = FilterCfc(raw[1], dt, 180);
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_DOUBLE_EQ(f[0][i], fx[i]);
    EXPECT_NEAR(f[3][i], std::hypot(fx[i], fy[i]), 1e-12);
    EXPECT_EQ(f[4][i], raw[4][i]);
  }
  // A grid that is not uniform is refused, naming the channel.
  std::vector<double> bent = t;
  bent[10] += 0.3 * dt;
  try {
    FilterChannels(ch, raw, bent, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("channel a X (CFC180)"), std::string::npos) << e.what();
  }
}

TEST(FilterChannelsTest, ResampleIsExactOnCommonTimes) {
  const std::vector<double> from = {0.0, 0.1, 0.2, 0.3}, x = {1.0, 3.0, 2.0, 5.0};
  const std::vector<double> y = Resample(from, x, std::vector<double>{-1.0, 0.1, 0.15, 0.3, 9.0});
  EXPECT_EQ(y, (std::vector<double>{1.0, 3.0, 2.5, 5.0, 5.0}));
}

// EvaluateInjury on signals given directly (as manikin-injury does): Nkm, NIC, FNIC tension
// time at level and a load-cell peak, each against its closed form.
TEST(EvaluateInjuryTest, NeckCriteriaOnConstantLoads) {
  const std::vector<double> t = Grid(0.1, 1e-4);
  auto constant = [&](double v) { return std::vector<double>(t.size(), v); };
  InjurySignal force{
      "F", "NONE", "N", t, {constant(200), constant(0), constant(1500), constant(0)}};
  InjurySignal torque{
      "M", "NONE", "N*m", t, {constant(0), constant(-20), constant(0), constant(0)}};
  Criterion nkm{.name = "NEA_inj", .element = "INJURY.NKM", .kind = InjuryKind::kNkm};
  nkm.option = "NEA", nkm.table_key = "human_50m", nkm.condyle_offset = 0.01;
  const NeckIntercepts& k = FindNkmIntercepts("human_50m");
  // At the condyles My = -20 - 0.01 * 200 = -22 N*m: extension with anterior shear.
  EXPECT_NEAR(EvaluateInjury(nkm, {force, torque}).peak.value,
              200 / k.force_positive + 22 / k.extension, 1e-12);

  Criterion fnic{.name = "FNICTension_inj", .element = "INJURY.FNIC", .kind = InjuryKind::kFnic};
  fnic.option = "TENSION", fnic.table_key = "r94_neck_tension";
  // 1500 N held for the whole 0.1 s: past the curve's end (1100 N from 60 ms), so the
  // ratio is 1500 / 1100 at durations beyond 60 ms.
  const InjuryOutcome o = EvaluateInjury(fnic, {force, torque});
  EXPECT_NEAR(o.peak.value, 1500.0 / 1100.0, 1e-12);
  ASSERT_EQ(o.histories.size(), 1u);
  EXPECT_EQ(o.columns[0].component, "tension");

  // Extension at the condyles, -22 N*m, against R94's 57 N*m (a one-point curve).
  fnic.option = "BENDING", fnic.table_key = "r94_neck_extension", fnic.condyle_offset = 0.01;
  EXPECT_NEAR(EvaluateInjury(fnic, {force, torque}).peak.value, 22.0 / 57.0, 1e-12);
  EXPECT_EQ(FindLimitCurve("r94_neck_extension").unit, "N*m");

  Criterion cell{
      .name = "FZ", .element = "INJURY.LOAD_CELL", .kind = InjuryKind::kLoadCell, .component = 2};
  EXPECT_EQ(EvaluateInjury(cell, {force}).peak.value, 1500);
  EXPECT_EQ(EvaluateInjury(cell, {force}).peak.unit, "N");

  // NIC of a constant relative acceleration a: NIC(t) = 0.2 a + (a t)^2, largest at t_end.
  InjurySignal t1{"T1", "NONE", "m/s^2", t, {constant(30)}},
      head{"H", "NONE", "m/s^2", t, {constant(10)}};
  Criterion nic{.name = "NIC", .element = "INJURY.NIC", .kind = InjuryKind::kNic};
  nic.time_end = 0.05;
  const InjuryOutcome n = EvaluateInjury(nic, {t1, head});
  EXPECT_NEAR(n.peak.value, 0.2 * 20 + (20 * 0.05) * (20 * 0.05), 1e-9);
  EXPECT_NEAR(n.peak.t1, 0.05, 1e-12);
  // A signal too short for its window names the criterion.
  Criterion con{
      .name = "Con3ms", .element = "INJURY.CONTIGUOUS_3MS", .kind = InjuryKind::kContiguous3ms};
  InjurySignal brief{"A", "NONE", "m/s^2", {0.0, 1e-3}, {{1.0, 1.0}}};
  try {
    EvaluateInjury(con, {brief});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("INJURY.CONTIGUOUS_3MS Con3ms: "), std::string::npos)
        << e.what();
  }
}

// The one diagnostic a reader reported, in compiler form ("" when it reported none).
std::string OnlyDiagnostic(const Diagnostics& diag) {
  if (diag.items().size() != 1)
    return "expected one diagnostic, got " + std::to_string(diag.items().size());
  return FormatDiagnostic(diag.items()[0]);
}

// The table `text` parses to; the test fails on any diagnostic.
SignalTable Table(const std::string& text, const std::string& path,
                  const std::string& time_column = "") {
  Diagnostics diag;
  std::optional<SignalTable> t = ParseSignalTable(text, path, diag, time_column);
  EXPECT_TRUE(t && diag.empty()) << (diag.empty() ? "" : FormatDiagnostic(diag.items()[0]));
  return t ? *t : SignalTable{};
}

// What parsing `text` reports (the table must not come back).
std::string TableError(const std::string& text, const std::string& path) {
  Diagnostics diag;
  const std::optional<SignalTable> t = ParseSignalTable(text, path, diag);
  EXPECT_FALSE(t);
  return OnlyDiagnostic(diag);
}

// Signal tables: a Manikin time history keeps its signal:component names; a plain CSV
// with a units row and tab delimiters; bad cells are diagnostics naming the line and column.
TEST(SignalTableTest, ReadsManikinAndPlainLayouts) {
  const SignalTable m = Table(
      "# manikin time-history "
      "1\nsignal,A,A\ncomponent,X,R\nunit,N,N\nfilter,NONE,NONE\n0,1,2\n0.5,3,4\n",
      "m.csv");
  EXPECT_EQ(m.names, (std::vector<std::string>{"A:X", "A:R"}));
  EXPECT_EQ(m.FindColumn("A:R"), 1u);
  EXPECT_EQ(m.FindColumn("#1"), 0u);
  EXPECT_EQ(m.time, (std::vector<double>{0, 0.5}));
  const SignalTable p =
      Table("# test rig export\nt\tFz\tMy\ns\tkN\tNm\n0\t1\t2\n1\t3\t4\n", "p.csv");
  EXPECT_EQ(p.names, (std::vector<std::string>{"Fz", "My"}));
  EXPECT_EQ(p.units, (std::vector<std::string>{"kN", "Nm"}));
  EXPECT_EQ(p.columns[1], (std::vector<double>{2, 4}));
  const SignalTable q = Table("a,time\n5,0\n6,1\n", "q.csv", "time");
  EXPECT_EQ(q.names, (std::vector<std::string>{"a"}));
  EXPECT_EQ(q.time, (std::vector<double>{0, 1}));
  EXPECT_EQ(TableError("t,a\n0,1\n1,nan\n", "r.csv"),
            "r.csv:3:3: error: column 'a': 'nan' is not a finite number");
  EXPECT_EQ(TableError("t,a\n0,1\n", "s.csv"), "s.csv: error: fewer than two data rows");
  EXPECT_EQ(TableError("t,a\n0,1\n0,2\n", "d.csv"),
            "d.csv:3:1: error: time 0 does not follow 0; times must increase");
  EXPECT_EQ(TableError("t,a,b\n0,1,2\n1,2\n", "w.csv"),
            "w.csv:3: error: 2 cells, the header has 3 columns");
  EXPECT_EQ(TableError("# only a comment\n", "e.csv"), "e.csv: error: no header row");
  EXPECT_EQ(TableError("t\n0\n1\n", "h.csv"),
            "h.csv:1: error: the header names 1 column(s); a time column and at least one "
            "signal are needed");
  EXPECT_FALSE(p.FindColumn("Fx"));
  EXPECT_EQ(p.ColumnList(), "Fz, My");
  Diagnostics diag;
  EXPECT_FALSE(ReadSignalTable("/nonexistent/x.csv", diag));
  EXPECT_EQ(OnlyDiagnostic(diag),
            "/nonexistent/x.csv: error: cannot open (No such file or directory)");
}

// Units: each quantity's spellings, the units row before the command line, a contradiction
// named with both, an unknown unit named with its column; a decimal comma gets a hint.
TEST(SignalTableTest, UnitsOfColumns) {
  EXPECT_DOUBLE_EQ(*UnitFactorToSi(Quantity::kAcceleration, "g"), kStandardGravity);
  EXPECT_DOUBLE_EQ(*UnitFactorToSi(Quantity::kAcceleration, "[mm/ms^2]"), 1e3);
  EXPECT_DOUBLE_EQ(*UnitFactorToSi(Quantity::kAcceleration, "m/s\u00b2"), 1.0);
  EXPECT_DOUBLE_EQ(*UnitFactorToSi(Quantity::kMoment, "N\u00b7mm"), 1e-3);
  EXPECT_DOUBLE_EQ(*UnitFactorToSi(Quantity::kMoment, "kNm"), 1e3);
  EXPECT_DOUBLE_EQ(*UnitFactorToSi(Quantity::kTime, " ms "), 1e-3);
  EXPECT_FALSE(UnitFactorToSi(Quantity::kForce, "g"));
  EXPECT_EQ(KnownUnits(Quantity::kTime), "s, ms");
  EXPECT_EQ(KnownUnits(Quantity::kAcceleration), "m/s^2, g, mm/ms^2");

  const SignalTable t = Table("time,a,b,c\nms,g,,deg\n0,1,2,3\n1,1,2,3\n", "u.csv");
  EXPECT_EQ(t.time_unit, "ms");
  EXPECT_EQ(t.units_line, 2);
  const size_t kTime = static_cast<size_t>(-1);
  auto factor = [&](size_t column, Quantity q, const char* option, const char* unit) {
    Diagnostics diag;
    const std::optional<double> f = ColumnUnitFactor(t, column, q, option, unit, diag);
    EXPECT_TRUE(f && diag.empty());
    return f.value_or(-1.0);
  };
  EXPECT_DOUBLE_EQ(factor(kTime, Quantity::kTime, "--time-unit", ""), 1e-3);
  EXPECT_DOUBLE_EQ(factor(kTime, Quantity::kTime, "--time-unit", "ms"), 1e-3);  // agrees
  EXPECT_DOUBLE_EQ(factor(0, Quantity::kAcceleration, "--acc-unit", ""), kStandardGravity);
  // An empty cell of the units row: the option decides, else SI.
  EXPECT_DOUBLE_EQ(factor(1, Quantity::kAcceleration, "--acc-unit", "g"), kStandardGravity);
  EXPECT_DOUBLE_EQ(factor(1, Quantity::kAcceleration, "--acc-unit", ""), 1.0);
  auto message = [&](size_t column, const char* unit) {
    Diagnostics diag;
    EXPECT_FALSE(ColumnUnitFactor(t, column, Quantity::kAcceleration, "--acc-unit", unit, diag));
    return OnlyDiagnostic(diag);
  };
  EXPECT_EQ(message(0, "m/s^2"),
            "u.csv:2: error: --acc-unit m/s^2 contradicts the units row, which gives column 'a' "
            "in 'g' (leave --acc-unit out, or correct the file)");
  EXPECT_EQ(message(2, ""),
            "u.csv:2: error: column 'c': unit 'deg' of the units row is not an acceleration unit "
            "it knows (m/s^2, g, mm/ms^2)");
  EXPECT_EQ(message(0, "furlong"),
            "<input>: error: --acc-unit 'furlong' is not an acceleration unit (m/s^2, g, "
            "mm/ms^2)");
  EXPECT_EQ(TableError("t;a\n0;1,5\n1;2\n", "c.csv"),
            "c.csv:2:3: error: column 'a': '1,5' is not a finite number (a decimal comma? numbers "
            "are read with a decimal point: 0.5, not 0,5)");
  EXPECT_EQ(TableError("t,a\n0,1\n1,\"x\"\n", "q.csv"),
            "q.csv:3:3: error: column 'a': 'x' is not a finite number");
}

}  // namespace
}  // namespace manikin::injury
