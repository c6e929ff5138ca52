// Filtering of recorded channels, the INJURY.* criteria and the PEAK file (injury.h).

#include "manikin/injury/injury.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "manikin/core/deck_writer.h"
#include "manikin/core/output_file.h"
#include "manikin/injury/criteria.h"

namespace manikin::injury {

namespace {

// The interval of a uniform grid; throws naming `what` when the grid is not uniform.
double GridInterval(const std::string& what, std::span<const double> t) {
  if (t.size() < 2) return 0.0;
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (size_t i = 1; i < t.size(); ++i) {
    if (!(std::abs((t[i] - t[i - 1]) - dt) <= 1e-6 * dt)) {
      throw std::invalid_argument(
          what + ": the sample interval at t = " + FormatRoundTrip(t[i - 1]) + " s is " +
          FormatRoundTrip(t[i] - t[i - 1]) + " s, not the grid's " + FormatRoundTrip(dt) +
          " s; filtering needs a uniform grid");
    }
  }
  return dt;
}

std::string Describe(const std::vector<InjurySignal>& inputs) {
  std::string s;
  for (const InjurySignal& in : inputs)
    s += (s.empty() ? "" : " ") + in.name + "(" + in.filter + ")";
  return s;
}

// The deflection of a distance signal: how much the two points have approached since the
// first sample (compression positive).
std::vector<double> Deflection(const std::vector<double>& distance) {
  std::vector<double> d(distance.size());
  for (size_t i = 0; i < d.size(); ++i) d[i] = distance.front() - distance[i];
  return d;
}

std::vector<double> Scaled(const std::vector<double>& x, double factor) {
  std::vector<double> y(x.size());
  for (size_t i = 0; i < x.size(); ++i) y[i] = factor * x[i];
  return y;
}

std::string Fmt(double v) { return FormatRoundTrip(v); }

}  // namespace

std::vector<double> Resample(std::span<const double> from, std::span<const double> x,
                             std::span<const double> to) {
  std::vector<double> y(to.size());
  size_t k = 0;
  for (size_t i = 0; i < to.size(); ++i) {
    if (to[i] <= from.front()) {
      y[i] = x.front();
    } else if (to[i] >= from.back()) {
      y[i] = x.back();
    } else {
      while (from[k + 1] < to[i]) ++k;
      if (from[k + 1] == to[i]) {
        y[i] = x[k + 1];
      } else {
        const double w = (to[i] - from[k]) / (from[k + 1] - from[k]);
        y[i] = x[k] + w * (x[k + 1] - x[k]);
      }
    }
  }
  return y;
}

std::vector<std::vector<double>> FilterChannels(const std::vector<ChannelFilter>& channels,
                                                const std::vector<std::vector<double>>& raw,
                                                std::span<const double> time,
                                                const CfcFilterOptions& options) {
  std::vector<std::vector<double>> out(raw);
  double dt = -1.0;
  for (size_t c = 0; c < channels.size(); ++c) {
    if (channels[c].cfc <= 0 || channels[c].resultant_of_previous) continue;
    const std::string what = "channel " + channels[c].column.signal + " " +
                             channels[c].column.component + " (" + channels[c].column.filter + ")";
    if (dt < 0) dt = GridInterval(what, time);
    if (raw[c].size() < 3) continue;
    try {
      out[c] = FilterCfc(raw[c], dt, channels[c].cfc, options);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(what + ": " + e.what());
    }
  }
  for (size_t c = 0; c < channels.size(); ++c) {
    if (!channels[c].resultant_of_previous || c < 3) continue;
    for (size_t i = 0; i < out[c].size(); ++i) {
      out[c][i] = std::sqrt(out[c - 3][i] * out[c - 3][i] + out[c - 2][i] * out[c - 2][i] +
                            out[c - 1][i] * out[c - 1][i]);
    }
  }
  return out;
}

void ResolveTableKey(Criterion& inj) {
  std::string& key = inj.table_key;
  switch (inj.kind) {
    case InjuryKind::kNij:
      if (key.empty()) key = "hybrid3_50m";
      FindNijIntercepts(key);
      break;
    case InjuryKind::kNkm:
      if (key.empty()) key = "human_50m";
      FindNkmIntercepts(key);
      break;
    case InjuryKind::kCti:
      if (key.empty()) key = "hybrid3_50m";
      FindCtiIntercepts(key);
      break;
    case InjuryKind::kFnic:
      if (key.empty()) {
        key = inj.option == "TENSION" ? "r94_neck_tension"
              : inj.option == "SHEAR" ? "r94_neck_shear"
                                      : "r94_neck_extension";
      }
      FindLimitCurve(key);
      break;
    case InjuryKind::kFfc:
      if (key.empty()) key = "r94_femur_compression";
      FindLimitCurve(key);
      break;
    default:
      break;
  }
}

namespace {

// The neck criteria on the upper neck load cell: Nij and Nkm by load case, FNIC against its
// limit curve. `history` and `set` are EvaluateInjury's.
template <typename History, typename Set>
void EvaluateNeck(const Criterion& inj, const std::vector<InjurySignal>& in,
                  const std::vector<double>& t, PeakValue& p, History&& history, Set&& set) {
  const std::vector<double>& fx = in[0].channels[0];
  const std::vector<double>& fz = in[0].channels[2];
  const std::vector<double>& my = in[1].channels[1];
  std::vector<double> m_oc(t.size());
  for (size_t i = 0; i < t.size(); ++i) m_oc[i] = my[i] - inj.condyle_offset * fx[i];
  if (inj.kind == InjuryKind::kNij) {
    static const std::vector<std::string> kCases = {"NTE", "NTF", "NCE", "NCF"};
    const size_t c = std::find(kCases.begin(), kCases.end(), inj.option) - kCases.begin();
    if (c >= kCases.size())
      throw std::invalid_argument("LOAD_CASE \"" + inj.option + "\" is not NTE, NTF, NCE or NCF");
    std::array<std::vector<double>, 4> h;
    const NijResult r =
        CalcNij(t, fz, fx, my, FindNijIntercepts(inj.table_key), inj.condyle_offset, &h);
    const CriterionResult* by_case[4] = {&r.nte, &r.ntf, &r.nce, &r.ncf};
    set(*by_case[c], "-");
    history(inj.option, "-", std::move(h[c]));
  } else if (inj.kind == InjuryKind::kNkm) {
    static const std::vector<std::string> kCases = {"NFA", "NEA", "NFP", "NEP"};
    const size_t c = std::find(kCases.begin(), kCases.end(), inj.option) - kCases.begin();
    if (c >= kCases.size())
      throw std::invalid_argument("LOAD_CASE \"" + inj.option + "\" is not NFA, NEA, NFP or NEP");
    std::array<std::vector<double>, 4> h;
    const NkmResult r = CalcNkm(t, fx, m_oc, FindNkmIntercepts(inj.table_key), &h);
    const CriterionResult* by_case[4] = {&r.nfa, &r.nea, &r.nfp, &r.nep};
    set(*by_case[c], "-");
    history(inj.option, "-", std::move(h[c]));
  } else {
    std::vector<double> load(t.size());
    for (size_t i = 0; i < t.size(); ++i) {
      load[i] = inj.option == "TENSION" ? std::max(fz[i], 0.0)
                : inj.option == "SHEAR" ? std::abs(fx[i])
                                        : std::max(-m_oc[i], 0.0);
    }
    const LimitCurve& curve = FindLimitCurve(inj.table_key);
    const CriterionResult r = CalcTimeAtLevel(t, load, curve.points);
    p.value = r.value;
    p.t1 = p.t2 = r.t2;
    p.note = "time at level against " + curve.name + " (" + curve.source + ", " + curve.unit +
             "), maximum at a duration of " + Fmt(r.t1) + " s";
    history(inj.option == "TENSION" ? "tension"
            : inj.option == "SHEAR" ? "shear"
                                    : "extension moment",
            curve.unit, std::move(load));
    p.unit = "-";
  }
}

// Inputs on different grids (one sampled at the integration step, one at the output step)
// brought to the coarsest of them.
std::vector<InjurySignal> OnCoarsestGrid(const std::vector<InjurySignal>& given) {
  size_t coarse = 0;
  for (size_t k = 1; k < given.size(); ++k) {
    if (given[k].time.size() < given[coarse].time.size()) coarse = k;
  }
  std::vector<InjurySignal> in = given;
  const std::vector<double> t = given[coarse].time;
  for (InjurySignal& s : in) {
    if (s.time == t) continue;
    for (std::vector<double>& c : s.channels) c = Resample(s.time, c, t);
    s.time = t;
  }
  return in;
}

}  // namespace

InjuryOutcome EvaluateInjury(const Criterion& inj, const std::vector<InjurySignal>& given) {
  InjuryOutcome o;
  PeakValue& p = o.peak;
  p.criterion = inj.name;
  p.element = inj.element;
  p.inputs = Describe(given);
  if (given.empty() || given.front().time.empty()) {
    throw std::invalid_argument(inj.element + " " + inj.name + ": no samples");
  }
  const std::vector<InjurySignal> in = OnCoarsestGrid(given);
  const std::vector<double>& t = in.front().time;
  o.time = t;
  auto history = [&](const std::string& component, const std::string& unit,
                     std::vector<double> values) {
    o.columns.push_back({inj.name, component, unit, in.front().filter});
    o.histories.push_back(std::move(values));
  };
  auto set = [&](const CriterionResult& r, const std::string& unit) {
    p.value = r.value;
    p.t1 = r.t1;
    p.t2 = r.t2;
    p.unit = unit;
  };
  try {
    switch (inj.kind) {
      case InjuryKind::kHic:
      case InjuryKind::kContiguous3ms:
      case InjuryKind::kCumulative3ms: {
        // The filtered resultant in g is what each of them reads, and their time history.
        std::vector<double> a_g = Scaled(in[0].channels.back(), 1.0 / kStandardGravity);
        if (inj.kind == InjuryKind::kHic) {
          set(CalcHic(t, a_g, inj.window), "-");
          p.note = "window " + Fmt(inj.window) + " s";
        } else {
          set(inj.kind == InjuryKind::kContiguous3ms ? CalcContiguous3ms(t, a_g)
                                                     : CalcCumulative3ms(t, a_g),
              "g");
        }
        history("acceleration", "g", std::move(a_g));
        break;
      }
      case InjuryKind::kVc: {
        const std::vector<double> D = Deflection(in[0].channels[0]);
        std::vector<double> vc;
        set(CalcViscousCriterion(t, D, inj.scale, inj.deform_const * inj.chest_depth, &vc), "m/s");
        p.note = "chest depth " + Fmt(inj.chest_depth) + " m, scale " + Fmt(inj.scale) +
                 ", deformation constant " + Fmt(inj.deform_const);
        history("deflection", "m", D);
        history("VC", "m/s", std::move(vc));
        break;
      }
      case InjuryKind::kLoadCell: {
        const std::vector<double>& x =
            in[0].channels[std::min<size_t>(inj.component, in[0].channels.size() - 1)];
        size_t k = 0;
        for (size_t i = 1; i < x.size(); ++i) {
          if (std::abs(x[i]) > std::abs(x[k])) k = i;
        }
        p.value = x[k];
        p.t1 = p.t2 = t[k];
        p.unit = in[0].unit;
        static const char* kComp[4] = {"X", "Y", "Z", "R"};
        history(kComp[std::clamp(inj.component, 0, 3)], in[0].unit, x);
        break;
      }
      case InjuryKind::kNij:
      case InjuryKind::kNkm:
      case InjuryKind::kFnic: {
        EvaluateNeck(inj, in, t, p, history, set);
        break;
      }
      case InjuryKind::kFfc: {
        const std::vector<double>& fz = in[0].channels[2];
        std::vector<double> compression(t.size());
        for (size_t i = 0; i < t.size(); ++i) compression[i] = std::max(-fz[i], 0.0);
        const size_t k =
            std::max_element(compression.begin(), compression.end()) - compression.begin();
        p.value = compression[k];
        p.t1 = p.t2 = t[k];
        p.unit = "N";
        const LimitCurve& curve = FindLimitCurve(inj.table_key);
        const CriterionResult r = CalcTimeAtLevel(t, compression, curve.points);
        p.note = "peak axial compression; time at level against " + curve.name + " (" +
                 curve.source + "): " + Fmt(r.value);
        history("compression", "N", std::move(compression));
        break;
      }
      case InjuryKind::kNic: {
        std::vector<double> nic;
        const double t_end =
            inj.time_end > 0 ? inj.time_end : std::numeric_limits<double>::infinity();
        set(CalcNic(t, in[0].channels[0], in[1].channels[0], t_end, inj.length, &nic), "m^2/s^2");
        if (inj.time_end > 0) p.note = "up to " + Fmt(inj.time_end) + " s";
        history("NIC", "m^2/s^2", std::move(nic));
        break;
      }
      case InjuryKind::kCti: {
        const CtiIntercepts& c = FindCtiIntercepts(inj.table_key);
        set(CalcCti(t, Scaled(in[0].channels.back(), 1.0 / kStandardGravity),
                    Deflection(in[1].channels[0]), c),
            "-");
        p.note = "intercepts " + c.occupant + ": " + Fmt(c.acceleration_g) + " g, " +
                 Fmt(c.deflection) + " m (" + c.source + ")";
        break;
      }
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(inj.element + " " + inj.name + ": " + e.what());
  }
  return o;
}

std::string FormatPeakCsv(const std::string& title, const std::vector<PeakValue>& peaks) {
  std::ostringstream o;
  auto quote = [](const std::string& s) {
    std::string q;
    AppendCsvCell(q, s);
    return q;
  };
  o << "# manikin peak 1\n# " << title << "\n"
    << "criterion,element,value,unit,t1,t2,inputs,note\n";
  for (const PeakValue& p : peaks) {
    o << quote(p.criterion) << ',' << p.element << ',' << FormatRoundTrip(p.value) << ',' << p.unit
      << ',' << (p.has_times ? FormatRoundTrip(p.t1) : "") << ','
      << (p.has_times ? FormatRoundTrip(p.t2) : "") << ',' << quote(p.inputs) << ','
      << quote(p.note) << '\n';
  }
  return o.str();
}

std::string FormatPeakText(const std::string& title, const std::vector<PeakValue>& peaks) {
  std::ostringstream o;
  size_t w = 9;
  for (const PeakValue& p : peaks) w = std::max(w, p.criterion.size());
  o << "Manikin peak values: " << title << "\n\n"
    << std::left << std::setw(static_cast<int>(w) + 2) << "criterion" << std::right << std::setw(14)
    << "value"
    << "  " << std::left << std::setw(8) << "unit" << std::right << std::setw(11) << "t1 [s]"
    << std::setw(11) << "t2 [s]"
    << "  inputs\n";
  for (const PeakValue& p : peaks) {
    std::ostringstream v, t1, t2;
    v << std::setprecision(6) << p.value;
    if (p.has_times)
      t1 << std::fixed << std::setprecision(5) << p.t1,
          t2 << std::fixed << std::setprecision(5) << p.t2;
    o << std::left << std::setw(static_cast<int>(w) + 2) << p.criterion << std::right
      << std::setw(14) << v.str() << "  " << std::left << std::setw(8) << p.unit << std::right
      << std::setw(11) << t1.str() << std::setw(11) << t2.str() << "  " << p.inputs << "\n";
    if (!p.note.empty()) o << std::string(w + 2, ' ') << "  " << p.note << "\n";
  }
  return o.str();
}

std::optional<std::vector<PeakValue>> ParsePeakCsv(const std::string& text,
                                                   const std::string& file_name,
                                                   Diagnostics& diag) {
  std::vector<PeakValue> peaks;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool header = false;
  const int errors_before = diag.error_count();
  auto fail = [&](const std::string& why) { diag.Error({file_name, line_no}, why); };
  auto number = [&](const std::string& cell, const char* what, double& v) {
    if (cell == "nan") {
      v = std::nan("");
      return true;
    }
    char* end = nullptr;
    v = std::strtod(cell.c_str(), &end);
    if (!cell.empty() && *end == '\0') return true;
    fail(std::string(what) + " '" + cell + "' is not a number");
    return false;
  };
  while (std::getline(in, line) && diag.error_count() == errors_before) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1 && line.rfind("# manikin peak 1", 0) != 0) {
      fail("not a Manikin PEAK file (no '# manikin peak 1' line)");
      break;
    }
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    if (std::string why = SplitCsvCells(line, f); !why.empty()) {
      fail(why);
    } else if (f.size() != 8) {
      fail("expected 8 cells, found " + std::to_string(f.size()));
    } else if (!header) {
      if (f[0] != "criterion") fail("expected the header row 'criterion,element,value,...'");
      header = true;
    } else {
      PeakValue p{.criterion = f[0], .element = f[1], .unit = f[3]};
      p.has_times = !f[4].empty();
      if (!number(f[2], "value", p.value)) break;
      if (p.has_times && (!number(f[4], "t1", p.t1) || !number(f[5], "t2", p.t2))) break;
      p.inputs = f[6];
      p.note = f[7];
      peaks.push_back(std::move(p));
    }
  }
  if (diag.error_count() == errors_before && !header) diag.Error({file_name}, "no header row");
  if (diag.error_count() > errors_before) return std::nullopt;
  return peaks;
}

