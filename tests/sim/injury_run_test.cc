// Filtering and injury criteria in simulation runs, against closed forms: a free body in a
// constant 50 g field (HIC, 3 ms criteria of a constant pulse), a block resting on a
// sliding joint in gravity (load cell, Nij, FFC and their signs), a free fall towards a
// fixed point (VC and CTI of D = g t^2 / 2), and the PEAK, INJURY and filtered files.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "deck_test_util.h"
#include "manikin/core/time_history.h"
#include "manikin/injury/criteria.h"
#include "manikin/injury/injury.h"
#include "manikin/sim/run.h"

namespace manikin::sim {
namespace {

using injury::CtiIntercepts;
using injury::FindCtiIntercepts;
using injury::FindNijIntercepts;
using injury::kStandardGravity;
using injury::NijIntercepts;
using injury::ParsePeakCsv;
using injury::PeakValue;
using injury::ReadPeakCsv;
using testing::CompileText;
using testing::Lines;

constexpr double kG = kStandardGravity;

// The PEAK CSV of a run; the test fails on any diagnostic.
std::vector<PeakValue> PeakFile(const std::string& path) {
  Diagnostics diag;
  std::optional<std::vector<PeakValue>> peaks = ReadPeakCsv(path, diag);
  EXPECT_TRUE(peaks && diag.empty()) << (diag.empty() ? "" : FormatDiagnostic(diag.items()[0]));
  return peaks ? *peaks : std::vector<PeakValue>{};
}

std::string TempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/manikin_injury_run_test_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

struct RunResult {
  RunSummary summary;
  std::string log;
  std::string dir;
};

RunResult RunDeck(const Model& m, const std::string& name) {
  RunOptions opt;
  opt.run_dir = TempDir(name);
  opt.deck_path = name + ".xml";
  std::ostringstream log;
  RunResult r{RunSimulation(m, opt, log), log.str(), opt.run_dir};
  return r;
}

// Compiles and runs `deck` as <name>.xml in its own directory; the PEAK rows (none, with a
// failure, when the deck does not compile or the run stops). `run` gets the run's result.
std::vector<PeakValue> RunPeaks(const std::string& deck, const std::string& name,
                                RunResult* run = nullptr) {
  const auto c = CompileText(deck, name + ".xml");
  if (!c.model) {
    ADD_FAILURE() << Lines(c.diag);
    return {};
  }
  RunResult r = RunDeck(*c.model, name);
  if (!r.summary.completed) {
    ADD_FAILURE() << r.summary.stop_reason << "\n" << r.log;
    return {};
  }
  std::vector<PeakValue> peaks = PeakFile(r.dir + "/" + name + ".peak.csv");
  if (run) *run = std::move(r);
  return peaks;
}

const PeakValue& Find(const std::vector<PeakValue>& peaks, const std::string& name) {
  for (const PeakValue& p : peaks) {
    if (p.criterion == name) return p;
  }
  static const PeakValue none{.criterion = "missing"};
  ADD_FAILURE() << name << " is not in the PEAK file";
  return none;
}

// A function table with a constant value.
std::string Constant(const std::string& name, const std::string& value) {
  return "<FUNCTION.XY NAME=\"" + name + "\"><TABLE TYPE=\"XY_PAIR\"><![CDATA[\n| XI YI |\n0 " +
         value + "\n1 " + value + "\n]]></TABLE></FUNCTION.XY>\n";
}

// A free body in a constant field of 50 g along x: its acceleration is 50 g throughout.
std::string SledDeck(const std::string& control) {
  return R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.05" TIME_STEP="1e-5"/>
)" + control +
         R"(
<SYSTEM.MODEL NAME="Sled">
<BODY.RIGID NAME="Head" MASS="4.5" INERTIA="0.02 0.02 0.02 0 0 0"/>
<JOINT.FREE NAME="Head_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Head"/></JOINT.FREE>
<OUTPUT_BODY NAME="HeadCG_lac" SIGNAL_TYPE="LIN_ACC" FILTER="CFC1000"><CRDSYS_OBJECT_1.MB BODY="Head"/></OUTPUT_BODY>
<INJURY.HIC NAME="HIC15_inj" OUTPUT_ACC="HeadCG_lac" TIME_WINDOW="0.015"/>
<INJURY.HIC NAME="HIC36_inj" OUTPUT_ACC="HeadCG_lac" TIME_WINDOW="0.036"/>
<INJURY.CONTIGUOUS_3MS NAME="Con3ms_HeadCG_inj" OUTPUT_ACC="HeadCG_lac"/>
<INJURY.CUMULATIVE_3MS NAME="Cum3ms_HeadCG_inj" OUTPUT_ACC="HeadCG_lac"/>
</SYSTEM.MODEL>
)" + Constant("pulse", std::to_string(50 * kG)) +
         R"(<LOAD.SYSTEM_ACC NAME="Pulse" SYSTEM_LIST="ALL" AX_FUNC="pulse"/>
</MADYMO>
)";
}

