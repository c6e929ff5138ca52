// Restraints, joint coordinates, sensors and switches through decks: analytic frequencies
// and forces, energy balance with dissipation, hysteresis losses, the power identity of
// every restraint's load map, and the fracture mechanism (a locked joint that releases when
// its constraint-load sensor crosses a level).

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <sstream>

#include "deck_test_util.h"
#include "manikin/sim/integrate.h"
#include "manikin/sim/joint_coordinates.h"
#include "manikin/sim/run.h"
#include "manikin/sim/step.h"
#include "sim_test_util.h"

namespace manikin::sim {
namespace {

using testing::CompileText;
using testing::GravityElements;
using testing::Lines;

constexpr double kG = 9.80665;

std::string Header(double end = 1.0, double dt = 1e-4, const char* method = "EULER") {
  return "<MADYMO>\n<CONTROL_ANALYSIS.TIME TIME_END=\"" + std::to_string(end) + "\" TIME_STEP=\"" +
         std::to_string(dt) + "\" INT_MTH=\"" + method + "\"/>\n";
}

// A linear function y = slope * x through the origin.
std::string Linear(const std::string& name, double slope) {
  return "<FUNCTION.XY NAME=\"" + name + "\"><TABLE TYPE=\"XY_PAIR\"><![CDATA[\n| XI YI |\n-1 " +
         std::to_string(-slope) + "\n1 " + std::to_string(slope) + "\n]]></TABLE></FUNCTION.XY>\n";
}

std::vector<double> ZeroCrossings(const Model& m, State& s, int dof_q, int count) {
  Data d;
  std::vector<double> t;
  double prev = s.q[dof_q];
  while (static_cast<int>(t.size()) < count && s.time < 20) {
    EXPECT_EQ(Step(m, s, d), "");
    const double x = s.q[dof_q];
    if (prev > 0 && x <= 0) t.push_back(s.time - m.time_step * x / (x - prev));
    prev = x;
  }
  return t;
}

// A translational spring-mass: period 2 pi sqrt(m / k) (RESTRAINT.JOINT on a TRAN joint).
TEST(RestraintTest, SpringMassFrequency) {
  const double mass = 2.5, k = 1000.0;
  const auto c = CompileText(Header() + R"(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Mass" MASS="2.5" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.TRAN NAME="Slide"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Mass"/></JOINT.TRAN>
<INITIAL.JOINT_POS JOINT="Slide" D1="0.01"/>
<CHARACTERISTIC.LOAD NAME="Spring" LOAD_FUNC="k_fun"/>
<RESTRAINT.JOINT NAME="Slide_res" JOINT="Slide" Q1_CHAR="Spring"/>
)" + Linear("k_fun", k) + "</SYSTEM.MODEL>\n</MADYMO>\n");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  State s = MakeInitialState(*c.model);
  const std::vector<double> t = ZeroCrossings(*c.model, s, 0, 4);
  ASSERT_EQ(t.size(), 4u);
  const double T = (t[3] - t[0]) / 3, T_exact = 2 * std::numbers::pi * std::sqrt(mass / k);
  EXPECT_NEAR(T / T_exact, 1.0, 1e-4);
}

// A pendulum (point-like mass on a massless rod) passing the bottom at angular rate w:
// the rod tension, i.e. the joint's constraint force, is m (g + w^2 l).
TEST(RestraintTest, HangingPendulumConstraintForce) {
  const double mass = 3.0, len = 0.8, w = 2.5;
  const auto c = CompileText(Header() + R"(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Bob" MASS="3" CENTRE_OF_GRAVITY="0 0 -0.8" INERTIA="1e-6 1e-6 1e-6 0 0 0"/>
<JOINT.REVO NAME="Pivot"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Bob"/></JOINT.REVO>
<INITIAL.JOINT_VEL JOINT="Pivot" V4="2.5"/>
<SENSOR.JOINT_CONSTRAINT NAME="Tension" JOINT="Pivot" SIGNAL_TYPE="FORCE" SELECT_OBJECT="CHILD" COMP="Z"/>
<SENSOR.JOINT_CONSTRAINT NAME="Reaction" JOINT="Pivot" SIGNAL_TYPE="FORCE" SELECT_OBJECT="PARENT" COMP="R"/>
<SENSOR.JOINT_CONSTRAINT NAME="Moment" JOINT="Pivot" SIGNAL_TYPE="TORQUE" COMP="R"/>
</SYSTEM.MODEL>
<FUNCTION.XY NAME="g"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 -9.80665
1 -9.80665
]]></TABLE></FUNCTION.XY>
<LOAD.SYSTEM_ACC NAME="Gravity" SYSTEM_LIST="ALL" AZ_FUNC="g"/>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const State s = MakeInitialState(*c.model);
  Data d;
  CalcDynamics(*c.model, s, d);
  const double expected = mass * (kG + w * w * len);
  EXPECT_NEAR(d.sensor[0], expected, 1e-9 * expected);
  EXPECT_NEAR(d.sensor[1], expected, 1e-9 * expected);
  // The rotational inertia about the bob's centre is 1e-6: no moment about the free axis,
  // and none about the constrained ones at the bottom.
  EXPECT_NEAR(d.sensor[2], 0.0, 1e-9);
}

// Energy balance of a damped spring-mass in gravity: the integrated power of the element
// loads equals the change of kinetic and potential energy, and the work of the damper is
// what the system lost beyond the spring's stored energy.
TEST(RestraintTest, EnergyBalanceWithDissipation) {
  const double k = 2000.0;
  const auto c = CompileText(Header(1.0, 1e-5) + R"(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Mass" MASS="1.5" INERTIA="0.01 0.01 0.01 0 0 0"/>
<ORIENTATION.SUCCESSIVE_ROT NAME="Down" AXIS_1="Y" R1="pi/2"/>
<JOINT.TRAN NAME="Slide"><CRDSYS_OBJECT_1.REF ORIENT="Down"/><CRDSYS_OBJECT_2.MB BODY="Mass"/></JOINT.TRAN>
<INITIAL.JOINT_VEL JOINT="Slide" V1="1.2"/>
<CHARACTERISTIC.LOAD NAME="Spring" LOAD_FUNC="k_fun" DAMP_COEF="8"/>
<RESTRAINT.JOINT NAME="Slide_res" JOINT="Slide" Q1_CHAR="Spring" Q1_FRIC_LOAD="0.5"/>
)" + Linear("k_fun", k) + R"(</SYSTEM.MODEL>
<FUNCTION.XY NAME="g"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 -9.80665
1 -9.80665
]]></TABLE></FUNCTION.XY>
<LOAD.SYSTEM_ACC NAME="Gravity" SYSTEM_LIST="ALL" AZ_FUNC="g"/>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  State s = MakeInitialState(m);
  Data d;
  CalcDynamics(m, s, d);
  const Energy e0 = CalcEnergy(m, d);
  for (int i = 0; i < 50000; ++i) ASSERT_EQ(Step(m, s, d), "");
  CalcDynamics(m, s, d);
  const Energy e1 = CalcEnergy(m, d);
  const double x = s.q[0];
  const double change = (e1.kinetic + e1.potential) - (e0.kinetic + e0.potential);
  const double scale = e0.kinetic;
  EXPECT_LT(s.work_dissipated, -0.5 * scale);  // the damper and friction took most of it
  EXPECT_NEAR(change, s.work_elements, 2e-3 * scale);
  EXPECT_NEAR(change + 0.5 * k * x * x, s.work_dissipated, 5e-3 * scale);
}

