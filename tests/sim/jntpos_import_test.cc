// manikin-jntpos's import (libcore jntpos_import.h) in the settle -> import -> impact round
// trip: a chain settles, the last JNTPOS frame is written into the user file's
// INITIAL.JOINT_POS elements, and the imported deck starts in the settled posture to
// round-off. The rest of the file stays byte for byte; missing joints and changed joint
// types are reported.

#include "manikin/core/jntpos_import.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "deck_test_util.h"
#include "manikin/core/jntpos.h"
#include "manikin/sim/compile.h"
#include "manikin/sim/run.h"

namespace manikin::sim {
namespace {

using testing::Lines;

std::string TempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/manikin_jntpos_import_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A chain settling in gravity on damped restraints. Its INITIAL.JOINT_POS elements come in
// both layouts (an attribute per line, all on one line), one of them without R2 and one
// without R3, and a DEFINE reference, so that the import must replace, insert and keep.
const std::string kSettle = R"(<MADYMO>
<!-- settling run: keep this comment -->
<DEFINE VAR_NAME="lean" VALUE="0.3"/>
<CONTROL_ANALYSIS.TIME TIME_END="0.3" TIME_STEP="1e-4"/>
<CONTROL_OUTPUT TIME_STEP="1e-3" TIME_STEP_ANI="1e-2"/>
<SYSTEM.MODEL NAME="Chain">
<INITIAL.JOINT_POS
   JOINT="Root_jnt"
   R1="#lean"
   R2="0.2"
/>
<INITIAL.JOINT_POS
   JOINT="AB_jnt"
   R1="0.5"
   R2="-0.3"
/>
<INITIAL.JOINT_POS JOINT="BC_jnt" R1="0.4"/>
)" + testing::ChainElements("0.5", "40") +
                            "</SYSTEM.MODEL>\n" + testing::GravityElements("9.81") + "</MADYMO>\n";

TEST(JntposImportTest, SettleImportAndStartFromTheSettledPosture) {
  const std::string dir = TempDir("roundtrip");
  const std::string user = dir + "/chain.xml";
  Write(user, kSettle);
  Diagnostics diag;
  const std::optional<Model> m = CompileDeckFile(user, {}, diag);
  ASSERT_TRUE(m) << Lines(diag);
  RunOptions opt;
  opt.run_dir = dir + "/settle";
  std::ostringstream log;
  ASSERT_TRUE(RunSimulation(*m, opt, log).completed) << log.str();
  const auto frames = ReadJntpos(opt.run_dir + "/chain.jntpos");
  ASSERT_TRUE(frames.ok()) << frames.error();

  const std::optional<JntposImport> r = ImportJointPositions(user, *frames.value, {}, diag);
  ASSERT_TRUE(r) << Lines(diag);
  EXPECT_EQ(r->updated, 3);
  EXPECT_TRUE(r->missing.empty());
  EXPECT_TRUE(r->dof_differs.empty());
  EXPECT_NEAR(r->frame_time, 0.3, 1e-12);
  // Everything else is kept: the comment, the DEFINE, the layout of the other elements.
  EXPECT_NE(r->text.find("<!-- settling run: keep this comment -->"), std::string::npos);
  EXPECT_NE(r->text.find("<DEFINE VAR_NAME=\"lean\" VALUE=\"0.3\"/>"), std::string::npos);
  EXPECT_EQ(r->text.substr(r->text.find("<BODY.RIGID")),
            kSettle.substr(kSettle.find("<BODY.RIGID")));
  // The missing degrees of freedom were added in each element's layout.
  EXPECT_NE(r->text.find("\n   R3=\""), std::string::npos) << r->text;
  EXPECT_NE(r->text.find("<INITIAL.JOINT_POS JOINT=\"BC_jnt\" R1=\""), std::string::npos);
  EXPECT_EQ(r->text.find("R1=\"#lean\""), std::string::npos);  // the value replaced

  // The imported deck starts where the settling run ended, to round-off.
  const std::string impact = dir + "/impact.xml";
  Write(impact, r->text);
  const std::optional<Model> m2 = CompileDeckFile(impact, {}, diag);
  ASSERT_TRUE(m2) << Lines(diag);
  const std::vector<JointDofs> start = CalcJntposJoints(*m2, MakeInitialState(*m2));
  const JntposFrame& last = frames.value->back();
  ASSERT_EQ(start.size(), last.joints.size());
  for (size_t j = 0; j < start.size(); ++j) {
    ASSERT_EQ(start[j].path, last.joints[j].path);
    for (size_t k = 0; k < start[j].dofs.size(); ++k) {
      EXPECT_NEAR(start[j].dofs[k].second, last.joints[j].dofs[k].second, 1e-12)
          << start[j].path << " " << start[j].dofs[k].first;
    }
  }
  // Importing the same frame again changes nothing.
  const std::optional<JntposImport> again = ImportJointPositions(impact, *frames.value, {}, diag);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->text, r->text);
}

// A frame from another model: its joints are not the deck's, and a joint whose type
// changed is reported.
TEST(JntposImportTest, MismatchesAreReported) {
  const std::string dir = TempDir("mismatch");
  const std::string user = dir + "/chain.xml";
  Write(user, kSettle);
  std::vector<JntposFrame> frames(1);
  frames[0].time = 0.5;
  frames[0].joints = {{"/Chain/Root_jnt",
                       "JOINT.FREE",
                       {{"D1", 0}, {"D2", 0}, {"D3", 0}, {"R1", 0}, {"R2", 0}, {"R3", 0}}},
                      {"/Chain/AB_jnt", "JOINT.REVO", {{"R1", 0.1}}},
                      {"/Other/Knee_jnt", "JOINT.REVO", {{"R1", 0.2}}}};
  Diagnostics diag;
  const std::optional<JntposImport> r = ImportJointPositions(user, frames, {}, diag);
  ASSERT_TRUE(r) << Lines(diag);
  EXPECT_EQ(r->missing, (std::vector<std::string>{"/Chain/BC_jnt"}));
  ASSERT_EQ(r->dof_differs.size(), 1u);
  EXPECT_NE(r->dof_differs[0].find(
                "/Chain/AB_jnt is JOINT.SPHE in the deck, JOINT.REVO in the JNTPOS file"),
            std::string::npos);
  EXPECT_EQ(r->not_positioned, (std::vector<std::string>{"/Other/Knee_jnt"}));
  EXPECT_FALSE(ImportJointPositions(user, {}, {}, diag));  // no frame
  EXPECT_NE(Lines(diag).find("no complete frame"), std::string::npos);

  // An attribute written across lines (its name on one, its value on the next) cannot be
  // patched in place: an error with the file and line, and no result.
  std::string split = kSettle;
  split.replace(split.find("   R2=\"-0.3\""), 13, "   R2\n=\"-0.3\"");
  Write(user, split);
  Diagnostics d2;
  frames[0].joints[1] = {"/Chain/AB_jnt", "JOINT.SPHE", {{"R1", 0.1}, {"R2", 0.2}, {"R3", 0.3}}};
  EXPECT_FALSE(ImportJointPositions(user, frames, {}, d2));
  EXPECT_NE(Lines(d2).find("chain.xml:15: error: cannot find attribute R2 on its line"),
            std::string::npos)
      << Lines(d2);
}

}  // namespace
}  // namespace manikin::sim
