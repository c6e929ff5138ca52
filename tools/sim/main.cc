// manikin-sim: checks, compiles and runs a deck (docs/tools/manikin-sim.md).

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>

#include "cli.h"
#include "manikin/core/output_file.h"
#include "manikin/sim/compile.h"
#include "manikin/sim/run.h"

namespace {

constexpr const char* kUsage =
    R"(usage: manikin-sim deck.xml [-o run_dir] [--end T] [--quiet] [--dry-run] [-I dir]...

Checks, compiles and runs a Manikin/MADYMO-XML deck. Writes the deck's time
histories (<name>.<family>.csv), the joint positions (<name>.jntpos), the
kinematics for manikin-render (<name>.kin.h5), every contact pair's initial
distance (<name>.contact_init.csv) and the run log (<name>.log) into the run
directory. Warnings of the run (a contact that starts too deep, the energy
balance off) are printed on stderr when it ends.

  -o DIR        run directory (default: the deck's name in the current directory)
  --end T       end time [s], instead of the deck's TIME_END
  --quiet       no progress and no log on stdout (the log file is still written)
  --dry-run     check and compile the deck, report its diagnostics (those manikin-check
                reports) and stop before the run; writes nothing
  -I DIR        also look for INCLUDE files in DIR (repeatable)
  -h, --help    show this help

Exit status: 0 the run completed (--dry-run: the deck would run); 1 the deck was rejected or the run stopped
(instability, interruption; all output up to then is written); 2 bad command line.
Ctrl-C stops the run cleanly.
)";

std::atomic<bool> g_interrupt{false};

extern "C" void OnSignal(int) { g_interrupt.store(true); }

}  // namespace

int main(int argc, char** argv) {
  using namespace manikin;
  const std::string tool = "manikin-sim";
  std::string deck, run_dir;
  std::optional<double> end_time;
  bool quiet = false, dry_run = false;
  ReadOptions options;
  cli::ArgParser args(tool, kUsage);
  args.Flag("-q,--quiet", &quiet)
      .Flag("--dry-run", &dry_run)
      .Value("-o", "a directory", &run_dir)
      .Number("--end", "a time in seconds", &end_time)
      .Repeated("-I", "a directory", &options.include_dirs, /*joinable=*/true)
      .Positional("the deck", &deck);
  if (const std::optional<int> rc = args.Parse(argc, argv)) return *rc;
  if (end_time && (!(*end_time >= 0) || *end_time > 1e6)) {
    return cli::UsageError(
        tool, "--end '" + FormatRoundTrip(*end_time) + "' is not a time in seconds (0 to 1e6)");
  }
  if (deck.empty()) return cli::UsageError(tool, "no deck given");

  try {
    Diagnostics diag;
    const std::optional<sim::Model> model = sim::CompileDeckFile(deck, options, diag);
    cli::PrintDiagnostics(diag.items(), cli::Format::kText);
    if (!model) {
      std::cerr << deck << ": " << diag.error_count() << " error"
                << (diag.error_count() == 1 ? "" : "s") << " - not run\n";
      return cli::kExitFailed;
    }
    if (dry_run) {
      std::cerr << deck << ": 0 errors, " << diag.warning_count() << " warning"
                << (diag.warning_count() == 1 ? "" : "s") << " - would run\n";
      return cli::kExitOk;
    }
    if (model->time_end <= model->time_start && !end_time) {
      std::cerr << deck << ": TIME_END is not after TIME_START - nothing to run\n";
      return cli::kExitFailed;
    }
    if (run_dir.empty()) run_dir = model->run_name;  // the deck's stem
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    sim::RunOptions run;
    run.run_dir = run_dir;
    run.deck_path = deck;
    run.end_time = end_time;
    run.interrupt = &g_interrupt;
    for (const Diagnostic& d : diag.items()) run.remarks.push_back(FormatDiagnostic(d));
    const bool tty = isatty(STDERR_FILENO);
    if (!quiet) {
      // The decile lives in the closure: the callback runs after this block has closed.
      run.progress = [tty, last_decile = 0](double t, double t_end, long steps,
                                            double wall) mutable {
        const double span = t_end > 0 ? t_end : 1.0;
        const double frac = std::min(1.0, std::max(0.0, t / span));
        const double rate = wall > 0 ? steps / wall : 0.0;
        const double eta = frac > 0 ? wall * (1 - frac) / frac : 0.0;
        if (tty) {
          const int width = 30, filled = static_cast<int>(frac * width);
          std::fprintf(stderr, "\r[%-*s] t = %.4f s  %.0f steps/s  ETA %.0f s ", width,
                       std::string(filled, '#').c_str(), t, rate, eta);
        } else if (static_cast<int>(frac * 10) > last_decile) {
          last_decile = static_cast<int>(frac * 10);
          std::fprintf(stderr, "progress: t = %.4f s (%d %%), %.0f steps/s, ETA %.0f s\n", t,
                       last_decile * 10, rate, eta);
        }
      };
    }
    std::ostringstream sink;
    const sim::RunSummary summary =
        sim::RunSimulation(*model, run, quiet ? static_cast<std::ostream&>(sink) : std::cout);
    if (!quiet && tty) std::fprintf(stderr, "\n");
    // The run's own warnings (a contact that starts too deep, the energy balance off).
    cli::PrintDiagnostics(summary.warnings, cli::Format::kText);
    if (!summary.completed) {
      std::cerr << deck << ": run stopped: " << summary.stop_reason << "\n";
      return cli::kExitFailed;
    }
    return cli::kExitOk;
  } catch (const std::exception& e) {
    std::cerr << tool << ": internal error: " << e.what() << "\n";
    return cli::kExitFailed;
  }
}
