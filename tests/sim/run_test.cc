// The run loop: output files, JNTPOS round trip (import the last frame as initial positions
// and get the final posture back), stop on blow-up with the output written, end time.

#include "manikin/sim/run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "deck_test_util.h"
#include "manikin/core/jntpos.h"
#include "manikin/core/kinematics_file.h"
#include "manikin/core/time_history.h"

namespace manikin::sim {
namespace {

using testing::CompileText;
using testing::Lines;

std::string TempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/manikin_run_test_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

// A chain hanging in gravity: a free root on a soft point restraint, a spherical and a
// universal joint with Cardan restraints, and output of each kind.
const std::string kChain = R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.2" TIME_STEP="1e-4"/>
<CONTROL_OUTPUT TIME_STEP="1e-3" TIME_STEP_ANI="1e-2">
  <TIME_HISTORY_MB BODY_OUTPUT_LIST="ALL" JOINT_DOF_OUTPUT_LIST="ALL" RESTRAINT_OUTPUT_LIST="ALL"
                   JOINT_CONSTRAINT_OUTPUT_LIST="ALL" FILENAME="chain"/>
</CONTROL_OUTPUT>
<SYSTEM.MODEL NAME="Chain">
)" + testing::ChainElements("0.05", "20") +
                           R"(<INITIAL.JOINT_POS JOINT="Root_jnt" R1="0.3" R2="0.2"/>
<INITIAL.JOINT_POS JOINT="AB_jnt" R1="0.5" R2="-0.3" R3="0.2"/>
<INITIAL.JOINT_POS JOINT="BC_jnt" R1="0.4" R2="0.6"/>
<INITIAL.JOINT_VEL JOINT="AB_jnt" V4="2" V6="-1"/>
<OUTPUT_BODY NAME="C_lac" SIGNAL_TYPE="LIN_ACC"><CRDSYS_OBJECT_1.MB BODY="C"/></OUTPUT_BODY>
<OUTPUT_JOINT_CONSTRAINT NAME="AB_frc" JOINT="AB_jnt" SIGNAL_TYPE="FORCE"/>
<OUTPUT_JOINT_DOF NAME="Dofs" JOINT_LIST="ALL"/>
<OUTPUT_RESTRAINT NAME="Res" RESTRAINT_LIST="Hang_res AB_res BC_res" EXTENDED="ON"/>
</SYSTEM.MODEL>
<FUNCTION.XY NAME="g"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 -9.81
1 -9.81
]]></TABLE></FUNCTION.XY>
<LOAD.SYSTEM_ACC NAME="Gravity" SYSTEM_LIST="ALL" AZ_FUNC="g"/>
</MADYMO>
)";

std::vector<SpatialTransform> BodyPoses(const Model& m, const State& s) {
  Kinematics kin;
  ForwardKinematics(m, s, kin);
  std::vector<SpatialTransform> X;
  for (BodyIndex b = 0; b < m.nbody(); ++b)
    X.push_back(m.body_X_link[b] * kin.X_link_world[m.body_link[b]]);
  return X;
}