std::optional<size_t> SignalTable::FindColumn(const std::string& name) const {
  if (name.size() > 1 && name[0] == '#') {
    char* end = nullptr;
    const long k = std::strtol(name.c_str() + 1, &end, 10);
    if (*end == '\0' && k >= 1 && static_cast<size_t>(k) <= names.size())
      return static_cast<size_t>(k - 1);
  }
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return i;
  }
  return std::nullopt;
}

std::string SignalTable::ColumnList() const {
  std::string known;
  for (size_t i = 0; i < names.size() && i < 12; ++i) known += (i ? ", " : "") + names[i];
  if (names.size() > 12) known += ", ... (" + std::to_string(names.size()) + " in all)";
  return known;
}

namespace {

// Reads a plain CSV (or ';' / tab separated) signal file line by line, reporting the first
// problem with its line and the column of the offending cell.
class SignalTableParser {
 public:
  SignalTableParser(const std::string& path, const std::string& time_column, Diagnostics& diag)
      : path_(path), time_column_(time_column), diag_(diag) {
    table_.path = path;
  }

  std::optional<SignalTable> Run(const std::string& text) {
    std::istringstream in(text);
    std::string line;
    while (!failed_ && std::getline(in, line)) {
      ++line_no_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
      if (header_.empty()) {
        Header(line);
      } else {
        Row(line);
      }
    }
    if (failed_) return std::nullopt;
    if (header_.empty()) return Fail(0, 0, "no header row");
    if (all_[time_index_].size() < 2) return Fail(0, 0, "fewer than two data rows");
    table_.time = all_[time_index_];
    for (size_t i = 0; i < header_.size(); ++i) {
      if (i == time_index_) continue;
      table_.names.push_back(header_[i]);
      table_.columns.push_back(std::move(all_[i]));
    }
    if (table_.units.empty()) table_.units.assign(table_.names.size(), "");
    return std::move(table_);
  }

