#pragma once
// Controller states: the activation levels of an active model's controllers at each output
// time (docs/file-formats.md, "Controller state"), so that an impact run can start its
// controllers where a settling run left them (seed 3.3.2 step 3, 3.3.6). manikin-jntpos
// --control writes a frame into the SIGNAL.CONSTANT elements of the impact deck.
//
//   # manikin control 1
//   frame time=0.5 signals=2
//   /Occ/Neck_cs/NeckFlex_act 0.0125
//   /Occ/Neck_cs/NeckExt_act 0.003
//
// Each line names the SIGNAL.CONSTANT (full path) and its value. As for JNTPOS, a last
// frame that the writer did not finish is dropped with a warning.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "manikin/core/read_result.h"

namespace manikin {

struct ControlFrame {
  double time = 0;                                      // [s]
  std::vector<std::pair<std::string, double>> signals;  // full path -> value, each path once
};

ReadResult<std::vector<ControlFrame>> ReadControlFile(const std::string& path);
ReadResult<std::vector<ControlFrame>> ReadControlText(std::string_view text,
                                                      const std::string& file_name);

}  // namespace manikin