const char* kSledOutput = R"(<CONTROL_OUTPUT TIME_STEP="1e-4">
  <TIME_HISTORY_MB BODY_OUTPUT_LIST="ALL" FILENAME="sled"/>
</CONTROL_OUTPUT>)";

// HIC of a constant pulse of a g lasting T >= window: window * a^2.5 (the longest window
// wins since HIC grows with T at a constant mean); the 3 ms criteria are a.
TEST(InjuryRunTest, ConstantPulseGivesClosedFormHicAnd3ms) {
  const auto c = CompileText(SledDeck(kSledOutput), "sled.xml");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  EXPECT_EQ(c.diag.warning_count(), 0) << Lines(c.diag);
  const RunResult r = RunDeck(*c.model, "sled");
  ASSERT_TRUE(r.summary.completed) << r.summary.stop_reason << "\n" << r.log;
  const std::vector<PeakValue> peaks = PeakFile(r.dir + "/sled.peak.csv");
  ASSERT_EQ(peaks.size(), 4u);
  EXPECT_NEAR(Find(peaks, "HIC15_inj").value, 0.015 * std::pow(50.0, 2.5),
              1e-6 * 0.015 * std::pow(50.0, 2.5));
  EXPECT_NEAR(Find(peaks, "HIC15_inj").t2 - Find(peaks, "HIC15_inj").t1, 0.015, 1e-9);
  EXPECT_NEAR(Find(peaks, "HIC36_inj").value, 0.036 * std::pow(50.0, 2.5),
              1e-6 * 0.036 * std::pow(50.0, 2.5));
  EXPECT_NEAR(Find(peaks, "Con3ms_HeadCG_inj").value, 50.0, 1e-6);
  EXPECT_EQ(Find(peaks, "Con3ms_HeadCG_inj").unit, "g");
  EXPECT_NEAR(Find(peaks, "Cum3ms_HeadCG_inj").value, 50.0, 1e-6);
  EXPECT_NE(Find(peaks, "HIC15_inj").inputs.find("HeadCG_lac(CFC1000)"), std::string::npos);
  // The readable twin and the log say the same.
  std::ifstream text(r.dir + "/sled.peak");
  std::stringstream t;
  t << text.rdbuf();
  EXPECT_NE(t.str().find("HIC15_inj"), std::string::npos);
  EXPECT_NE(r.log.find("injury: HIC15_inj = "), std::string::npos) << r.log;
  // The time-history file was rewritten filtered: its filter row names the class, and a
  // constant passes the filter unchanged.
  const auto h = ReadTimeHistory(r.dir + "/sled.lac.csv");
  ASSERT_TRUE(h.ok());
  const int x = h.value->FindColumn("HeadCG_lac", "X");
  ASSERT_GE(x, 0);
  EXPECT_EQ(h.value->columns[x].filter, "CFC1000");
  for (double v : h.value->values[x]) EXPECT_NEAR(v, 50 * kG, 1e-6 * 50 * kG);
  EXPECT_FALSE(std::filesystem::exists(r.dir + "/sled.lac.csv.tmp"));
}

