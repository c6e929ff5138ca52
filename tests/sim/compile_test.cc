// Deck -> Model: bodies, joint frames, initial positions and velocities, locks, fields,
// attachment to another system, and the analytic pendulum through the whole deck path.

#include "manikin/sim/compile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "deck_test_util.h"
#include "manikin/core/number.h"
#include "manikin/core/schema.h"
#include "manikin/sim/integrate.h"
#include "manikin/sim/step.h"

namespace manikin::sim {
namespace {

using testing::Compiled;
using testing::CompileText;
using testing::Lines;

// World pose of a body: rotation and origin.
std::pair<Eigen::Matrix3d, Eigen::Vector3d> BodyPose(const Model& m, const State& s, BodyIndex b) {
  Kinematics kin;
  ForwardKinematics(m, s, kin);
  const SpatialTransform X = m.body_X_link[b] * kin.X_link_world[m.body_link[b]];
  return {X.R(), X.r};
}

TEST(CompileTest, ExampleDeck) {
  Diagnostics d;
  const Deck deck =
      ReadDeck(std::string(MANIKIN_SOURCE_DIR) + "/models/e_double_pendulum.xml", {}, d);
  const DeckIndex index(deck, d);
  const std::optional<Model> m = CompileDeck(index, d);
  ASSERT_TRUE(m) << Lines(d);
  EXPECT_EQ(d.error_count(), 0) << Lines(d);
  EXPECT_EQ(d.warning_count(), 0) << Lines(d);
  EXPECT_EQ(m->nbody(), 2);
  EXPECT_EQ(m->njoint(), 2);
  EXPECT_EQ(m->nq, 2);
  EXPECT_EQ(m->joint_path[0], "/Pendulum/Hinge_jnt");
  EXPECT_DOUBLE_EQ(m->q0[0], std::numbers::pi / 4);
  ASSERT_EQ(m->fields.size(), 1u);
  // Gravity was written as a constant table: folded into the constant part.
  EXPECT_EQ(m->fields[0].constant, Eigen::Vector3d(0, 0, -9.80665));
  EXPECT_FALSE(m->fields[0].function[2].has_value());
}

const char* kHeader = R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="1" TIME_STEP="1e-5"/>
)";

// Joint frames with positions and orientations on both sides, and successive rotations.
TEST(CompileTest, JointFramesAndInitialRotation) {
  const Compiled c = CompileText(std::string(kHeader) + R"(<SYSTEM.MODEL ID="1" NAME="S">
<ORIENTATION.SUCCESSIVE_ROT NAME="J1_ori" AXIS_1="Z" R1="pi/2"/>
<BODY.RIGID NAME="A" MASS="1" INERTIA="1 1 1 0 0 0"/>
<JOINT.REVO NAME="J">
  <CRDSYS_OBJECT_1.REF POS="1 2 3" ORIENT="J1_ori"/>
  <CRDSYS_OBJECT_2.MB BODY="A" POS="0.5 0 0"/>
</JOINT.REVO>
<INITIAL.JOINT_POS JOINT="J" R1="pi/2"/>
</SYSTEM.MODEL>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  const State s = MakeInitialState(m);
  const auto [R, p] = BodyPose(m, s, 0);
  // J1 = Rz(90deg) at (1,2,3); the revolute turns 90deg about J1's x (= world y);
  // the body origin sits 0.5 m back along the body x axis from J2.
  const Eigen::Matrix3d R_expected =
      ElementaryRotation(2, std::numbers::pi / 2) * ElementaryRotation(0, std::numbers::pi / 2);
  EXPECT_LT((R - R_expected).norm(), 1e-12);
  EXPECT_LT((p - (Eigen::Vector3d(1, 2, 3) - R_expected * Eigen::Vector3d(0.5, 0, 0))).norm(),
            1e-12);
}

TEST(CompileTest, FreeJointPositionVelocityAndLock) {
  const Compiled c = CompileText(std::string(kHeader) + R"(<SYSTEM.MODEL ID="1" NAME="S">
<BODY.RIGID NAME="A" MASS="2" INERTIA="1 1 1 0 0 0" CENTRE_OF_GRAVITY="0.1 0 0"/>
<BODY.RIGID NAME="B" MASS="1" INERTIA="1 1 1 0 0 0"/>
<JOINT.FREE NAME="Fj"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.FREE>
<JOINT.SPHE NAME="Sj"><CRDSYS_OBJECT_1.MB BODY="A" POS="0 0 1"/><CRDSYS_OBJECT_2.MB BODY="B"/></JOINT.SPHE>
<INITIAL.JOINT_POS JOINT="Fj" D1="1" D2="2" D3="3" R3="0.3"/>
<INITIAL.JOINT_VEL JOINT="Fj" V1="4" V6="0.5"/>
<INITIAL.JOINT_STATUS JOINT="Sj" STATUS="LOCK"/>
</SYSTEM.MODEL>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  State s = MakeInitialState(m);
  EXPECT_TRUE(s.locked[1]);
  const auto [R, p] = BodyPose(m, s, 0);
  EXPECT_LT((p - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
  EXPECT_LT((R - ElementaryRotation(2, 0.3)).norm(), 1e-12);
  // Velocity of the body origin in the reference space is (4, 0, 0), spin 0.5 rad/s about z.
  Kinematics kin;
  ForwardKinematics(m, s, kin);
  const Vector6d v_W = kin.X_link_world[0].InverseMotion(kin.v_link[0]);
  // Spatial velocity about the world origin: v_origin_world = v_point + w x (0 - p).
  const Eigen::Vector3d v_point = v_W.tail<3>() + v_W.head<3>().cross(p);
  EXPECT_LT((v_point - Eigen::Vector3d(4, 0, 0)).norm(), 1e-12);
  EXPECT_LT((v_W.head<3>() - Eigen::Vector3d(0, 0, 0.5)).norm(), 1e-12);
}

// INITIAL.MB_VEL: a car on a free joint (turned, with a wheel on a revolute joint and a
// relative wheel spin) starts as one rigid body with the given twist; every body's velocity
// is V + W x (p - c), the wheel's own spin added. A sled on a joint along x takes only the x
// part of an oblique velocity, with a warning that names the joint.
TEST(CompileTest, SystemVelocityMovesTheWholeSystem) {
  const Compiled c = CompileText(std::string(kHeader) + R"(<SYSTEM.MODEL ID="1" NAME="Car">
<BODY.RIGID NAME="Car_bod" MASS="880" INERTIA="300 1200 1300 0 0 0"/>
<BODY.RIGID NAME="Wheel_bod" MASS="10" INERTIA="0.3 0.5 0.3 0 0 0"/>
<JOINT.FREE NAME="Car_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Car_bod"/></JOINT.FREE>
<JOINT.REVO NAME="Wheel_jnt"><CRDSYS_OBJECT_1.MB BODY="Car_bod" POS="1.2 0.7 -0.3"/><CRDSYS_OBJECT_2.MB BODY="Wheel_bod"/></JOINT.REVO>
<INITIAL.JOINT_POS JOINT="Car_jnt" D1="2" D3="0.6" R3="0.3"/>
<INITIAL.JOINT_VEL JOINT="Wheel_jnt" V4="3"/>
<INITIAL.MB_VEL LIN_VEL="-8.89 0 0.1" ANG_VEL="0 0.2 0.5" CENTRE="1 0 0.5"/>
</SYSTEM.MODEL>
<SYSTEM.MODEL ID="2" NAME="Sled">
<BODY.RIGID NAME="Sled_bod" MASS="50" INERTIA="1 1 1 0 0 0"/>
<JOINT.TRAN NAME="Sled_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Sled_bod"/></JOINT.TRAN>
<INITIAL.MB_VEL LIN_VEL="2 1 0"/>
</SYSTEM.MODEL>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const std::string warnings = Lines(c.diag);
  EXPECT_NE(warnings.find("'Sled_jnt' cannot give its system the whole velocity"),
            std::string::npos)
      << warnings;
  EXPECT_EQ(warnings.find("'Car_jnt'"), std::string::npos) << warnings;
  const Model& m = *c.model;
  const State s = MakeInitialState(m);
  Kinematics kin;
  ForwardKinematics(m, s, kin);
  const Eigen::Vector3d V(-8.89, 0, 0.1), W(0, 0.2, 0.5), centre(1, 0, 0.5);
  auto body = [&](const std::string& name) {
    return static_cast<BodyIndex>(std::find(m.body_name.begin(), m.body_name.end(), name) -
                                  m.body_name.begin());
  };
  auto velocity = [&](BodyIndex b) {  // [w; v of the body origin], reference axes
    const LinkIndex l = m.body_link[b];
    const Vector6d t = kin.X_link_world[l].InverseMotion(kin.v_link[l]);  // about the world origin
    const Eigen::Vector3d p = (m.body_X_link[b] * kin.X_link_world[l]).r;
    Vector6d out;
    out << t.head<3>(), t.tail<3>() + t.head<3>().cross(p);
    return std::make_pair(out, p);
  };
  const auto [car, p_car] = velocity(body("Car_bod"));
  EXPECT_LT((car.head<3>() - W).norm(), 1e-12);
  EXPECT_LT((car.tail<3>() - (V + W.cross(p_car - centre))).norm(), 1e-12);
  // The wheel: the rigid motion at its origin plus its spin of 3 rad/s about its axle.
  const auto [wheel, p_wheel] = velocity(body("Wheel_bod"));
  const Eigen::Vector3d axle =
      ElementaryRotation(2, 0.3) * Eigen::Vector3d(1, 0, 0);  // REVO turns about x
  EXPECT_LT((wheel.head<3>() - (W + 3.0 * axle)).norm(), 1e-12);
  EXPECT_LT((wheel.tail<3>() - (V + W.cross(p_wheel - centre))).norm(), 1e-12);
  // The sled moves along its joint's x axis only.
  EXPECT_NEAR(s.v[m.link_v[m.body_link[body("Sled_bod")]]], 2.0, 1e-12);
}

// INITIAL.MB_VEL's refusals, each at the element's line: outside a system; on a system that
// hangs from another system's body (its velocity is relative to that body; no second
// remark about missing roots).
TEST(CompileTest, SystemVelocityErrorsNameTheElementAndJoint) {
  const Compiled top = CompileText(std::string(kHeader) + R"(<SYSTEM.MODEL ID="1" NAME="S">
<BODY.RIGID NAME="A" MASS="1" INERTIA="1 1 1 0 0 0"/>
<JOINT.FREE NAME="Aj"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.FREE>
</SYSTEM.MODEL>
<INITIAL.MB_VEL LIN_VEL="1 0 0"/>
</MADYMO>
)",
                                   "top.xml");
  EXPECT_FALSE(top.model);
  EXPECT_NE(Lines(top.diag).find(
                "top.xml:7: error: INITIAL.MB_VEL belongs inside the SYSTEM.MODEL it sets moving"),
            std::string::npos)
      << Lines(top.diag);
  const Compiled attached = CompileText(std::string(kHeader) + R"(<SYSTEM.MODEL ID="1" NAME="Car">
<BODY.RIGID NAME="Car_bod" MASS="1000" INERTIA="400 1500 1600 0 0 0"/>
<JOINT.TRAN NAME="Car_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Car_bod"/></JOINT.TRAN>
</SYSTEM.MODEL>
<SYSTEM.MODEL ID="2" NAME="Ped">
<CRDSYS_OBJECT.MB NAME="Human_Attachment" BODY="../Car/Car_bod" POS="1 0 0.5"/>
<BODY.RIGID NAME="Pelvis_bod" MASS="10" INERTIA="0.1 0.1 0.1 0 0 0"/>
<JOINT.FREE NAME="Human_jnt"><CRDSYS_OBJECT_1.REF CRDSYS_REF="Human_Attachment"/><CRDSYS_OBJECT_2.MB BODY="Pelvis_bod"/></JOINT.FREE>
<INITIAL.MB_VEL LIN_VEL="1 0 0"/>
</SYSTEM.MODEL>
</MADYMO>
)",
                                        "attached.xml");
  EXPECT_FALSE(attached.model);
  const std::string lines = Lines(attached.diag);
  EXPECT_NE(
      lines.find(
          "attached.xml:11: error: INITIAL.MB_VEL: joint 'Human_jnt' hangs the system from another "
          "system's body"),
      std::string::npos)
      << lines;
  EXPECT_EQ(lines.find("no joint on the reference space"), std::string::npos) << lines;
}

// Output elements' refusals and remarks at their lines: OUTPUT_CONTACT in a body's axes
// without the BODY; CORRECT_AX on a signal other than LIN_ACC.
TEST(CompileTest, OutputErrorsNameTheElement) {
  const Compiled c = CompileText(std::string(kHeader) + R"(<CONTROL_OUTPUT TIME_STEP="1e-3">
<TIME_HISTORY_MB BODY_OUTPUT_LIST="ALL"/><TIME_HISTORY_CONTACT CONTACT_OUTPUT_LIST="ALL"/>
</CONTROL_OUTPUT>
<SYSTEM.MODEL ID="1" NAME="S">
<BODY.RIGID NAME="A" MASS="1" INERTIA="1 1 1 0 0 0"/>
<JOINT.FREE NAME="Aj"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.FREE>
<OUTPUT_BODY NAME="A_lvl" SIGNAL_TYPE="LIN_VEL" CORRECT_AX="ON"><CRDSYS_OBJECT_1.MB BODY="A"/></OUTPUT_BODY>
<SURFACE.ELLIPSOID NAME="A_ell" SEMI_AXIS="0.1 0.1 0.1" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="A"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="Soft" LOAD_FUNC="k_fun"/>
<FUNCTION.XY NAME="k_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 0
1 1000
]]></TABLE></FUNCTION.XY>
<SURFACE.PLANE NAME="Floor_pln" POINT_1="-1 -1 0" POINT_2="1 -1 0" POINT_3="-1 1 0"/>
<CONTACT.MB_MB NAME="C" MASTER_SURFACE="A_ell" SLAVE_SURFACE="Floor_pln"><CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/></CONTACT.MB_MB>
</SYSTEM.MODEL>
<OUTPUT_CONTACT NAME="Cnt" CONTACT_LIST="/S/C" CRDSYS="BODY"/>
</MADYMO>
)",
                                 "out.xml");
  const std::string lines = Lines(c.diag);
  EXPECT_NE(lines.find("out.xml:9: warning: CORRECT_AX=\"ON\" applies to LIN_ACC only; ignored"),
            std::string::npos)
      << lines;
  EXPECT_NE(lines.find("out.xml:20: error: OUTPUT_CONTACT 'Cnt'"), std::string::npos) << lines;
  EXPECT_NE(lines.find("CRDSYS=\"BODY\" needs the BODY whose axes the forces are in"),
            std::string::npos)
      << lines;
  EXPECT_FALSE(c.model);
}

// Column names, one rule for every family: the NAME of the element the column is about
// (an output element, or the joint, restraint or contact a list output names), its path
// only where two elements of one file share the NAME.
TEST(CompileTest, OutputColumnsAreNamedByOneRule) {
  const std::string system = R"(
<BODY.RIGID NAME="A" MASS="1" INERTIA="1 1 1 0 0 0"/>
<JOINT.FREE NAME="Aj"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.FREE>
<OUTPUT_JOINT_DOF NAME="Aj_jps" JOINT_LIST="Aj"/>
)";
  const Compiled c = CompileText(
      std::string(kHeader) + R"(<CONTROL_OUTPUT TIME_STEP="1e-3">
<TIME_HISTORY_MB BODY_OUTPUT_LIST="ALL" JOINT_DOF_OUTPUT_LIST="ALL"/>
</CONTROL_OUTPUT>
<SYSTEM.MODEL ID="1" NAME="S">)" +
          system +
          R"(<OUTPUT_BODY NAME="A_lvl" SIGNAL_TYPE="LIN_VEL"><CRDSYS_OBJECT_1.MB BODY="A"/></OUTPUT_BODY>
</SYSTEM.MODEL>
<SYSTEM.MODEL ID="2" NAME="T">)" +
          system + R"(<BODY.RIGID NAME="B" MASS="1" INERTIA="1 1 1 0 0 0"/>