 private:
  // Reports `why` at the current line (line 0: the whole file) and `column` (1-based, 0:
  // none) and stops reading.
  std::nullopt_t Fail(int line, int column, const std::string& why) {
    diag_.Error({path_, line, column}, why);
    failed_ = true;
    return std::nullopt;
  }
  void FailAt(size_t cell, const std::string& why) {
    Fail(line_no_, cell < starts_.size() ? starts_[cell] + 1 : 0, why);
  }

  // The cells of `l` and the 0-based offset of each in starts_: CSV quoting for ',', the
  // delimiter alone for ';' and tab files (spreadsheet exports), so that a decimal comma stays
  // inside its cell and can be named.
  std::vector<std::string> Split(const std::string& l) {
    starts_.clear();
    bool quoted = false;
    starts_.push_back(0);
    for (size_t i = 0; i < l.size(); ++i) {
      if (l[i] == '"') quoted = !quoted;
      if (l[i] == delimiter_ && (!quoted || delimiter_ != ','))
        starts_.push_back(static_cast<int>(i + 1));
    }
    std::vector<std::string> cells;
    if (delimiter_ == ',') {
      if (std::string why = SplitCsvCells(l, cells); !why.empty()) Fail(line_no_, 0, why);
      return cells;
    }
    std::istringstream cells_in(l);
    for (std::string cell; std::getline(cells_in, cell, delimiter_);) {
      cell.erase(0, cell.find_first_not_of(" \t"));
      cell.erase(cell.find_last_not_of(" \t") + 1);
      if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"')
        cell = cell.substr(1, cell.size() - 2);
      cells.push_back(cell);
    }
    if (!l.empty() && l.back() == delimiter_) cells.emplace_back();
    return cells;
  }

