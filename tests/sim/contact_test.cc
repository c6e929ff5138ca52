// Contacts through decks: an ellipsoid resting on a plane settles at the penetration m g / k;
// two ellipsoids in contact with COMBINED characteristics settle at m g (1/k1 + 1/k2);
// friction stops a sliding block; INITIAL_TYPE="CORRECT" ignores the initial overlap.

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "deck_test_util.h"
#include "manikin/sim/compile.h"
#include "manikin/sim/run.h"
#include "manikin/sim/step.h"

namespace manikin::sim {
namespace {

using testing::CompileText;
using testing::LinearFunction;
using testing::Lines;
using testing::Settle;

const std::string kGravity = testing::GravityElements();

TEST(ContactTest, EllipsoidOnPlaneSettlesAtWeightOverStiffness) {
  const double mass = 2.0, k = 1e5, g = 9.81;
  const auto c = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="1" TIME_STEP="1e-4"/>
<SYSTEM.REF_SPACE NAME="Ground">
<SURFACE.PLANE NAME="Floor_pln" POINT_1="-1 -1 0" POINT_2="1 -1 0" POINT_3="-1 1 0"/>
</SYSTEM.REF_SPACE>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Ball" MASS="2" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.FREE NAME="Ball_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Ball"/></JOINT.FREE>
<INITIAL.JOINT_POS JOINT="Ball_jnt" D1="0.2" D2="-0.1" D3="0.12"/>
<SURFACE.ELLIPSOID NAME="Ball_ell" SEMI_AXIS="0.1 0.1 0.1" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="Ball"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="Soft" LOAD_FUNC="k_fun"/>
)" + LinearFunction("k_fun", k) +
                             R"(</SYSTEM.MODEL>
<CONTACT.MB_MB NAME="Ball_Floor" MASTER_SURFACE="/S/Ball_ell" SLAVE_SURFACE="/Ground/Floor_pln" DAMP_COEF="300" FRIC_COEF="0.5">
  <CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/>
</CONTACT.MB_MB>
)" + kGravity + "</MADYMO>\n");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  ASSERT_EQ(c.model->contact_pairs.size(), 1u);
  State s = MakeInitialState(*c.model);
  const Data d = Settle(*c.model, s, 1.0);
  EXPECT_NEAR(d.loads.contact_penetration[0], mass * g / k, 1e-3 * mass * g / k);
  // The force on the floor (the slave) is the weight, downwards.
  EXPECT_NEAR(d.loads.contact_force[0].z(), -mass * g, 1e-3 * mass * g);
  EXPECT_NEAR(s.q[2], 0.1 - mass * g / k, 1e-6);
  EXPECT_EQ(d.loads.active_pairs, 1);
  // 1e5 N/m on 2 kg is far inside the stability limit of 1e-4 s (8e8 N/m).
  Diagnostics stability;
  CheckStability(*c.model, stability);
  EXPECT_TRUE(stability.empty()) << Lines(stability);
}

// A contact stiffer than the time step allows for the reduced mass is warned about.
TEST(ContactTest, StiffContactIsWarnedAbout) {
  const auto c = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="1" TIME_STEP="1e-3"/>
<SYSTEM.REF_SPACE NAME="Ground">
<SURFACE.PLANE NAME="Floor_pln" POINT_1="-1 -1 0" POINT_2="1 -1 0" POINT_3="-1 1 0"/>
</SYSTEM.REF_SPACE>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Ball" MASS="2" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.FREE NAME="Ball_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Ball"/></JOINT.FREE>
<SURFACE.ELLIPSOID NAME="Ball_ell" SEMI_AXIS="0.1 0.1 0.1" CHAR="Hard"><CRDSYS_OBJECT_1.MB BODY="Ball"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="Hard" LOAD_FUNC="k_fun"/>
)" + LinearFunction("k_fun", 1e8) +
                             R"(</SYSTEM.MODEL>
<CONTACT.MB_MB NAME="Ball_Floor" MASTER_SURFACE="/S/Ball_ell" SLAVE_SURFACE="/Ground/Floor_pln">
  <CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/>