// Hysteresis model 1 on a one-sided linear spring (load slope k, unloading slope s): a mass
// that compresses it and rebounds keeps k / s of its kinetic energy, the rest being the
// area of the loop.
TEST(RestraintTest, HysteresisLoopDissipation) {
  const double k = 4000.0, slope = 10000.0, mass = 2.0, v0 = 1.0;
  const auto c = CompileText(Header(1.0, 1e-5) + R"(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Mass" MASS="2" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.TRAN NAME="Slide"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Mass"/></JOINT.TRAN>
<INITIAL.JOINT_VEL JOINT="Slide" V1="1"/>
<CHARACTERISTIC.LOAD NAME="Stop" LOAD_FUNC="k_fun" HYS_MODEL="1" HYS_SLOPE="10000"/>
<RESTRAINT.JOINT NAME="Stop_res" JOINT="Slide" Q1_CHAR="Stop"/>
<FUNCTION.XY NAME="k_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
-1 0
0 0
1 4000
]]></TABLE></FUNCTION.XY>
</SYSTEM.MODEL>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  State s = MakeInitialState(*c.model);
  Data d;
  while (s.q[0] >= -1e-3 && s.time < 1.0) ASSERT_EQ(Step(*c.model, s, d), "");
  const double ke = 0.5 * mass * s.v[0] * s.v[0], ke0 = 0.5 * mass * v0 * v0;
  EXPECT_LT(s.v[0], 0.0);
  EXPECT_NEAR(ke / ke0, k / slope, 2e-3);
}

// Every restraint's wrenches do the work its loads do on its coordinates:
// Q_gen . v = sum over components of (-load) * rate, at random states of two free bodies.
TEST(RestraintTest, LoadMapsArePowerConsistent) {
  const std::string bodies = R"(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="A" MASS="2" CENTRE_OF_GRAVITY="0.1 0 0" INERTIA="0.02 0.03 0.04 0 0 0"/>
<BODY.RIGID NAME="B" MASS="1" CENTRE_OF_GRAVITY="0 0.1 0" INERTIA="0.01 0.02 0.01 0 0 0"/>
<JOINT.FREE NAME="JA"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.FREE>
<JOINT.FREE NAME="JB"><CRDSYS_OBJECT_1.MB BODY="A" POS="0.3 0 0"/><CRDSYS_OBJECT_2.MB BODY="B" POS="0 0 0.05"/></JOINT.FREE>
<ORIENTATION.SUCCESSIVE_ROT NAME="O1" AXIS_1="Z" AXIS_2="X" R1="0.3" R2="-0.2"/>
<CHARACTERISTIC.LOAD NAME="C" LOAD_FUNC="f" DAMP_COEF="3"/>
<CHARACTERISTIC.LOAD NAME="Cn" LOAD_FUNC="f"/>
)" + Linear("f", 50.0);
  const std::string restraints = R"(
<RESTRAINT.CARDAN NAME="Car" R1_CHAR="C" R2_CHAR="C" R3_CHAR="C" R2_FRIC_TORQUE="0.3">
  <CRDSYS_OBJECT_1.MB BODY="A" POS="0.2 0.1 0" ORIENT="O1"/><CRDSYS_OBJECT_2.MB BODY="B" POS="0 0.1 0.2"/>