  static bool Parse(const std::string& cell, double& v) {
    if (cell.empty()) return false;
    char* end = nullptr;
    v = std::strtod(cell.c_str(), &end);
    return *end == '\0' && std::isfinite(v);
  }

  // The header row: the delimiter, the column names and the time column.
  void Header(const std::string& line) {
    if (line.find(',') == std::string::npos) {
      if (line.find(';') != std::string::npos)
        delimiter_ = ';';
      else if (line.find('\t') != std::string::npos)
        delimiter_ = '\t';
    }
    header_ = Split(line);
    if (failed_) return;
    if (header_.size() < 2) {
      Fail(line_no_, 0,
           "the header names " + std::to_string(header_.size()) +
               " column(s); a time column and at least one signal are needed");
      return;
    }
    if (!time_column_.empty()) {
      const auto it = std::find(header_.begin(), header_.end(), time_column_);
      if (it == header_.end()) {
        Fail(line_no_, 0, "no time column '" + time_column_ + "' in the header");
        return;
      }
      time_index_ = static_cast<size_t>(it - header_.begin());
    }
    all_.resize(header_.size());
  }

  // A data row, or the units row right under the header (a first cell that is not a number).
  void Row(const std::string& line) {
    const std::vector<std::string> cells = Split(line);
    if (failed_) return;
    double v = 0;
    if (units_possible_ && !cells.empty() && !Parse(cells[0], v)) {
      if (cells.size() != header_.size()) {
        Fail(line_no_, 0,
             std::to_string(cells.size()) + " cells in the units row, the header has " +
                 std::to_string(header_.size()));
        return;
      }
      for (size_t i = 0; i < cells.size(); ++i) {
        if (i != time_index_) table_.units.push_back(cells[i]);
      }
      table_.time_unit = cells[time_index_];
      table_.units_line = line_no_;
      units_possible_ = false;
      return;
    }
    units_possible_ = false;
    if (cells.size() != header_.size()) {
      Fail(line_no_, 0,
           std::to_string(cells.size()) + " cells, the header has " +
               std::to_string(header_.size()) + " columns");
      return;
    }
    for (size_t i = 0; i < cells.size(); ++i) {
      if (!Parse(cells[i], v)) {
        const bool comma = cells[i].find(',') != std::string::npos;
        FailAt(i, "column '" + header_[i] + "': '" + cells[i] + "' is not a finite number" +
                      (comma ? " (a decimal comma? numbers are read with a decimal point: 0.5, "
                               "not 0,5)"
                             : ""));
        return;
      }
      all_[i].push_back(v);
    }
    const std::vector<double>& t = all_[time_index_];
    if (t.size() > 1 && !(t.back() > t[t.size() - 2])) {
      FailAt(time_index_, "time " + cells[time_index_] + " does not follow " +
                              FormatRoundTrip(t[t.size() - 2]) + "; times must increase");
    }
  }

