#include "manikin/injury/criteria.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "manikin/core/assert.h"
#include "manikin/core/output_file.h"

namespace manikin::injury {

namespace {

// Rejects signals that are not a finite, strictly increasing time axis with finite values.
void CheckSignal(const char* what, std::span<const double> t, std::span<const double> x,
                 size_t min_samples) {
  if (t.size() != x.size()) {
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(t.size()) +
                                " times but " + std::to_string(x.size()) + " values");
  }
  if (t.size() < min_samples) {
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(t.size()) +
                                " samples; it needs at least " + std::to_string(min_samples));
  }
  for (size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(x[i])) {
      throw std::invalid_argument(std::string(what) + ": sample " + std::to_string(i) +
                                  " has time " + FormatRoundTrip(t[i]) + " s and value " +
                                  FormatRoundTrip(x[i]) + "; both must be finite");
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      throw std::invalid_argument(std::string(what) + ": time " + FormatRoundTrip(t[i]) +
                                  " s of sample " + std::to_string(i) + " does not follow " +
                                  FormatRoundTrip(t[i - 1]) + " s; the times must increase");
    }
  }
}

// The samples that make `duration` on a uniform grid (throws when the grid is not uniform
// or the signal is shorter).
size_t WindowSamples(const char* what, std::span<const double> t, double duration) {
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (size_t i = 1; i < t.size(); ++i) {
    if (std::abs((t[i] - t[i - 1]) - dt) > 1e-6 * dt) {
      throw std::invalid_argument(std::string(what) + ": the sample interval at " +
                                  FormatRoundTrip(t[i - 1]) + " s is " +
                                  FormatRoundTrip(t[i] - t[i - 1]) + " s, not the grid's " +
                                  FormatRoundTrip(dt) + " s; a uniform grid is needed");
    }
  }
  const size_t m = static_cast<size_t>(std::max(1.0, std::round(duration / dt)));
  if (m > t.size()) {
    throw std::invalid_argument(std::string(what) + ": the signal's " + std::to_string(t.size()) +
                                " samples of " + FormatRoundTrip(dt) + " s are shorter than " +
                                FormatRoundTrip(duration) + " s");
  }
  return m;
}

}  // namespace

CriterionResult CalcHic(std::span<const double> t, std::span<const double> a, double window) {
  CheckSignal("CalcHic", t, a, 2);
  if (!(window > 0.0) || !std::isfinite(window)) {
    throw std::invalid_argument("CalcHic: window = " + FormatRoundTrip(window) +
                                " s must be finite and > 0");
  }
  // Cumulative integral by the trapezoid rule.
  std::vector<double> I(t.size(), 0.0);
  for (size_t i = 1; i < t.size(); ++i)
    I[i] = I[i - 1] + 0.5 * (a[i] + a[i - 1]) * (t[i] - t[i - 1]);
  CriterionResult best;
  const double slack = 1e-9 * window;  // a window of exactly `window` on a grid counts
  for (size_t i = 0; i + 1 < t.size(); ++i) {
    for (size_t j = i + 1; j < t.size() && t[j] - t[i] <= window + slack; ++j) {
      const double T = t[j] - t[i];
      const double mean = (I[j] - I[i]) / T;
      if (!(mean > 0.0)) continue;
      const double hic = T * std::pow(mean, 2.5);
      if (hic > best.value) best = {hic, t[i], t[j]};
    }
  }
  return best;
}

CriterionResult CalcContiguous3ms(std::span<const double> t, std::span<const double> x,
                                  double duration) {
  CheckSignal("CalcContiguous3ms", t, x, 2);
  const size_t m = WindowSamples("CalcContiguous3ms", t, duration);
  CriterionResult best{-INFINITY, t.front(), t.front()};
  for (size_t i = 0; i + m <= t.size(); ++i) {
    const double low = *std::min_element(x.begin() + static_cast<std::ptrdiff_t>(i),
                                         x.begin() + static_cast<std::ptrdiff_t>(i + m));
    // The window covers m sample intervals from t[i] (sample and hold).
    if (low > best.value) best = {low, t[i], t[i] + static_cast<double>(m) * (t[1] - t[0])};
  }
  return best;
}