</CONTACT.MB_MB>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  Diagnostics d;
  CheckStability(*c.model, d);
  EXPECT_EQ(
      Lines(d),
      "deck.xml:17: warning: contact 'Ball_Floor': stiffness 1e+08 is beyond the stability limit "
      "8e+06 of the time step 0.001 s for the reduced mass 2 kg of its lightest pair; the run may "
      "become unstable\n");
}

TEST(ContactTest, CombinedCharacteristicsActInSeries) {
  const double mass = 1.5, k1 = 4e4, k2 = 6e4, g = 9.81;
  const auto c = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="1" TIME_STEP="1e-4"/>
<SYSTEM.MODEL NAME="Ground">
<BODY.RIGID NAME="Base" MASS="10" INERTIA="1 1 1 0 0 0"/>
<JOINT.BRAC NAME="Base_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Base"/></JOINT.BRAC>
<SURFACE.ELLIPSOID NAME="Base_ell" SEMI_AXIS="0.3 0.2 0.1" DEGREE="4" CHAR="C2"><CRDSYS_OBJECT_1.MB BODY="Base"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="C2" LOAD_FUNC="k2"/>
)" + LinearFunction("k2", k2) +
                             R"(</SYSTEM.MODEL>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Ball" MASS="1.5" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.TRAN NAME="Drop_jnt"><CRDSYS_OBJECT_1.REF ORIENT="Up"/><CRDSYS_OBJECT_2.MB BODY="Ball"/></JOINT.TRAN>
<ORIENTATION.SUCCESSIVE_ROT NAME="Up" AXIS_1="Y" R1="-pi/2"/>
<INITIAL.JOINT_POS JOINT="Drop_jnt" D1="0.16"/>
<SURFACE.ELLIPSOID NAME="Ball_ell" SEMI_AXIS="0.06 0.06 0.06" CHAR="C1"><CRDSYS_OBJECT_1.MB BODY="Ball"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="C1" LOAD_FUNC="k1"/>
)" + LinearFunction("k1", k1) +
                             R"(</SYSTEM.MODEL>
<CONTACT.MB_MB NAME="Ball_Base" MASTER_SURFACE="/Ground/Base_ell" SLAVE_SURFACE="/S/Ball_ell" DAMP_COEF="150">
  <CONTACT_FORCE.CHAR CONTACT_TYPE="COMBINED"/>
</CONTACT.MB_MB>
)" + kGravity + "</MADYMO>\n");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  State s = MakeInitialState(*c.model);
  const Data d = Settle(*c.model, s, 1.0);
  const double expected = mass * g * (1 / k1 + 1 / k2);
  EXPECT_NEAR(d.loads.contact_penetration[0], expected, 2e-3 * expected);
  EXPECT_NEAR(s.q[0], 0.16 - expected,
              1e-6);  // the ball's centre above the base's top (0.1 + 0.06)
}

// A puck sliding on a floor with Coulomb friction mu decelerates at mu g and stops after
// v0^2 / (2 mu g). (Its rotational inertia is made huge so that it slides and does not roll.)
TEST(ContactTest, FrictionStopsASlidingBody) {
  const double mu = 0.4, v0 = 1.0, g = 9.81;
  const auto c = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="1" TIME_STEP="1e-4"/>
<SYSTEM.REF_SPACE NAME="Ground">
<SURFACE.PLANE NAME="Floor_pln" POINT_1="-5 -5 0" POINT_2="5 -5 0" POINT_3="-5 5 0"/>
</SYSTEM.REF_SPACE>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Puck" MASS="1" INERTIA="1000 1000 1000 0 0 0"/>
<JOINT.FREE NAME="Puck_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Puck"/></JOINT.FREE>
<INITIAL.JOINT_POS JOINT="Puck_jnt" D3="0.0499019"/>
<INITIAL.JOINT_VEL JOINT="Puck_jnt" V1="1"/>
<SURFACE.ELLIPSOID NAME="Puck_ell" SEMI_AXIS="0.05 0.05 0.05" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="Puck"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="Soft" LOAD_FUNC="k_fun"/>
)" + LinearFunction("k_fun", 1e5) +
                             R"(</SYSTEM.MODEL>
<CONTACT.MB_MB NAME="Puck_Floor" MASTER_SURFACE="/S/Puck_ell" SLAVE_SURFACE="/Ground/Floor_pln" DAMP_COEF="300" FRIC_COEF="0.4">
  <CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/>
