// The checker, one class of problem per test, on inline decks (line numbers visible).

#include "manikin/core/check.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace manikin {
namespace {

using testing::Body;
using testing::CheckText;
using testing::Wrap;
using Lines = std::vector<std::string>;

TEST(CheckTest, ValidDeckHasNoDiagnostics) { EXPECT_EQ(CheckText(Wrap(Body("A", 1))), Lines{}); }

TEST(CheckTest, MissingRequiredAttributeAndChild) {
  EXPECT_EQ(
      CheckText(Wrap("<BODY.RIGID NAME=\"A\" INERTIA=\"1 1 1 0 0 0\"/>\n"
                     "<JOINT.FREE NAME=\"J\"><CRDSYS_OBJECT_2.MB BODY=\"A\"/></JOINT.FREE>\n")),
      (Lines{"deck.xml:3: error: SYSTEM.MODEL 'Sys' does not connect to the reference space: none "
             "of its joints has a CRDSYS_OBJECT_1.REF or a parent body in another system",
             "deck.xml:4: error: BODY.RIGID 'A' needs the attribute MASS (Mass)",
             "deck.xml:5: error: JOINT.FREE 'J' needs a child <CRDSYS_OBJECT_1.MB> or "
             "<CRDSYS_OBJECT_1.REF>"}));
}

TEST(CheckTest, ElementNotAllowedHere) {
  EXPECT_EQ(
      CheckText(Wrap(Body("A", 1),
                     "<BODY.RIGID NAME=\"T\" MASS=\"1\" INERTIA=\"1 1 1 0 0 0\">"
                     "<CRDSYS_OBJECT_1.MB BODY=\"T\"/></BODY.RIGID>\n")),
      (Lines{"deck.xml:3: error: <CRDSYS_OBJECT_1.MB> is not allowed inside <BODY.RIGID>",
             "deck.xml:3: error: BODY.RIGID 'T' has no joint: every body hangs from a joint (its "
             "CRDSYS_OBJECT_2.MB) to a parent body or the reference space"}));
}

TEST(CheckTest, UnknownElementSuggestsTheNearest) {
  EXPECT_EQ(
      CheckText(Wrap(Body("A", 1) + "<JOINT.SPHERE NAME=\"X\"/>\n")),
      Lines{"deck.xml:6: error: unknown element <JOINT.SPHERE> (did you mean 'JOINT.SPHE'?)"});
}

TEST(CheckTest, ValueTypesCountsAndRanges) {
  EXPECT_EQ(
      CheckText(Wrap(Body("A", 1) +
                     "<SURFACE.ELLIPSOID NAME=\"E\" SEMI_AXIS=\"0.1 0.1\" DEGREE=\"1\" CHAR=\"\">\n"
                     "<CRDSYS_OBJECT_1.MB BODY=\"A\" POS=\"0 0 1e999\"/></SURFACE.ELLIPSOID>\n"
                     "<PORT SEQ_NR=\"1.5\" SWITCH=\"1\"/>\n")),
      (Lines{"deck.xml:6: error: SEMI_AXIS takes 3 values, got 2 ('0.1 0.1')",
             "deck.xml:6: error: DEGREE must be >= 2, got 1",
             "deck.xml:6: error: CHAR: empty reference (expected the name of a contact "
             "characteristic)",
             "deck.xml:7: error: POS (value 3) is not a finite number ('0 0 1e999')",
             "deck.xml:8: error: <PORT> is not allowed inside <SYSTEM.MODEL>",
             "deck.xml:8: error: SEQ_NR must be an integer, got 1.5",
             "deck.xml:8: error: SWITCH: no switch with ID 1 in this system"}));
}

TEST(CheckTest, DefinesAndExpressions) {
  EXPECT_EQ(
      CheckText(Wrap("<DEFINE VAR_NAME=\"m\" VALUE=\"2*1.5\"/>\n"
                     "<DEFINE VAR_NAME=\"1bad\" VALUE=\"1\"/>\n"
                     "<BODY.RIGID NAME=\"A\" MASS=\"#m/3\" INERTIA=\"#m #m #m 0 0 #mm\"/>\n"
                     "<JOINT.FREE NAME=\"J\"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB "
                     "BODY=\"A\"/></JOINT.FREE>\n")),
      (Lines{
          "deck.xml:5: error: VAR_NAME '1bad' is not a valid variable name (a letter or '_' "
          "followed by letters, digits and '_')",
          "deck.xml:6: error: bad value of INERTIA '#m #m #m 0 0 #mm': unknown variable '#mm' (no "
          "DEFINE named 'mm' is visible here) at column 14"}));
}

TEST(CheckTest, StructureTwoParentsAndCycles) {
  const std::string bodies =
      "<BODY.RIGID NAME=\"A\" MASS=\"1\" INERTIA=\"1 1 1 0 0 0\"/>\n"
      "<BODY.RIGID NAME=\"B\" MASS=\"1\" INERTIA=\"1 1 1 0 0 0\"/>\n";
  EXPECT_EQ(
      CheckText(Wrap(bodies + "<JOINT.FREE NAME=\"J1\"><CRDSYS_OBJECT_1.MB "
                              "BODY=\"A\"/><CRDSYS_OBJECT_2.MB BODY=\"B\"/></JOINT.FREE>\n"
                              "<JOINT.FREE NAME=\"J2\"><CRDSYS_OBJECT_1.MB "
                              "BODY=\"B\"/><CRDSYS_OBJECT_2.MB BODY=\"A\"/></JOINT.FREE>\n")),
      (Lines{"deck.xml:3: error: SYSTEM.MODEL 'Sys' does not connect to the reference space: none "
             "of its joints has a CRDSYS_OBJECT_1.REF or a parent body in another system",
             "deck.xml:7: error: joint cycle: A -> B -> A (bodies that hang from each other never "
             "reach the reference space)"}));
  EXPECT_EQ(
      CheckText(Wrap(Body("A", 1) + Body("B", 2) +
                     "<JOINT.FREE NAME=\"J3\"><CRDSYS_OBJECT_1.MB BODY=\"A\"/><CRDSYS_OBJECT_2.MB "
                     "BODY=\"B\"/></JOINT.FREE>\n")),
      Lines{
          "deck.xml:8: error: JOINT.FREE 'J3' makes BODY.RIGID 'B' the child of a second joint; it "
          "already hangs from JOINT.FREE 'B_jnt' (deck.xml:7); a body has one parent joint"});
}

TEST(CheckTest, AttachmentToAnotherSystemConnects) {
  const std::string deck = R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.1" TIME_STEP="1e-5"/>
<SYSTEM.MODEL ID="1" NAME="Car">
<BODY.RIGID NAME="Car_bod" MASS="1000" INERTIA="400 1500 1600 0 0 0"/>
<JOINT.FREE NAME="Car_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Car_bod"/></JOINT.FREE>
</SYSTEM.MODEL>
<SYSTEM.MODEL ID="2" NAME="Ped">
<CRDSYS_OBJECT.MB NAME="Human_Attachment" BODY="../Car/Car_bod" POS="1 0 0.5"/>
<BODY.RIGID NAME="Pelvis_bod" MASS="10" INERTIA="0.1 0.1 0.1 0 0 0"/>
<JOINT.FREE NAME="Human_jnt"><CRDSYS_OBJECT_1.REF CRDSYS_REF="Human_Attachment"/><CRDSYS_OBJECT_2.MB BODY="Pelvis_bod"/></JOINT.FREE>
</SYSTEM.MODEL>
</MADYMO>
)";
  EXPECT_EQ(CheckText(deck), Lines{});
}

