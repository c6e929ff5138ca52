#pragma once
// Importing settled joint positions into an impact deck (manikin-jntpos,
// docs/tools/manikin-jntpos.md): one frame of a JNTPOS file written into the matching
// INITIAL.JOINT_POS elements of a user file. The file's text is patched in place, value by
// value, so that everything else (comments, order, layout, DEFINE references elsewhere)
// stays byte for byte.

#include <optional>
#include <string>
#include <vector>

#include "manikin/core/control_file.h"
#include "manikin/core/diagnostics.h"
#include "manikin/core/jntpos.h"

namespace manikin {

struct JntposImportOptions {
  std::optional<double> time;  // [s] the frame nearest this time; the last frame when absent
  std::vector<std::string> include_dirs;
  // Controller states (manikin-jntpos --control): the frame nearest the imported JNTPOS
  // frame's time is written into the user file's SIGNAL.CONSTANT VALUEs.
  const std::vector<ControlFrame>* control = nullptr;
  std::string control_file;  // its name, for the messages
};

struct JntposImport {
  std::string text;         // the patched user file
  double frame_time = 0.0;  // [s] of the frame imported
  int updated = 0;          // INITIAL.JOINT_POS elements written
  // Mismatches (each makes manikin-jntpos exit 1 unless --allow-missing):
  std::vector<std::string> missing;  // INITIAL.JOINT_POS joints the frame does not have
  std::vector<std::string>
      dof_differs;  // joints whose degrees of freedom differ (the joint's type changed)
  // For the report only: joints of the frame without an INITIAL.JOINT_POS in the file (the
  // frame lists every joint; the user file holds the positioning joints).
  std::vector<std::string> not_positioned;
  // Values written that lie outside a RANGE_OF_MOTION of the deck (reported, not an error).
  std::vector<std::string> outside_range;
  // With options.control: the control frame's time, the SIGNAL.CONSTANT values written, and
  // the mismatches (exit 1 unless --allow-missing): signals of the user file the frame lacks,
  // and signals of the frame without a SIGNAL.CONSTANT in the user file.
  double control_time = 0.0;
  int control_updated = 0;
  std::vector<std::string> control_missing;
  std::vector<std::string> control_unused;
};

// Reads the user file `deck_path` (with its includes, to resolve the joints), takes the
// frame of `frames` options.time selects, and writes its values into the file's
// INITIAL.JOINT_POS elements: every degree of freedom of the joint's type, replacing the
// attribute's value where it is written and adding the attribute (on its own line, indented
// like the others) where it is not. Problems with the files (unreadable deck, no frames,
// an attribute the patcher cannot find on its line) are errors in `diag`, with the file and
// line; the result is then empty.
std::optional<JntposImport> ImportJointPositions(const std::string& deck_path,
                                                 const std::vector<JntposFrame>& frames,
                                                 const JntposImportOptions& options,
                                                 Diagnostics& diag);

}  // namespace manikin