</CONTACT.MB_MB>
)" + kGravity + "</MADYMO>\n");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  State s = MakeInitialState(*c.model);
  Settle(*c.model, s, 0.6);
  const double expected = v0 * v0 / (2 * mu * g);
  EXPECT_NEAR(s.q[0], expected, 0.01 * expected);
  EXPECT_NEAR(s.v[3], 0.0, 0.02);  // stopped (linear velocity of the free joint, x)
}

// Two balls that overlap by more than the smaller one's diameter have passed through each
// other: the step says so, naming the contact, the surfaces, their bodies and the time.
// A surface without the CHAR its CONTACT_TYPE needs is a compile error at the contact.
std::string OverlapDeck(const std::string& ball_char) {
  return R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="1" TIME_STEP="1e-4"/>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Big" MASS="1" INERTIA="0.01 0.01 0.01 0 0 0"/>
<BODY.RIGID NAME="Small" MASS="1" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.BRAC NAME="Big_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Big"/></JOINT.BRAC>
<JOINT.FREE NAME="Small_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Small"/></JOINT.FREE>
<INITIAL.JOINT_POS JOINT="Small_jnt" D1="0.02"/>
<SURFACE.ELLIPSOID NAME="Big_ell" SEMI_AXIS="0.1 0.1 0.1")" +
         ball_char + R"(><CRDSYS_OBJECT_1.MB BODY="Big"/></SURFACE.ELLIPSOID>
<SURFACE.ELLIPSOID NAME="Small_ell" SEMI_AXIS="0.05 0.05 0.05"><CRDSYS_OBJECT_1.MB BODY="Small"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="Soft" LOAD_FUNC="k_fun"/>
)" + LinearFunction("k_fun", 1e4) +
         R"(</SYSTEM.MODEL>
<CONTACT.MB_MB NAME="Overlap" MASTER_SURFACE="/S/Big_ell" SLAVE_SURFACE="/S/Small_ell">
  <CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/>
</CONTACT.MB_MB>
</MADYMO>
)";
}

TEST(ContactTest, PassingThroughStopsTheStep) {
  const auto c = CompileText(OverlapDeck(" CHAR=\"Soft\""));
  ASSERT_TRUE(c.model) << Lines(c.diag);
  State s = MakeInitialState(*c.model);
  Data d;
  EXPECT_EQ(Step(*c.model, s, d),
            "unbounded penetration at t = 0 s: contact 'Overlap' (deck.xml:18), surface 'Big_ell' "
            "of body 'Big' "
            "against 'Small_ell' of body 'Small' penetrates deeper than the thinner solid is thick "
            "(one passed through "
            "the other)");
}

// Choice attributes are read after DEFINE substitution, as the checker reads them: a
// CONTACT_TYPE of "#ct" with ct = MASTER needs only the master's characteristic.
TEST(ContactTest, ChoiceAttributesTakeDefines) {
  std::string deck = OverlapDeck(" CHAR=\"Soft\"");
  const std::string type = "CONTACT_TYPE=\"MASTER\"";
  deck.replace(deck.find(type), type.size(), "CONTACT_TYPE=\"#ct\"");
  deck.replace(deck.find("<SYSTEM.MODEL"), 0, "<DEFINE VAR_NAME=\"ct\" VALUE=\"MASTER\"/>\n");
  const auto c = CompileText(deck);
  ASSERT_TRUE(c.model) << Lines(
      c.diag);  // read raw, "#ct" was taken as COMBINED: Small_ell has no CHAR
  EXPECT_EQ(c.model->contact_pairs.size(), 1u);
}

TEST(ContactTest, SurfaceWithoutCharacteristicIsAnError) {
  const auto c = CompileText(OverlapDeck(""));
  EXPECT_FALSE(c.model);
  EXPECT_EQ(Lines(c.diag),
            "deck.xml:18: error: CONTACT.MB_MB 'Overlap': CONTACT_TYPE=\"MASTER\" takes each "
            "pair's characteristic from its master surface, and 1 surface of "
            "MASTER_SURFACE=\"/S/Big_ell\" has no CHAR: SURFACE.ELLIPSOID 'Big_ell' "
            "(deck.xml:9); give it a CHAR, or choose another CONTACT_TYPE\n");
}