TEST(CheckTest, PhysicsSanity) {
  EXPECT_EQ(
      CheckText(
          Wrap("<BODY.RIGID NAME=\"A\" MASS=\"0\" INERTIA=\"1 1 1 2 0 0\"/>\n"
               "<JOINT.FREE NAME=\"J\"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB "
               "BODY=\"A\"/></JOINT.FREE>\n"
               "<SURFACE.PLANE NAME=\"P\" POINT_1=\"0 0 0\" POINT_2=\"1 0 0\" POINT_3=\"3 0 0\"/>\n"
               "<ORIENTATION.MATRIX NAME=\"M\" MATRIX=\"1 0 0 0 1 0 0 0 -1\"/>\n"
               "<ORIENTATION.VECTOR NAME=\"V\" VECTOR_1=\"1 0 0\" VECTOR_2=\"2 0 0\"/>\n",
               "<CONTROL_OUTPUT TIME_STEP=\"1e-5\"/>\n")),
      (Lines{
          "deck.xml:3: warning: output TIME_STEP 1e-05 s is below 1e-04 s, which causes problems "
          "with filtering of output signals (seed §1.3.5)",
          "deck.xml:5: error: MASS must be > 0, got 0",
          "deck.xml:5: error: inertia of BODY.RIGID 'A' is not positive definite (principal "
          "moments "
          "-1, 1, 3 kg*m^2)",
          "deck.xml:7: error: SURFACE.PLANE 'P' is degenerate: POINT_1, POINT_2 and POINT_3 are "
          "collinear or coincide, so they span no plane",
          "deck.xml:8: error: MATRIX of ORIENTATION.MATRIX 'M' is not a rotation (largest error of "
          "R^T R - I is 0, det -1)",
          "deck.xml:9: error: ORIENTATION.VECTOR 'V': VECTOR_1 and VECTOR_2 must be non-zero and "
          "not "
          "parallel"}));
}