<JOINT.REVO NAME="Bj"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="B"/></JOINT.REVO>
<OUTPUT_JOINT_DOF NAME="Bj_jps" JOINT_LIST="Bj"/>
</SYSTEM.MODEL>
</MADYMO>
)",
      "names.xml");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  std::map<std::string, std::set<std::string>> signals;  // family -> signals
  for (const OutputFileSpec& f : c.model->output_files) {
    for (const Channel& ch : f.channels) signals[f.family].insert(ch.column.signal);
  }
  EXPECT_EQ(signals["lvl"], (std::set<std::string>{"A_lvl"}));
  // Aj is in both systems: its columns carry the paths; Bj is unique: its name.
  EXPECT_EQ(signals["jps"], (std::set<std::string>{"/S/Aj", "/T/Aj", "Bj"}));
}

TEST(CompileTest, AttachmentToAnotherSystemsBody) {
  const Compiled c = CompileText(std::string(kHeader) + R"(<SYSTEM.MODEL ID="1" NAME="Car">
<BODY.RIGID NAME="Car_bod" MASS="1000" INERTIA="400 1500 1600 0 0 0"/>
<JOINT.TRAN NAME="Car_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Car_bod"/></JOINT.TRAN>
<INITIAL.JOINT_POS JOINT="Car_jnt" D1="5"/>
</SYSTEM.MODEL>
<SYSTEM.MODEL ID="2" NAME="Ped">
<CRDSYS_OBJECT.MB NAME="Human_Attachment" BODY="../Car/Car_bod" POS="1 0 0.5"/>
<BODY.RIGID NAME="Pelvis_bod" MASS="10" INERTIA="0.1 0.1 0.1 0 0 0"/>
<JOINT.FREE NAME="Human_jnt"><CRDSYS_OBJECT_1.REF CRDSYS_REF="Human_Attachment"/><CRDSYS_OBJECT_2.MB BODY="Pelvis_bod"/></JOINT.FREE>
</SYSTEM.MODEL>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  EXPECT_EQ(m.link_parent[m.body_link[1]], m.body_link[0]);  // the pelvis hangs from the car
  const auto [R, p] = BodyPose(m, MakeInitialState(m), 1);
  EXPECT_LT((p - Eigen::Vector3d(6, 0, 0.5)).norm(), 1e-12);
}

// Q1..Q7 (whose meaning and normalisation are not published): refused once per element,
// naming every one given and what the joint's type takes instead.
TEST(CompileTest, GeneralisedCoordinatesAreRefused) {
  const Compiled c = CompileText(std::string(kHeader) + R"(<SYSTEM.MODEL ID="1" NAME="S">
<BODY.RIGID NAME="A" MASS="1" INERTIA="1 1 1 0 0 0"/>
<JOINT.SPHE NAME="J"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.SPHE>
<INITIAL.JOINT_POS JOINT="J" Q1="1.4142135624" Q2="0.0" Q3="0.0" Q4="0.0"/>
<BODY.RIGID NAME="B" MASS="1" INERTIA="1 1 1 0 0 0"/>
<JOINT.FREE NAME="K"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="B"/></JOINT.FREE>
<ORIENTATION.SUCCESSIVE_ROT NAME="K_ori" AXIS_1="X" R1="0" AXIS_2="Y" R2="0" AXIS_3="Z" R3="0"/>
<INITIAL.JOINT_POS JOINT="K" ORIENT="K_ori"
  Q5="0.0" Q6="0.0" Q7="0.0"/>
<BODY.RIGID NAME="C" MASS="1" INERTIA="1 1 1 0 0 0"/>
<JOINT.TRAN NAME="L"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="C"/></JOINT.TRAN>
<INITIAL.JOINT_POS JOINT="L" Q1="0.0"/>
</SYSTEM.MODEL>
</MADYMO>
)");
  EXPECT_FALSE(c.model);
  EXPECT_EQ(Lines(c.diag),
            "deck.xml:6: error: INITIAL.JOINT_POS of JOINT.SPHE 'J': Q1 Q2 Q3 Q4: generalised "
            "coordinates are not read (their meaning and normalisation are not published); give "
            "the position as R1 R2 R3 (the rotations also as ORIENT), or delete them where they "
            "hold the reference position (docs/vendor-decks.md)\n"
            "deck.xml:11: error: INITIAL.JOINT_POS of JOINT.FREE 'K': Q5 Q6 Q7: generalised "
            "coordinates are not read (their meaning and normalisation are not published); give "
            "the position as D1 D2 D3 R1 R2 R3 (the rotations also as ORIENT), or delete them "
            "where they hold the reference position (docs/vendor-decks.md)\n"
            "deck.xml:14: error: INITIAL.JOINT_POS of JOINT.TRAN 'L': Q1: generalised "
            "coordinates are not read (their meaning and normalisation are not published); give "
            "the position as D1, or delete them where they hold the reference position "
            "(docs/vendor-decks.md)\n");
}

// The compound pendulum of a deck: period 2 pi sqrt(I_pivot / (m g l)) within 0.5 %,
// with gravity from LOAD.SYSTEM_ACC scaled by FUNC_USAGE.2D (the table is in g units).
TEST(CompileTest, PendulumPeriodThroughTheDeck) {
  const Compiled c = CompileText(std::string(kHeader) + R"(<SYSTEM.MODEL ID="1" NAME="S">
<BODY.RIGID NAME="Rod" MASS="1.2" CENTRE_OF_GRAVITY="0 0 -0.3" INERTIA="0.036 0.036 0.0002 0 0 0"/>
<JOINT.REVO NAME="Hinge"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Rod"/></JOINT.REVO>
<INITIAL.JOINT_POS JOINT="Hinge" R1="0.01"/>
</SYSTEM.MODEL>
<FUNCTION.XY NAME="g_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 -1
100 -1
]]></TABLE></FUNCTION.XY>
<LOAD.SYSTEM_ACC NAME="Gravity" SYSTEM_LIST="S" AZ_FUNC="g_fun">
  <FUNC_USAGE.2D FUNC="g_fun" Y_SCALE="9.80665"/>
</LOAD.SYSTEM_ACC>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  Model m = *c.model;
  ASSERT_EQ(m.fields.size(), 1u);
  EXPECT_NEAR(m.fields[0].constant.z(), -9.80665, 1e-12);
  m.time_step = 1e-4;  // the deck's 1e-5 s is finer than the period needs
  State s = MakeInitialState(m);
  Data d;
  std::vector<double> crossings;
  double prev = s.q[0];
  while (crossings.size() < 3 && s.time < 10) {
    ASSERT_EQ(Step(m, s, d), "");
    if (prev > 0 && s.q[0] <= 0) crossings.push_back(s.time);
    prev = s.q[0];
  }
  ASSERT_EQ(crossings.size(), 3u);
  const double T = (crossings[2] - crossings[0]) / 2;
  const double T_exact =
      2 * std::numbers::pi * std::sqrt((0.036 + 1.2 * 0.09) / (1.2 * 9.80665 * 0.3));
  EXPECT_NEAR(T / T_exact, 1.0, 0.005);
}