</RESTRAINT.CARDAN>
<RESTRAINT.SIX_DOF NAME="Six" JOINT="JB">
  <COMP_SIX_DOF DOF_TYPE="D1" LOAD_TYPE="D1" CHAR="C"/><COMP_SIX_DOF DOF_TYPE="D2" LOAD_TYPE="D2" CHAR="C"/>
  <COMP_SIX_DOF DOF_TYPE="D3" LOAD_TYPE="D3" CHAR="C"/><COMP_SIX_DOF DOF_TYPE="R1" LOAD_TYPE="R1" CHAR="C"/>
  <COMP_SIX_DOF DOF_TYPE="R2" LOAD_TYPE="R2" CHAR="C"/><COMP_SIX_DOF DOF_TYPE="R3" LOAD_TYPE="R3" CHAR="C"/>
</RESTRAINT.SIX_DOF>
<RESTRAINT.JOINT NAME="Jr" JOINT="JB" Q1_CHAR="C" Q2_CHAR="C" Q3_CHAR="C" Q4_CHAR="C" Q5_CHAR="C" Q6_CHAR="C"/>
<RESTRAINT.POINT NAME="Pt" D1_CHAR="C" D2_CHAR="C" D3_CHAR="C">
  <CRDSYS_OBJECT_1.MB BODY="A" ORIENT="O1"/><POINT_OBJECT_2.MB BODY="B" POS="0.1 0 0"/>
</RESTRAINT.POINT>
<RESTRAINT.KELVIN NAME="Kv" CHAR="C" UND_LENGTH="0.1">
  <POINT_OBJECT_1.MB BODY="A" POS="0 0.2 0"/><POINT_OBJECT_2.MB BODY="B" POS="0.1 0 0.1"/>
</RESTRAINT.KELVIN>
<RESTRAINT.FLEX_TORS NAME="Ft" BENDING_CHAR="Cn">
  <CRDSYS_OBJECT_1.MB BODY="A"/><CRDSYS_OBJECT_2.MB BODY="B"/>
</RESTRAINT.FLEX_TORS>
</SYSTEM.MODEL>
</MADYMO>
)";
  const auto c = CompileText(Header() + bodies + restraints);
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  ASSERT_EQ(m.restraints.size(), 6u);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    State s = testing::RandomState(m, rng);
    s.q *= 0.5;  // moderate rotations (away from the Cardan singularity)
    NormalizeQuaternions(m, s.q);
    for (size_t r = 0; r < m.restraints.size(); ++r) {
      Model single = m;
      single.restraints = {m.restraints[r]};
      Data d;
      CalcDynamics(single, s, d);
      const Eigen::VectorXd Q = d.loads.tau + GeneralisedForces(single, s, d.kin, d.loads.f_ext);
      double expected = 0.0;
      const Restraint& rs = single.restraints[0];
      for (int k = rs.first_component; k < rs.first_component + rs.ncomponents; ++k) {
        // Components here read and load the same coordinate.
        expected -= d.loads.component[k].load.total * d.loads.component[k].rate;
      }
      EXPECT_NEAR(Q.dot(s.v), expected, 1e-9 * (1 + std::abs(expected)))
          << m.restraint_name[r] << " trial " << trial;
    }
  }
}

