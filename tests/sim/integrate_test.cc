// The integrators through the code a deck runs: decks with INT_MTH="EULER" and
// "RUNGE_KUTTA" compiled and stepped by Step(), against closed forms: free fall, the
// pendulum's energy and small-angle period, the order of convergence; bounded energy of an
// undamped chain, locked joints, and a blow-up under RUNGE_KUTTA reported, not thrown.

#include "manikin/sim/integrate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

#include "deck_test_util.h"
#include "manikin/sim/step.h"
#include "sim_test_util.h"

namespace manikin::sim {
namespace {

using testing::AddGravity;
using testing::CompileText;
using testing::GravityElements;
using testing::Lines;

constexpr double kG = 9.81;  // [m/s^2] of GravityElements()

std::string Header(const std::string& method, double dt) {
  std::ostringstream o;
  o.precision(17);
  o << "<MADYMO>\n<CONTROL_ANALYSIS.TIME TIME_END=\"10\" TIME_STEP=\"" << dt << "\" INT_MTH=\""
    << method << "\"/>\n";
  return o.str();
}

// A compound pendulum: a revolute joint about x at the origin, the rod's mass centre 0.25 m
// below it (I_com 0.02 kg*m^2 about x, mass 1 kg), released at `angle` [rad].
Model Pendulum(const std::string& method, double dt, double angle) {
  std::ostringstream o;
  o.precision(17);
  o << Header(method, dt) << R"(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Rod" MASS="1" CENTRE_OF_GRAVITY="0 0 -0.25" INERTIA="0.02 0.02 0.0001 0 0 0"/>
<JOINT.REVO NAME="Hinge"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Rod"/></JOINT.REVO>
<INITIAL.JOINT_POS JOINT="Hinge" R1=")"
    << angle << R"("/>
</SYSTEM.MODEL>
)" << GravityElements()
    << "</MADYMO>\n";
  const auto c = CompileText(o.str());
  EXPECT_TRUE(c.model) << Lines(c.diag);
  return c.model ? *c.model : Model{};
}

// The pendulum's angle after `steps` steps.
double PendulumAngleAfter(const std::string& method, double dt, int steps) {
  const Model m = Pendulum(method, dt, 1.0);
  State s = MakeInitialState(m);
  Data d;
  for (int i = 0; i < steps; ++i) EXPECT_EQ(Step(m, s, d), "");
  return s.q[0];
}

double TotalEnergy(const Model& m, const State& s, Data& d) {
  CalcDynamics(m, s, d);
  const Energy e = CalcEnergy(m, d);
  return e.kinetic + e.potential;
}

// A free body falls with z = z0 - g t^2 / 2 exactly under RK4; semi-implicit Euler takes
// v first, so after n steps z = z0 - g t (t + dt) / 2, also exactly (t = n dt).
TEST(IntegrateTest, FreeFallMatchesClosedForms) {
  const double dt = 1e-3, z0 = 2.0;
  for (const char* method : {"RUNGE_KUTTA", "EULER"}) {
    std::ostringstream o;
    o << Header(method, dt) << R"(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Ball" MASS="3" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.FREE NAME="Ball_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Ball"/></JOINT.FREE>
<INITIAL.JOINT_POS JOINT="Ball_jnt" D3="2"/>
</SYSTEM.MODEL>
)" << GravityElements()
      << "</MADYMO>\n";
    const auto c = CompileText(o.str());
    ASSERT_TRUE(c.model) << Lines(c.diag);
    const Model& m = *c.model;
    EXPECT_EQ(m.runge_kutta, std::string(method) == "RUNGE_KUTTA");
    State s = MakeInitialState(m);
    Data d;
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(Step(m, s, d), "");
    const double t = 1000 * dt;
    const double z_exact =
        m.runge_kutta ? z0 - 0.5 * kG * t * t : z0 - 0.5 * kG * t * (t + dt);  // [m]
    EXPECT_NEAR(s.q[2], z_exact, 1e-9) << method;
    EXPECT_NEAR(s.q[0], 0.0, 1e-12) << method;
    EXPECT_NEAR(s.v[5], -kG * t, 1e-9) << method;  // the free joint's linear velocity (z)
  }
}