TEST(RunTest, WritesOutputAndJntposRoundTrips) {
  const auto c = CompileText(kChain, "chain.xml");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const Model& m = *c.model;
  RunOptions opt;
  opt.run_dir = TempDir("chain");
  opt.deck_path = "chain.xml";
  std::ostringstream log;
  const RunSummary sum = RunSimulation(m, opt, log);
  ASSERT_TRUE(sum.completed) << sum.stop_reason << "\n" << log.str();
  EXPECT_EQ(sum.steps, 2000);
  EXPECT_NEAR(sum.end_time, 0.2, 1e-12);
  // Energy: the damped system lost energy through its dampers, and the books balance.
  EXPECT_LT(sum.work_dissipated, 0.0);
  EXPECT_NEAR(sum.energy_error, 0.0, 1e-2 * std::abs(sum.work_dissipated)) << log.str();

  // Time histories: 201 rows on the output grid, one file per family.
  const auto lac = ReadTimeHistory(opt.run_dir + "/chain.lac.csv");
  ASSERT_TRUE(lac.ok()) << lac.error();
  EXPECT_EQ(lac.value->time.size(), 201u);
  EXPECT_EQ(lac.value->columns.size(), 4u);
  EXPECT_NEAR(lac.value->time.back(), 0.2, 1e-12);
  for (const char* family : {"jps", "rtf", "rtt", "frc"}) {
    EXPECT_TRUE(ReadTimeHistory(opt.run_dir + "/chain." + family + ".csv").ok()) << family;
  }
  // Kinematics: the animation grid of 21 frames.
  const auto kin = ReadKinematicsFile(opt.run_dir + "/chain.kin.h5");
  ASSERT_TRUE(kin.ok()) << kin.error();
  EXPECT_EQ(kin.value->frames.size(), 21u);
  EXPECT_EQ(kin.value->geometry.bodies.size(), 3u);

  // JNTPOS: the last frame, imported as INITIAL.JOINT_POS, reproduces the final posture.
  const auto jp = ReadJntpos(opt.run_dir + "/chain.jntpos");
  ASSERT_TRUE(jp.ok()) << jp.error();
  const JntposFrame* last = FindLastFrame(*jp.value);
  ASSERT_NE(last, nullptr);
  EXPECT_NEAR(last->time, 0.2, 1e-12);
  std::string deck = kChain;
  std::string initial;
  for (const JointDofs& j : last->joints) {
    initial += "<INITIAL.JOINT_POS JOINT=\"" + j.path + "\"";
    for (const auto& [name, value] : j.dofs) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", value);
      initial += " " + name + "=\"" + buf + "\"";
    }
    initial += "/>\n";
  }
  // Replace the deck's initial positions with the imported ones.
  for (size_t at; (at = deck.find("<INITIAL.JOINT_POS")) != std::string::npos;)
    deck.erase(at, deck.find("/>", at) + 3 - at);
  deck.insert(deck.find("<OUTPUT_BODY"), initial);
  const auto again = CompileText(deck, "chain.xml");
  ASSERT_TRUE(again.model) << Lines(again.diag);

  // The final state of the run, recomputed.
  State s = MakeInitialState(m);
  Data d;
  while (s.time < 0.2 - 0.5e-4) {
    ASSERT_EQ(Step(m, s, d), "");
  }
  const std::vector<SpatialTransform> expected = BodyPoses(m, s);
  const std::vector<SpatialTransform> got = BodyPoses(*again.model, MakeInitialState(*again.model));
  for (size_t b = 0; b < expected.size(); ++b) {
    EXPECT_LT((expected[b].r - got[b].r).norm(), 1e-12) << b;
    EXPECT_LT((expected[b].E - got[b].E).norm(), 1e-12) << b;
  }
}

// A spring far too stiff for the step: the run stops, says why and when, and what was
// written up to then is readable.
TEST(RunTest, BlowUpStopsWithOutputWritten) {
  const auto c = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="1" TIME_STEP="1e-3"/>
<CONTROL_OUTPUT TIME_STEP="1e-3"><TIME_HISTORY_MB JOINT_DOF_OUTPUT_LIST="ALL"/></CONTROL_OUTPUT>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="M" MASS="1" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.TRAN NAME="Slide"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="M"/></JOINT.TRAN>
<INITIAL.JOINT_POS JOINT="Slide" D1="0.01"/>
<CHARACTERISTIC.LOAD NAME="Stiff" LOAD_FUNC="k"/>
<RESTRAINT.JOINT NAME="Stiff_res" JOINT="Slide" Q1_CHAR="Stiff"/>
<OUTPUT_JOINT_DOF NAME="Dofs" JOINT_LIST="ALL"/>
<FUNCTION.XY NAME="k"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
-1 -1e8
1 1e8
]]></TABLE></FUNCTION.XY>
</SYSTEM.MODEL>
</MADYMO>
)",
                             "stiff.xml");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  RunOptions opt;
  opt.run_dir = TempDir("stiff");
  std::ostringstream log;
  const RunSummary sum = RunSimulation(*c.model, opt, log);
  EXPECT_FALSE(sum.completed);
  EXPECT_NE(sum.stop_reason.find(" at t = "), std::string::npos) << sum.stop_reason;
  // It names the element, where it is written, and the bodies it acts between.
  EXPECT_NE(sum.stop_reason.find("'Stiff_res' (stiff.xml:9) between the reference space and 'M'"),
            std::string::npos)
      << sum.stop_reason;
  EXPECT_NE(log.str().find("stopped: "), std::string::npos);
  const auto h = ReadTimeHistory(opt.run_dir + "/stiff.jps.csv");
  ASSERT_TRUE(h.ok()) << h.error();
  EXPECT_GT(h.value->time.size(), 1u);
  EXPECT_LT(h.value->time.size(), 100u);
}