  const std::string& path_;
  const std::string& time_column_;
  Diagnostics& diag_;
  SignalTable table_;
  int line_no_ = 0;
  bool failed_ = false;
  char delimiter_ = ',';
  std::vector<std::string> header_;
  std::vector<int> starts_;  // 0-based offsets of the cells of the current line
  size_t time_index_ = 0;
  bool units_possible_ = true;
  std::vector<std::vector<double>> all_;  // per file column
};

// A Manikin time-history file as a signal table.
std::optional<SignalTable> ManikinSignalTable(const std::string& text, const std::string& path,
                                              const std::string& time_column, Diagnostics& diag) {
  const ReadResult<TimeHistory> h = ReadTimeHistoryText(text, path);
  if (!h.ok()) {
    diag.Error({path}, h.error());
    return std::nullopt;
  }
  if (!time_column.empty()) {
    diag.Error({path},
               "a Manikin time history has its time in the first column; --time does not apply");
    return std::nullopt;
  }
  if (h.value->time.size() < 2) {
    diag.Error({path}, "fewer than two data rows");
    return std::nullopt;
  }
  SignalTable table;
  table.path = path;
  for (const TimeHistoryColumn& c : h.value->columns) {
    table.names.push_back(c.component.empty() ? c.signal : c.signal + ":" + c.component);
    table.units.push_back(c.unit);
  }
  table.time = h.value->time;
  table.time_unit = "s";  // the layout's time column
  table.units_line = 4;   // version, signal, component, unit
  table.columns = h.value->values;
  return table;
}

}  // namespace

