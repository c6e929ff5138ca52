#include "manikin/core/function.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "manikin/core/text.h"

namespace manikin {
namespace {

// A number as the checker prints it in messages (%g).
std::string NumberText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// An exception for API misuse, naming the function.
[[noreturn]] void Misuse(const std::string& what) {
  throw std::invalid_argument("PiecewiseLinear: " + what);
}

}  // namespace

FunctionScale Compose(const FunctionScale& inner, const FunctionScale& outer) {
  FunctionScale s;
  s.x_scale = inner.x_scale * outer.x_scale;
  s.y_scale = inner.y_scale * outer.y_scale;
  s.x_offset = inner.x_offset + outer.x_offset / inner.x_scale;
  s.y_offset = outer.y_scale * inner.y_offset + outer.y_offset;
  return s;
}

PiecewiseLinear::PiecewiseLinear(std::vector<double> x, std::vector<double> y, FunctionScale scale)
    : x_(std::move(x)), y_(std::move(y)), scale_(scale) {
  // Shape and values of the table.
  if (x_.empty()) Misuse("the table has no points");
  if (x_.size() != y_.size()) {
    Misuse("the table has " + std::to_string(x_.size()) + " abscissae but " +
           std::to_string(y_.size()) + " ordinates");
  }
  for (size_t i = 0; i < x_.size(); ++i) {
    if (!std::isfinite(x_[i]) || !std::isfinite(y_[i])) {
      Misuse("point " + std::to_string(i) + " (" + NumberText(x_[i]) + ", " + NumberText(y_[i]) +
             ") is not finite");
    }
    if (i > 0 && !(x_[i] > x_[i - 1])) {
      Misuse("abscissae must increase strictly: x[" + std::to_string(i) +
             "] = " + NumberText(x_[i]) + " follows x[" + std::to_string(i - 1) +
             "] = " + NumberText(x_[i - 1]));
    }
  }

  // The scale.
  if (!std::isfinite(scale_.x_scale) || scale_.x_scale == 0.0 || !std::isfinite(scale_.y_scale) ||
      !std::isfinite(scale_.x_offset) || !std::isfinite(scale_.y_offset)) {
    Misuse("bad scale: x_scale = " + NumberText(scale_.x_scale) +
           " (must be finite and non-zero)"
           ", y_scale = " +
           NumberText(scale_.y_scale) + ", x_offset = " + NumberText(scale_.x_offset) +
           ", y_offset = " + NumberText(scale_.y_offset));
  }

  // Segment slopes and whether the scale is the identity, once.
  unscaled_ = scale_.x_scale == 1.0 && scale_.x_offset == 0.0 && scale_.y_scale == 1.0 &&
              scale_.y_offset == 0.0;
  slope_.resize(x_.size() - 1);
  for (size_t i = 0; i + 1 < x_.size(); ++i) {
    slope_[i] = (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
  }
}

PiecewiseLinear PiecewiseLinear::Constant(double value) { return PiecewiseLinear({0.0}, {value}); }

size_t PiecewiseLinear::Segment(double u) const {
  // The last point not beyond u, kept inside [0, n - 2] so that the end segments extrapolate.
  if (x_.size() < 2) return 0;
  const auto it = std::upper_bound(x_.begin(), x_.end(), u);
  const size_t after = static_cast<size_t>(it - x_.begin());
  return std::clamp<size_t>(after == 0 ? 0 : after - 1, 0, x_.size() - 2);
}

size_t PiecewiseLinear::SegmentFrom(double u, size_t hint) const {
  // Segment i holds u when x_i <= u < x_i+1, the first one also for u before the table
  // (Segment's rule for u below the last point; a NaN is held by none).
  const size_t last = x_.size() - 2;
  const size_t i = std::min(hint, last);
  auto holds = [&](size_t k) { return (k == 0 || x_[k] <= u) && u < x_[k + 1]; };
  if (holds(i)) return i;
  if (i < last && holds(i + 1)) return i + 1;
  if (i > 0 && holds(i - 1)) return i - 1;
  // Further away: the binary search.
  return Segment(u);
}

double PiecewiseLinear::TableValue(double u) const {
  // One point: a constant.
  if (x_.size() == 1) return y_[0];
  // From the last point on: the last segment, anchored at the last point so that the table
  // value there is exact.
  if (u >= x_.back()) return y_.back() + slope_.back() * (u - x_.back());
  // Inside the table and before it: the segment's left point plus its slope.
  return TableValueAt(u, Segment(u));
}

double PiecewiseLinear::TableSlope(double u) const {
  if (x_.size() == 1) return 0.0;
  return slope_[Segment(u)];
}

double PiecewiseLinear::Evaluate(double x) const {
  // Most functions are used unscaled: skip the division (the result is the same).
  if (unscaled_) return TableValue(x);
  const double u = x / scale_.x_scale - scale_.x_offset;
  return scale_.y_scale * TableValue(u) + scale_.y_offset;
}

double PiecewiseLinear::Evaluate(double x, uint32_t& segment) const {
  // TableValue(u) with the search started at `segment`, through the same scale as Evaluate.
  const double u = unscaled_ ? x : x / scale_.x_scale - scale_.x_offset;
  double f = 0.0;
  if (x_.size() == 1) {
    f = y_[0];
  } else if (u >= x_.back()) {
    segment = static_cast<uint32_t>(x_.size() - 2);
    f = y_.back() + slope_.back() * (u - x_.back());
  } else {
    const size_t i = SegmentFrom(u, segment);
    segment = static_cast<uint32_t>(i);
    f = TableValueAt(u, i);
  }
  return unscaled_ ? f : scale_.y_scale * f + scale_.y_offset;
}

double PiecewiseLinear::Slope(double x) const {
  const double u = x / scale_.x_scale - scale_.x_offset;
  return scale_.y_scale / scale_.x_scale * TableSlope(u);
}

PiecewiseLinear PiecewiseLinear::Scaled(const FunctionScale& outer) const {
  return PiecewiseLinear(x_, y_, Compose(scale_, outer));
}

std::optional<PiecewiseLinear> PiecewiseLinearFromTable(const Table& table,
                                                        const SourceLoc& table_loc,
                                                        std::string_view what, Diagnostics& diag) {
  // A function needs at least one row.
  if (table.rows.empty()) {
    diag.Error(table_loc, std::string(what) + " has no table rows");
    return std::nullopt;
  }
  std::vector<double> x;
  std::vector<double> y;
  x.reserve(table.rows.size());
  y.reserve(table.rows.size());
  for (size_t i = 0; i < table.rows.size(); ++i) {
    const TableRow& row = table.rows[i];
    const SourceLoc loc{table_loc.file, row.line};
    // Every row is one (x, y) pair of finite numbers.
    if (row.values.size() != 2) {
      diag.Error(loc, "table row of " + std::string(what) + " has " +
                          std::to_string(row.values.size()) +
                          " values; a function needs 2 (XI YI)");
      return std::nullopt;
    }
    if (!std::isfinite(row.values[0]) || !std::isfinite(row.values[1])) {
      diag.Error(loc, "table row of " + std::string(what) + " holds a value that is not finite");
      return std::nullopt;
    }
    // Abscissae strictly increase (the checker's message, so that both merge).
    if (i > 0 && !(row.values[0] > x.back())) {
      diag.Error(loc, "abscissae of " + std::string(what) + " must increase: XI = " +
                          NumberText(row.values[0]) + " follows XI = " + NumberText(x.back()));
      return std::nullopt;
    }
    x.push_back(row.values[0]);
    y.push_back(row.values[1]);
  }
  return PiecewiseLinear(std::move(x), std::move(y));
}

std::optional<PiecewiseLinear> FunctionFromDeck(const DeckIndex& index,
                                                ElementIndex function_element, Diagnostics& diag) {
  const IndexedElement& x = index.at(function_element);
  const Node& n = *x.node;

  // Encrypted data cannot be read (the checker's message).
  if (n.name == "FUNCTION.ENCRYPTED") {
    diag.Error(index.Loc(function_element),
               index.Describe(function_element) +
                   " holds vendor-encrypted data, which cannot be read; supply an open "
                   "FUNCTION.XY with the same NAME and ID instead");
    return std::nullopt;
  }
  if (n.name != "FUNCTION.XY") {
    throw std::invalid_argument("FunctionFromDeck: element " + std::to_string(function_element) +
                                " is " + index.Describe(function_element) +
                                ", not a FUNCTION.XY or FUNCTION.ENCRYPTED");
  }

  // Exactly one TABLE child (the checker's message).
  ElementIndex table_element = kNoElement;
  int tables = 0;
  for (ElementIndex c : x.children) {
    if (index.at(c).node->name != "TABLE") continue;
    if (tables++ == 0) table_element = c;
  }
  if (tables != 1) {
    diag.Error(
        index.Loc(function_element),
        index.Describe(function_element) +
            (tables == 0 ? " needs a child "
                         : " has " + std::to_string(tables) + " children; it takes exactly one ") +
            "<TABLE>");
    return std::nullopt;
  }
  const IndexedElement& t = index.at(table_element);
  const Node& tn = *t.node;

  // The table must be of pairs.
  const std::string_view type = Trim(tn.Value("TYPE"));
  if (type != "XY_PAIR") {
    const Attribute* a = tn.FindAttribute("TYPE");
    diag.Error(a ? index.Loc(table_element, *a) : index.Loc(table_element),
               "the TABLE of " + index.Describe(function_element) + " has TYPE '" + Quote(type) +
                   "'; a function needs TYPE=\"XY_PAIR\"");
    return std::nullopt;
  }

  // The CDATA text: the text children concatenated, starting at the first non-blank one.
  int text_line = tn.line;
  const std::string text = tn.ContentText(text_line);

  // Parse it; any problem in the text means no function.
  const SourceLoc start = index.LocAt(t.document, text_line);
  const int errors_before = diag.error_count();
  const Table table = ParseTable(text, *FindTableSpec("XY_PAIR"), start, diag);
  if (diag.error_count() != errors_before) return std::nullopt;
  return PiecewiseLinearFromTable(table, start, index.Describe(function_element), diag);
}

std::optional<FunctionScale> FunctionScaleFromDeck(const DeckIndex& index, ElementIndex element,
                                                   Diagnostics& diag) {
  const Node& n = *index.at(element).node;
  const bool usage = n.name == "FUNC_USAGE.2D";
  if (!usage && n.name != "FUNC_MOD") {
    throw std::invalid_argument("FunctionScaleFromDeck: element " + std::to_string(element) +
                                " is " + index.Describe(element) +
                                ", not a FUNC_USAGE.2D or FUNC_MOD");
  }

  // One attribute: its value, or the default when absent; nullopt after a diagnostic.
  bool ok = true;
  auto read = [&](std::string_view name, double fallback) {
    const Attribute* a = n.FindAttribute(name);
    if (!a) return fallback;
    const EvalResult r = index.EvaluateScalar(element, a->value);
    if (!r.ok || r.values.size() != 1 || !std::isfinite(r.values[0])) {
      diag.Error(index.Loc(element, *a),
                 "bad value of " + a->name + " '" + Quote(Trim(a->value)) +
                     "': " + (r.ok ? std::string("not a finite number") : r.error));
      ok = false;
      return fallback;
    }
    return r.values[0];
  };
  FunctionScale s;
  s.x_scale = read("X_SCALE", 1.0);
  s.y_scale = read("Y_SCALE", 1.0);
  if (usage) {
    s.x_offset = read("X_OFFSET", 0.0);
    s.y_offset = read("Y_OFFSET", 0.0);
  }

  // X_SCALE divides the argument.
  if (ok && s.x_scale == 0.0) {
    diag.Error(index.Loc(element, *n.FindAttribute("X_SCALE")),
               "X_SCALE of " + index.Describe(element) + " must not be 0 (it divides x)");
    ok = false;
  }

  // Only linear interpolation is implemented.
  if (usage) {
    if (const Attribute* a = n.FindAttribute("INTERPOLATION"); a && Trim(a->value) == "SPLINE") {
      diag.Warning(index.Loc(element, *a),
                   "INTERPOLATION=\"SPLINE\" is not supported; the function is interpolated "
                   "linearly");
    }
  }
  if (!ok) return std::nullopt;
  return s;
}

}  // namespace manikin