// A Cardan restraint driven to gimbal lock keeps a bounded torque, and the run log says so
// once, naming the restraint and its line.
TEST(RunTest, GimbalLockIsReportedOnce) {
  const auto c = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.01" TIME_STEP="1e-4"/>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="A" MASS="1" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.SPHE NAME="Ball"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.SPHE>
<INITIAL.JOINT_POS JOINT="Ball" R1="0.2" R2="pi/2" R3="0.1"/>
<CHARACTERISTIC.LOAD NAME="Rot" LOAD_FUNC="k" DAMP_COEF="0.01"/>
<FUNCTION.XY NAME="k"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
-3 -3
3 3
]]></TABLE></FUNCTION.XY>
<RESTRAINT.CARDAN NAME="Ball_res" R1_CHAR="Rot" R2_CHAR="Rot" R3_CHAR="Rot">
  <CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/>
</RESTRAINT.CARDAN>
</SYSTEM.MODEL>
</MADYMO>
)",
                             "gimbal.xml");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  RunOptions opt;
  opt.run_dir = TempDir("gimbal");
  std::ostringstream log;
  const RunSummary sum = RunSimulation(*c.model, opt, log);
  ASSERT_TRUE(sum.completed) << sum.stop_reason;
  const std::string text = log.str();
  const std::string remark = "s: warning: restraint /S/Ball_res (gimbal.xml:13) is at gimbal lock";
  const size_t at = text.find(remark);
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_EQ(text.find(remark, at + 1), std::string::npos) << "said once";
}

// ---- The initial-contact report and the energy check.