CriterionResult CalcCumulative3ms(std::span<const double> t, std::span<const double> x,
                                  double duration) {
  CheckSignal("CalcCumulative3ms", t, x, 2);
  const size_t m = WindowSamples("CalcCumulative3ms", t, duration);
  std::vector<size_t> order(x.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  // The m-th largest sample (ties keep the earlier time).
  std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(m - 1), order.end(),
                   [&](size_t p, size_t q) { return x[p] > x[q] || (x[p] == x[q] && p < q); });
  const size_t k = order[m - 1];
  return {x[k], t[k], t[k]};
}

CriterionResult CalcViscousCriterion(std::span<const double> t, std::span<const double> D,
                                     double scale, double deformation_constant,
                                     std::vector<double>* history) {
  CheckSignal("CalcViscousCriterion", t, D, 5);
  if (!(deformation_constant > 0.0) || !std::isfinite(deformation_constant) ||
      !std::isfinite(scale)) {
    throw std::invalid_argument(
        "CalcViscousCriterion: scale = " + FormatRoundTrip(scale) + " and deformation constant = " +
        FormatRoundTrip(deformation_constant) + " m must be finite, the constant > 0");
  }
  WindowSamples("CalcViscousCriterion", t, 0.0);  // the uniform grid
  const double dt = t[1] - t[0];
  CriterionResult best{-INFINITY, t[2], t[2]};
  if (history) history->assign(t.size(), 0.0);
  for (size_t i = 2; i + 2 < t.size(); ++i) {
    const double V = (8.0 * (D[i + 1] - D[i - 1]) - (D[i + 2] - D[i - 2])) / (12.0 * dt);
    const double vc = scale * V * D[i] / deformation_constant;
    if (history) (*history)[i] = vc;
    if (vc > best.value) best = {vc, t[i], t[i]};
  }
  return best;
}

CriterionResult CalcNic(std::span<const double> t, std::span<const double> a_t1,
                        std::span<const double> a_head, double t_end, double length,
                        std::vector<double>* history) {
  CheckSignal("CalcNic", t, a_t1, 1);
  CheckSignal("CalcNic", t, a_head, 1);
  if (!(length > 0.0) || !std::isfinite(length) || std::isnan(t_end)) {
    throw std::invalid_argument("CalcNic: length = " + FormatRoundTrip(length) + " m and t_end = " +
                                FormatRoundTrip(t_end) + " s: the length must be finite and > 0");
  }
  CriterionResult best{-INFINITY, t[0], t[0]};
  double v = 0.0;
  if (history) history->assign(t.size(), 0.0);
  for (size_t i = 0; i < t.size(); ++i) {
    const double a = a_t1[i] - a_head[i];
    if (i > 0) v += 0.5 * (a + (a_t1[i - 1] - a_head[i - 1])) * (t[i] - t[i - 1]);
    const double nic = length * a + v * v;
    if (history) (*history)[i] = nic;
    if (t[i] <= t_end && nic > best.value) best = {nic, t[i], t[i]};
  }
  return best;
}

CriterionResult CalcTimeAtLevel(std::span<const double> t, std::span<const double> x,
                                const std::vector<std::pair<double, double>>& curve) {
  CheckSignal("CalcTimeAtLevel", t, x, 2);
  WindowSamples("CalcTimeAtLevel", t, 0.0);  // the uniform grid
  if (curve.empty()) throw std::invalid_argument("CalcTimeAtLevel: the limit curve has no points");
  for (size_t k = 0; k < curve.size(); ++k) {
    if (!(curve[k].second > 0.0) || !std::isfinite(curve[k].first) ||
        (k > 0 && !(curve[k].first > curve[k - 1].first))) {
      throw std::invalid_argument("CalcTimeAtLevel: limit point " + std::to_string(k) + " (" +
                                  FormatRoundTrip(curve[k].first) + " s, " +
                                  FormatRoundTrip(curve[k].second) +
                                  "): durations must increase and levels be > 0");
    }
  }
  auto limit = [&](double T) {
    if (T <= curve.front().first) return curve.front().second;
    if (T >= curve.back().first) return curve.back().second;
    size_t k = 1;
    while (curve[k].first < T) ++k;
    const auto& [T0, L0] = curve[k - 1];
    const auto& [T1, L1] = curve[k];
    return L0 + (L1 - L0) * (T - T0) / (T1 - T0);
  };
  const double dt = t[1] - t[0];
  std::vector<size_t> order(x.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t p, size_t q) { return x[p] > x[q]; });
  CriterionResult best{-INFINITY, 0.0, t[order[0]]};
  for (size_t k = 0; k < order.size(); ++k) {
    const double T = static_cast<double>(k + 1) * dt;
    const double ratio = x[order[k]] / limit(T);
    if (ratio > best.value) best = {ratio, T, t[order[k]]};
  }
  return best;
}