// An output step too coarse for the filter moves the channel to the integration step (with
// a warning) and still gives the closed form; FILTER_IGNORE writes raw columns.
TEST(InjuryRunTest, CoarseOutputStepFiltersAtTheIntegrationStep) {
  const auto c = CompileText(SledDeck(R"(<CONTROL_OUTPUT TIME_STEP="1e-3">
  <TIME_HISTORY_MB BODY_OUTPUT_LIST="ALL" FILENAME="sled"/>
</CONTROL_OUTPUT>)"),
                             "sled.xml");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  EXPECT_NE(Lines(c.diag).find("cannot be applied at the output time step"), std::string::npos)
      << Lines(c.diag);
  const RunResult r = RunDeck(*c.model, "sled_coarse");
  ASSERT_TRUE(r.summary.completed) << r.summary.stop_reason;
  const std::vector<PeakValue> peaks = PeakFile(r.dir + "/sled.peak.csv");
  // Evaluated on the 1e-5 s grid: 3 ms is 300 samples, and the window is exact.
  EXPECT_NEAR(Find(peaks, "HIC15_inj").value, 0.015 * std::pow(50.0, 2.5),
              1e-6 * 0.015 * std::pow(50.0, 2.5));
  EXPECT_NEAR(Find(peaks, "Cum3ms_HeadCG_inj").value, 50.0, 1e-6);
  const auto h = ReadTimeHistory(r.dir + "/sled.lac.csv");
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h.value->time.size(), 51u);

  const auto padded = CompileText(
      SledDeck(R"(<CONTROL_OUTPUT TIME_STEP="1e-4" PADDING_TIME="0.02"/>)"), "sled.xml");
  ASSERT_TRUE(padded.model) << Lines(padded.diag);
  EXPECT_EQ(padded.model->padding_time, 0.02);

  const auto raw = CompileText(SledDeck(R"(<CONTROL_OUTPUT TIME_STEP="1e-4" FILTER_IGNORE="ON">
  <TIME_HISTORY_MB BODY_OUTPUT_LIST="ALL" FILENAME="sled"/>
</CONTROL_OUTPUT>)"),
                               "sled.xml");
  ASSERT_TRUE(raw.model) << Lines(raw.diag);
  const RunResult rr = RunDeck(*raw.model, "sled_raw");
  const auto hr = ReadTimeHistory(rr.dir + "/sled.lac.csv");
  ASSERT_TRUE(hr.ok());
  EXPECT_EQ(hr.value->columns[0].filter, "NONE");
  EXPECT_NE(Find(PeakFile(rr.dir + "/sled.peak.csv"), "HIC15_inj").inputs.find("(NONE)"),
            std::string::npos);
}