// A SIX_DOF restraint on a joint of one ball primitive takes its coordinates from the
// joint's q and v (on_ball_joint); they agree with those from the kinematics of its two
// frames (the general path), and so do the loads: on a free joint, a spherical one and a
// locked free one, at random states. RESTRAINT.JOINT's load map from CalcJointDofs agrees
// with the one computed again from q.
TEST(RestraintTest, BallJointCoordinatesAgreeWithTheFrames) {
  const auto c = CompileText(Header() + R"(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="A" MASS="2" CENTRE_OF_GRAVITY="0.1 0 0" INERTIA="0.02 0.03 0.04 0 0 0"/>
<BODY.RIGID NAME="B" MASS="1" CENTRE_OF_GRAVITY="0 0.1 0" INERTIA="0.01 0.02 0.01 0 0 0"/>
<BODY.RIGID NAME="C" MASS="1" CENTRE_OF_GRAVITY="0 0 0.1" INERTIA="0.01 0.01 0.02 0 0 0"/>
<BODY.RIGID NAME="D" MASS="1" CENTRE_OF_GRAVITY="0.1 0 0" INERTIA="0.01 0.01 0.02 0 0 0"/>
<ORIENTATION.SUCCESSIVE_ROT NAME="O1" AXIS_1="Z" AXIS_2="X" R1="0.3" R2="-0.2"/>
<JOINT.FREE NAME="JA"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.FREE>
<JOINT.FREE NAME="JB"><CRDSYS_OBJECT_1.MB BODY="A" POS="0.3 0 0" ORIENT="O1"/><CRDSYS_OBJECT_2.MB BODY="B" POS="0 0 0.05"/></JOINT.FREE>
<JOINT.SPHE NAME="JC"><CRDSYS_OBJECT_1.MB BODY="A" POS="0 0.2 0"/><CRDSYS_OBJECT_2.MB BODY="C" POS="0 0 0.1" ORIENT="O1"/></JOINT.SPHE>
<JOINT.FREE NAME="JD"><CRDSYS_OBJECT_1.MB BODY="B" POS="0.1 0 0"/><CRDSYS_OBJECT_2.MB BODY="D"/></JOINT.FREE>
<INITIAL.JOINT_STATUS JOINT="JD" STATUS="LOCK"/>
<CHARACTERISTIC.LOAD NAME="Ch" LOAD_FUNC="f" DAMP_COEF="3"/>
)" + Linear("f", 50.0) + R"(
<RESTRAINT.SIX_DOF NAME="SixB" JOINT="JB">
  <COMP_SIX_DOF DOF_TYPE="D1" LOAD_TYPE="D1" CHAR="Ch"/><COMP_SIX_DOF DOF_TYPE="D2" LOAD_TYPE="D2" CHAR="Ch"/>
  <COMP_SIX_DOF DOF_TYPE="D3" LOAD_TYPE="D3" CHAR="Ch"/><COMP_SIX_DOF DOF_TYPE="R1" LOAD_TYPE="R1" CHAR="Ch"/>
  <COMP_SIX_DOF DOF_TYPE="R2" LOAD_TYPE="R2" CHAR="Ch"/><COMP_SIX_DOF DOF_TYPE="R3" LOAD_TYPE="R3" CHAR="Ch"/>
</RESTRAINT.SIX_DOF>
<RESTRAINT.SIX_DOF NAME="SixC" JOINT="JC">
  <COMP_SIX_DOF DOF_TYPE="R1" LOAD_TYPE="R1" CHAR="Ch"/><COMP_SIX_DOF DOF_TYPE="R2" LOAD_TYPE="R2" CHAR="Ch"/>
  <COMP_SIX_DOF DOF_TYPE="R3" LOAD_TYPE="R3" CHAR="Ch"/>
</RESTRAINT.SIX_DOF>
<RESTRAINT.SIX_DOF NAME="SixD" JOINT="JD">
  <COMP_SIX_DOF DOF_TYPE="D2" LOAD_TYPE="D2" CHAR="Ch"/><COMP_SIX_DOF DOF_TYPE="R1" LOAD_TYPE="R1" CHAR="Ch"/>
</RESTRAINT.SIX_DOF>
</SYSTEM.MODEL>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  ASSERT_EQ(m.restraints.size(), 3u);
  for (const Restraint& r : m.restraints) EXPECT_TRUE(r.on_ball_joint);
  // The same model with every restraint on the general path.
  Model frames = m;
  for (Restraint& r : frames.restraints) r.on_ball_joint = false;
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    State s = testing::RandomState(m, rng);
    s.q *= 0.5;  // moderate rotations (away from the Cardan singularity)
    NormalizeQuaternions(m, s.q);
    Data a, b;
    CalcDynamics(m, s, a);
    CalcDynamics(frames, s, b);
    for (size_t k = 0; k < m.restraint_components.size(); ++k) {
      const ComponentResult &x = a.loads.component[k], &y = b.loads.component[k];
      EXPECT_NEAR(x.deflection, y.deflection, 1e-12) << "component " << k << " trial " << trial;
      EXPECT_NEAR(x.rate, y.rate, 1e-11 * (1 + std::abs(y.rate))) << "component " << k;
      EXPECT_NEAR(x.load.total, y.load.total, 1e-9 * (1 + std::abs(y.load.total)));
    }
    // The locked joint's coordinates do not move.
    for (size_t k = m.restraints[2].first_component; k < m.restraint_components.size(); ++k)
      EXPECT_EQ(a.loads.component[k].rate, 0.0);
    const Eigen::VectorXd Qa = a.loads.tau + GeneralisedForces(m, s, a.kin, a.loads.f_ext);
    const Eigen::VectorXd Qb = b.loads.tau + GeneralisedForces(frames, s, b.kin, b.loads.f_ext);
    EXPECT_LT((Qa - Qb).norm(), 1e-9 * (1 + Qb.norm())) << "trial " << trial;

    // RESTRAINT.JOINT: the load map kept from CalcJointDofs equals the one from q.
    for (JointIndex j = 0; j < m.njoint(); ++j) {
      std::vector<double> x, xd, Q(6);
      JointBallMap ball;
      CalcJointDofs(m, s.q, s.v, j, x, xd, ball);
      std::vector<double> x0, xd0;
      CalcJointDofs(m, s.q, s.v, j, x0, &xd0);
      EXPECT_EQ(x, x0);
      EXPECT_EQ(xd, xd0);
      EXPECT_GE(ball.link, 0);
      for (double& q : Q) q = std::uniform_real_distribution<double>(-10, 10)(rng);
      Eigen::VectorXd tau_kept = Eigen::VectorXd::Zero(m.nv), tau_q = tau_kept;
      AddJointDofLoads(m, ball, j, Q.data(), tau_kept);
      AddJointDofLoads(m, s.q, j, Q.data(), tau_q);
      EXPECT_LT((tau_kept - tau_q).norm(), 1e-12 * (1 + tau_q.norm())) << "joint " << j;
    }
  }
}