// Released at 1 rad, the undamped pendulum keeps its energy: to round-off and the
// fifth-order local error under RK4, within a band that does not drift under Euler
// (symplectic: the band after 4 s is the band after 2 s).
TEST(IntegrateTest, PendulumEnergy) {
  const double dt = 1e-3;
  for (const char* method : {"RUNGE_KUTTA", "EULER"}) {
    const Model m = Pendulum(method, dt, 1.0);
    State s = MakeInitialState(m);
    Data d;
    const double E0 = TotalEnergy(m, s, d);
    const double scale = 1.0 * kG * 0.25 * (1.0 - std::cos(1.0));  // [J] the swing's energy
    double band_2s = 0.0, band_4s = 0.0;
    for (int i = 1; i <= 4000; ++i) {
      ASSERT_EQ(Step(m, s, d), "");
      if (i % 10) continue;
      const double err = std::abs(TotalEnergy(m, s, d) - E0) / scale;
      (i <= 2000 ? band_2s : band_4s) = std::max(i <= 2000 ? band_2s : band_4s, err);
    }
    if (m.runge_kutta) {
      EXPECT_LT(std::max(band_2s, band_4s), 1e-9) << method;
    } else {
      EXPECT_LT(band_2s, 2e-2) << method;
      EXPECT_GT(band_2s, 1e-5) << method;  // first order: visibly not exact
      EXPECT_LT(band_4s, 1.1 * band_2s) << method;
    }
  }
}

// Small-angle period T = 2 pi sqrt(I_pivot / (m g l)) from zero crossings, both methods.
TEST(IntegrateTest, PendulumSmallAnglePeriod) {
  const double I_pivot = 0.02 + 1.0 * 0.25 * 0.25;
  const double T_exact = 2 * std::numbers::pi * std::sqrt(I_pivot / (1.0 * kG * 0.25));
  for (const char* method : {"RUNGE_KUTTA", "EULER"}) {
    const Model m = Pendulum(method, 1e-4, 0.01);  // finite-amplitude correction 6e-6
    State s = MakeInitialState(m);
    Data d;
    std::vector<double> crossings;
    double prev = s.q[0];
    while (crossings.size() < 5 && s.time < 10) {
      ASSERT_EQ(Step(m, s, d), "");
      if (prev > 0 && s.q[0] <= 0)
        crossings.push_back(s.time - m.time_step * s.q[0] / (s.q[0] - prev));
      prev = s.q[0];
    }
    ASSERT_EQ(crossings.size(), 5u);
    EXPECT_NEAR((crossings[4] - crossings[0]) / 4 / T_exact, 1.0, 1e-4) << method;
  }
}

// The order of convergence at a fixed time (0.48 s, past the bottom of the swing from
// 1 rad): halving the step divides the error by 2^4 under RK4 and by 2 under Euler.
// The reference is RK4 at 1/16 of the finest step.
TEST(IntegrateTest, ConvergenceOrder) {
  const double t = 0.48;
  const double reference = PendulumAngleAfter("RUNGE_KUTTA", 1e-3 / 16, 16 * 480);
  for (const char* method : {"RUNGE_KUTTA", "EULER"}) {
    const double dt0 = std::string(method) == "EULER" ? 1e-3 : 8e-3;
    double errors[3];
    for (int k = 0; k < 3; ++k) {
      const double dt = dt0 / (1 << k);
      errors[k] = std::abs(PendulumAngleAfter(method, dt, static_cast<int>(std::lround(t / dt))) -
                           reference);
    }
    const double order1 = std::log2(errors[0] / errors[1]),
                 order2 = std::log2(errors[1] / errors[2]);
    const double expected = std::string(method) == "EULER" ? 1.0 : 4.0;
    EXPECT_NEAR(order1, expected, 0.25) << method << " errors " << errors[0] << " " << errors[1];
    EXPECT_NEAR(order2, expected, 0.25) << method << " errors " << errors[1] << " " << errors[2];
  }
}