// A group whose surfaces lack the CHAR of a COMBINED contact (as in vendor decks where a
// group holds surfaces of a part that never carries that contact): one error per side,
// naming every such surface and the SURFACE_LIST_EXCL that leaves them out.
TEST(ContactTest, GroupSurfacesWithoutCharacteristicAreNamedWithTheirExclusion) {
  std::string deck = OverlapDeck(" CHAR=\"Soft\"");
  const std::string extra =
      "<SURFACE.ELLIPSOID NAME=\"Hand_ell\" SEMI_AXIS=\"0.02 0.02 0.02\"><CRDSYS_OBJECT_1.MB "
      "BODY=\"Big\"/></SURFACE.ELLIPSOID>\n"
      "<SURFACE.ELLIPSOID NAME=\"Foot_ell\" SEMI_AXIS=\"0.02 0.02 0.02\"><CRDSYS_OBJECT_1.MB "
      "BODY=\"Big\"/></SURFACE.ELLIPSOID>\n"
      "<GROUP_MB NAME=\"Big_gmb\" SURFACE_LIST=\"Big_ell Hand_ell Foot_ell\"/>\n";
  deck.replace(deck.find("<CHARACTERISTIC.CONTACT"), 0, extra);
  deck.replace(deck.find("MASTER_SURFACE=\"/S/Big_ell\""), 28, "MASTER_SURFACE=\"/S/Big_gmb\"");
  deck.replace(deck.find("CONTACT_TYPE=\"MASTER\""), 21, "CONTACT_TYPE=\"COMBINED\"");
  const auto c = CompileText(deck);
  EXPECT_FALSE(c.model);
  EXPECT_EQ(Lines(c.diag),
            "deck.xml:21: error: CONTACT.MB_MB 'Overlap': CONTACT_TYPE=\"COMBINED\" combines the "
            "characteristics of both surfaces, and 2 surfaces of MASTER_SURFACE=\"/S/Big_gmb\" "
            "have no CHAR: SURFACE.ELLIPSOID 'Hand_ell' (deck.xml:11), SURFACE.ELLIPSOID "
            "'Foot_ell' (deck.xml:12); give each a CHAR, or leave them out of the contact with "
            "SURFACE_LIST_EXCL=\"Hand_ell Foot_ell\" in GROUP_MB 'Big_gmb', or choose another "
            "CONTACT_TYPE\n"
            "deck.xml:21: error: CONTACT.MB_MB 'Overlap': CONTACT_TYPE=\"COMBINED\" combines the "
            "characteristics of both surfaces, and 1 surface of SLAVE_SURFACE=\"/S/Small_ell\" "
            "has no CHAR: SURFACE.ELLIPSOID 'Small_ell' (deck.xml:10); give it a CHAR, or choose "
            "another CONTACT_TYPE\n");
}