// The schema's default of an attribute, as a number (the test fails where there is none).
double SchemaDefaultOf(std::string_view element, std::string_view attr) {
  const ElementSpec* e = FindElementSpec(element);
  const AttributeSpec* a = e ? FindAttributeSpec(*e, attr) : nullptr;
  const std::optional<double> d = a ? ParseNumber(a->default_value) : std::nullopt;
  EXPECT_TRUE(d.has_value()) << element << " " << attr << " has no numeric default";
  return d.value_or(std::nan(""));
}

// Attributes left out compile to the schema's default (the only place defaults are written):
// a representative set of the compiler's readers, each checked against the table.
TEST(CompileTest, OmittedAttributesTakeTheSchemaDefault) {
  const Compiled c = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.01" TIME_STEP="1e-5"/>
<SYSTEM.REF_SPACE NAME="Ground">
<SURFACE.PLANE NAME="Floor_pln" POINT_1="-1 -1 0" POINT_2="1 -1 0" POINT_3="-1 1 0"/>
</SYSTEM.REF_SPACE>
<SYSTEM.MODEL NAME="S">
<ORIENTATION.SUCCESSIVE_ROT NAME="Z_ori" AXIS_1="Z"/>
<BODY.RIGID NAME="Ball" MASS="2" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.FREE NAME="Ball_jnt"><CRDSYS_OBJECT_1.REF ORIENT="Z_ori"/><CRDSYS_OBJECT_2.MB BODY="Ball"/></JOINT.FREE>
<SURFACE.ELLIPSOID NAME="Ball_ell" SEMI_AXIS="0.1 0.1 0.1" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="Ball"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="Soft" LOAD_FUNC="k_fun"/>
<FUNCTION.XY NAME="k_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 0
1 1000
]]></TABLE></FUNCTION.XY>
<OUTPUT_BODY NAME="Ball_lac" SIGNAL_TYPE="LIN_ACC" FILTER="CFC1000"><CRDSYS_OBJECT_1.MB BODY="Ball"/></OUTPUT_BODY>
<INJURY.HIC NAME="HIC_inj" OUTPUT_ACC="Ball_lac"/>
<INJURY.VC NAME="VC_inj" OUTPUT_DISP="Ball_dst" CHEST_DEPTH="0.2"/>
<OUTPUT_BODY_REL NAME="Ball_dst" SIGNAL_TYPE="DIST"><POINT_OBJECT_1.MB BODY="Ball"/><POINT_OBJECT_2.REF POS="0 0 0"/></OUTPUT_BODY_REL>
</SYSTEM.MODEL>
<CONTACT.MB_MB NAME="Ball_Floor" MASTER_SURFACE="/S/Ball_ell" SLAVE_SURFACE="/Ground/Floor_pln">
  <CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/>