// The Cardan load map is the inverse transpose of the rate matrix, whether it is built from
// the angles or from the rotation matrix's entries; guarded near gimbal lock.
TEST(RestraintTest, CardanLoadMapInvertsTheRateMatrix) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d phi(2 * u(rng), u(rng), 2 * u(rng));
    const Eigen::Matrix3d R = ElementaryRotation(0, phi[0]) * ElementaryRotation(1, phi[1]) *
                              ElementaryRotation(2, phi[2]);
    Eigen::Matrix3d A, B;
    Eigen::Vector3d phi_R;
    EXPECT_FALSE(CardanLoadMap(phi, 1e-9, A));
    EXPECT_FALSE(CardanAnglesAndLoadMap(R, 1e-9, phi_R, B));
    EXPECT_LT((phi_R - phi).norm(), 1e-12);
    EXPECT_LT((A.transpose() * CardanRateMatrix(phi) - Eigen::Matrix3d::Identity()).norm(), 1e-9);
    EXPECT_LT((A - B).norm(), 1e-9 * (1 + A.norm()));
  }
  // At phi2 = 89.9 degrees the determinant 0.0017 is held at 0.01.
  Eigen::Matrix3d G;
  EXPECT_TRUE(CardanLoadMap(Eigen::Vector3d(0.1, M_PI / 2 - 0.0017, 0.2), 0.01, G));
  EXPECT_TRUE(G.allFinite());
}

// Joint coordinates: INITIAL.JOINT_POS values come back from CalcJointDofs for every joint
// type, the rates agree with a finite difference of the values and the accelerations with
// one of the rates.
TEST(RestraintTest, JointDofsRoundTrip) {
  const char* types[] = {"FREE", "SPHE", "REVO",          "UNIV",
                         "TRAN", "CYLI", "FREE_ROT_DISP", "UNIV_TRAN"};
  const std::map<std::string, double> given = {{"D1", 0.1}, {"D2", -0.2}, {"D3", 0.3},
                                               {"R1", 0.4}, {"R2", -0.5}, {"R3", 0.6}};
  const std::map<std::string, std::string> rate_of = {{"D1", "V1"}, {"D2", "V2"}, {"D3", "V3"},
                                                      {"R1", "V4"}, {"R2", "V5"}, {"R3", "V6"}};
  for (const char* type : types) {
    // Only the degrees of freedom the joint type has (the checker refuses the others).
    std::string pos, vel;
    double rate = 0.7;
    for (std::string_view name : FindJointType(std::string("JOINT.") + type)->dofs) {
      const std::string dof(name);
      pos += " " + dof + "=\"" + std::to_string(given.at(dof)) + "\"";
      vel += " " + rate_of.at(dof) + "=\"" + std::to_string(rate) + "\"";
      rate = -(std::abs(rate) + 0.1);
    }
    const auto c = CompileText(Header() + R"(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="A" MASS="1" INERTIA="0.1 0.1 0.1 0 0 0"/>
<JOINT.)" + type + R"( NAME="J"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.)" +
                               type + R"(>
<INITIAL.JOINT_POS JOINT="J")" +
                               pos + R"(/>
<INITIAL.JOINT_VEL JOINT="J")" +
                               vel + R"(/>
</SYSTEM.MODEL>
</MADYMO>
)");
    ASSERT_TRUE(c.model) << type << "\n" << Lines(c.diag);
    const Model& m = *c.model;
    const std::vector<std::string>& names = JointDofNames(m.joint_type[0]);
    State s = MakeInitialState(m);
    std::vector<double> x, xd;
    CalcJointDofs(m, s.q, s.v, 0, x, &xd);
    ASSERT_EQ(x.size(), names.size());
    for (size_t k = 0; k < names.size(); ++k)
      EXPECT_NEAR(x[k], given.at(names[k]), 1e-14) << type << " " << names[k];
    // Rates against a central difference of the values along the motion.
    const double h = 1e-6;
    State a = s, b = s;
    IntegratePositions(m, s.v, h, b.q);
    IntegratePositions(m, s.v, -h, a.q);
    std::vector<double> xa, xb;
    CalcJointDofs(m, a.q, a.v, 0, xa, nullptr);
    CalcJointDofs(m, b.q, b.v, 0, xb, nullptr);
    for (size_t k = 0; k < names.size(); ++k) {
      EXPECT_NEAR(xd[k], (xb[k] - xa[k]) / (2 * h), 1e-6) << type << " " << names[k];
    }
    // Accelerations at some qdd against a central difference of the rates along the motion
    // (positions with v, velocities with qdd).
    Eigen::VectorXd qdd(m.nv);
    for (int i = 0; i < m.nv; ++i) qdd[i] = 0.3 * (i + 1) * (i % 2 ? -1 : 1);
    std::vector<double> acc, ra, rb;
    CalcJointDofAccelerations(m, s.q, s.v, qdd, 0, acc);
    ASSERT_EQ(acc.size(), names.size());
    const double g = 1e-5;
    State c2 = s, d2 = s;
    IntegratePositions(m, s.v, -g, c2.q);
    IntegratePositions(m, s.v, g, d2.q);
    c2.v -= g * qdd, d2.v += g * qdd;
    CalcJointDofs(m, c2.q, c2.v, 0, xa, &ra);
    CalcJointDofs(m, d2.q, d2.v, 0, xb, &rb);
    for (size_t k = 0; k < names.size(); ++k) {
      EXPECT_NEAR(acc[k], (rb[k] - ra[k]) / (2 * g), 1e-6) << type << " " << names[k];
    }
  }
}