// A body with the given INERTIA on a free joint (line 4 of the wrapped deck).
std::string InertiaDeck(const std::string& inertia) {
  return Wrap("<BODY.RIGID NAME=\"A\" MASS=\"1\" INERTIA=\"" + inertia +
              "\"/>\n"
              "<JOINT.FREE NAME=\"J\"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB "
              "BODY=\"A\"/></JOINT.FREE>\n");
}

// Rounded published inertias break the triangle inequality by a few percent: a warning with
// the amount (of the largest moment), the axes named when the tensor has no products.
TEST(CheckTest, RoundedInertiaBreakingTheTriangleInequalityIsAWarningWithTheAmount) {
  const std::string tail =
      "; no mass distribution has it, but rounded published data do, and the body is "
      "simulated as given";
  // 0.0222 - (0.0112 + 0.0105) = 0.0005 = 2.25 % of 0.0222.
  EXPECT_EQ(CheckText(InertiaDeck("0.0112 0.0105 0.0222 0 0 0")),
            Lines{"deck.xml:4: warning: inertia of BODY.RIGID 'A' breaks the triangle inequality: "
                  "Ixx + Iyy < Izz by 2.3 % (0.0112 + 0.0105 < 0.0222 kg*m^2)" +
                  tail});
  EXPECT_EQ(CheckText(InertiaDeck("0.0222 0.0112 0.0105 0 0 0")),
            Lines{"deck.xml:4: warning: inertia of BODY.RIGID 'A' breaks the triangle inequality: "
                  "Iyy + Izz < Ixx by 2.3 % (0.0112 + 0.0105 < 0.0222 kg*m^2)" +
                  tail});
  // diag(1, 1.1, 2.15) turned 45 degrees about x: principal moments, 0.05 / 2.15 = 2.3 %.
  EXPECT_EQ(CheckText(InertiaDeck("1 1.625 1.625 0 0.525 0")),
            Lines{"deck.xml:4: warning: inertia of BODY.RIGID 'A' breaks the triangle inequality: "
                  "I1 + I2 < I3 by 2.3 % (1 + 1.1 < 2.15 kg*m^2)" +
                  tail});
  // A lamina (equality) and a body well inside are fine.
  EXPECT_EQ(CheckText(InertiaDeck("0.01 0.02 0.03 0 0 0")), Lines{});
  EXPECT_EQ(CheckText(InertiaDeck("0.02 0.02 0.03 0 0 0")), Lines{});
}