// A 100 kg block whose centre lies 0.1 m ahead of a sliding joint along x, at rest in
// gravity: the joint carries its weight W = m g and the moment W * 0.1 about y. The child
// exerts on the parent a force -W along z (compression) and a moment +W * 0.1 about y
// (flexion), so Nij is in compression-flexion, FFC is W, and the load cell on the child
// reads +W along z.
TEST(InjuryRunTest, LoadCellNijAndFemurForceOfABlockAtRest) {
  const std::string deck = R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.02" TIME_STEP="1e-5"/>
<CONTROL_OUTPUT TIME_STEP="1e-4"/>
<SYSTEM.MODEL NAME="Cell">
<BODY.RIGID NAME="Block" MASS="100" CENTRE_OF_GRAVITY="0.1 0 0" INERTIA="1 1 1 0 0 0"/>
<JOINT.TRAN NAME="Cell_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Block"/></JOINT.TRAN>
<OUTPUT_JOINT_CONSTRAINT NAME="Cell_Force" JOINT="Cell_jnt" SIGNAL_TYPE="FORCE" FILTER="CFC1000"/>
<OUTPUT_JOINT_CONSTRAINT NAME="Cell_Torque" JOINT="Cell_jnt" SIGNAL_TYPE="TORQUE" FILTER="CFC600"/>
<INJURY.LOAD_CELL NAME="CellFZ_AXIAL" OUTPUT_LOAD="Cell_Force" COMP="Z"/>
<INJURY.LOAD_CELL NAME="CellMY_PITCH" OUTPUT_LOAD="Cell_Torque" COMP="Y" SELECT_OBJECT="PARENT"/>
<INJURY.NIJ NAME="NCF_inj" OUTPUT_FORCE="Cell_Force" OUTPUT_TORQUE="Cell_Torque" LOAD_CASE="NCF"/>
<INJURY.NIJ NAME="NTE_inj" OUTPUT_FORCE="Cell_Force" OUTPUT_TORQUE="Cell_Torque" LOAD_CASE="NTE"/>
<INJURY.FFC NAME="FFCL_inj" OUTPUT_FORCE="Cell_Force"/>
<INJURY.FNIC NAME="FNICBending_inj" OUTPUT_FORCE="Cell_Force" OUTPUT_TORQUE="Cell_Torque" COMPONENT="BENDING"/>
</SYSTEM.MODEL>
)" + testing::GravityElements(std::to_string(kG)) +
                           "</MADYMO>\n";
  RunResult r;
  const std::vector<PeakValue> peaks = RunPeaks(deck, "cell", &r);
  ASSERT_FALSE(peaks.empty());
  const double W = 100 * kG;
  const double tol = 1e-6 * W;
  EXPECT_NEAR(Find(peaks, "CellFZ_AXIAL").value, W, tol);
  EXPECT_EQ(Find(peaks, "CellFZ_AXIAL").unit, "N");
  EXPECT_NEAR(Find(peaks, "CellMY_PITCH").value, 0.1 * W, tol);
  const NijIntercepts& hiii = FindNijIntercepts("hybrid3_50m");
  EXPECT_NEAR(Find(peaks, "NCF_inj").value, W / hiii.force_negative + 0.1 * W / hiii.flexion, 1e-6);
  EXPECT_EQ(Find(peaks, "NTE_inj").value, 0.0);  // never in tension-extension
  EXPECT_NEAR(Find(peaks, "FFCL_inj").value, W, tol);
  EXPECT_EQ(Find(peaks, "FNICBending_inj").value, 0.0);  // flexion, no extension
  // The INJURY file has the load-cell signals and the criteria's histories.
  const auto h = ReadTimeHistory(r.dir + "/cell.injury.csv");
  ASSERT_TRUE(h.ok());
  const int z = h.value->FindColumn("CellFZ_AXIAL", "Z");
  ASSERT_GE(z, 0);
  EXPECT_EQ(h.value->columns[z].filter, "CFC1000");
  EXPECT_NEAR(h.value->values[z].back(), W, tol);
  EXPECT_GE(h.value->FindColumn("NCF_inj", "NCF"), 0);
  EXPECT_GE(h.value->FindColumn("FFCL_inj", "compression"), 0);
}

// A body falling freely from rest towards a fixed point 1 m below: the distance shrinks by
// D = g t^2 / 2, so V = g t and VC(t) = g t * D / depth = g^2 t^3 / (2 depth), largest at
// the last sample with a centred difference. The 3 ms clip of its 1 g acceleration is 1 g,
// and CTI = 1 / A_int + D_max / D_int.
TEST(InjuryRunTest, FreeFallGivesClosedFormVcAndCti) {
  const std::string deck = R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.1" TIME_STEP="1e-5"/>
<CONTROL_OUTPUT TIME_STEP="1e-4"/>
<SYSTEM.MODEL NAME="Fall">
<BODY.RIGID NAME="Rib" MASS="1" INERTIA="0.01 0.01 0.01 0 0 0"/>
<JOINT.FREE NAME="Rib_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Rib"/></JOINT.FREE>
<OUTPUT_BODY NAME="Rib_lac" SIGNAL_TYPE="LIN_ACC"><CRDSYS_OBJECT_1.MB BODY="Rib"/></OUTPUT_BODY>
<OUTPUT_BODY_REL NAME="Rib_dvl" SIGNAL_TYPE="DIST_VEL">
  <POINT_OBJECT_1.MB BODY="Rib"/><POINT_OBJECT_2.REF POS="0 0 -1"/>
</OUTPUT_BODY_REL>
<INJURY.VC NAME="VCRibs1_inj" OUTPUT_DISP="Rib_dvl" CHEST_DEPTH="0.2" SCALE_FACTOR="1.3"/>
<INJURY.CTI NAME="CTISternum_inj" OUTPUT_ACC="Rib_lac" OUTPUT_DISP="Rib_dvl"/>
</SYSTEM.MODEL>
)" + testing::GravityElements(std::to_string(kG)) +
                           "</MADYMO>\n";
  const std::vector<PeakValue> peaks = RunPeaks(deck, "fall");
  ASSERT_FALSE(peaks.empty());
  // Semi-implicit Euler: the position after n steps is g dt^2 n (n + 1) / 2, a quadratic in
  // t shifted by dt / 2, for which the five-point difference is exact too.
  const double dt = 1e-5, t = 0.1 - 2e-4;  // the last sample with a centred difference
  const double n = t / dt;
  const double D = kG * dt * dt * n * (n + 1) / 2, V = kG * (t + dt / 2);
  const PeakValue& vc = Find(peaks, "VCRibs1_inj");
  EXPECT_NEAR(vc.value, 1.3 * V * D / 0.2, 1e-6 * vc.value);
  EXPECT_NEAR(vc.t1, t, 1e-9);
  EXPECT_EQ(vc.unit, "m/s");
  const CtiIntercepts& cti = FindCtiIntercepts("hybrid3_50m");
  const double d_end = kG * dt * dt * (0.1 / dt) * (0.1 / dt + 1) / 2;
  EXPECT_NEAR(Find(peaks, "CTISternum_inj").value,
              1.0 / cti.acceleration_g + d_end / cti.deflection, 1e-6);
}

