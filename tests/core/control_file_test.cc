// Controller-state files (control_file.h): a complete file read back, the unfinished last
// frame dropped, and every malformed line named with its file and line.

#include "manikin/core/control_file.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

namespace manikin {
namespace {

constexpr const char* kHeader = "# manikin control 1\n";

TEST(ControlFileTest, FramesAreReadInOrder) {
  const auto r = ReadControlText(
      std::string(kHeader) +
          "# a comment\n\nframe time=0 signals=1\n/Occ/Neck_cs/Flex_act 0\r\n"
          "frame time=0.5 signals=2\n/Occ/Neck_cs/Flex_act 0.0125\n/Occ/Neck_cs/Ext_act 3e-3\n",
      "s.control");
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r.diagnostics.empty());
  ASSERT_EQ(r.value->size(), 2u);
  EXPECT_EQ(r.value->at(1).time, 0.5);
  EXPECT_EQ(r.value->at(1).signals,
            (std::vector<std::pair<std::string, double>>{{"/Occ/Neck_cs/Flex_act", 0.0125},
                                                         {"/Occ/Neck_cs/Ext_act", 0.003}}));
}

TEST(ControlFileTest, AnUnfinishedEndIsDroppedWithAWarning) {
  // A last line without its end of line, then a frame short of its signals.
  auto r = ReadControlText(
      std::string(kHeader) +
          "frame time=0 signals=1\n/A/c/s 0\nframe time=1 signals=2\n/A/c/s 0.5\n/A/c/t 0.",
      "s.control");
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r.value->size(), 1u);
  EXPECT_EQ(r.warnings(), (std::vector<std::string>{
                              "s.control:6: warning: the last line is unfinished and was dropped",
                              "s.control:4: warning: the last frame is unfinished (1 of 2 signals) "
                              "and was dropped"}));
}

TEST(ControlFileTest, MalformedLinesAreNamed) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "c.control: error: the file is empty"},
      {"# manikin jntpos 1\n",
       "c.control:1: error: the first line is '# manikin jntpos 1', expected '# manikin control "
       "1'"},
      {std::string(kHeader) + "/A/c/s 0\n",
       "c.control:2: error: a signal line before the first 'frame' line"},
      {std::string(kHeader) + "frame t=0 signals=1\n",
       "c.control:2: error: expected 'frame time=T signals=N', found 'frame t=0 signals=1'"},
      {std::string(kHeader) + "frame time=soon signals=1\n",
       "c.control:2: error: time 'soon' is not a number"},
      {std::string(kHeader) + "frame time=0 signals=-1\n",
       "c.control:2: error: signals '-1' is not a count"},
      {std::string(kHeader) + "frame time=1 signals=0\nframe time=1 signals=0\n",
       "c.control:3: error: time 1 is not after the previous frame's"},
      {std::string(kHeader) + "frame time=0 signals=2\n/A/c/s 0\nframe time=1 signals=0\n",
       "c.control:2: error: the frame declares signals=2 but lists 1"},
      {std::string(kHeader) + "frame time=0 signals=1\nA/c/s 0\n",
       "c.control:3: error: expected '/System/.../Signal VALUE', found 'A/c/s 0'"},
      {std::string(kHeader) + "frame time=0 signals=1\n/A/c/s 0 1\n",
       "c.control:3: error: expected '/System/.../Signal VALUE', found '/A/c/s 0 1'"},
      {std::string(kHeader) + "frame time=0 signals=2\n/A/c/s 0\n/A/c/s 1\n",
       "c.control:4: error: signal '/A/c/s' is listed twice in the frame"},
  };
  for (const auto& [text, want] : cases) {
    const auto r = ReadControlText(text, "c.control");
    EXPECT_FALSE(r.ok()) << want;
    EXPECT_EQ(r.error(), want);
  }
}

TEST(ControlFileTest, AMissingFileIsNamed) {
  const auto r = ReadControlFile("/nonexistent/dir/s.control");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("/nonexistent/dir/s.control:"), std::string::npos) << r.error();
}

}  // namespace
}  // namespace manikin