// Beyond 10 % of the largest moment no rounding explains it: an error.
TEST(CheckTest, InertiaFarBeyondTheTriangleInequalityIsAnError) {
  EXPECT_EQ(CheckText(InertiaDeck("0.1 0.1 0.3 0 0 0")),
            Lines{"deck.xml:4: error: inertia of BODY.RIGID 'A' breaks the triangle inequality: "
                  "Ixx + Iyy < Izz by 33 % (0.1 + 0.1 < 0.3 kg*m^2), more than the 10 % that "
                  "rounded published data explain; no mass distribution has it"});
  // Just inside the tolerance (9.9 %) is a warning, just beyond (10.1 %) an error.
  EXPECT_EQ(CheckText(InertiaDeck("0.4505 0.4505 1 0 0 0")).at(0).substr(0, 20),
            "deck.xml:4: warning:");
  EXPECT_EQ(CheckText(InertiaDeck("0.4495 0.4495 1 0 0 0")).at(0).substr(0, 18),
            "deck.xml:4: error:");
}

// X_SCALE divides a function's argument: 0 is refused by the checker (the solver threw).
TEST(CheckTest, ZeroXScaleOfAFunctionModifierIsAnError) {
  EXPECT_EQ(
      CheckText(Wrap(Body("A", 1) + "<FUNCTION.XY NAME=\"f\"><TABLE TYPE=\"XY_PAIR\"><![CDATA[\n"
                                    "| XI YI |\n0 0\n1 1\n]]></TABLE></FUNCTION.XY>\n"
                                    "<FUNC_MOD FUNC=\"f\" X_SCALE=\"0\"/>\n")),
      Lines{"deck.xml:11: error: X_SCALE of FUNC_MOD must not be 0 (it divides x)"});
}

// A NAME is one word: lists separate names by blanks (the run's JNTPOS writer threw on one).
TEST(CheckTest, NameWithABlankIsAnError) {
  EXPECT_EQ(CheckText(Wrap("<BODY.RIGID NAME=\"A bod\" MASS=\"1\" INERTIA=\"1 1 1 0 0 0\"/>\n"
                           "<JOINT.FREE NAME=\"A_jnt\"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB "
                           "BODY=\"A bod\"/></JOINT.FREE>\n")),
            Lines{"deck.xml:4: error: BODY.RIGID 'A bod': NAME 'A bod' contains a blank; a name is "
                  "one word, since lists such as JOINT_LIST separate names by blanks"});
}

TEST(CheckTest, JointPositionsDofsAndRangeOfMotion) {
  EXPECT_EQ(
      CheckText(Wrap(Body("A", 1) + Body("B", 2) +
                     "<JOINT.REVO NAME=\"K\"><CRDSYS_OBJECT_1.MB BODY=\"A\"/></JOINT.REVO>\n"
                     "<RANGE_OF_MOTION JOINT=\"K\" DOF=\"R1\" MIN=\"-0.1\" MAX=\"2.5\"/>\n"
                     "<RANGE_OF_MOTION JOINT=\"K\" DOF=\"R2\" MIN=\"0\" MAX=\"1\"/>\n"
                     "<INITIAL.JOINT_POS JOINT=\"K\" R1=\"2.6\" D1=\"0\" Q2=\"0\"/>\n"
                     "<INITIAL.JOINT_POS JOINT=\"A_jnt\" R1=\"0.3\" D3=\"1\" Q7=\"0\"/>\n")),
      (Lines{
          "deck.xml:8: error: JOINT.REVO 'K' needs a child <CRDSYS_OBJECT_2.MB>",
          "deck.xml:10: error: DOF R2 does not apply to JOINT.REVO 'K'",
          "deck.xml:11: error: D1 does not apply to JOINT.REVO 'K' (JOINT.REVO has the degrees of "
          "freedom: R1)",
          "deck.xml:11: error: Q2 does not apply to JOINT.REVO 'K', which has 1 generalised "
          "coordinates",
          "deck.xml:11: warning: R1 = 2.6 of JOINT.REVO 'K' is outside the range of motion [-0.1, "
          "2.5] stated at deck.xml:9"}));
}