// The fracture mechanism: a locked cantilever joint carries the bending moment m a(t) l of
// a growing acceleration field; a SENSOR.JOINT_CONSTRAINT on it trips a SWITCH.SENSOR at a
// DEFINEd level, and STATE.JOINT unlocks the joint, which then swings.
TEST(RestraintTest, LockedJointReleasesAtSensorLevel) {
  const auto c = CompileText(Header(1.0, 1e-4) + R"(<SYSTEM.MODEL NAME="S">
<DEFINE VAR_NAME="FractTorque" VALUE="30"/>
<BODY.RIGID NAME="Beam" MASS="2" CENTRE_OF_GRAVITY="0.5 0 0" INERTIA="0.01 0.1 0.1 0 0 0"/>
<JOINT.SPHE NAME="Fract_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Beam"/></JOINT.SPHE>
<INITIAL.JOINT_STATUS JOINT="Fract_jnt" STATUS="LOCK"/>
<SENSOR.JOINT_CONSTRAINT NAME="Bend_snsr" JOINT="Fract_jnt" SIGNAL_TYPE="TORQUE" SELECT_OBJECT="PARENT" COMP="Y"/>
<SWITCH.SENSOR ID="3" NAME="Pos_swi" SENSOR="Bend_snsr" LEVEL="#FractTorque" LOGIC_OPERATOR="GE"/>
<SWITCH.SENSOR ID="4" NAME="Neg_swi" SENSOR="Bend_snsr" LEVEL="-#FractTorque" LOGIC_OPERATOR="LE"/>
<SWITCH.LOGIC ID="5" NAME="Any_swi" LOGIC_EXPRESSION="3 OR 4"/>
<SWITCH.MULTI_PORT ID="6" NAME="Fract_swi"><PORT SEQ_NR="1" SWITCH="5"/></SWITCH.MULTI_PORT>
<STATE.JOINT JOINT_LIST="Fract_jnt" SWITCH="Fract_swi"/>
</SYSTEM.MODEL>
<FUNCTION.XY NAME="ramp"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 0
1 -100
]]></TABLE></FUNCTION.XY>
<LOAD.SYSTEM_ACC NAME="Pulse" SYSTEM_LIST="ALL" AZ_FUNC="ramp"/>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  State s = MakeInitialState(m);
  ASSERT_TRUE(s.locked[0]);
  Data d;
  double released = -1;
  while (s.time < 0.5) {
    ASSERT_EQ(Step(m, s, d), "");
    if (!s.locked[0] && released < 0) released = s.time - m.time_step;  // evaluated at step start
  }
  // The bending moment about the parent's y axis is m |a| l = 2 * 100 t * 0.5 = 100 t
  // (the load pushes the beam down: a positive moment about y); it reaches 30 at t = 0.3.
  ASSERT_GT(released, 0);
  EXPECT_NEAR(released, 0.3, 1.5e-4);
  EXPECT_TRUE(s.switch_on[3]);
  // Free, the beam rotates under the field.
  std::vector<double> x;
  CalcJointDofs(m, s.q, s.v, 0, x, nullptr);
  EXPECT_GT(std::abs(x[1]), 0.1);
  // A run reports the release, when it happened, in its summary and its log.
  RunOptions opt;
  opt.run_dir = ::testing::TempDir() + "/manikin_release_test";
  opt.end_time = 0.5;
  std::ostringstream log;
  const RunSummary sum = RunSimulation(m, opt, log);
  ASSERT_TRUE(sum.completed) << sum.stop_reason;
  ASSERT_EQ(sum.released.size(), 1u);
  EXPECT_EQ(sum.released[0].second, 0);
  EXPECT_NEAR(sum.released[0].first, 0.3, 1.5e-4);
  EXPECT_NE(log.str().find("s: joint /S/Fract_jnt released\n"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("released joints: 1 Fract_jnt@0.3"), std::string::npos)
      << log.str();  // 0.3 or 0.3001
}