// OUTPUT_CONTACT: per contact, SUM="ON" over a list, and CRDSYS="BODY" in a body's axes. Two
// resting balls (2 and 3 kg) each carry their weight; the sum carries both; the first
// ball is turned 90 degrees about x, so in its axes the floor's -z force points along -y.
TEST(ContactTest, ContactOutputSumsAndTurnsIntoBodyAxes) {
  const double g = 9.81;
  std::string balls;
  for (int i = 1; i <= 2; ++i) {
    const std::string b = "Ball" + std::to_string(i);
    balls += "<BODY.RIGID NAME=\"" + b + "\" MASS=\"" + std::to_string(i + 1) +
             "\" INERTIA=\"0.01 0.01 0.01 0 0 0\"/>\n"
             "<JOINT.FREE NAME=\"" +
             b + "_jnt\"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY=\"" + b +
             "\"/></JOINT.FREE>\n"
             "<INITIAL.JOINT_POS JOINT=\"" +
             b + "_jnt\" D1=\"" + std::to_string(0.5 * i) + "\" D3=\"0.1\"" +
             (i == 1 ? " R1=\"pi/2\"" : "") +
             "/>\n"
             "<SURFACE.ELLIPSOID NAME=\"" +
             b + "_ell\" SEMI_AXIS=\"0.1 0.1 0.1\" CHAR=\"Soft\"><CRDSYS_OBJECT_1.MB BODY=\"" + b +
             "\"/></SURFACE.ELLIPSOID>\n";
  }
  std::string contacts;
  for (int i = 1; i <= 2; ++i) {
    contacts += "<CONTACT.MB_MB NAME=\"C" + std::to_string(i) + "\" MASTER_SURFACE=\"/S/Ball" +
                std::to_string(i) +
                "_ell\" SLAVE_SURFACE=\"/Ground/Floor_pln\" DAMP_COEF=\"300\"><CONTACT_FORCE.CHAR "
                "CONTACT_TYPE=\"MASTER\"/></CONTACT.MB_MB>\n";
  }
  const auto c = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="1" TIME_STEP="1e-4"/>
<CONTROL_OUTPUT TIME_STEP="1e-2"><TIME_HISTORY_CONTACT CONTACT_OUTPUT_LIST="Each Sum Turned TurnedSum" FILENAME="c"/></CONTROL_OUTPUT>
<SYSTEM.REF_SPACE NAME="Ground">
<SURFACE.PLANE NAME="Floor_pln" POINT_1="-1 -1 0" POINT_2="2 -1 0" POINT_3="-1 1 0"/>
</SYSTEM.REF_SPACE>
<SYSTEM.MODEL NAME="S">
)" + balls + R"(<CHARACTERISTIC.CONTACT NAME="Soft" LOAD_FUNC="k_fun"/>
)" + LinearFunction("k_fun", 1e5) +
                             R"(</SYSTEM.MODEL>
)" + contacts + R"(<OUTPUT_CONTACT NAME="Each" CONTACT_LIST="C1 C2"/>
<OUTPUT_CONTACT NAME="Sum" CONTACT_LIST="C1 C2" SUM="ON"/>
<OUTPUT_CONTACT NAME="Turned" CONTACT_LIST="C1" CRDSYS="BODY" BODY="/S/Ball1"/>
<OUTPUT_CONTACT NAME="TurnedSum" CONTACT_LIST="C1" CRDSYS="BODY" BODY="/S/Ball1" SUM="ON"/>
)" + kGravity + "</MADYMO>\n");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  State s = MakeInitialState(m);
  const Data d = Settle(m, s, 1.0);
  ASSERT_EQ(m.output_files.size(), 1u);
  std::map<std::string, double> value;
  for (const Channel& ch : m.output_files[0].channels) {
    value[ch.column.signal + " " + ch.column.component] = CalcChannelValue(m, s, d, ch);
  }
  EXPECT_EQ(value.size(), 5u * 5u) << "two single contacts, the sum, the turned one and its sum";
  // Columns are named by the contact's NAME (docs/file-formats.md, "Column names").
  EXPECT_NEAR(value["C1 Z"], -2 * g, 1e-2);
  EXPECT_NEAR(value["C2 Z"], -3 * g, 1e-2);
  EXPECT_NEAR(value["Sum Z"], -5 * g, 1e-2);
  EXPECT_NEAR(value["Sum R"], 5 * g, 1e-2);
  EXPECT_NEAR(value["Sum penetration"], 3 * g / 1e5, 1e-6);
  for (const char* turned : {"C1@Ball1", "TurnedSum"}) {
    const std::string t = turned;
    EXPECT_NEAR(value[t + " Y"], -2 * g, 1e-2) << t;
    EXPECT_NEAR(value[t + " Z"], 0.0, 1e-2) << t;
    EXPECT_NEAR(value[t + " R"], 2 * g, 1e-2) << t;
  }
}

