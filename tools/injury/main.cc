// manikin-injury: injury criteria from a time-history file that need not come from a
// Manikin run (docs/tools/manikin-injury.md). The criteria are those manikin-sim
// evaluates for INJURY.* elements, through the same code (manikin/injury/injury.h).

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "manikin/core/output_file.h"
#include "manikin/core/time_history.h"
#include "manikin/injury/criteria.h"
#include "manikin/injury/filter.h"
#include "manikin/injury/injury.h"

namespace {

using namespace manikin;
using namespace manikin::injury;

constexpr const char* kUsage = R"(usage: manikin-injury FILE --criterion LIST [inputs] [options]

Computes injury criteria from the signals of FILE: a Manikin time history, or any CSV
with a header row of column names (an optional second row of units), the time in the
first column (or --time NAME) and one row per sample. Prints the PEAK table (or, with
--csv, the PEAK CSV) and writes the PEAK and INJURY files with -o.

criteria (comma-separated):
  HIC15 HIC36 HIC      head injury criterion, 15 ms, 36 ms or --window S      --acc
  CON3MS CUM3MS        3 ms criteria, contiguous and cumulative [g]            --acc
  VC                   viscous criterion [m/s] (needs --chest-depth)           --deflection
  CTI                  combined thoracic index                                 --acc --deflection
  NTE NTF NCE NCF NIJ  Nij per load case, NIJ for all four                     --force --moment
  NFA NEA NFP NEP NKM  Nkm per load case, NKM for all four                     --force --moment
  FNIC-TENSION FNIC-SHEAR FNIC-BENDING   neck loads against the R94 limits     --force --moment
  FFC                  femur force criterion: peak axial compression [N]       --force
  NIC                  neck injury criterion, rear impact [m^2/s^2]            --t1 --head
  PEAK                 largest magnitude of a signal                           --signal

inputs (column names, "#N" for the N-th data column; a Manikin column is SIGNAL:COMPONENT):
  --acc X,Y,Z | R      acceleration: three components (resultant taken after filtering)
                       or one resultant column
  --deflection COL     chest deflection, compression positive (relative to its first sample)
  --force FX,FY,FZ     load-cell forces, "-" for a component the file does not have;
  --moment MX,MY,MZ    signs: Fz > 0 tension, My > 0 flexion, Fx > 0 head forward
  --t1 COL --head COL  x accelerations of T1 and of the head (NIC)
  --signal COL         any signal (PEAK)

options:
  --filter CFC         CFC60|CFC180|CFC600|CFC1000|NONE for every input (default NONE)
  --moment-filter CFC  another class for the moments (J211: CFC600 for neck moments)
  --iso-6487           the ISO 6487 filter design constant instead of SAE J211's
  --padding S          length of the reflected ends before filtering [s] (default 0.01)
  --time NAME          the time column of a plain CSV (default: the first)
  --time-unit s|ms     (default s)
  --acc-unit m/s^2|g|mm/ms^2   --length-unit m|mm   --force-unit N|kN
  --moment-unit N*m|N*mm|kN*m  (defaults: SI)
                       A units row in the file (s, ms, g, m/s^2, mm, kN, N*m, N*mm, ...) is
                       used for each column; a unit option that contradicts it is an error,
                       as is a unit the tool does not know in a column it reads.
  --window S           HIC window [s]              --chest-depth M   VC chest depth [m]
  --scale F            VC scale factor (1)          --deform-const F  VC factor on the depth (1)
  --intercepts NAME    Nij/Nkm/CTI intercept row    --condyle-offset M  (Nij, Nkm, FNIC)
  --limit-curve NAME   FNIC/FFC limit curve (default: R94's for the load)
  --t-end S            NIC evaluated up to S        --length M         NIC length (0.2)
  --csv                print the PEAK CSV instead of the table
  -o PREFIX            write PREFIX.peak, PREFIX.peak.csv and PREFIX.injury.csv (the
                       criteria's time histories; the folder is created)
  -h, --help           show this help

Exit status: 0 every criterion was computed; 1 a file or a criterion failed (the others
are still printed); 2 bad command line.
)";

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(s);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

struct Options {
  std::string file, time_column, output;
  std::vector<std::string> criteria;
  std::map<std::string, std::string> inputs;  // --acc, --force, ...
  std::string filter = "NONE", moment_filter;
  bool iso = false, csv = false;
  double padding = 0.01;
  std::map<std::string, std::string> units;  // --time-unit, --acc-unit, ...
  std::optional<double> window, chest_depth, scale, deform_const, condyle_offset, t_end, length;
  std::string intercepts, limit_curve;
};

// The quantity and the unit option of each input option (a --signal column has none).
struct InputKind {
  const char* option;
  std::optional<Quantity> quantity;
  const char* unit_option;
};
constexpr InputKind kInputKinds[] = {{"--acc", Quantity::kAcceleration, "--acc-unit"},
                                     {"--t1", Quantity::kAcceleration, "--acc-unit"},
                                     {"--head", Quantity::kAcceleration, "--acc-unit"},
                                     {"--deflection", Quantity::kLength, "--length-unit"},
                                     {"--force", Quantity::kForce, "--force-unit"},
                                     {"--moment", Quantity::kMoment, "--moment-unit"},
                                     {"--signal", std::nullopt, ""}};

// The unit options and the quantity each gives the unit of.
constexpr std::pair<const char*, Quantity> kUnitOptions[] = {
    {"--time-unit", Quantity::kTime},
    {"--acc-unit", Quantity::kAcceleration},
    {"--length-unit", Quantity::kLength},
    {"--force-unit", Quantity::kForce},
    {"--moment-unit", Quantity::kMoment}};

// The criteria the tool computes (the command-line names; see Build).
const std::vector<std::string>& KnownCriteria() {
  static const std::vector<std::string> k = {
      "HIC15", "HIC36",        "HIC",        "CON3MS",       "CUM3MS", "VC",  "CTI", "NIJ",
      "NTE",   "NTF",          "NCE",        "NCF",          "NKM",    "NFA", "NEA", "NFP",
      "NEP",   "FNIC-TENSION", "FNIC-SHEAR", "FNIC-BENDING", "FFC",    "NIC", "PEAK"};
  return k;
}

const std::string& OptionUnit(const Options& o, const std::string& unit_option) {
  static const std::string kNone;
  const auto it = o.units.find(unit_option);
  return it == o.units.end() ? kNone : it->second;
}

// One input signal from columns, each converted to SI by its own unit (the units row of the
// file, else the --*-unit option): components filtered, then the resultant of three.
// `sign` -1 turns a deflection into the approach EvaluateInjury reads.
// A problem in the input file, reported already as a diagnostic in the caller's Diagnostics.
struct FileProblem {};

// The column `name` of the file (a command-line problem when there is none).
size_t Column(const SignalTable& table, const std::string& name) {
  if (const std::optional<size_t> c = table.FindColumn(name)) return *c;
  throw std::invalid_argument(table.path + ": no column '" + name +
                              "' (columns: " + table.ColumnList() + ")");
}

// The factor to SI of a column (ColumnUnitFactor); a unit the file gets wrong is a FileProblem.
double UnitFactor(const SignalTable& table, size_t column, Quantity q, const std::string& option,
                  const std::string& option_unit, Diagnostics& diag) {
  const std::optional<double> f = ColumnUnitFactor(table, column, q, option, option_unit, diag);
  if (!f) throw FileProblem{};
  return *f;
}

InjurySignal MakeSignal(const SignalTable& table, const Options& o, const std::string& option,
                        double sign, const std::string& filter, size_t need, Diagnostics& diag) {
  const auto it = o.inputs.find(option);
  if (it == o.inputs.end()) throw std::invalid_argument("this criterion needs " + option);
  const InputKind& kind = *std::find_if(std::begin(kInputKinds), std::end(kInputKinds),
                                        [&](const InputKind& k) { return option == k.option; });
  const std::vector<std::string> names = SplitList(it->second);
  if (need == 1 && names.size() != 1) throw std::invalid_argument(option + " takes one column");
  if (need == 3 && names.size() != 3)
    throw std::invalid_argument(option + " takes three columns (X,Y,Z; \"-\" for none)");
  if (need == 0 && names.size() != 1 && names.size() != 3) {
    throw std::invalid_argument(option + " takes one resultant column or three components");
  }
  const int cfc = CfcClassOf(filter);
  if (cfc < 0)
    throw std::invalid_argument("filter '" + filter +
                                "' is not CFC60, CFC180, CFC600, CFC1000 or NONE");
  std::vector<ChannelFilter> channels;
  std::vector<std::vector<double>> raw;
  static const char* kComp[4] = {"X", "Y", "Z", "R"};
  for (size_t k = 0; k < names.size(); ++k) {
    ChannelFilter c;
    c.column = {it->second, names.size() == 3 ? kComp[k] : "R", "", filter};
    c.cfc = cfc;
    channels.push_back(c);
    if (names[k] == "-") {
      raw.emplace_back(table.time.size(), 0.0);
    } else {
      const size_t column = Column(table, names[k]);
      const double factor =
          sign * (kind.quantity ? UnitFactor(table, column, *kind.quantity, kind.unit_option,
                                             OptionUnit(o, kind.unit_option), diag)
                                : 1.0);
      const std::vector<double>& x = table.columns[column];
      raw.emplace_back(x.size());
      for (size_t i = 0; i < x.size(); ++i) raw.back()[i] = factor * x[i];
    }
  }
  if (names.size() == 3) {
    ChannelFilter r = channels.back();
    r.column.component = "R";
    r.resultant_of_previous = true;
    channels.push_back(r);
    raw.emplace_back(table.time.size(), 0.0);
  }
  InjurySignal s{it->second, filter, "", {}, {}};
  const double tf = UnitFactor(table, static_cast<size_t>(-1), Quantity::kTime, "--time-unit",
                               OptionUnit(o, "--time-unit"), diag);
  for (double t : table.time) s.time.push_back(tf * t);
  CfcFilterOptions fo;
  fo.padding_time = o.padding;
  if (o.iso) fo.design_constant = kCfcDesignConstantIso6487;
  s.channels = FilterChannels(channels, raw, s.time, fo);
  return s;
}

// The Injury descriptions and the signals of one command-line criterion (NIJ, NKM: four).
std::vector<std::pair<Criterion, std::vector<InjurySignal>>> Build(const std::string& criterion,
                                                                   const SignalTable& table,
                                                                   const Options& o,
                                                                   Diagnostics& diag) {
  auto acc = [&](size_t need) { return MakeSignal(table, o, "--acc", 1.0, o.filter, need, diag); };
  auto distance = [&] {
    // EvaluateInjury takes the deflection as the approach of two points: D = d(0) - d(t).
    InjurySignal s = MakeSignal(table, o, "--deflection", -1.0, o.filter, 1, diag);
    s.channels.resize(1);
    return s;
  };
  auto force = [&] { return MakeSignal(table, o, "--force", 1.0, o.filter, 3, diag); };
  auto moment = [&] {
    return MakeSignal(table, o, "--moment", 1.0,
                      o.moment_filter.empty() ? o.filter : o.moment_filter, 3, diag);
  };
  Criterion inj;
  inj.name = criterion;
  std::vector<std::pair<Criterion, std::vector<InjurySignal>>> out;
  auto add = [&](InjuryKind kind, const char* element, std::vector<InjurySignal> in) {
    Criterion one = inj;
    one.kind = kind;
    one.element = element;
    ResolveTableKey(one);  // the default row, and a clear error for an unknown one
    out.emplace_back(std::move(one), std::move(in));
  };
  if (o.condyle_offset) inj.condyle_offset = *o.condyle_offset;
  if (criterion == "HIC15" || criterion == "HIC36" || criterion == "HIC") {
    inj.window = criterion == "HIC15"   ? 0.015
                 : criterion == "HIC36" ? 0.036
                                        : o.window.value_or(0.036);
    add(InjuryKind::kHic, "INJURY.HIC", {acc(0)});
  } else if (criterion == "CON3MS") {
    add(InjuryKind::kContiguous3ms, "INJURY.CONTIGUOUS_3MS", {acc(0)});
  } else if (criterion == "CUM3MS") {
    add(InjuryKind::kCumulative3ms, "INJURY.CUMULATIVE_3MS", {acc(0)});
  } else if (criterion == "VC") {
    if (!o.chest_depth) throw std::invalid_argument("VC needs --chest-depth");
    inj.chest_depth = *o.chest_depth;
    inj.scale = o.scale.value_or(1.0);
    inj.deform_const = o.deform_const.value_or(1.0);
    add(InjuryKind::kVc, "INJURY.VC", {distance()});
  } else if (criterion == "CTI") {
    inj.table_key = o.intercepts;
    add(InjuryKind::kCti, "INJURY.CTI", {acc(0), distance()});
  } else if (criterion == "NIJ" || criterion == "NTE" || criterion == "NTF" || criterion == "NCE" ||
             criterion == "NCF" || criterion == "NKM" || criterion == "NFA" || criterion == "NEA" ||
             criterion == "NFP" || criterion == "NEP") {
    const bool nij = criterion == "NIJ" || criterion[1] == 'T' || criterion[1] == 'C';
    inj.table_key = o.intercepts;
    const std::vector<InjurySignal> in = {force(), moment()};
    const std::vector<std::string> cases =
        criterion == "NIJ"   ? std::vector<std::string>{"NTE", "NTF", "NCE", "NCF"}
        : criterion == "NKM" ? std::vector<std::string>{"NFA", "NEA", "NFP", "NEP"}
                             : std::vector<std::string>{criterion};
    for (const std::string& c : cases) {
      inj.option = c;
      inj.name = c;
      add(nij ? InjuryKind::kNij : InjuryKind::kNkm, nij ? "INJURY.NIJ" : "INJURY.NKM", in);
    }
  } else if (criterion.rfind("FNIC-", 0) == 0) {
    inj.option = criterion.substr(5);
    if (inj.option != "TENSION" && inj.option != "SHEAR" && inj.option != "BENDING") {
      throw std::invalid_argument("unknown criterion '" + criterion + "'");
    }
    inj.table_key = o.limit_curve;
    add(InjuryKind::kFnic, "INJURY.FNIC", {force(), moment()});
  } else if (criterion == "FFC") {
    inj.table_key = o.limit_curve;
    add(InjuryKind::kFfc, "INJURY.FFC", {force()});
  } else if (criterion == "NIC") {
    inj.time_end = o.t_end.value_or(0.0);
    inj.length = o.length.value_or(0.2);
    add(InjuryKind::kNic, "INJURY.NIC",
        {MakeSignal(table, o, "--t1", 1.0, o.filter, 1, diag),
         MakeSignal(table, o, "--head", 1.0, o.filter, 1, diag)});
  } else if (criterion == "PEAK") {
    inj.component = 0;
    const auto it = o.inputs.find("--signal");
    InjurySignal s = MakeSignal(table, o, "--signal", 1.0, o.filter, 1, diag);
    if (it != o.inputs.end()) s.unit = table.units[Column(table, it->second)];
    add(InjuryKind::kLoadCell, "PEAK", {s});
  } else {
    throw std::invalid_argument("unknown criterion '" + criterion + "' (see --help)");
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string tool = "manikin-injury";
  Options o;
  std::vector<std::string> criteria_lists;
  std::optional<double> padding;
  std::string filter, moment_filter;
  cli::ArgParser args(tool, kUsage);
  args.Repeated("-c,--criterion", "a list of criteria", &criteria_lists)
      .Flag("--csv", &o.csv)
      .Flag("--iso-6487", &o.iso)
      .Value("--filter", "CFC60, CFC180, CFC600, CFC1000 or NONE", &filter)
      .Value("--moment-filter", "CFC60, CFC180, CFC600, CFC1000 or NONE", &moment_filter)
      .Number("--padding", "a time >= 0 [s]", &padding)
      .Value("--time", "a column name", &o.time_column)
      .Value("--intercepts", "a name", &o.intercepts)
      .Value("--limit-curve", "a name", &o.limit_curve)
      .Value("-o", "a file prefix", &o.output)
      .Positional("the input file", &o.file);
  for (const InputKind& k : kInputKinds) args.Value(k.option, "column names", &o.inputs[k.option]);
  for (const auto& [option, quantity] : kUnitOptions)
    args.Value(option, "a unit", &o.units[option]);
  static const std::map<std::string, std::optional<double> Options::*> kNumbers = {
      {"--window", &Options::window},
      {"--chest-depth", &Options::chest_depth},
      {"--scale", &Options::scale},
      {"--deform-const", &Options::deform_const},
      {"--condyle-offset", &Options::condyle_offset},
      {"--t-end", &Options::t_end},
      {"--length", &Options::length}};
  for (const auto& [name, member] : kNumbers) args.Number(name, "a number", &(o.*member));
  if (const std::optional<int> rc = args.Parse(argc, argv)) return *rc;

  // What the command line says on its own: every value known before the file is read.
  for (auto it = o.inputs.begin(); it != o.inputs.end();) {
    if (!args.Given(it->first)) {
      it = o.inputs.erase(it);
    } else if (it->second.empty()) {
      return cli::UsageError(tool, it->first + " needs column names");
    } else {
      ++it;
    }
  }
  for (const auto& [option, quantity] : kUnitOptions) {
    if (!args.Given(option)) {
      o.units.erase(option);
    } else if (!UnitFactorToSi(quantity, o.units[option])) {
      return cli::UsageError(tool, std::string(option) + " '" + o.units[option] +
                                       "' is not a unit it knows (" + KnownUnits(quantity) + ")");
    }
  }
  for (const auto& [name, member] : kNumbers) {
    const std::optional<double>& v = o.*member;
    if (v && name != "--condyle-offset" && !(*v > 0))
      return cli::UsageError(tool, name + " must be > 0");
  }
  if (padding) {
    if (*padding < 0) return cli::UsageError(tool, "--padding needs a time >= 0 [s]");
    o.padding = *padding;
  }
  for (const auto& [option, value] :
       {std::pair{"--filter", &filter}, std::pair{"--moment-filter", &moment_filter}}) {
    if (args.Given(option) && CfcClassOf(*value) < 0) {
      return cli::UsageError(tool, std::string(option) + " '" + *value +
                                       "': use CFC60, CFC180, CFC600, CFC1000 or NONE");
    }
  }
  if (!filter.empty()) o.filter = filter;
  o.moment_filter = moment_filter;
  for (const std::string& list : criteria_lists) {
    for (const std::string& c : SplitList(list)) {
      const std::vector<std::string>& known = KnownCriteria();
      if (std::find(known.begin(), known.end(), c) == known.end()) {
        std::string all;
        for (const std::string& k : known) all += (all.empty() ? "" : " ") + k;
        return cli::UsageError(tool, "unknown criterion '" + c + "' (" + all + ")");
      }
      o.criteria.push_back(c);
    }
  }
  if (o.file.empty()) return cli::UsageError(tool, "no input file given");
  if (o.criteria.empty()) return cli::UsageError(tool, "no --criterion given");

  // Problems in the file are diagnostics in compiler form (file:line:column: error: ...).
  Diagnostics diag;
  auto print = [&] {
    for (const Diagnostic& d : diag.items()) std::cerr << FormatDiagnostic(d) << "\n";
    diag = Diagnostics();
  };
  const std::optional<SignalTable> read = ReadSignalTable(o.file, diag, o.time_column);
  if (!read) {
    print();
    return cli::kExitFailed;
  }
  const SignalTable& table = *read;
  std::vector<PeakValue> peaks;
  TimeHistory histories;
  int failed = 0;
  for (const std::string& criterion : o.criteria) {
    try {
      for (auto& [inj, signals] : Build(criterion, table, o, diag)) {
        InjuryOutcome out = EvaluateInjury(inj, signals);
        if (histories.time.empty()) histories.time = out.time;
        for (size_t c = 0; c < out.columns.size(); ++c) {
          histories.columns.push_back(out.columns[c]);
          histories.values.push_back(out.time == histories.time
                                         ? out.histories[c]
                                         : Resample(out.time, out.histories[c], histories.time));
        }
        peaks.push_back(out.peak);
      }
    } catch (const std::invalid_argument& e) {
      std::cerr << tool << ": " << o.file << ": " << criterion << ": " << e.what() << "\n";
      ++failed;
    } catch (const FileProblem&) {
      print();
      ++failed;
    }
  }
  const std::string title = o.file + ", " + std::to_string(table.time.size()) + " samples";
  std::cout << (o.csv ? FormatPeakCsv(title, peaks) : FormatPeakText(title, peaks));
  if (!o.output.empty() && !peaks.empty()) {
    // The prefix's folder is made as manikin-sim makes its run directory.
    namespace fs = std::filesystem;
    const fs::path folder = fs::path(o.output).parent_path();
    std::error_code ec;
    if (!folder.empty() && !fs::is_directory(folder, ec) && !fs::create_directories(folder, ec)) {
      std::cerr << tool << ": cannot create the folder '" << folder.string() << "' of -o "
                << o.output << ": " << (ec ? ec.message() : "it exists and is not a folder")
                << "\n";
      return cli::kExitFailed;
    }
    // The INJURY file first: when the PEAK files then fail, it is removed again (all or none).
    const std::string injury_csv = o.output + ".injury.csv";
    std::string err = histories.columns.empty() ? "" : WriteTimeHistory(injury_csv, histories);
    if (err.empty()) {
      err = WritePeakFiles(o.output + ".peak", o.output + ".peak.csv", title, peaks);
      if (!err.empty()) fs::remove(injury_csv, ec);
    }
    if (!err.empty()) {
      std::cerr << tool << ": " << err << "\n";
      return cli::kExitFailed;
    }
  }
  return failed ? cli::kExitFailed : cli::kExitOk;
}