std::optional<SignalTable> ParseSignalTable(const std::string& text, const std::string& path,
                                            Diagnostics& diag, const std::string& time_column) {
  if (text.rfind("# manikin time-history", 0) == 0)
    return ManikinSignalTable(text, path, time_column, diag);
  return SignalTableParser(path, time_column, diag).Run(text);
}

namespace {

struct UnitSpelling {
  Quantity quantity;
  const char* spelling;
  double factor;  // to SI
};

// The known spellings of each quantity's units; the first of each factor is the main one
// (KnownUnits). Accelerations in g use the standard gravity (ISO 80000-3).
constexpr UnitSpelling kUnitSpellings[] = {
    {Quantity::kTime, "s", 1.0},
    {Quantity::kTime, "sec", 1.0},
    {Quantity::kTime, "ms", 1e-3},
    {Quantity::kTime, "msec", 1e-3},
    {Quantity::kAcceleration, "m/s^2", 1.0},
    {Quantity::kAcceleration, "m/s2", 1.0},
    {Quantity::kAcceleration, "m/s\u00b2", 1.0},
    {Quantity::kAcceleration, "m/s/s", 1.0},
    {Quantity::kAcceleration, "g", kStandardGravity},
    {Quantity::kAcceleration, "G", kStandardGravity},
    {Quantity::kAcceleration, "mm/ms^2", 1e3},
    {Quantity::kAcceleration, "mm/ms2", 1e3},
    {Quantity::kAcceleration, "mm/ms\u00b2", 1e3},
    {Quantity::kLength, "m", 1.0},
    {Quantity::kLength, "mm", 1e-3},
    {Quantity::kForce, "N", 1.0},
    {Quantity::kForce, "kN", 1e3},
    {Quantity::kMoment, "N*m", 1.0},
    {Quantity::kMoment, "Nm", 1.0},
    {Quantity::kMoment, "N.m", 1.0},
    {Quantity::kMoment, "N\u00b7m", 1.0},
    {Quantity::kMoment, "N-m", 1.0},
    {Quantity::kMoment, "N*mm", 1e-3},
    {Quantity::kMoment, "Nmm", 1e-3},
    {Quantity::kMoment, "N.mm", 1e-3},
    {Quantity::kMoment, "N\u00b7mm", 1e-3},
    {Quantity::kMoment, "kN*m", 1e3},
    {Quantity::kMoment, "kNm", 1e3},
    {Quantity::kMoment, "kN.m", 1e3},
    {Quantity::kMoment, "kN\u00b7m", 1e3},
};

const char* QuantityName(Quantity q) {
  switch (q) {
    case Quantity::kTime:
      return "a time";
    case Quantity::kAcceleration:
      return "an acceleration";
    case Quantity::kLength:
      return "a length";
    case Quantity::kForce:
      return "a force";
    case Quantity::kMoment:
      return "a moment";
  }
  return "?";
}

}  // namespace

