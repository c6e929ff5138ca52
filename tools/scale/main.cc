// manikin-scale: a parameter model scaled to a target anthropometry
// (docs/tools/manikin-scale.md, docs/theory/scaling.md).

#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "cli.h"
#include "manikin/core/check.h"
#include "manikin/core/deck_reader.h"
#include "manikin/core/deck_writer.h"
#include "manikin/scale/scale.h"

namespace {

constexpr const char* kUsage = R"(usage: manikin-scale model.par TARGET -o out_prefix [options]

Scales the parameter model's deck to a target anthropometry and writes
out_prefix_usr.xml, out_prefix_inc.xml and the report out_prefix.scale.txt / .scale.csv.

TARGET is one of
  --anthropometry FILE   the 35 dimensions (CSV dimension,value,unit[,source]); dimensions
                         not given are estimated from stature and weight
  --factors FILE         14 x 4 fixed factors (CSV part,depth,breadth,length,mass)
  --regression --sex M|F --stature S --weight W [--age A]
                         the dimensions from the public ANSUR II regression (S in m, W in kg)

options
  -o PREFIX              output prefix, e.g. models/h_ped05el (required)
  --scenario FILE        also write out_prefix_FILE: the scenario deck (e.g. models/e_ped50el.xml)
                         with the scaled model in place of the reference
  --name NAME            NAME of the scaled SYSTEM.MODEL (default: the target's or the .par's)
  --modulus-ratio E      material factor: the target's elastic moduli and strengths relative to
                         the reference's (e.g. for children); default 1, off
  --no-fit               skip the fit of the measured dimensions to their targets
  --quiet                no report on standard output
  --dimensions           print the 35 dimensions (key, name, unit, definition) as a table
  -h, --help             show this help

Exit status: 0 written; 1 bad input or a scaled deck that fails the checks (nothing is
written); 2 bad command line.
)";