// An undamped chain of five spherical joints swinging in gravity: total energy stays
// within a small band over 10^5 semi-implicit Euler steps (no drift, no blow-up).
TEST(IntegrateTest, UndampedChainEnergyIsBounded) {
  Model m;
  LinkIndex parent = kWorld;
  for (int i = 0; i < 5; ++i) {
    m.joint_name.push_back("J" + std::to_string(i));
    const LinkIndex l =
        m.AddLink(parent, Primitive::kSpherical,
                  SpatialTransform::FromPose(Eigen::Matrix3d::Identity(),
                                             Eigen::Vector3d(0, 0, i == 0 ? 0.0 : -0.3)),
                  i);
    m.AddBody("B" + std::to_string(i), l, {}, 1.0, Eigen::Vector3d(0, 0, -0.15),
              Eigen::Vector3d(0.0075, 0.0075, 0.0005).asDiagonal());
    parent = l;
  }
  m.ResetInitialState();
  AddGravity(m, {0, 0, -9.81});
  m.time_step = 1e-5;
  State s = MakeInitialState(m);
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 0.3, 0).normalized()));
  s.q.segment<4>(0) << tilt.w(), tilt.x(), tilt.y(), tilt.z();
  s.v.segment<3>(3) = Eigen::Vector3d(0, 0, 5.0);  // a twist on the second link
  Data d;
  const double E0 = TotalEnergy(m, s, d);
  double lo = E0, hi = E0;
  for (int step = 0; step < 100000; ++step) {
    ASSERT_EQ(Step(m, s, d), "");
    if (step % 100 == 0) {
      const double E = TotalEnergy(m, s, d);
      lo = std::min(lo, E);
      hi = std::max(hi, E);
    }
  }
  CalcDynamics(m, s, d);
  const Energy e = CalcEnergy(m, d);
  EXPECT_LT((hi - lo) / (e.kinetic + std::abs(e.potential)), 2e-3)
      << "energy band [" << lo << ", " << hi << "] J";
}

// A locked joint keeps its position under load, and moves once unlocked (both methods).
TEST(IntegrateTest, LockedJointHoldsUntilReleased) {
  for (const bool rk4 : {false, true}) {
    Model m = Pendulum("EULER", 1e-4, 0.5);
    m.runge_kutta = rk4;
    m.joint_locked0[0] = true;
    State s = MakeInitialState(m);
    Data d;
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(Step(m, s, d), "");
    EXPECT_EQ(s.q[0], 0.5);
    EXPECT_EQ(s.v[0], 0.0);
    s.locked[0] = false;
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(Step(m, s, d), "");
    EXPECT_LT(s.q[0], 0.5);
  }
}

// A restraint far too stiff for the step: under RUNGE_KUTTA a stage goes non-finite. The
// step says so (time, stage, the restraint with its deck line) instead of throwing.
std::string StiffSlideDeck(const char* method) {
  return Header(method, 1e-3) + R"(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="M" MASS="1" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.TRAN NAME="Slide"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="M"/></JOINT.TRAN>
<INITIAL.JOINT_POS JOINT="Slide" D1="0.01"/>
<CHARACTERISTIC.LOAD NAME="Stiff" LOAD_FUNC="k"/>
<RESTRAINT.JOINT NAME="Stiff_res" JOINT="Slide" Q1_CHAR="Stiff"/>
<FUNCTION.XY NAME="k"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
-1 -1e8
1 1e8
]]></TABLE></FUNCTION.XY>
</SYSTEM.MODEL>
</MADYMO>
)";
}

// Steps until a step reports; returns the report and the number of steps.
std::pair<std::string, int> StepUntilReport(const Model& m) {
  State s = MakeInitialState(m);
  Data d;
  std::string err;
  int steps = 0;
  while (err.empty() && steps < 10000) err = Step(m, s, d), ++steps;
  return {err, steps};
}

TEST(IntegrateTest, RungeKuttaBlowUpIsReported) {
  const auto c = CompileText(StiffSlideDeck("RUNGE_KUTTA"));
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const auto [err, steps] = StepUntilReport(*c.model);
  ASSERT_FALSE(err.empty()) << "the stiff restraint never blew up";
  EXPECT_NE(err.find("the solution became non-finite at t = "), std::string::npos) << err;
  EXPECT_NE(err.find("(RUNGE_KUTTA stage "), std::string::npos) << err;
  EXPECT_NE(
      err.find("the element with the largest power is the restraint 'Stiff_res' (deck.xml:8)"),
      std::string::npos)
      << err;
  EXPECT_LT(steps, 1000);
}

// The same under EULER: the first step whose accelerations or coordinates are infinite or
// NaN is reported, with the restraint that drove it, and no later one is taken.
TEST(IntegrateTest, EulerBlowUpIsReported) {
  const auto c = CompileText(StiffSlideDeck("EULER"));
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const auto [err, steps] = StepUntilReport(*c.model);
  ASSERT_FALSE(err.empty()) << "the stiff restraint never blew up";
  EXPECT_NE(err.find("the solution became non-finite at t = "), std::string::npos) << err;
  EXPECT_EQ(err.find("RUNGE_KUTTA"), std::string::npos) << err;
  EXPECT_NE(err.find("'Stiff_res' (deck.xml:8)"), std::string::npos) << err;
  EXPECT_LT(steps, 1000);
}

}  // namespace
}  // namespace manikin::sim