// An output step that is not a multiple of the integration step gives an uneven grid: the
// file is left unfiltered with a warning naming it and the interval, its filter row says
// NONE, and the criteria that need a uniform grid say why they were not evaluated.
TEST(InjuryRunTest, UnevenOutputGridIsLeftUnfilteredAndSaysSo) {
  std::string deck = SledDeck(kSledOutput);
  deck.replace(deck.find("TIME_STEP=\"1e-4\""), 16, "TIME_STEP=\"2.5e-5\"");
  const auto c = CompileText(deck, "sled.xml");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const RunResult r = RunDeck(*c.model, "sled_uneven");
  ASSERT_TRUE(r.summary.completed) << r.summary.stop_reason;
  EXPECT_NE(r.log.find("warning: sled.lac.csv is left unfiltered: channel HeadCG_lac X (CFC1000): "
                       "the sample interval at"),
            std::string::npos)
      << r.log;
  const auto h = ReadTimeHistory(r.dir + "/sled.lac.csv");
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h.value->columns[0].filter, "NONE");
  const std::vector<PeakValue> peaks = PeakFile(r.dir + "/sled.peak.csv");
  EXPECT_TRUE(std::isnan(Find(peaks, "Con3ms_HeadCG_inj").value));
  EXPECT_NE(Find(peaks, "Con3ms_HeadCG_inj").note.find("uniform grid"), std::string::npos)
      << Find(peaks, "Con3ms_HeadCG_inj").note;
}

// A run too short for the 3 ms window: the criterion's row says why, the others are there.
TEST(InjuryRunTest, CriterionThatCannotBeEvaluatedIsReported) {
  std::string deck = SledDeck(kSledOutput);
  deck.replace(deck.find("TIME_END=\"0.05\""), 15, "TIME_END=\"0.002\"");
  const auto c = CompileText(deck, "sled.xml");
  ASSERT_TRUE(c.model) << Lines(c.diag);
  const RunResult r = RunDeck(*c.model, "sled_short");
  ASSERT_TRUE(r.summary.completed) << r.summary.stop_reason;
  const std::vector<PeakValue> peaks = PeakFile(r.dir + "/sled.peak.csv");
  const PeakValue& con = Find(peaks, "Con3ms_HeadCG_inj");
  EXPECT_TRUE(std::isnan(con.value));
  EXPECT_NE(con.note.find("shorter than"), std::string::npos) << con.note;
  EXPECT_NE(r.log.find("sled.xml:"), std::string::npos) << r.log;
  EXPECT_FALSE(std::isnan(Find(peaks, "HIC15_inj").value));
}