std::string FileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace manikin;
  const std::string tool = "manikin-scale";
  std::string par_path, anthropometry, factors, prefix, name, sex, scenario;
  bool regression = false, no_fit = false, quiet = false, dimensions = false;
  std::optional<double> stature, weight, age, modulus;
  cli::ArgParser args(tool, kUsage);
  args.Value("--anthropometry", "a file", &anthropometry)
      .Value("--factors", "a file", &factors)
      .Flag("--regression", &regression)
      .Value("--sex", "M or F", &sex)
      .Number("--stature", "a stature [m]", &stature)
      .Number("--weight", "a weight [kg]", &weight)
      .Number("--age", "an age [years]", &age)
      .Value("-o", "an output prefix", &prefix)
      .Value("--scenario", "a scenario deck", &scenario)
      .Value("--name", "a system name", &name)
      .Number("--modulus-ratio", "a number", &modulus)
      .Flag("--no-fit", &no_fit)
      .Flag("--quiet", &quiet)
      .Flag("--dimensions", &dimensions)
      .Positional("the parameter model", &par_path);
  if (const std::optional<int> rc = args.Parse(argc, argv)) return *rc;
  const bool fit = !no_fit;
  if (dimensions) {
    std::cout << "| # | key | dimension | unit | how it is measured |\n|---|---|---|---|---|\n";
    for (const scale::DimensionDef& d : scale::Dimensions()) {
      std::cout << "| " << d.number << " | `" << d.key << "` | " << d.name << " | "
                << scale::DimensionUnit(d) << " | " << d.definition << " |\n";
    }
    return cli::kExitOk;
  }
  if (modulus && !(*modulus > 0.05 && *modulus < 20)) {
    return cli::UsageError(tool, "--modulus-ratio must lie between 0.05 and 20");
  }
  if (par_path.empty()) return cli::UsageError(tool, "a parameter model (.par) is needed");
  if (prefix.empty()) return cli::UsageError(tool, "-o PREFIX is needed");
  const int targets = !anthropometry.empty() + !factors.empty() + regression;
  if (targets != 1)
    return cli::UsageError(tool, "give exactly one of --anthropometry, --factors, --regression");
  if (regression && (sex.empty() || !stature || !weight)) {
    return cli::UsageError(tool,
                           "--regression needs --sex M|F, --stature S [m] and --weight W [kg]");
  }
  if (!regression && (!sex.empty() || stature || weight || age)) {
    return cli::UsageError(tool, "--sex, --stature, --weight and --age belong to --regression");
  }

  Diagnostics diag;
  auto finish = [&](int rc) {
    diag.SortAndUnique();
    cli::PrintDiagnostics(diag.items(), cli::Format::kText);
    if (rc != cli::kExitOk) std::cerr << tool << ": nothing written\n";
    return rc;
  };
  const std::optional<scale::ParModel> par = scale::ReadParModel(par_path, diag);
  if (!par) return finish(cli::kExitFailed);
  std::optional<scale::Target> target;
  if (!anthropometry.empty())
    target = scale::ReadTargetFile(anthropometry, diag);
  else if (!factors.empty())
    target = scale::ReadFactorFile(factors, diag);
  else
    target = scale::RegressionTarget({sex, *stature, *weight, age}, diag);
  if (!target || !scale::FillTarget(*par, *target, diag)) return finish(cli::kExitFailed);
  if (!name.empty()) target->model_name = name;
  if (modulus) target->modulus_ratio = *modulus;

  scale::ScaleOptions options;
  options.usr_name = prefix + "_usr.xml";
  options.inc_name = FileName(prefix) + "_inc.xml";
  options.fit = fit;
  std::optional<scale::ScaleResult> r = scale::ScaleModel(*par, *target, options, diag);
  if (!r) return finish(cli::kExitFailed);
  r->deck.documents[1].path = prefix + "_inc.xml";

  // The scaled pair must pass the checker (as manikin-check --strict: warnings count).
  Diagnostics check;
  CheckDeck(r->deck, check);
  if (check.error_count() + check.warning_count() > 0) {
    for (const Diagnostic& d : check.items()) {
      Diagnostic e = d;
      e.severity = Severity::kError;
      e.message = "scaled deck: " + e.message;
      diag.Add(e);
    }
    return finish(cli::kExitFailed);
  }
  std::vector<std::pair<std::string, std::string>> files = {
      {prefix + "_inc.xml", WriteDocumentToString(r->deck.documents[1])},
      {prefix + "_usr.xml", WriteDocumentToString(r->deck.documents[0])}};
  if (!scenario.empty()) {
    ReadOptions ro;
    ro.resolve_includes = false;
    const Deck sc = ReadDeck(scenario, ro, diag);
    if (diag.HasErrors()) return finish(cli::kExitFailed);
    std::optional<Document> doc =
        scale::ScaleScenario(*r, r->reference_inc, sc, FileName(prefix) + "_inc.xml", diag);
    if (!doc) return finish(cli::kExitFailed);
    doc->path = prefix + "_" + FileName(scenario);
    files.emplace_back(doc->path, WriteDocumentToString(*doc));
  }
  const std::string report = scale::ReportText(*par, *target, *r);
  const std::string csv = scale::ReportCsv(*target, *r);
  files.emplace_back(prefix + ".scale.txt", report);
  files.emplace_back(prefix + ".scale.csv", csv);
  // All of them or none: a deck without its include, or without its report, is no output.
  if (const std::string err = WriteFilesAtomically(files); !err.empty()) {
    diag.Error({prefix, 0}, err);
    return finish(cli::kExitFailed);
  }
  diag.SortAndUnique();
  cli::PrintDiagnostics(diag.items(), cli::Format::kText);
  if (!quiet) std::cout << report;
  std::cout << tool << ": wrote";
  for (size_t i = 0; i < files.size(); ++i) std::cout << (i ? ", " : " ") << files[i].first;
  std::cout << "\n";
  return cli::kExitOk;
}
