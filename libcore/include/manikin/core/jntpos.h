#pragma once
// JNTPOS: every joint's degrees of freedom at every output time (docs/file-formats.md,
// "JNTPOS"), in the convention of the deck element INITIAL.JOINT_POS, so that importing a
// frame (normally the last) reproduces that posture exactly.
//
//   # manikin jntpos 1
//   frame time=0.2 joints=3
//   /Ped/Human_jnt JOINT.FREE D1=0.1 D2=0 D3=0.93 R1=0 R2=0 R3=1.5707963267948966
//   /Ped/KneeL_jnt JOINT.REVO R1=0.25
//   /Ped/Weld_jnt JOINT.BRAC
//
// Translations D1 D2 D3 are in m, successive rotations R1 R2 R3 in rad; which of them a
// joint has depends on its type (FindJointType in joint_types.h). Numbers are written in the
// shortest form that reads back to the same double. The writer writes a frame at once and
// flushes it; the reader drops a last frame that the writer did not finish and says so in a
// warning, so that a run that stops early still gives its last complete posture.

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "manikin/core/output_file.h"
#include "manikin/core/read_result.h"

namespace manikin {

// One joint's degrees of freedom.
struct JointDofs {
  std::string path;  // full joint path, e.g. "/Ped/KneeL_jnt"
  std::string type;  // the joint element, e.g. "JOINT.SPHE"
  // The type's degrees of freedom with their values: ("D1", 0.1) [m], ("R1", 0.2) [rad].
  // Every one the type has, each once, in any order (the writer keeps the order given).
  std::vector<std::pair<std::string, double>> dofs;
};

// All joints at one output time.
struct JntposFrame {
  double time = 0;                // [s]
  std::vector<JointDofs> joints;  // each joint path at most once
};

// Writes a JNTPOS file frame by frame; every frame is written with one write and flushed.
//
// Write failures (disk full) are returned as messages; the first one is sticky. Misuse
// throws: Append before Open or after Close (std::logic_error); a time that is not finite
// or not after the previous frame's, a joint path that is empty, does not start with '/' or
// contains blanks, a joint listed twice, an unknown joint type, a degree of freedom the type
// does not have, or a missing or repeated one (std::invalid_argument).
class JntposWriter {
 public:
  JntposWriter() = default;
  ~JntposWriter();  // closes the file
  JntposWriter(JntposWriter&&) noexcept = default;
  JntposWriter& operator=(JntposWriter&&) noexcept = default;

  // Creates (or truncates) `path` and writes the version line. "" on success.
  std::string Open(const std::string& path);
  // Writes one frame. "" on success.
  std::string Append(const JntposFrame& frame);
  // Closes the file; "" when every write succeeded.
  std::string Close();

  bool is_open() const { return file_.is_open(); }
  size_t frame_count() const { return frames_; }

 private:
  OutputFile file_;
  std::string text_;  // reused frame buffer
  size_t frames_ = 0;
  double last_time_ = 0;
};

// Reads a JNTPOS file. The first error ends reading; an unfinished last frame is dropped
// with a warning. Errors are in compiler form, e.g. `settle.jntpos:7: error: joint
// '/Ped/KneeL_jnt' of type JOINT.REVO has no degree of freedom 'R2' (it has R1)`.
ReadResult<std::vector<JntposFrame>> ReadJntpos(const std::string& path);
// The same for text already in memory; `file_name` is used in the diagnostics.
ReadResult<std::vector<JntposFrame>> ReadJntposText(std::string_view text,
                                                    const std::string& file_name);

// The last frame, or nullptr when there is none.
const JntposFrame* FindLastFrame(const std::vector<JntposFrame>& frames);
// The frame whose time is nearest to `time` (the earlier one of two equally near), or
// nullptr when there is none.
const JntposFrame* FindNearestFrame(const std::vector<JntposFrame>& frames, double time);

}  // namespace manikin