// The initial-contact distances of each kind of pair against closed forms: a degree-2
// ellipsoid sunk into a floor (depth from its smallest semi-axis, which is also the
// thickness), a rod and a ball beside it within reach of the ellipsoid query (the gap along
// the rod's short axis), a ball below the level of a bounded pane but beside it (outside:
// no depth counted), and a ball whose centre is behind a reversed plane (its depth h + r).
TEST(ContactTest, PairDistancesMatchClosedForms) {
  const auto c = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.1" TIME_STEP="1e-4"/>
<SYSTEM.REF_SPACE NAME="Ground">
<SURFACE.PLANE NAME="Floor_pln" POINT_1="-1 -1 0" POINT_2="5 -1 0" POINT_3="-1 1 0"/>
<SURFACE.PLANE NAME="Pane_pln" POINT_1="3 -1 0.5" POINT_2="4 -1 0.5" POINT_3="3 1 0.5"/>
<SURFACE.PLANE NAME="Roof_pln" POINT_1="-1 -1 1" POINT_2="5 -1 1" POINT_3="-1 1 1"/>
</SYSTEM.REF_SPACE>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Flat" MASS="1" INERTIA="0.01 0.01 0.01 0 0 0"/>
<BODY.RIGID NAME="Rod" MASS="1" INERTIA="0.01 0.01 0.01 0 0 0"/>
<BODY.RIGID NAME="Ball" MASS="1" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.FREE NAME="Flat_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Flat"/></JOINT.FREE>
<JOINT.FREE NAME="Rod_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Rod"/></JOINT.FREE>
<JOINT.FREE NAME="Ball_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Ball"/></JOINT.FREE>
<INITIAL.JOINT_POS JOINT="Flat_jnt" D3="0.04"/>
<INITIAL.JOINT_POS JOINT="Rod_jnt" D1="1" D3="0.3"/>
<INITIAL.JOINT_POS JOINT="Ball_jnt" D1="1" D2="0.15" D3="0.3"/>
<SURFACE.ELLIPSOID NAME="Flat_ell" SEMI_AXIS="0.2 0.1 0.05" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="Flat"/></SURFACE.ELLIPSOID>
<SURFACE.ELLIPSOID NAME="Rod_ell" SEMI_AXIS="0.2 0.05 0.05" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="Rod"/></SURFACE.ELLIPSOID>
<SURFACE.ELLIPSOID NAME="Ball_ell" SEMI_AXIS="0.05 0.05 0.05" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="Ball"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="Soft" LOAD_FUNC="k_fun"/>
)" + LinearFunction("k_fun", 1e4) +
                             R"(</SYSTEM.MODEL>
<CONTACT.MB_MB NAME="Flat_Floor" MASTER_SURFACE="/S/Flat_ell" SLAVE_SURFACE="/Ground/Floor_pln"><CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/></CONTACT.MB_MB>
<CONTACT.MB_MB NAME="Rod_Ball" MASTER_SURFACE="/S/Rod_ell" SLAVE_SURFACE="/S/Ball_ell"><CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/></CONTACT.MB_MB>
<CONTACT.MB_MB NAME="Ball_Pane" MASTER_SURFACE="/S/Ball_ell" SLAVE_SURFACE="/Ground/Pane_pln"><CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/></CONTACT.MB_MB>
<CONTACT.MB_MB NAME="Ball_Roof" MASTER_SURFACE="/S/Ball_ell" SLAVE_SURFACE="/Ground/Roof_pln"><CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/></CONTACT.MB_MB>
</MADYMO>
)");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  Kinematics kin;
  ForwardKinematics(m, MakeInitialState(m), kin);
  const std::vector<PairDistance> d = CalcContactPairDistances(m, kin);
  ASSERT_EQ(d.size(), 4u);
  // Flat on the floor: its lowest point 0.05 below its centre at 0.04, so 1 cm deep, 20 %
  // of its smallest semi-axis.
  EXPECT_EQ(d[0].proximity, PairProximity::kTouching);
  EXPECT_NEAR(d[0].distance, 0.04 - 0.05, 1e-15);
  EXPECT_EQ(m.surfaces[d[0].thinner].name, "Flat_ell");
  EXPECT_EQ(d[0].thickness, 0.05);
  EXPECT_NEAR(d[0].fraction, 0.2, 1e-13);
  // Rod and ball side by side along y: 0.15 - 0.05 - 0.05, found by the ellipsoid query
  // (their bounding spheres overlap).
  EXPECT_EQ(d[1].proximity, PairProximity::kApart);
  EXPECT_NEAR(d[1].distance, 0.05, 1e-9);
  EXPECT_EQ(d[1].fraction, 0.0);
  // The ball at x = 1 lies below the pane's level (z = 0.5) but the pane spans x = 3 .. 4:
  // outside, a lower bound of zero, and no depth.
  EXPECT_EQ(d[2].proximity, PairProximity::kOutside);
  EXPECT_EQ(d[2].distance, 0.0);
  EXPECT_EQ(d[2].fraction, 0.0);
  // The roof at z = 1 faces up (its points in a floor's order: reversed for a roof), so the
  // ball's centre 0.7 m below it is on its material side: depth 0.7 + 0.05, 15 times the
  // ball's radius.
  EXPECT_EQ(d[3].proximity, PairProximity::kBehind);
  EXPECT_NEAR(d[3].distance, -(0.7 + 0.05), 1e-14);
  EXPECT_NEAR(d[3].fraction, 15.0, 1e-12);
}

