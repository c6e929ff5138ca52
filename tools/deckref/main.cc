// manikin-deckref: writes docs/deck-reference.md (generated from the schema table) and
// models/joint_types.json (generated from the joint table, for the Python generators).

#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "cli.h"
#include "manikin/core/deck_writer.h"
#include "manikin/core/joint_types.h"
#include "manikin/core/schema.h"

namespace {

constexpr const char* kUsage = R"(usage: manikin-deckref [--joint-types FILE] [output.md]

Writes the deck reference (every element and attribute of the schema table: type, unit,
default, range, meaning) as Markdown to output.md, or to standard output when no file is
given. `make docs` writes docs/deck-reference.md with it.

  --joint-types FILE  also write the joint table (joint types, primitives, degrees of
                      freedom) as JSON to FILE: models/joint_types.json, which the
                      Python model generators read (alone, without output.md,
                      only the JSON is written)
  -h, --help          show this help

Exit status: 0 written; 1 the file could not be written; 2 bad command line.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace manikin;
  const std::string tool = "manikin-deckref";
  std::string out_path, joint_types_path;
  cli::ArgParser args(tool, kUsage);
  args.Value("--joint-types", "FILE", &joint_types_path);
  args.Positional("the output file", &out_path);
  if (const std::optional<int> rc = args.Parse(argc, argv)) return *rc;
  if (!joint_types_path.empty()) {
    std::ostringstream js;
    WriteJointTypesJson(js);
    if (const std::string err = WriteFileAtomically(joint_types_path, js.str()); !err.empty()) {
      std::cerr << tool << ": " << err << "\n";
      return cli::kExitFailed;
    }
    if (out_path.empty()) return cli::kExitOk;  // only the joint table was asked for
  }
  std::ostringstream ss;
  WriteDeckReference(ss);
  if (out_path.empty()) {
    std::cout << ss.str();
    return cli::kExitOk;
  }
  if (const std::string err = WriteFileAtomically(out_path, ss.str()); !err.empty()) {
    std::cerr << tool << ": " << err << "\n";
    return cli::kExitFailed;
  }
  return cli::kExitOk;
}