// The rows of a <run>.contact_init.csv after its two comment lines and its header, each
// split at the commas (the paths hold none).
std::vector<std::vector<std::string>> ReadContactInit(const std::string& file,
                                                      std::string* header) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::vector<std::string>> rows;
  for (int n = 0; std::getline(in, line); ++n) {
    if (n == 0) {
      EXPECT_EQ(line, "# manikin contact-init 1");
    }
    if (n < 2) continue;
    if (n == 2) {
      *header = line;
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Three balls of radius r = 0.1 m over a floor, centred at heights h = 0.1 (resting on it),
// 0.35 and 0.08 (2 cm deep): the report gives h - r for each, and no warning.
TEST(RunTest, InitialContactReportGivesEveryPairsDistance) {
  const auto c = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.001" TIME_STEP="1e-4"/>
<SYSTEM.REF_SPACE NAME="Ground">
<SURFACE.PLANE NAME="Floor_pln" POINT_1="-1 -1 0" POINT_2="5 -1 0" POINT_3="-1 1 0"/>
</SYSTEM.REF_SPACE>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="A" MASS="2" INERTIA="0.01 0.01 0.01 0 0 0"/>
<BODY.RIGID NAME="B" MASS="2" INERTIA="0.01 0.01 0.01 0 0 0"/>
<BODY.RIGID NAME="C" MASS="2" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.FREE NAME="A_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="A"/></JOINT.FREE>
<JOINT.FREE NAME="B_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="B"/></JOINT.FREE>
<JOINT.FREE NAME="C_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="C"/></JOINT.FREE>
<INITIAL.JOINT_POS JOINT="A_jnt" D3="0.1"/>
<INITIAL.JOINT_POS JOINT="B_jnt" D1="1" D3="0.35"/>
<INITIAL.JOINT_POS JOINT="C_jnt" D1="2" D3="0.08"/>
<SURFACE.ELLIPSOID NAME="A_ell" SEMI_AXIS="0.1 0.1 0.1" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="A"/></SURFACE.ELLIPSOID>
<SURFACE.ELLIPSOID NAME="B_ell" SEMI_AXIS="0.1 0.1 0.1" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="B"/></SURFACE.ELLIPSOID>
<SURFACE.ELLIPSOID NAME="C_ell" SEMI_AXIS="0.1 0.1 0.1" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="C"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="Soft" LOAD_FUNC="k_fun"/>
<FUNCTION.XY NAME="k_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 0
1 100000
]]></TABLE></FUNCTION.XY>
</SYSTEM.MODEL>
<CONTACT.MB_MB NAME="Floor" MASTER_SURFACE="/S/A_ell /S/B_ell /S/C_ell" SLAVE_SURFACE="/Ground/Floor_pln">
  <CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/>
</CONTACT.MB_MB>
<CONTACT.MB_MB NAME="Balls" MASTER_SURFACE="/S/A_ell" SLAVE_SURFACE="/S/B_ell">
  <CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/>
</CONTACT.MB_MB>
</MADYMO>
)",
                             "balls.xml");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  RunOptions opt;
  opt.run_dir = TempDir("balls");
  std::ostringstream log;
  const RunSummary sum = RunSimulation(*c.model, opt, log);
  ASSERT_TRUE(sum.completed) << sum.stop_reason;
  EXPECT_TRUE(sum.warnings.empty()) << FormatDiagnostic(sum.warnings.front());
  EXPECT_EQ(sum.energy_warnings, 0);
  // U0 = k p^2 / 2 of the one ball that starts 2 cm deep.
  EXPECT_NEAR(sum.stored_initial, 0.5 * 1e5 * 0.02 * 0.02, 1e-9);

  std::string header;
  const auto rows = ReadContactInit(opt.run_dir + "/balls.contact_init.csv", &header);
  EXPECT_EQ(
      header,
      "contact,master,master_body,slave,slave_body,state,distance,thinner,thickness,fraction");
  ASSERT_EQ(rows.size(), 4u);
  struct Expected {
    std::string contact, master, master_body, slave, slave_body, state;
    double distance, fraction;
  };
  const double r = 0.1;
  // Balls A and B: centres 1 m apart horizontally and 0.25 m vertically (beyond the
  // query's quick reject; for spheres the centre-line gap is exact).
  const Expected expected[] = {
      {"/Floor", "/S/A_ell", "/S/A", "/Ground/Floor_pln", "REF_SPACE", "apart", 0.1 - r, 0.0},
      {"/Floor", "/S/B_ell", "/S/B", "/Ground/Floor_pln", "REF_SPACE", "apart", 0.35 - r, 0.0},
      {"/Floor", "/S/C_ell", "/S/C", "/Ground/Floor_pln", "REF_SPACE", "touching", 0.08 - r,
       (r - 0.08) / r},
      {"/Balls", "/S/A_ell", "/S/A", "/S/B_ell", "/S/B", "far", std::hypot(1.0, 0.25) - 2 * r, 0.0},
  };
  for (size_t i = 0; i < rows.size(); ++i) {
    const Expected& e = expected[i];
    ASSERT_EQ(rows[i].size(), 10u) << i;
    EXPECT_EQ(rows[i][0], e.contact) << i;
    EXPECT_EQ(rows[i][1], e.master) << i;
    EXPECT_EQ(rows[i][2], e.master_body) << i;
    EXPECT_EQ(rows[i][3], e.slave) << i;
    EXPECT_EQ(rows[i][4], e.slave_body) << i;
    EXPECT_EQ(rows[i][5], e.state) << i;
    EXPECT_NEAR(std::stod(rows[i][6]), e.distance, 1e-12) << i;
    EXPECT_EQ(rows[i][7], e.master)
        << i;  // the ball is the thinner surface: a plane has no thickness
    EXPECT_EQ(std::stod(rows[i][8]), r) << i;
    EXPECT_NEAR(std::stod(rows[i][9]), e.fraction, 1e-12) << i;
  }
  // The log lists the pairs at or below contact: the resting ball and the sunk one.
  const std::string text = log.str();
  EXPECT_NE(text.find("initial contacts: 4 pairs, 2 at or below contact, 0 deeper than 50 % of the "
                      "thinner surface"),
            std::string::npos)
      << text;
  EXPECT_NE(
      text.find(
          "  /S/A_ell - /Ground/Floor_pln (Floor): apart, distance 0 m, 0.0 % of A_ell (0.1 m)\n"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("  /S/C_ell - /Ground/Floor_pln (Floor): touching, distance -0.02 m, 20.0 % "
                      "of C_ell (0.1 m)\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(std::count(sum.files.begin(), sum.files.end(), "balls.contact_init.csv"), 1);
}

// A ball of radius r over a floor: the plane's points in the given order (POINT_2 and
// POINT_3 swapped reverse its normal), the ball's centre at `height`, and `end` [s].
std::string BallOverFloor(const std::string& p2, const std::string& p3, const std::string& height,
                          const std::string& end, const std::string& damping = "0") {
  return R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END=")" +
         end + R"(" TIME_STEP="1e-4"/>
<SYSTEM.REF_SPACE NAME="Ground">
<SURFACE.PLANE NAME="Floor_pln" POINT_1="-1 -1 0" POINT_2=")" +
         p2 + R"(" POINT_3=")" + p3 + R"("/>
</SYSTEM.REF_SPACE>
<SYSTEM.MODEL NAME="S">
<BODY.RIGID NAME="Ball" MASS="2" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.FREE NAME="Ball_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Ball"/></JOINT.FREE>
<INITIAL.JOINT_POS JOINT="Ball_jnt" D3=")" +
         height + R"("/>
<SURFACE.ELLIPSOID NAME="Ball_ell" SEMI_AXIS="0.1 0.1 0.1" CHAR="Soft"><CRDSYS_OBJECT_1.MB BODY="Ball"/></SURFACE.ELLIPSOID>
<CHARACTERISTIC.CONTACT NAME="Soft" LOAD_FUNC="k_fun"/>
<FUNCTION.XY NAME="k_fun"><TABLE TYPE="XY_PAIR"><![CDATA[
| XI YI |
0 0
1 100000
]]></TABLE></FUNCTION.XY>
</SYSTEM.MODEL>
<CONTACT.MB_MB NAME="Ball_Floor" MASTER_SURFACE="/S/Ball_ell" SLAVE_SURFACE="/Ground/Floor_pln" DAMP_COEF=")" +
         damping + R"(">
  <CONTACT_FORCE.CHAR CONTACT_TYPE="MASTER"/>
</CONTACT.MB_MB>
)" + testing::GravityElements() +
         "</MADYMO>\n";
}

// The plane's normal points down, and the ball's centre sits h = 5 cm above the floor's
// level, on the plane's material side: the deepest point into that side is the top of the
// ball, h + r = 0.15 m from the plane. The start is warned about with the hint; when the
// centre falls through, the plane pushes the ball down and out the far side with energy
// from nowhere, and the energy check says so once, naming the contact.
TEST(RunTest, ReversedPlaneIsWarnedAtTheStartAndByTheEnergyCheck) {
  const auto c = CompileText(BallOverFloor("-1 1 0", "1 -1 0", "0.05", "0.3"), "reversed.xml");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  RunOptions opt;
  opt.run_dir = TempDir("reversed");
  opt.deck_path = "reversed.xml";
  std::ostringstream log;
  const RunSummary sum = RunSimulation(*c.model, opt, log);
  ASSERT_TRUE(sum.completed) << sum.stop_reason;
  ASSERT_EQ(sum.initial_contacts.size(), 1u);
  EXPECT_EQ(sum.initial_contacts[0].proximity, PairProximity::kBehind);
  EXPECT_NEAR(sum.initial_contacts[0].distance, -(0.05 + 0.1), 1e-15);
  EXPECT_NEAR(sum.initial_contacts[0].fraction, 1.5, 1e-14);

  ASSERT_EQ(sum.warnings.size(), 2u) << log.str();
  EXPECT_EQ(FormatDiagnostic(sum.warnings[0]),
            "reversed.xml:18: warning: contact 'Ball_Floor': master 'Ball_ell' (body 'Ball', "
            "reversed.xml:10) and slave "
            "'Floor_pln' (the reference space, reversed.xml:4) start 150 mm deep in each other, "
            "150 % of the thinner "
            "surface 'Ball_ell' (100 mm; warned above 50 %); the centre of 'Ball_ell' is behind "
            "plane 'Floor_pln', "
            "which pushes only towards its normal and will push it out the far side: is the "
            "plane's normal reversed? "
            "swap POINT_2 and POINT_3");
  // The energy warning: once, at the contact, after the centre has crossed the plane at
  // t = sqrt(2 h / g) = 0.101 s.
  const std::string energy = FormatDiagnostic(sum.warnings[1]);
  EXPECT_EQ(energy.rfind("reversed.xml:18: warning: at t = ", 0), 0u) << energy;
  EXPECT_NE(energy.find("the energy balance is off by more than 1 % of the work done"),
            std::string::npos)
      << energy;
  EXPECT_NE(energy.find("the element with the largest power is the contact 'Ball_Floor' "
                        "(reversed.xml:18), 'Ball_ell' "
                        "of body 'Ball' against 'Floor_pln' of the reference space"),
            std::string::npos)
      << energy;
  const double t =
      std::stod(energy.substr(std::string("reversed.xml:18: warning: at t = ").size()));
  EXPECT_GT(t, std::sqrt(2 * 0.05 / 9.81));
  EXPECT_LT(t, std::sqrt(2 * 0.05 / 9.81) + 0.01);
  EXPECT_GT(sum.energy_warnings, 1);
  const std::string text = log.str();
  EXPECT_EQ(Count(text, "the energy balance is off"), 1) << text;
  EXPECT_EQ(Count(text, "is the plane's normal reversed?"), 1) << text;
  EXPECT_NE(text.find("energy check: off by more than 1 % of the work done at "), std::string::npos)
      << text;
}

// Runs that keep their books: no warning. A ball dropped onto a damped floor, a ball that
// starts 2 cm deep and pops out with the energy stored in the contact (U0 = k p^2 / 2 =
// 20 J), the damped chain of restraints.
TEST(RunTest, SoundRunsPassTheEnergyCheck) {
  struct Case {
    std::string name, deck;
  };
  const Case cases[] = {
      {"dropped", BallOverFloor("1 -1 0", "-1 1 0", "0.3", "0.6", "200")},
      {"popping", BallOverFloor("1 -1 0", "-1 1 0", "0.08", "0.3")},
      {"chain", kChain},
  };
  for (const Case& k : cases) {
    const auto c = CompileText(k.deck, k.name + ".xml");
    ASSERT_TRUE(c.model) << Lines(c.diag);
    RunOptions opt;
    opt.run_dir = TempDir(k.name);
    std::ostringstream log;
    const RunSummary sum = RunSimulation(*c.model, opt, log);
    ASSERT_TRUE(sum.completed) << k.name << ": " << sum.stop_reason;
    EXPECT_EQ(sum.energy_warnings, 0) << k.name << "\n" << log.str();
    EXPECT_TRUE(sum.warnings.empty()) << k.name << ": " << FormatDiagnostic(sum.warnings.front());
    if (k.name == "popping") {
      EXPECT_NEAR(sum.stored_initial, 20.0, 1e-9);
    }
  }
}

}  // namespace
}  // namespace manikin::sim