TEST(CheckTest, ReferenceListsAndLogic) {
  EXPECT_EQ(
      CheckText(
          Wrap(Body("A", 1) +
               "<SWITCH.TIME ID=\"3\" NAME=\"T\" TIME=\"0.01\"/>\n"
               "<SWITCH.LOGIC ID=\"4\" LOGIC_EXPRESSION=\"3 OR (T AND NOT 9)\"/>\n"
               "<SWITCH.LOGIC ID=\"5\" LOGIC_EXPRESSION=\"3 T\"/>\n"
               "<GROUP_MB NAME=\"G\" SURFACE_LIST=\"ALL Nope\" SURFACE_LIST_EXCL=\"ALL\"/>\n")),
      (Lines{"deck.xml:7: error: LOGIC_EXPRESSION: no switch with ID 9 in this system",
             "deck.xml:8: error: LOGIC_EXPRESSION: 'T' follows an operand; join switches with AND "
             "or OR",
             "deck.xml:9: error: SURFACE_LIST: unknown surface or multibody surface group 'Nope'",
             "deck.xml:9: error: SURFACE_LIST_EXCL does not accept ALL"}));
}

// One missing include file is one error: the references that may point into it are not
// reported one by one (92 errors for the pedestrian), but counted in one warning; a
// reference that cannot be in it (another system, a wrong class) is still an error.
TEST(CheckTest, MissingIncludeIsOneErrorNotItsConsequences) {
  testing::TempDir dir;
  const std::string deck =
      dir.Write("deck.xml",
                "<MADYMO RELEASE=\"R7.6\">\n"
                "<CONTROL_ANALYSIS.TIME TIME_END=\"0.1\" TIME_STEP=\"1e-5\"/>\n"
                "<SYSTEM.MODEL ID=\"1\" NAME=\"Ped\">\n"
                "<INCLUDE FILE=\"gone_inc.xml\"/>\n"
                "<INITIAL.JOINT_POS JOINT=\"Human_jnt\" R1=\"0\"/>\n"
                "</SYSTEM.MODEL>\n"
                "<SYSTEM.MODEL ID=\"2\" NAME=\"Car\">\n" +
                    testing::Body("Car_bod", 1) +
                    "<INITIAL.JOINT_POS JOINT=\"Bonnet_jnt\" R1=\"0\"/>\n"
                    "</SYSTEM.MODEL>\n"
                    "<SWITCH.LOGIC NAME=\"S\" LOGIC_EXPRESSION=\"/Ped/Fract_swi\"/>\n"
                    "</MADYMO>\n");
  const std::vector<std::string> lines = testing::Lines(CheckDeckFile(deck, {}));
  EXPECT_EQ(lines, (Lines{deck + ":4: error: cannot open include file 'gone_inc.xml' (looked for " +
                              dir.path() +
                              "/gone_inc.xml); if it is in another folder, give it with -I DIR",
                          deck + ":4: warning: 2 references that may point into 'gone_inc.xml' "
                                 "(not read) were not checked",
                          deck + ":10: error: JOINT: unknown joint 'Bonnet_jnt'"}));
}

// A plain name is looked up in its container and outward, never inside a system: the
// message says where the name is and which path to write.
TEST(CheckTest, PlainNameInsideASystemGetsItsPath) {
  EXPECT_EQ(CheckText(Wrap(Body("A", 1) + "<SWITCH.TIME NAME=\"T_swi\" TIME=\"0.01\"/>\n",
                           "<SWITCH.LOGIC NAME=\"L\" LOGIC_EXPRESSION=\"T_swi\"/>\n")),
            (Lines{"deck.xml:3: error: LOGIC_EXPRESSION: unknown switch 'T_swi'; a plain name is "
                   "looked up only in "
                   "its own container and the ones around it: there is SWITCH.TIME 'T_swi' in "
                   "SYSTEM.MODEL 'Sys' "
                   "(deck.xml:7): write '/Sys/T_swi'"}));
}