// COMP="XY", the transverse resultant: a beam held still by a locked spherical joint in a
// constant field a = (30, -40, 10) m/s^2 carries the field load F = m a at its centre of
// gravity r = (0.1, 0, -0.5) m and the moment M = r x F about the joint (joint axes = world
// axes). So F = (60, -80, 20) N: F_xy = 100 N, F_R = 102.0 N; M = (-40, -32, -8) N*m:
// M_xy = sqrt(40^2 + 32^2) = 51.23 N*m, M_R = 51.85 N*m. XY leaves out the axial part
// that R keeps, on either side of the joint, and the component may be a text DEFINE (the
// pedestrian's FractTorqueComp / FractForceComp switch).
TEST(RestraintTest, JointConstraintSensorGivesTheTransverseResultant) {
  const auto c = CompileText(Header(0.01, 1e-4) + R"(<SYSTEM.MODEL NAME="S">
<DEFINE VAR_NAME="BendComp" VALUE="XY"/>
<DEFINE VAR_NAME="LatComp" VALUE="X"/>
<BODY.RIGID NAME="Beam" MASS="2" CENTRE_OF_GRAVITY="0.1 0 -0.5" INERTIA="0.1 0.1 0.01 0 0 0"/>
<JOINT.SPHE NAME="Cell_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Beam"/></JOINT.SPHE>
<INITIAL.JOINT_STATUS JOINT="Cell_jnt" STATUS="LOCK"/>
<SENSOR.JOINT_CONSTRAINT NAME="Fxy" JOINT="Cell_jnt" SIGNAL_TYPE="FORCE" SELECT_OBJECT="PARENT" COMP="XY"/>
<SENSOR.JOINT_CONSTRAINT NAME="Fr" JOINT="Cell_jnt" SIGNAL_TYPE="FORCE" SELECT_OBJECT="PARENT" COMP="R"/>
<SENSOR.JOINT_CONSTRAINT NAME="Mxy" JOINT="Cell_jnt" SIGNAL_TYPE="TORQUE" SELECT_OBJECT="PARENT" COMP="#BendComp"/>
<SENSOR.JOINT_CONSTRAINT NAME="Mr" JOINT="Cell_jnt" SIGNAL_TYPE="TORQUE" SELECT_OBJECT="PARENT" COMP="R"/>
<SENSOR.JOINT_CONSTRAINT NAME="Mx" JOINT="Cell_jnt" SIGNAL_TYPE="TORQUE" SELECT_OBJECT="PARENT" COMP="#LatComp"/>
<SENSOR.JOINT_CONSTRAINT NAME="My" JOINT="Cell_jnt" SIGNAL_TYPE="TORQUE" SELECT_OBJECT="PARENT" COMP="Y"/>
<SENSOR.JOINT_CONSTRAINT NAME="MxyChild" JOINT="Cell_jnt" SIGNAL_TYPE="TORQUE" SELECT_OBJECT="CHILD" COMP="XY"/>
</SYSTEM.MODEL>
<FUNCTION.XY NAME="ax"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 30
1 30
]]></TABLE></FUNCTION.XY>
<FUNCTION.XY NAME="ay"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 -40
1 -40
]]></TABLE></FUNCTION.XY>
<FUNCTION.XY NAME="az"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 10
1 10
]]></TABLE></FUNCTION.XY>
<LOAD.SYSTEM_ACC NAME="Field" SYSTEM_LIST="ALL" AX_FUNC="ax" AY_FUNC="ay" AZ_FUNC="az"/>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  EXPECT_EQ(c.diag.warning_count(), 0) << Lines(c.diag);
  const Model& m = *c.model;
  ASSERT_EQ(m.sensors.size(), 7u);
  EXPECT_EQ(m.sensors[2].component, 4);  // #BendComp -> XY
  EXPECT_EQ(m.sensors[4].component, 0);  // #LatComp -> X
  const State s = MakeInitialState(m);
  Data d;
  CalcDynamics(m, s, d);
  const Eigen::Vector3d F = 2.0 * Eigen::Vector3d(30, -40, 10), r(0.1, 0, -0.5), M = r.cross(F);
  EXPECT_NEAR(d.sensor[0], 100.0, 1e-9);
  EXPECT_NEAR(d.sensor[1], F.norm(), 1e-9);
  EXPECT_NEAR(d.sensor[2], std::sqrt(40.0 * 40.0 + 32.0 * 32.0), 1e-9);
  EXPECT_NEAR(d.sensor[2], M.head<2>().norm(), 1e-9);
  EXPECT_NEAR(d.sensor[3], M.norm(), 1e-9);
  EXPECT_NEAR(std::abs(d.sensor[4]), 40.0, 1e-9);
  EXPECT_NEAR(std::abs(d.sensor[5]), 32.0, 1e-9);
  EXPECT_NEAR(d.sensor[2], std::hypot(d.sensor[4], d.sensor[5]), 1e-12);
  EXPECT_NEAR(d.sensor[6], d.sensor[2], 1e-9);
  EXPECT_LT(d.sensor[2], d.sensor[3]);  // the axial moment is left out
}

// STATE.JOINT STIF_ROT: once the switch unlocks the joint, the restraints acting across
// it (here a Cardan restraint between the reference space and the beam) carry the scaled
// elastic load; a restraint across another joint is untouched.
TEST(RestraintTest, StateJointScalesTheStiffnessAcrossTheReleasedJoint) {
  const auto c = CompileText(Header(0.1, 1e-4) + R"(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Beam" MASS="2" CENTRE_OF_GRAVITY="0.5 0 0" INERTIA="0.01 0.1 0.1 0 0 0"/>
<BODY.RIGID NAME="Other" MASS="2" CENTRE_OF_GRAVITY="0.5 0 0" INERTIA="0.01 0.1 0.1 0 0 0"/>
<JOINT.SPHE NAME="Fract_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Beam"/></JOINT.SPHE>
<JOINT.SPHE NAME="Other_jnt"><CRDSYS_OBJECT_1.REF POS="0 1 0"/><CRDSYS_OBJECT_2.MB BODY="Other"/></JOINT.SPHE>
<INITIAL.JOINT_STATUS JOINT="Fract_jnt" STATUS="LOCK"/>
<CHARACTERISTIC.LOAD NAME="Bend" LOAD_FUNC="k"/>
<FUNCTION.XY NAME="k"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
-1 -100
1 100
]]></TABLE></FUNCTION.XY>
<RESTRAINT.CARDAN NAME="Fract_res" R1_CHAR="Bend" R2_CHAR="Bend" R3_CHAR="Bend">
  <CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Beam"/>
</RESTRAINT.CARDAN>
<RESTRAINT.CARDAN NAME="Other_res" R1_CHAR="Bend" R2_CHAR="Bend" R3_CHAR="Bend">
  <CRDSYS_OBJECT_1.REF POS="0 1 0"/><CRDSYS_OBJECT_2.MB BODY="Other"/>