// ------------------------------------------------------------ Skipping separated pairs

// The largest difference of the contact loads of two evaluations, relative to the largest
// force (1 N at least), and of the penetrations over 1 mm. (The number of active pairs is
// no measure: a resting pair of INITIAL_TYPE="CORRECT" contacts has a penetration of
// round-off size beyond its offset, so a difference of 1e-16 m switches it on or off.)
double ContactLoadDifference(const ElementLoads& a, const ElementLoads& b) {
  double scale = 1.0, diff = 0.0, pen = 0.0;
  for (size_t c = 0; c < a.contact_force.size(); ++c) {
    scale = std::max({scale, a.contact_force[c].norm(), b.contact_force[c].norm()});
    diff = std::max(diff, (a.contact_force[c] - b.contact_force[c]).norm());
    pen = std::max(pen, std::abs(a.contact_penetration[c] - b.contact_penetration[c]));
  }
  return std::max(diff / scale, pen / 1e-3);
}

// The pedestrian example's first 8 ms (standing on the ground, the bumper reaching the legs
// at about 2 ms, arms beside the torso) with and without skipping separated pairs: the
// forces and penetrations agree to the Newton tolerance, while the
// skipping tests less than a third of the pairs.
TEST(ContactSkipTest, SkippingSeparatedPairsGivesTheSameLoads) {
  Diagnostics diag;
  const std::optional<Model> m =
      CompileDeckFile(std::string(MANIKIN_SOURCE_DIR) + "/models/e_ped50el.xml", {}, diag);
  ASSERT_TRUE(m.has_value()) << Lines(diag);
  State s_on = MakeInitialState(*m), s_off = s_on;
  Data d_on, d_off;
  d_off.contact_cache.skip_separated = false;
  double worst = 0.0;
  long tested = 0, active = 0;
  const int steps = 800;
  for (int i = 0; i < steps; ++i) {
    ASSERT_EQ(Step(*m, s_on, d_on), "");
    ASSERT_EQ(Step(*m, s_off, d_off), "");
    worst = std::max(worst, ContactLoadDifference(d_on.loads, d_off.loads));
    tested += static_cast<long>(d_on.contact_cache.due.size());
    active += d_on.loads.active_pairs;
    ASSERT_EQ(d_off.contact_cache.due.size(), m->contact_pairs.size());
  }
  EXPECT_LT(worst, 1e-9);
  for (int k = 0; k < m->nq; ++k) EXPECT_NEAR(s_on.q[k], s_off.q[k], 1e-12) << "q " << k;
  EXPECT_GT(active, steps * 5);  // contact-rich: the feet, the bumper, the arms
  EXPECT_LT(tested, steps * static_cast<long>(m->contact_pairs.size()) / 3);
  RecordProperty("pairs_tested_per_step", std::to_string(static_cast<double>(tested) / steps));
  RecordProperty("pairs_active_per_step", std::to_string(static_cast<double>(active) / steps));
}

