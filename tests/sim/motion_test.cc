// Prescribed joint motion (MOTION.JOINT_POS / _VEL / _ACC): a sled accelerating at a makes
// the damped pendulum it carries settle at atan(a / g); a prescribed position is followed
// exactly; the energy balance closes with the work of the driving loads. A crash pulse
// given as an acceleration field reads out of LIN_ACC unless CORRECT_AX takes it out.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "deck_test_util.h"
#include "manikin/core/time_history.h"
#include "manikin/sim/run.h"

namespace manikin::sim {
namespace {

using testing::CompileText;
using testing::Lines;

std::string SledDeck(const std::string& motion) {
  return R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="3" TIME_STEP="1e-4"/>
<SYSTEM.MODEL NAME="Sled">
<BODY.RIGID NAME="Sled_bod" MASS="50" INERTIA="1 1 1 0 0 0"/>
<BODY.RIGID NAME="Bob_bod" MASS="2" CENTRE_OF_GRAVITY="0 0 -0.5" INERTIA="0.001 0.001 0.001 0 0 0"/>
<JOINT.TRAN NAME="Sled_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Sled_bod"/></JOINT.TRAN>
<ORIENTATION.SUCCESSIVE_ROT NAME="Y_axis" AXIS_1="Z" R1="pi/2"/>
<JOINT.REVO NAME="Pivot_jnt"><CRDSYS_OBJECT_1.MB BODY="Sled_bod" ORIENT="Y_axis"/><CRDSYS_OBJECT_2.MB BODY="Bob_bod" ORIENT="Y_axis"/></JOINT.REVO>
<CHARACTERISTIC.LOAD NAME="Damper" DAMP_COEF="2"/>
<RESTRAINT.JOINT NAME="Pivot_res" JOINT="Pivot_jnt" Q1_CHAR="Damper"/>
<FUNCTION.XY NAME="motion_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 0
10 )" + motion +
         R"(
]]></TABLE></FUNCTION.XY>
</SYSTEM.MODEL>
<FUNCTION.XY NAME="g"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 -9.81
1 -9.81
]]></TABLE></FUNCTION.XY>
<LOAD.SYSTEM_ACC NAME="Gravity" SYSTEM_LIST="ALL" AZ_FUNC="g"/>
</MADYMO>
)";
}

TEST(MotionTest, AcceleratingSledTiltsPendulumToAtanAOverG) {
  std::string deck = SledDeck("50");  // 5 m/s^2 as an acceleration table 0 .. 10 s
  deck.insert(deck.find("</SYSTEM.MODEL>"),
              "<FUNCTION.XY NAME=\"acc_fun\"><TABLE TYPE=\"XY_PAIR\"><![CDATA[\n| XI YI |\n0 5\n10 "
              "5\n]]></TABLE></FUNCTION.XY>\n"
              "<MOTION.JOINT_ACC NAME=\"Pulse\" JOINT=\"Sled_jnt\" D1_FUNC=\"acc_fun\"/>\n");
  const auto c = CompileText(deck);
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  ASSERT_EQ(m.prescribed.size(), 1u);
  RunOptions opt;
  opt.run_dir = ::testing::TempDir() + "/manikin_motion_test";
  std::filesystem::remove_all(opt.run_dir);
  std::ostringstream log;
  const RunSummary sum = RunSimulation(m, opt, log);
  ASSERT_TRUE(sum.completed) << sum.stop_reason;
  // Energy: the work of the load that accelerates the sled went into the motion.
  EXPECT_GT(sum.work_prescribed, 0.5 * 52 * 15.0 * 15.0 * 0.99);
  EXPECT_NEAR(sum.energy_error, 0.0, 1e-3 * sum.work_prescribed) << log.str();
  // The sled position is a t^2 / 2 and the pendulum leans back by atan(a / g).
  State s = MakeInitialState(m);
  Data d;
  while (s.time < 3.0 - 0.5e-4) ASSERT_EQ(Step(m, s, d), "");
  EXPECT_NEAR(s.q[0], 0.5 * 5 * 9, 1e-3);
  EXPECT_NEAR(s.v[0], 15.0, 1e-9);
  EXPECT_NEAR(s.q[1], std::atan(5 / 9.81), 2e-3);
}

TEST(MotionTest, PrescribedPositionIsFollowedExactly) {
  std::string deck = SledDeck("20");  // 2 m/s
  deck.insert(deck.find("</SYSTEM.MODEL>"),
              "<MOTION.JOINT_POS NAME=\"Drive\" JOINT=\"Sled_jnt\" D1_FUNC=\"motion_fun\"/>\n");
  const auto c = CompileText(deck);
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  State s = MakeInitialState(m);
  Data d;
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(Step(m, s, d), "");
  EXPECT_NEAR(s.q[0], 2.0 * s.time, 1e-12);
  EXPECT_NEAR(s.v[0], 2.0, 1e-12);
}