extern const char* const kNijInterceptsCsv;  // injury_data.cc, generated from injury/data
extern const char* const kNkmInterceptsCsv;

namespace {

// The data rows of an embedded CSV table ('#' comment lines and the header skipped), each
// split at commas and required to have `fields` cells. A malformed row is an internal error
// (the tables are part of the build and tested).
std::vector<std::vector<std::string>> CsvRows(const char* name, const char* csv, size_t fields) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> f;
    std::string cell;
    std::istringstream cells(line);
    while (std::getline(cells, cell, ',')) f.push_back(cell);
    // The tables are embedded from injury/data when the library is built: a malformed row
    // is a broken build, not user input.
    MANIKIN_ASSERT(f.size() == fields, std::string(name) + ": row '" + line + "' has " +
                                           std::to_string(f.size()) + " fields, not " +
                                           std::to_string(fields));
    rows.push_back(std::move(f));
  }
  return rows;
}

// An intercept table: one row per occupant.
std::vector<NeckIntercepts> ParseInterceptTable(const char* name, const char* csv) {
  std::vector<NeckIntercepts> rows;
  for (const std::vector<std::string>& f : CsvRows(name, csv, 6)) {
    rows.push_back(
        {f[0], std::stod(f[1]), std::stod(f[2]), std::stod(f[3]), std::stod(f[4]), f[5]});
  }
  return rows;
}

template <typename Row>
const Row& FindIn(const char* what, const std::vector<Row>& table, const std::string& occupant) {
  std::string known;
  for (const Row& r : table) {
    if (r.occupant == occupant) return r;
    known += (known.empty() ? "" : ", ") + r.occupant;
  }
  throw std::invalid_argument(std::string(what) + ": no intercepts for '" + occupant +
                              "' (known: " + known + ")");
}

// The interaction criterion force / Fc + moment / Mc at every sample, each sample in the
// quadrant of its signs (force >= 0 first, then moment >= 0); the maximum per quadrant.
std::array<CriterionResult, 4> Interaction(const char* what, std::span<const double> t,
                                           std::span<const double> force,
                                           std::span<const double> moment, const NeckIntercepts& c,
                                           std::array<std::vector<double>, 4>* history) {
  CheckSignal(what, t, force, 1);
  CheckSignal(what, t, moment, 1);
  if (!(c.force_positive > 0 && c.force_negative > 0 && c.flexion > 0 && c.extension > 0)) {
    throw std::invalid_argument(std::string(what) + ": the intercepts of '" + c.occupant +
                                "' must all be > 0");
  }
  std::array<CriterionResult, 4> q{};  // (+F, +M), (+F, -M), (-F, +M), (-F, -M)
  if (history) {
    for (auto& h : *history) h.assign(t.size(), 0.0);
  }
  for (size_t i = 0; i < t.size(); ++i) {
    const bool fp = force[i] >= 0.0, mp = moment[i] >= 0.0;
    const double n = std::abs(force[i]) / (fp ? c.force_positive : c.force_negative) +
                     std::abs(moment[i]) / (mp ? c.flexion : c.extension);
    const int quadrant = (fp ? 0 : 2) + (mp ? 0 : 1);
    if (history) (*history)[quadrant][i] = n;
    CriterionResult& k = q[quadrant];
    if (n > k.value) k = {n, t[i], t[i]};
  }
  return q;
}

}  // namespace

const std::vector<NeckIntercepts>& NijInterceptTable() {
  static const std::vector<NeckIntercepts> table =
      ParseInterceptTable("nij_intercepts.csv", kNijInterceptsCsv);
  return table;
}