// The same 8 ms with the warm starts extrapolated along each pair's motion and without: the
// forces and penetrations agree to the Newton tolerance, and the extrapolated starts
// need fewer iterations (one Newton step where the plain warm start takes two).
TEST(ContactSkipTest, ExtrapolatedWarmStartsGiveTheSameLoadsInFewerIterations) {
  Diagnostics diag;
  const std::optional<Model> m =
      CompileDeckFile(std::string(MANIKIN_SOURCE_DIR) + "/models/e_ped50el.xml", {}, diag);
  ASSERT_TRUE(m.has_value()) << Lines(diag);
  State s_on = MakeInitialState(*m), s_off = s_on;
  Data d_on, d_off;
  d_off.contact_cache.extrapolate_warm_start = false;
  double worst = 0.0;
  for (int i = 0; i < 800; ++i) {
    ASSERT_EQ(Step(*m, s_on, d_on), "");
    ASSERT_EQ(Step(*m, s_off, d_off), "");
    worst = std::max(worst, ContactLoadDifference(d_on.loads, d_off.loads));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(d_off.contact_cache.iterations, 1000);
  EXPECT_LT(d_on.contact_cache.iterations, 0.75 * d_off.contact_cache.iterations);
  RecordProperty("iterations_extrapolated", std::to_string(d_on.contact_cache.iterations));
  RecordProperty("iterations_plain", std::to_string(d_off.contact_cache.iterations));
}

// Two balls 0.1 m apart, one of them at 300 m/s (3 mm a step of 1e-5 s): the skipping never
// steps over the first touch, which comes in the same step as without it, with the same
// force; and a ball moved into the other between two evaluations at the same time (a
// state set by hand) is found at once, because the bound rests on the poses.
std::string FlyingBallDeck() {
  return R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="1" TIME_STEP="1e-5"/>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Big" MASS="1" INERTIA="0.01 0.01 0.01 0 0 0"/>
<BODY.RIGID NAME="Small" MASS="1" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.BRAC NAME="Big_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Big"/></JOINT.BRAC>
<JOINT.FREE NAME="Small_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Small"/></JOINT.FREE>
<INITIAL.JOINT_POS JOINT="Small_jnt" D1="0.25" D2="0.01"/>
<INITIAL.JOINT_VEL JOINT="Small_jnt" V1="-300" V6="50"/>
<SURFACE.ELLIPSOID NAME="Big_ell" SEMI_AXIS="0.1 0.1 0.1" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="Big"/></SURFACE.ELLIPSOID>
<SURFACE.ELLIPSOID NAME="Small_ell" SEMI_AXIS="0.05 0.04 0.03" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="Small"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="Soft" LOAD_FUNC="k_fun"/>
)" + LinearFunction("k_fun", 1e6) +
         R"(</SYSTEM.MODEL>
<CONTACT.MB_MB NAME="Hit" MASTER_SURFACE="/S/Big_ell" SLAVE_SURFACE="/S/Small_ell">
  <CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/>
</CONTACT.MB_MB>
</MADYMO>
)";
}

TEST(ContactSkipTest, AFastPairIsNotSteppedThrough) {
  const auto c = CompileText(FlyingBallDeck());
  ASSERT_TRUE(c.model) << Lines(c.diag);
  State s_on = MakeInitialState(*c.model), s_off = s_on;
  Data d_on, d_off;
  d_off.contact_cache.skip_separated = false;
  int first_on = -1, first_off = -1, skipped = 0;
  for (int i = 0; i < 40; ++i) {
    ASSERT_EQ(Step(*c.model, s_on, d_on), "");
    ASSERT_EQ(Step(*c.model, s_off, d_off), "");
    if (d_on.contact_cache.due.empty()) ++skipped;
    if (first_on < 0 && d_on.loads.active_pairs > 0) first_on = i;
    if (first_off < 0 && d_off.loads.active_pairs > 0) first_off = i;
    EXPECT_LT(ContactLoadDifference(d_on.loads, d_off.loads), 1e-9) << "step " << i;
  }
  // 0.1 m at 3 mm a step: the touch comes in step 32 or so, after steps that were skipped.
  EXPECT_GT(first_off, 20);
  EXPECT_EQ(first_on, first_off);
  EXPECT_GT(skipped, 5);
}

TEST(ContactSkipTest, AStateSetByHandIsTestedAtOnce) {
  const auto c = CompileText(FlyingBallDeck());
  ASSERT_TRUE(c.model) << Lines(c.diag);
  State s = MakeInitialState(*c.model);
  s.v.setZero();
  Data d;
  CalcDynamics(*c.model, s, d);
  CalcDynamics(*c.model, s, d);
  EXPECT_TRUE(d.contact_cache.due.empty());  // 0.1 m apart and still: skipped
  s.q[0] = 0.149;                            // 1 mm into the big ball along x, at the same time
  s.q[1] = 0.0;
  CalcDynamics(*c.model, s, d);
  EXPECT_EQ(d.loads.active_pairs, 1);
  EXPECT_NEAR(d.loads.contact_penetration[0], 1e-3, 1e-9);
}

}  // namespace
}  // namespace manikin::sim
