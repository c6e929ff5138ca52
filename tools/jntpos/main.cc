// manikin-jntpos: settled joint positions from a JNTPOS file into the INITIAL.JOINT_POS
// elements of an impact deck's user file (docs/tools/manikin-jntpos.md).

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include "cli.h"
#include "manikin/core/control_file.h"
#include "manikin/core/deck_writer.h"
#include "manikin/core/jntpos.h"
#include "manikin/core/jntpos_import.h"
#include "manikin/core/output_file.h"

namespace {

constexpr const char* kUsage =
    R"(usage: manikin-jntpos settle.jntpos impact_usr.xml [-o out.xml] [--time T] [--control settle.control] [--allow-missing] [-I dir]...

Writes the joint positions of one frame of a JNTPOS file (the last, or the one nearest
--time) into the matching INITIAL.JOINT_POS elements of a user file. Only the values
change; comments, order, layout and everything else stay byte for byte.

  -o FILE          write the result here (default: update impact_usr.xml in place)
  --time T         the frame nearest T [s] instead of the last
  --control FILE   also write the controllers' activation levels of FILE (the frame nearest
                   the imported time) into the matching SIGNAL.CONSTANT VALUEs
  --allow-missing  write even when joints are missing or their degrees of freedom differ
  -I DIR           also look for INCLUDE files in DIR (repeatable)
  -h, --help       show this help

Values outside a RANGE_OF_MOTION of the deck are reported as warnings.

Exit status: 0 written; 1 a file could not be read, or joints (or control signals) are
missing or differ (nothing is written unless --allow-missing); 2 bad command line.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace manikin;
  const std::string tool = "manikin-jntpos";
  std::string jntpos_path, deck_path, out_path, control_path;
  bool allow_missing = false;
  JntposImportOptions options;
  cli::ArgParser args(tool, kUsage);
  args.Value("-o", "a file", &out_path)
      .Number("--time", "a time in seconds", &options.time)
      .Value("--control", "a controller-state file", &control_path)
      .Flag("--allow-missing", &allow_missing)
      .Repeated("-I", "a directory", &options.include_dirs, /*joinable=*/true)
      .Positional("the JNTPOS file", &jntpos_path)
      .Positional("the user file", &deck_path);
  if (const std::optional<int> rc = args.Parse(argc, argv)) return *rc;
  if (jntpos_path.empty() || deck_path.empty())
    return cli::UsageError(tool, "a JNTPOS file and a user file are needed");

  const ReadResult<std::vector<JntposFrame>> frames = ReadJntpos(jntpos_path);
  for (const std::string& w : frames.warnings()) std::cerr << w << "\n";
  if (!frames.ok()) {
    std::cerr << frames.error() << "\n";
    return cli::kExitFailed;
  }
  ReadResult<std::vector<ControlFrame>> control;
  if (!control_path.empty()) {
    control = ReadControlFile(control_path);
    for (const std::string& w : control.warnings()) std::cerr << w << "\n";
    if (!control.ok()) {
      std::cerr << control.error() << "\n" << tool << ": nothing written\n";
      return cli::kExitFailed;
    }
    options.control = &*control.value;
    options.control_file = control_path;
  }
  Diagnostics diag;
  const std::optional<JntposImport> r =
      ImportJointPositions(deck_path, *frames.value, options, diag);
  diag.SortAndUnique();
  cli::PrintDiagnostics(diag.items(), cli::Format::kText);
  if (!r) return cli::kExitFailed;
  for (const std::string& j : r->missing)
    std::cerr << tool << ": " << deck_path << ": joint " << j << " is not in " << jntpos_path
              << "\n";
  for (const std::string& j : r->dof_differs)
    std::cerr << tool << ": " << deck_path << ": " << j << "\n";
  for (const std::string& w : r->outside_range) std::cerr << tool << ": warning: " << w << "\n";
  for (const std::string& s : r->control_missing) {
    std::cerr << tool << ": " << deck_path << ": SIGNAL.CONSTANT " << s << " is not in "
              << control_path << "\n";
  }
  for (const std::string& s : r->control_unused) {
    std::cerr << tool << ": " << control_path << ": signal " << s << " has no SIGNAL.CONSTANT in "
              << deck_path << "\n";
  }
  const bool mismatch = !r->missing.empty() || !r->dof_differs.empty() ||
                        !r->control_missing.empty() || !r->control_unused.empty();
  if (mismatch && !allow_missing) {
    std::cerr << tool << ": nothing written: " << r->missing.size() << " joint(s) missing, "
              << r->dof_differs.size() << " differing";
    if (!control_path.empty()) {
      std::cerr << ", " << r->control_missing.size() + r->control_unused.size()
                << " control signal(s) unmatched";
    }
    std::cerr << " (is the file from another model? --allow-missing writes the others)\n";
    return cli::kExitFailed;
  }
  const std::string target = out_path.empty() ? deck_path : out_path;
  if (const std::string err = WriteFileAtomically(target, r->text); !err.empty()) {
    std::cerr << tool << ": " << err << "\n";
    return cli::kExitFailed;
  }
  std::cout << tool << ": frame t = " << FormatRoundTrip(r->frame_time) << " s of " << jntpos_path
            << ": " << r->updated << " INITIAL.JOINT_POS written to " << target << "; "
            << r->not_positioned.size() << " joints of the frame have no INITIAL.JOINT_POS there";
  if (!control_path.empty()) {
    std::cout << "; " << r->control_updated
              << " SIGNAL.CONSTANT from t = " << FormatRoundTrip(r->control_time) << " s of "
              << control_path;
  }
  std::cout << "\n";
  return cli::kExitOk;
}