</CONTACT.MB_MB>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  EXPECT_EQ(m.time_start, SchemaDefaultOf("CONTROL_ANALYSIS.TIME", "TIME_START"));
  ASSERT_FALSE(m.surfaces.empty());
  EXPECT_EQ(m.surfaces.back().degree, SchemaDefaultOf("SURFACE.ELLIPSOID", "DEGREE"));
  ASSERT_EQ(m.contacts.size(), 1u);
  EXPECT_EQ(m.contacts[0].friction_coefficient, SchemaDefaultOf("CONTACT.MB_MB", "FRIC_COEF"));
  EXPECT_EQ(m.contacts[0].damping_coefficient, SchemaDefaultOf("CONTACT.MB_MB", "DAMP_COEF"));
  ASSERT_EQ(m.injuries.size(), 2u);
  EXPECT_EQ(m.injuries[0].window, SchemaDefaultOf("INJURY.HIC", "TIME_WINDOW"));
  EXPECT_EQ(m.injuries[1].scale, SchemaDefaultOf("INJURY.VC", "SCALE_FACTOR"));
  EXPECT_EQ(m.injuries[1].deform_const, SchemaDefaultOf("INJURY.VC", "DEFORM_CONST"));
  // ORIENTATION.SUCCESSIVE_ROT without R1: the identity (R1..R3 default to 0).
  EXPECT_EQ(SchemaDefaultOf("ORIENTATION.SUCCESSIVE_ROT", "R1"), 0.0);
  Kinematics kin;
  ForwardKinematics(m, MakeInitialState(m), kin);
  EXPECT_LT((kin.X_link_world[m.body_link[0]].R() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

}  // namespace
}  // namespace manikin::sim