std::optional<double> UnitFactorToSi(Quantity q, const std::string& unit) {
  // "[g]" and " g " as some exporters write them.
  std::string u = unit;
  u.erase(0, u.find_first_not_of(" \t"));
  u.erase(u.find_last_not_of(" \t") + 1);
  if (u.size() > 2 && u.front() == '[' && u.back() == ']') u = u.substr(1, u.size() - 2);
  for (const UnitSpelling& k : kUnitSpellings) {
    if (k.quantity == q && u == k.spelling) return k.factor;
  }
  return std::nullopt;
}

std::string KnownUnits(Quantity q) {
  std::string out;
  std::vector<double> seen;
  for (const UnitSpelling& k : kUnitSpellings) {
    if (k.quantity != q || std::find(seen.begin(), seen.end(), k.factor) != seen.end()) continue;
    seen.push_back(k.factor);
    out += (out.empty() ? "" : ", ") + std::string(k.spelling);
  }
  return out;
}

std::optional<double> ColumnUnitFactor(const SignalTable& table, size_t column, Quantity q,
                                       const std::string& option, const std::string& option_unit,
                                       Diagnostics& diag) {
  const bool is_time = column == static_cast<size_t>(-1);
  const std::string& file_unit = is_time ? table.time_unit : table.units.at(column);
  const std::string what = is_time ? "the time column" : "column '" + table.names.at(column) + "'";
  std::optional<double> option_factor;
  if (!option_unit.empty()) {
    option_factor = UnitFactorToSi(q, option_unit);
    if (!option_factor) {
      diag.Error({}, option + " '" + option_unit + "' is not " + QuantityName(q) + " unit (" +
                         KnownUnits(q) + ")");
      return std::nullopt;
    }
  }
  if (file_unit.empty()) return option_factor.value_or(1.0);
  const SourceLoc where{table.path, table.units_line};
  const std::optional<double> file_factor = UnitFactorToSi(q, file_unit);
  if (!file_factor) {
    diag.Error(where, what + ": unit '" + file_unit + "' of the units row is not " +
                          QuantityName(q) + " unit it knows (" + KnownUnits(q) + ")");
    return std::nullopt;
  }
  if (option_factor && *option_factor != *file_factor) {
    diag.Error(where, option + " " + option_unit + " contradicts the units row, which gives " +
                          what + " in '" + file_unit + "' (leave " + option +
                          " out, or correct the file)");
    return std::nullopt;
  }
  return *file_factor;
}