</RESTRAINT.CARDAN>
<SWITCH.TIME ID="1" NAME="Break_swi" TIME="0.01"/>
<STATE.JOINT JOINT_LIST="Fract_jnt" SWITCH="Break_swi" STIF_ROT="0.25"/>
</SYSTEM.MODEL>
)" + GravityElements() + "</MADYMO>\n");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  State s = MakeInitialState(m);
  Data d;
  while (s.time < 0.1 - 0.5e-4) ASSERT_EQ(Step(m, s, d), "");
  CalcDynamics(m, s, d);
  ASSERT_FALSE(s.locked[0]);
  EXPECT_EQ(s.restraint_scale_rotational[0], 0.25);
  EXPECT_EQ(s.restraint_scale_rotational[1], 1.0);
  // Both beams have swung down about y by now; the loads follow the scales.
  const ComponentResult &fract = d.loads.component[m.restraints[0].first_component + 1],
                        &other = d.loads.component[m.restraints[1].first_component + 1];
  ASSERT_GT(std::abs(fract.deflection), 0.05);
  ASSERT_GT(std::abs(other.deflection), 0.05);
  EXPECT_NEAR(fract.load.elastic, 0.25 * 100 * fract.deflection, 1e-9);
  EXPECT_NEAR(other.load.elastic, 100 * other.deflection, 1e-9);
}

// Logic and multi-port switches on time switches: A AND NOT B is on between the two times;
// a multi-port switch follows its ports in sequence (on at A, off at B).
TEST(RestraintTest, LogicAndMultiPortSwitches) {
  const auto c = CompileText(Header(1.0, 1e-3) + R"deck(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="A" MASS="1" INERTIA="0.1 0.1 0.1 0 0 0"/>
<JOINT.SPHE NAME="J"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.SPHE>
<SWITCH.TIME ID="1" NAME="A_swi" TIME="0.1"/>
<SWITCH.TIME ID="2" NAME="B_swi" TIME="0.2"/>
<SWITCH.LOGIC ID="3" NAME="Window_swi" LOGIC_EXPRESSION="A_swi AND NOT (B_swi)"/>
<SWITCH.MULTI_PORT ID="4" NAME="Seq_swi"><PORT SEQ_NR="2" SWITCH="2"/><PORT SEQ_NR="1" SWITCH="1"/></SWITCH.MULTI_PORT>
</SYSTEM.MODEL>
</MADYMO>
)deck");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  State s = MakeInitialState(m);
  Data d;
  auto at = [&](double t) {
    while (s.time < t - 1e-9) Step(m, s, d);
    CalcDynamics(m, s, d);
    UpdateSwitches(m, s, d);
    return std::make_pair(bool(s.switch_on[2]), bool(s.switch_on[3]));
  };
  EXPECT_EQ(at(0.05), std::make_pair(false, false));
  EXPECT_EQ(at(0.15), std::make_pair(true, true));
  EXPECT_EQ(at(0.25), std::make_pair(false, false));
}

TEST(RestraintTest, MalformedLogicIsAnError) {
  const auto c = CompileText(Header() + R"(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="A" MASS="1" INERTIA="0.1 0.1 0.1 0 0 0"/>
<JOINT.SPHE NAME="J"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.SPHE>
<SWITCH.TIME ID="1" NAME="A_swi" TIME="0.1"/>
<SWITCH.LOGIC ID="3" NAME="Bad_swi" LOGIC_EXPRESSION="A_swi AND"/>
</SYSTEM.MODEL>
</MADYMO>
)");
  // The checker catches it first; the compiler would refuse it too (CompileLogic).
  EXPECT_FALSE(c.model);
  EXPECT_NE(Lines(c.diag).find(
                "deck.xml:7: error: LOGIC_EXPRESSION: the expression ends with an operator"),
            std::string::npos)
      << Lines(c.diag);
}

}  // namespace
}  // namespace manikin::sim

namespace manikin::sim {
namespace {

// The stability check: k = 1e8 N/m on 1 kg at dt = 1e-3 s is beyond 4 m / dt^2 = 4e6 N/m;
// 1000 N/m is not. The warning names the restraint, the value and the limit.
TEST(StabilityTest, WarnsAboutStiffElements) {
  auto deck = [](double k) {
    return Header(1.0, 1e-3) + R"(<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="M" MASS="1" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.TRAN NAME="Slide"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="M"/></JOINT.TRAN>
<CHARACTERISTIC.LOAD NAME="Spring" LOAD_FUNC="k_fun"/>
<RESTRAINT.JOINT NAME="Stiff_res" JOINT="Slide" Q1_CHAR="Spring"/>
)" + Linear("k_fun", k) +
           "</SYSTEM.MODEL>\n</MADYMO>\n";
  };
  {
    auto c = CompileText(deck(1e8));
    ASSERT_TRUE(c.model) << Lines(c.diag);
    Diagnostics d;
    CheckStability(*c.model, d);
    EXPECT_EQ(
        Lines(d),
        "deck.xml:7: warning: restraint 'Stiff_res' component 1: stiffness 1e+08 is beyond the "
        "stability limit 4e+06 of the time step 0.001 s for its effective mass 1 (SI units); the "
        "run "
        "may become unstable\n");
  }
  {
    auto c = CompileText(deck(1e3));
    ASSERT_TRUE(c.model) << Lines(c.diag);
    Diagnostics d;
    CheckStability(*c.model, d);
    EXPECT_TRUE(d.empty()) << Lines(d);
  }
}

}  // namespace
}  // namespace manikin::sim