TEST(MotionTest, RotationsOfSphericalJointsCannotBePrescribed) {
  std::string deck = SledDeck("1");
  deck.insert(deck.find("</SYSTEM.MODEL>"),
              "<BODY.RIGID NAME=\"Ball_bod\" MASS=\"1\" INERTIA=\"0.1 0.1 0.1 0 0 0\"/>\n"
              "<JOINT.SPHE NAME=\"Ball_jnt\"><CRDSYS_OBJECT_1.MB "
              "BODY=\"Sled_bod\"/><CRDSYS_OBJECT_2.MB BODY=\"Ball_bod\"/></JOINT.SPHE>\n"
              "<MOTION.JOINT_POS NAME=\"Turn\" JOINT=\"Ball_jnt\" R1_FUNC=\"motion_fun\"/>\n");
  const auto c = CompileText(deck);
  EXPECT_FALSE(c.model);
  EXPECT_NE(Lines(c.diag).find("R1_FUNC: JOINT.SPHE 'Ball_jnt' has no scalar R1 to prescribe"),
            std::string::npos)
      << Lines(c.diag);
}

// A free body in a field of a crash pulse (x, y) and gravity (z) moves with the field, so
// its LIN_ACC in the reference space is the field itself; CORRECT_AX="ON" subtracts the x
// and y parts (seed Tables 5.9/5.10, note 1) and leaves gravity. The pulse is a ramp, so
// the correction follows the time function, not only its constant part.
TEST(MotionTest, CorrectAxTakesThePulseFieldOutOfLinearAcceleration) {
  const auto c = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.1" TIME_STEP="1e-4"/>
<CONTROL_OUTPUT TIME_STEP="1e-2"><TIME_HISTORY_MB BODY_OUTPUT_LIST="ALL" FILENAME="pulse"/></CONTROL_OUTPUT>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="M" MASS="3" INERTIA="0.01 0.02 0.03 0 0 0"/>
<JOINT.FREE NAME="Free_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="M"/></JOINT.FREE>
<INITIAL.JOINT_VEL JOINT="Free_jnt" V1="2" V5="-3" V6="4"/>
<OUTPUT_BODY NAME="Raw_lac" SIGNAL_TYPE="LIN_ACC"><CRDSYS_OBJECT_1.MB BODY="M" POS="0.1 0 0"/></OUTPUT_BODY>
<OUTPUT_BODY NAME="Cor_lac" SIGNAL_TYPE="LIN_ACC" CORRECT_AX="ON"><CRDSYS_OBJECT_1.MB BODY="M" POS="0.1 0 0"/></OUTPUT_BODY>
<OUTPUT_BODY NAME="CG_lac" SIGNAL_TYPE="LIN_ACC" CORRECT_AX="ON"><CRDSYS_OBJECT_1.MB BODY="M"/></OUTPUT_BODY>
</SYSTEM.MODEL>
<FUNCTION.XY NAME="ax"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 0
0.1 -200
]]></TABLE></FUNCTION.XY>
<FUNCTION.XY NAME="ay"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 30
0.1 30
]]></TABLE></FUNCTION.XY>
<FUNCTION.XY NAME="g"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 -9.81
1 -9.81
]]></TABLE></FUNCTION.XY>
<LOAD.SYSTEM_ACC NAME="Pulse" SYSTEM_LIST="ALL" AX_FUNC="ax" AY_FUNC="ay" AZ_FUNC="g"/>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  RunOptions opt;
  opt.run_dir = ::testing::TempDir() + "/manikin_correct_ax_test";
  std::filesystem::remove_all(opt.run_dir);
  std::ostringstream log;
  ASSERT_TRUE(RunSimulation(*c.model, opt, log).completed) << log.str();
  const auto h = ReadTimeHistory(opt.run_dir + "/pulse.lac.csv");
  ASSERT_TRUE(h.ok()) << h.error();
  const TimeHistory& th = *h.value;
  ASSERT_EQ(th.time.size(), 11u);
  const int rx = th.FindColumn("Raw_lac", "X"), ry = th.FindColumn("Raw_lac", "Y"),
            rz = th.FindColumn("Raw_lac", "Z");
  const int cx = th.FindColumn("Cor_lac", "X"), cy = th.FindColumn("Cor_lac", "Y"),
            cz = th.FindColumn("Cor_lac", "Z");
  ASSERT_TRUE(rx >= 0 && ry >= 0 && rz >= 0 && cx >= 0 && cy >= 0 && cz >= 0);
  for (size_t i = 0; i < th.time.size(); ++i) {
    // The point is off the mass centre of a spinning body: its own centripetal part stays.
    const double t = th.time[i];
    const Eigen::Vector3d raw(th.values[rx][i], th.values[ry][i], th.values[rz][i]);
    const Eigen::Vector3d cor(th.values[cx][i], th.values[cy][i], th.values[cz][i]);
    EXPECT_NEAR(raw.x() - cor.x(), -2000 * t, 1e-9) << t;
    EXPECT_NEAR(raw.y() - cor.y(), 30, 1e-9) << t;
    EXPECT_NEAR(raw.z() - cor.z(), 0, 1e-12) << t;
  }
  // The mass centre moves with the field: corrected, only gravity is left.
  const int gx = th.FindColumn("CG_lac", "X"), gy = th.FindColumn("CG_lac", "Y"),
            gz = th.FindColumn("CG_lac", "Z");
  ASSERT_TRUE(gx >= 0 && gy >= 0 && gz >= 0);
  for (size_t i = 0; i < th.time.size(); ++i) {
    EXPECT_NEAR(th.values[gx][i], 0, 1e-9);
    EXPECT_NEAR(th.values[gy][i], 0, 1e-9);
    EXPECT_NEAR(th.values[gz][i], -9.81, 1e-9);
  }
}

}  // namespace
}  // namespace manikin::sim