// Deck errors: a criterion reading an output of the wrong signal, an unknown intercept row.
TEST(InjuryRunTest, WrongInputsAreDeckErrors) {
  std::string deck = SledDeck(kSledOutput);
  deck.replace(deck.find("SIGNAL_TYPE=\"LIN_ACC\""), 21, "SIGNAL_TYPE=\"LIN_VEL\"");
  const auto c = CompileText(deck, "sled.xml");
  EXPECT_FALSE(c.model);
  EXPECT_NE(Lines(c.diag).find("whose SIGNAL_TYPE is \"LIN_VEL\"; it needs LIN_ACC"),
            std::string::npos)
      << Lines(c.diag);

  const auto n = CompileText(R"(<MADYMO>
<CONTROL_ANALYSIS.TIME TIME_END="0.01" TIME_STEP="1e-5"/>
<SYSTEM.MODEL NAME="Cell">
<BODY.RIGID NAME="Block" MASS="1" INERTIA="1 1 1 0 0 0"/>
<JOINT.TRAN NAME="Cell_jnt"><CRDSYS_OBJECT_1.REF/><CRDSYS_OBJECT_2.MB BODY="Block"/></JOINT.TRAN>
<OUTPUT_JOINT_CONSTRAINT NAME="F" JOINT="Cell_jnt" SIGNAL_TYPE="FORCE"/>
<OUTPUT_JOINT_CONSTRAINT NAME="M" JOINT="Cell_jnt" SIGNAL_TYPE="TORQUE"/>
<INJURY.NIJ NAME="NTE_inj" OUTPUT_FORCE="F" OUTPUT_TORQUE="M" LOAD_CASE="NTE" INTERCEPTS="hybrid3_99m"/>
</SYSTEM.MODEL>
</MADYMO>
)",
                             "nij.xml");
  EXPECT_FALSE(n.model);
  EXPECT_NE(Lines(n.diag).find("nij.xml:8:"), std::string::npos) << Lines(n.diag);
  EXPECT_NE(Lines(n.diag).find("no intercepts for 'hybrid3_99m' (known: hybrid3_50m"),
            std::string::npos)
      << Lines(n.diag);
}

// The PEAK CSV reads back what was written, quoting included; malformed files are errors
// with the line.
TEST(InjuryRunTest, PeakCsvRoundTripsAndRejectsBadRows) {
  std::vector<PeakValue> peaks = {{.criterion = "HIC15_inj",
                                   .element = "INJURY.HIC",
                                   .value = 123.456789012345,
                                   .unit = "-",
                                   .t1 = 0.0101,
                                   .t2 = 0.0251,
                                   .inputs = "HeadCG_lac(CFC1000)",
                                   .note = "window 0.015 s, \"quoted\""},
                                  {.criterion = "X",
                                   .element = "INJURY.CTI",
                                   .value = std::nan(""),
                                   .has_times = false,
                                   .note = "not evaluated"}};
  const std::string text = FormatPeakCsv("test", peaks);
  Diagnostics diag;
  const std::vector<PeakValue> back =
      ParsePeakCsv(text, "p.csv", diag).value_or(std::vector<PeakValue>{});
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].value, peaks[0].value);
  EXPECT_EQ(back[0].t1, peaks[0].t1);
  EXPECT_EQ(back[0].note, peaks[0].note);
  EXPECT_TRUE(std::isnan(back[1].value));
  EXPECT_FALSE(back[1].has_times);
  EXPECT_TRUE(diag.empty());
  EXPECT_FALSE(ParsePeakCsv(text + "HIC,INJURY.HIC,abc,-,0,0,,\n", "p.csv", diag));
  ASSERT_EQ(diag.items().size(), 1u);
  EXPECT_EQ(FormatDiagnostic(diag.items()[0]), "p.csv:6: error: value 'abc' is not a number");
  Diagnostics diag2;
  EXPECT_FALSE(ParsePeakCsv("criterion,a\n", "q.csv", diag2));
  ASSERT_EQ(diag2.items().size(), 1u);
  EXPECT_EQ(FormatDiagnostic(diag2.items()[0]),
            "q.csv:1: error: not a Manikin PEAK file (no '# manikin peak 1' line)");
}

}  // namespace
}  // namespace manikin::sim
