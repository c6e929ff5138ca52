// manikin-check: validates a deck and everything it includes (docs/tools/manikin-check.md).

#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include "cli.h"
#include "manikin/sim/compile.h"
#include "manikin/sim/summary.h"

namespace {

constexpr const char* kUsage =
    R"(usage: manikin-check deck.xml [--strict] [--format text|json] [--summary] [-I dir]...

Validates a Manikin/MADYMO-XML deck and every file it includes and reports every
problem found, as 'file:line: error|warning: message' on stderr, sorted by file
and line (or as a JSON array on stdout with --format json). It runs the checks of
the deck language and then manikin-sim's compile step, so that a deck it passes
is one manikin-sim runs, and a deck manikin-sim refuses gets the same errors here.

  --strict         treat warnings as errors
  --format FMT     text (default) or json
  --summary        when the deck has no errors, also print a summary of the compiled model on
                   stdout: each body's mass, centre of gravity and principal moments of inertia
                   in the initial posture, each system's total mass and centre of gravity, the
                   joints and their degrees of freedom, the contacts and their pair counts
  -I DIR           also look for INCLUDE files in DIR (repeatable)
  -h, --help       show this help

Exit status: 0 no errors, 1 errors (or warnings with --strict), 2 bad command line.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace manikin;
  const std::string tool = "manikin-check";
  std::string deck, format_name;
  bool strict = false, summary = false;
  cli::Format format = cli::Format::kText;
  ReadOptions options;
  cli::ArgParser args(tool, kUsage);
  args.Flag("--strict", &strict)
      .Flag("--summary", &summary)
      .Value("--format", "a value (text or json)", &format_name)
      .Repeated("-I", "a directory", &options.include_dirs, /*joinable=*/true)
      .Positional("the deck", &deck);
  if (const std::optional<int> rc = args.Parse(argc, argv)) return *rc;
  if (summary && format_name == "json") {
    return cli::UsageError(tool,
                           "--summary prints a text table; it does not combine with --format json");
  }
  if (format_name == "json") {
    format = cli::Format::kJson;
  } else if (!format_name.empty() && format_name != "text") {
    return cli::UsageError(tool, "unknown --format '" + format_name + "' (use text or json)");
  }
  if (deck.empty()) return cli::UsageError(tool, "no deck given");

  try {
    // The checks of the deck language and then the solver's compile step (everything of
    // manikin-sim but the time integration), so that every deck manikin-sim refuses is
    // refused here with the same diagnostics (docs/tools/manikin-check.md).
    Diagnostics diag;
    const std::optional<sim::Model> model = sim::CompileDeckFile(deck, options, diag);
    cli::PrintDiagnostics(diag.items(), format);
    const bool failed = !model || diag.HasErrors() || (strict && diag.warning_count() > 0);
    if (format == cli::Format::kText) {
      std::cerr << deck << ": " << diag.error_count() << " error"
                << (diag.error_count() == 1 ? "" : "s") << ", " << diag.warning_count()
                << " warning" << (diag.warning_count() == 1 ? "" : "s") << (failed ? "" : " - ok")
                << "\n";
    }
    if (failed || !summary) return failed ? cli::kExitFailed : cli::kExitOk;
    // The summary is of the compiled model, as manikin-sim would run it.
    std::cout << FormatModelSummary(CalcModelSummary(*model));
    return cli::kExitOk;
  } catch (const std::exception& e) {
    std::cerr << tool << ": internal error: " << e.what() << "\n";
    return cli::kExitFailed;
  }
}