TEST(CheckTest, EncryptedDataIsAnErrorAndTheRestIsStillChecked) {
  EXPECT_EQ(
      CheckText(
          Wrap(Body("A", 1) +
               "<CHARACTERISTIC.ENCRYPTED ID=\"59\" "
               "NAME=\"c59\"><![CDATA[kq2fpYO]]></CHARACTERISTIC.ENCRYPTED>\n"
               "<RESTRAINT.JOINT NAME=\"R\" JOINT=\"A_jnt\" Q1_CHAR=\"59\" Q2_CHAR=\"c60\"/>\n")),
      (Lines{
          "deck.xml:6: error: CHARACTERISTIC.ENCRYPTED 'c59' holds vendor-encrypted data, which "
          "cannot be read; supply an open CHARACTERISTIC.LOAD or CHARACTERISTIC.CONTACT with the "
          "same NAME and ID instead",
          "deck.xml:7: error: Q2_CHAR: unknown load characteristic 'c60'"}));
}

TEST(CheckTest, HumanModelRules) {
  const std::string human =
      "<BODY.RIGID NAME=\"P\" MASS=\"1\" INERTIA=\"1 1 1 0 0 0\"/>\n"
      "<JOINT.FREE NAME=\"Human_jnt\"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB "
      "BODY=\"P\"/></JOINT.FREE>\n";
  EXPECT_EQ(
      CheckText("<MADYMO>\n<CONTROL_ANALYSIS.TIME TIME_END=\"0.1\" TIME_STEP=\"1e-4\" "
                "INT_MTH=\"RUNGE_KUTTA\"/>\n"
                "<SYSTEM.MODEL ID=\"1\" NAME=\"H\">\n" +
                human + "</SYSTEM.MODEL>\n</MADYMO>\n"),
      (Lines{
          "deck.xml:2: warning: INT_MTH is RUNGE_KUTTA; the human models are validated with EULER "
          "(seed §1.3.2)",
          "deck.xml:2: warning: TIME_STEP 0.0001 s is larger than the human models' recommended "
          "1e-05 s (seed §1.3.2)"}));
}

TEST(CheckTest, ActiveHumanModelSystemId) {
  testing::TempDir dir;
  dir.Write("h_act50fc_inc.xml",
            "<MADYMO_INCLUDE>\n<BODY.RIGID NAME=\"P\" MASS=\"1\" INERTIA=\"1 1 1 0 0 0\"/>\n"
            "<JOINT.FREE NAME=\"Human_jnt\"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB "
            "BODY=\"P\"/></JOINT.FREE>\n"
            "</MADYMO_INCLUDE>\n");
  const std::string deck = dir.Write("deck.xml", R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.1" TIME_STEP="1e-5"/>
<SYSTEM.MODEL ID="99" NAME="Act1"><INCLUDE FILE="h_act50fc_inc.xml"/></SYSTEM.MODEL>
<SYSTEM.MODEL ID="7" NAME="Act2"><INCLUDE FILE="h_act50fc_inc.xml"/></SYSTEM.MODEL>
<SYSTEM.MODEL ID="7" NAME="Act2"/>
</MADYMO>
)");
  const Diagnostics d = CheckDeckFile(deck, {});
  Lines got;
  for (const Diagnostic& x : d.items())
    got.push_back(std::to_string(x.loc.line) + ": " + x.message);
  EXPECT_EQ(
      got,
      (Lines{"4: SYSTEM.MODEL 'Act2' is a second active human model; a deck holds at most one, "
             "because its system ID must be 99 (seed §1.3.1); the first is at " +
                 deck + ":3",
             "4: SYSTEM.MODEL 'Act2' holds an active human model, whose system ID must be 99 "
             "(seed §1.3.1); it is '7'",
             "5: duplicate NAME 'Act2': SYSTEM.MODEL 'Act2' at " + deck +
                 ":4 has the same name in this container",
             "5: duplicate ID 7: SYSTEM.MODEL 'Act2' at " + deck +
                 ":4 has the same ID in this deck"}));
}

}  // namespace
}  // namespace manikin