const std::vector<NeckIntercepts>& NkmInterceptTable() {
  static const std::vector<NeckIntercepts> table =
      ParseInterceptTable("nkm_intercepts.csv", kNkmInterceptsCsv);
  return table;
}

const NeckIntercepts& FindNijIntercepts(const std::string& occupant) {
  return FindIn("FindNijIntercepts", NijInterceptTable(), occupant);
}

const NeckIntercepts& FindNkmIntercepts(const std::string& occupant) {
  return FindIn("FindNkmIntercepts", NkmInterceptTable(), occupant);
}

extern const char* const kLimitCurvesCsv;

const std::vector<LimitCurve>& LimitCurveTable() {
  static const std::vector<LimitCurve> table = [] {
    std::vector<LimitCurve> curves;
    for (const std::vector<std::string>& f : CsvRows("limit_curves.csv", kLimitCurvesCsv, 5)) {
      if (curves.empty() || curves.back().name != f[0]) curves.push_back({f[0], {}, f[3], f[4]});
      curves.back().points.emplace_back(1e-3 * std::stod(f[1]), std::stod(f[2]));
    }
    return curves;
  }();
  return table;
}

const LimitCurve& FindLimitCurve(const std::string& name) {
  std::string known;
  for (const LimitCurve& c : LimitCurveTable()) {
    if (c.name == name) return c;
    known += (known.empty() ? "" : ", ") + c.name;
  }
  throw std::invalid_argument("FindLimitCurve: no limit curve '" + name + "' (known: " + known +
                              ")");
}

extern const char* const kCtiInterceptsCsv;

const std::vector<CtiIntercepts>& CtiInterceptTable() {
  static const std::vector<CtiIntercepts> table = [] {
    std::vector<CtiIntercepts> rows;
    for (const std::vector<std::string>& f : CsvRows("cti_intercepts.csv", kCtiInterceptsCsv, 4)) {
      rows.push_back({f[0], std::stod(f[1]), 1e-3 * std::stod(f[2]), f[3]});
    }
    return rows;
  }();
  return table;
}

const CtiIntercepts& FindCtiIntercepts(const std::string& occupant) {
  return FindIn("FindCtiIntercepts", CtiInterceptTable(), occupant);
}

CriterionResult CalcCti(std::span<const double> t, std::span<const double> a,
                        std::span<const double> D, const CtiIntercepts& c) {
  CheckSignal("CalcCti", t, D, 2);
  if (!(c.acceleration_g > 0 && c.deflection > 0)) {
    throw std::invalid_argument("CalcCti: the intercepts of '" + c.occupant + "' must be > 0");
  }
  const CriterionResult A = CalcCumulative3ms(t, a);
  const size_t k = static_cast<size_t>(std::max_element(D.begin(), D.end()) - D.begin());
  return {A.value / c.acceleration_g + D[k] / c.deflection, A.t1, t[k]};
}

NijResult CalcNij(std::span<const double> t, std::span<const double> fz, std::span<const double> fx,
                  std::span<const double> my, const NijIntercepts& c, double condyle_offset,
                  std::array<std::vector<double>, 4>* history) {
  CheckSignal("CalcNij", t, fx, 1);
  CheckSignal("CalcNij", t, my, 1);
  if (!std::isfinite(condyle_offset)) {
    throw std::invalid_argument("CalcNij: the condyle offset " + FormatRoundTrip(condyle_offset) +
                                " m must be finite");
  }
  std::vector<double> m_oc(t.size());
  for (size_t i = 0; i < t.size(); ++i) m_oc[i] = my[i] - condyle_offset * fx[i];
  std::array<std::vector<double>, 4> h;
  const auto q = Interaction("CalcNij", t, fz, m_oc, c, history ? &h : nullptr);
  if (history) *history = {std::move(h[1]), std::move(h[0]), std::move(h[3]), std::move(h[2])};
  return {q[1], q[0], q[3], q[2]};  // NTE, NTF, NCE, NCF
}

NkmResult CalcNkm(std::span<const double> t, std::span<const double> fx, std::span<const double> my,
                  const NeckIntercepts& c, std::array<std::vector<double>, 4>* history) {
  const auto q = Interaction("CalcNkm", t, fx, my, c, history);
  return {q[0], q[1], q[2], q[3]};  // NFA, NEA, NFP, NEP
}

}  // namespace manikin::injury
