#pragma once
// Functions of one variable as the deck writes them: FUNCTION.XY tables, scaled and offset
// by FUNC_USAGE.2D and FUNC_MOD (docs/theory/characteristics.md).
//
// A PiecewiseLinear is plain data: a table of strictly increasing abscissae with their
// ordinates, plus the scale and offsets through which it is used. Evaluation is a pure
// function of the argument. Between table points the function is interpolated linearly;
// beyond the table it is EXTRAPOLATED LINEARLY along the first or last segment (the usual
// convention of MADYMO-style load functions, so that a stiffness keeps growing past the
// last tabulated deflection instead of saturating). A table of a single point is a
// constant.
//
// Scaling. With the table function f(u), the function in use is
//
//   y(x) = Y_SCALE * f(x / X_SCALE - X_OFFSET) + Y_OFFSET
//
// X_SCALE is what one table abscissa unit is worth in the unit of x: a FUNC_USAGE.2D with
// X_SCALE="0.001" ("Convert mm to m") means the table's abscissae are millimetres, so the
// function of a deflection d in metres is f(d / 0.001). X_OFFSET is in table units (it
// shifts the table before scaling), Y_OFFSET in the unit of y (after scaling). X_SCALE must
// not be zero.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "manikin/core/deck_index.h"
#include "manikin/core/diagnostics.h"
#include "manikin/core/table.h"

namespace manikin {

// The scale and offsets of y(x) = y_scale * f(x / x_scale - x_offset) + y_offset.
struct FunctionScale {
  double x_scale = 1.0;   // [unit of x per table abscissa unit] X_SCALE, non-zero
  double y_scale = 1.0;   // [unit of y per table ordinate unit] Y_SCALE
  double x_offset = 0.0;  // [table abscissa unit] X_OFFSET
  double y_offset = 0.0;  // [unit of y] Y_OFFSET
};

// The scale of `outer` applied to a function already scaled by `inner`:
// outer(inner(f)) as one FunctionScale. X scales multiply, Y scales multiply,
// x_offset = inner.x_offset + outer.x_offset / inner.x_scale and
// y_offset = outer.y_scale * inner.y_offset + outer.y_offset.
FunctionScale Compose(const FunctionScale& inner, const FunctionScale& outer);

// A piecewise-linear function with linear extrapolation, scaled by a FunctionScale.
class PiecewiseLinear {
 public:
  // `x` strictly increasing and finite, `y` finite and of the same non-zero size, the
  // scale finite with a non-zero x_scale. Violations are API misuse and throw
  // std::invalid_argument naming the offending index and values; deck input goes through
  // PiecewiseLinearFromTable or FunctionFromDeck, which report diagnostics instead.
  PiecewiseLinear(std::vector<double> x, std::vector<double> y, FunctionScale scale = {});

  // The constant function y(x) = value (a one-point table).
  static PiecewiseLinear Constant(double value);

  // y(x), interpolated inside the table and extrapolated linearly outside it.
  double Evaluate(double x) const;
  // The same y(x), bit for bit, with the table search started at `segment`: the caller's
  // record of the segment this function used last (0 for a fresh one, any value is safe),
  // left at the segment used now. While x moves within a segment or into its neighbour
  // the lookup is O(1); otherwise it is the binary search of Evaluate(x). A step loop keeps
  // one record per use of a function (next to its state), so that repeated evaluations at
  // slowly moving arguments skip the search.
  double Evaluate(double x, uint32_t& segment) const;
  // dy/dx at x: Y_SCALE / X_SCALE times the slope of the table segment that holds
  // u = x / X_SCALE - X_OFFSET. At a table point the segment to the right of it (in u) is
  // used; before the first point the first segment and from the last point on the last
  // segment. Zero for a one-point table.
  double Slope(double x) const;

  // This function used through one more scale (FUNC_MOD, then FUNC_USAGE.2D).
  PiecewiseLinear Scaled(const FunctionScale& outer) const;

  // The table abscissae and ordinates (unscaled, as written) and the scale.
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  const FunctionScale& scale() const { return scale_; }
  // Number of table points (at least 1).
  size_t size() const { return x_.size(); }

 private:
  // Index of the segment [x_i, x_i+1] used at table abscissa u (0 for a one-point table).
  size_t Segment(double u) const;
  // The segment Segment(u) would give, checking `hint` and its neighbours first.
  size_t SegmentFrom(double u, size_t hint) const;
  // The table function f(u) and its slope, without scale; the first at segment `i`.
  double TableValue(double u) const;
  double TableValueAt(double u, size_t i) const { return y_[i] + slope_[i] * (u - x_[i]); }
  double TableSlope(double u) const;

  std::vector<double> x_;      // [table abscissa unit] (n), strictly increasing
  std::vector<double> y_;      // [table ordinate unit] (n)
  std::vector<double> slope_;  // [ordinate per abscissa unit] (n - 1) segment slopes
  FunctionScale scale_;
  bool unscaled_ = true;  // the scale is the identity: Evaluate skips it
};

// Builds a function from the rows of an XY_PAIR table. `what` names the function in
// messages ("FUNCTION.XY 'fid_63'"); `table_loc` is where the table text starts. Errors
// (no rows, a row without exactly two values, abscissae that do not strictly increase) go
// to `diag` with the row's line, and the result is nullopt.
std::optional<PiecewiseLinear> PiecewiseLinearFromTable(const Table& table,
                                                        const SourceLoc& table_loc,
                                                        std::string_view what, Diagnostics& diag);

// Reads a FUNCTION.XY element of the deck: its TABLE child (TYPE="XY_PAIR") parsed with the
// deck's file and lines, as a function with unit scale. Errors with file:line go to `diag`
// and give nullopt: a FUNCTION.ENCRYPTED (cannot be read), no TABLE or more than one, a
// TABLE that is not XY_PAIR, any problem in the table text, and abscissae that do not
// strictly increase. The messages are the checker's where the checker reports the same
// problem, so that they merge after Diagnostics::SortAndUnique. Passing an element that is
// neither FUNCTION.XY nor FUNCTION.ENCRYPTED throws std::invalid_argument.
std::optional<PiecewiseLinear> FunctionFromDeck(const DeckIndex& index,
                                                ElementIndex function_element, Diagnostics& diag);

// Reads the scale of a FUNC_USAGE.2D or FUNC_MOD element (X_SCALE, Y_SCALE and, for
// FUNC_USAGE.2D, X_OFFSET and Y_OFFSET; absent attributes take the schema defaults 1 and
// 0). Errors with file:line (a value that does not evaluate, X_SCALE = 0) give nullopt.
// INTERPOLATION="SPLINE" is read as LINEAR with a warning. Passing another element throws
// std::invalid_argument.
std::optional<FunctionScale> FunctionScaleFromDeck(const DeckIndex& index, ElementIndex element,
                                                   Diagnostics& diag);

}  // namespace manikin