namespace {

// The whole of a file, or nullopt with "cannot open" reported.
std::optional<std::string> ReadWholeFile(const std::string& path, Diagnostics& diag) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    diag.Error({path}, std::string("cannot open (") + std::strerror(errno) + ")");
    return std::nullopt;
  }
  std::ostringstream text;
  text << f.rdbuf();
  return text.str();
}

}  // namespace

std::optional<SignalTable> ReadSignalTable(const std::string& path, Diagnostics& diag,
                                           const std::string& time_column) {
  const std::optional<std::string> text = ReadWholeFile(path, diag);
  if (!text) return std::nullopt;
  return ParseSignalTable(*text, path, diag, time_column);
}

std::optional<std::vector<PeakValue>> ReadPeakCsv(const std::string& path, Diagnostics& diag) {
  const std::optional<std::string> text = ReadWholeFile(path, diag);
  if (!text) return std::nullopt;
  return ParsePeakCsv(*text, path, diag);
}

std::string WritePeakFiles(const std::string& text_path, const std::string& csv_path,
                           const std::string& title, const std::vector<PeakValue>& peaks) {
  return WriteFilesAtomically(
      {{text_path, FormatPeakText(title, peaks)}, {csv_path, FormatPeakCsv(title, peaks)}});
}

}  // namespace manikin::injury
