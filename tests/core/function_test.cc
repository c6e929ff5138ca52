#include "manikin/core/function.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "manikin/core/deck_index.h"
#include "test_util.h"

namespace manikin {
namespace {

// f: (0, 0), (1, 10), (3, 14): slopes 10 then 2.
PiecewiseLinear ThreePoints(FunctionScale scale = {}) {
  return PiecewiseLinear({0.0, 1.0, 3.0}, {0.0, 10.0, 14.0}, scale);
}

// Table points are reproduced exactly, values between them are on the chord.
TEST(FunctionTest, InterpolatesLinearlyAndHitsTablePointsExactly) {
  const PiecewiseLinear f = ThreePoints();
  EXPECT_EQ(f.Evaluate(0.0), 0.0);
  EXPECT_EQ(f.Evaluate(1.0), 10.0);
  EXPECT_EQ(f.Evaluate(3.0), 14.0);
  EXPECT_DOUBLE_EQ(f.Evaluate(0.25), 2.5);
  EXPECT_DOUBLE_EQ(f.Evaluate(2.0), 12.0);
}

// Beyond the table the first and last segments continue as straight lines.
TEST(FunctionTest, ExtrapolatesTheEndSegmentsLinearly) {
  const PiecewiseLinear f = ThreePoints();
  EXPECT_DOUBLE_EQ(f.Evaluate(-0.5), -5.0);  // first segment, slope 10
  EXPECT_DOUBLE_EQ(f.Evaluate(5.0), 18.0);   // last segment, slope 2
  EXPECT_DOUBLE_EQ(f.Evaluate(103.0), 214.0);
}

// The slope is the segment's; at a table point the segment to the right is used.
TEST(FunctionTest, SlopeIsTheSegmentSlopeRightSidedAtPoints) {
  const PiecewiseLinear f = ThreePoints();
  EXPECT_DOUBLE_EQ(f.Slope(-1.0), 10.0);
  EXPECT_DOUBLE_EQ(f.Slope(0.0), 10.0);
  EXPECT_DOUBLE_EQ(f.Slope(0.999), 10.0);
  EXPECT_DOUBLE_EQ(f.Slope(1.0), 2.0);
  EXPECT_DOUBLE_EQ(f.Slope(3.0), 2.0);
  EXPECT_DOUBLE_EQ(f.Slope(50.0), 2.0);
}

// A one-point table is a constant with zero slope.
TEST(FunctionTest, OnePointIsAConstant) {
  const PiecewiseLinear f({2.0}, {7.5});
  for (double x : {-1e6, 0.0, 2.0, 3.0, 1e9}) {
    EXPECT_EQ(f.Evaluate(x), 7.5);
    EXPECT_EQ(f.Slope(x), 0.0);
  }
  EXPECT_EQ(PiecewiseLinear::Constant(-3.0).Evaluate(12.0), -3.0);
}

// y = Y_SCALE * f(x / X_SCALE - X_OFFSET) + Y_OFFSET, checked at exact values.
TEST(FunctionTest, ScaleAndOffsetsFollowTheDefinition) {
  const FunctionScale s{.x_scale = 0.5, .y_scale = 2.0, .x_offset = 1.0, .y_offset = 3.0};
  const PiecewiseLinear g = ThreePoints(s);
  // x = 1 -> u = 1 / 0.5 - 1 = 1 -> 2 * 10 + 3.
  EXPECT_DOUBLE_EQ(g.Evaluate(1.0), 23.0);
  // x = 0.5 -> u = 0 -> 2 * 0 + 3.
  EXPECT_DOUBLE_EQ(g.Evaluate(0.5), 3.0);
  // x = 1.5 -> u = 2 -> 2 * 12 + 3.
  EXPECT_DOUBLE_EQ(g.Evaluate(1.5), 27.0);
  // x = 0 -> u = -1 (extrapolated) -> 2 * -10 + 3.
  EXPECT_DOUBLE_EQ(g.Evaluate(0.0), -17.0);
  // dy/dx = Y_SCALE / X_SCALE * table slope.
  EXPECT_DOUBLE_EQ(g.Slope(0.75), 2.0 / 0.5 * 10.0);
  EXPECT_DOUBLE_EQ(g.Slope(1.5), 2.0 / 0.5 * 2.0);
}

// FUNC_USAGE.2D X_SCALE="0.001" "Convert mm to m": a table in mm used with metres.
TEST(FunctionTest, MillimetreTableUsedInMetres) {
  // 0 N at 0 mm, 1000 N at 10 mm: 100 N/mm = 1e5 N/m.
  const PiecewiseLinear f({0.0, 10.0}, {0.0, 1000.0}, {.x_scale = 0.001});
  EXPECT_DOUBLE_EQ(f.Evaluate(0.005), 500.0);   // 5 mm
  EXPECT_DOUBLE_EQ(f.Evaluate(0.010), 1000.0);  // 10 mm
  EXPECT_DOUBLE_EQ(f.Evaluate(0.020), 2000.0);  // 20 mm, extrapolated
  EXPECT_DOUBLE_EQ(f.Slope(0.005), 1e5);        // [N/m]
}

// Composing two scales is the same as applying them one after the other.
TEST(FunctionTest, ComposedScalesEqualSuccessiveScaling) {
  const FunctionScale inner{
      .x_scale = 0.7709, .y_scale = 0.59428, .x_offset = 0.2, .y_offset = -1.0};
  const FunctionScale outer{.x_scale = 0.001, .y_scale = 3.0, .x_offset = 5.0, .y_offset = 4.0};
  const PiecewiseLinear f = ThreePoints();
  const PiecewiseLinear g = f.Scaled(inner);
  const PiecewiseLinear h = g.Scaled(outer);
  for (double x : {-0.01, 0.0, 0.004, 0.0055, 0.01, 0.5}) {
    const double by_hand =
        outer.y_scale * g.Evaluate(x / outer.x_scale - outer.x_offset) + outer.y_offset;
    EXPECT_NEAR(h.Evaluate(x), by_hand, 1e-12 * (1.0 + std::abs(by_hand))) << "x = " << x;
  }
}

// The segment record: every lookup started from it gives the value of a fresh lookup, bit
// for bit, and leaves the segment that holds the argument.
TEST(FunctionTest, SegmentRecordGivesTheFreshLookupsValues) {
  // Five points (four segments), used plain and scaled.
  const std::vector<double> x{-2.0, -0.5, 0.0, 1.0, 4.0}, y{3.0, -1.0, 0.5, 2.0, -6.0};
  for (const FunctionScale& scale :
       {FunctionScale{},
        FunctionScale{.x_scale = 0.001, .y_scale = 3.0, .x_offset = 0.5, .y_offset = -2.0}}) {
    const PiecewiseLinear f(x, y, scale);
    // Arguments in table units: beyond both ends, at every point, just either side of
    // every point, and inside every segment.
    std::vector<double> u{-1e6, -7.0, -2.0000001, 4.0000001, 9.0, 1e9};
    for (double xi : x) {
      u.insert(u.end(), {xi, std::nextafter(xi, -1e300), std::nextafter(xi, 1e300)});
    }
    for (size_t i = 0; i + 1 < x.size(); ++i) u.push_back(0.5 * (x[i] + x[i + 1]));
    std::vector<double> args;
    for (double ui : u) args.push_back((ui + scale.x_offset) * scale.x_scale);
    // Forwards, backwards, and jumping about: one record through every sequence; from every
    // starting record, including one beyond the table's segments.
    std::vector<double> back(args.rbegin(), args.rend()), jumps;
    for (size_t i = 0; i < args.size(); ++i) jumps.push_back(args[(7 * i) % args.size()]);
    std::sort(args.begin(), args.end());
    std::sort(back.rbegin(), back.rend());
    for (const std::vector<double>* seq : {&args, &back, &jumps}) {
      for (uint32_t start : {0u, 1u, 2u, 3u, 99u}) {
        uint32_t segment = start;
        for (double a : *seq) {
          const double fresh = f.Evaluate(a);
          EXPECT_EQ(f.Evaluate(a, segment), fresh) << "x = " << a << ", from " << start;
          EXPECT_LE(segment, 3u);
          // The record is the segment that holds the argument (0 before, 3 beyond).
          const double ua = a / scale.x_scale - scale.x_offset;
          const uint32_t expected = ua < x[1] ? 0 : ua < x[2] ? 1 : ua < x[3] ? 2 : 3;
          EXPECT_EQ(segment, expected) << "x = " << a;
        }
      }
    }
  }
  // A one-point table is the constant whatever the record, and a NaN stays a NaN.
  uint32_t segment = 5;
  EXPECT_EQ(PiecewiseLinear::Constant(2.5).Evaluate(1.0, segment), 2.5);
  EXPECT_TRUE(std::isnan(PiecewiseLinear(x, y).Evaluate(std::nan(""), segment)));
}

// Misuse of the constructor throws, naming the problem.
TEST(FunctionTest, BadTablesThrow) {
  EXPECT_THROW(PiecewiseLinear({}, {}), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear({0.0, 1.0}, {0.0}), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear({0.0, 0.0}, {0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear({1.0, 0.0}, {0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(PiecewiseLinear({0.0, 1.0}, {0.0, 1.0}, {.x_scale = 0.0}), std::invalid_argument);
  try {
    PiecewiseLinear({0.0, 2.0, 1.0}, {0.0, 1.0, 2.0});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "PiecewiseLinear: abscissae must increase strictly: x[2] = 1 follows "
                 "x[1] = 2");
  }
}

// A Table of XY_PAIR rows becomes a function; bad rows give diagnostics at their line.
TEST(FunctionTest, FromTable) {
  Diagnostics d;
  const Table good =
      ParseTable("| XI YI |\n0 0\n1 10\n", *FindTableSpec("XY_PAIR"), {"f.xml", 5}, d);
  const auto f = PiecewiseLinearFromTable(good, {"f.xml", 5}, "FUNCTION.XY 'k'", d);
  ASSERT_TRUE(f.has_value());
  EXPECT_TRUE(d.empty());
  EXPECT_DOUBLE_EQ(f->Evaluate(0.5), 5.0);

  const Table bad =
      ParseTable("| XI YI |\n0 0\n1 10\n1 12\n", *FindTableSpec("XY_PAIR"), {"f.xml", 5}, d);
  EXPECT_FALSE(PiecewiseLinearFromTable(bad, {"f.xml", 5}, "FUNCTION.XY 'k'", d).has_value());
  EXPECT_EQ(
      testing::Lines(d),
      std::vector<std::string>{
          "f.xml:8: error: abscissae of FUNCTION.XY 'k' must increase: XI = 1 follows XI = 1"});

  Diagnostics e;
  EXPECT_FALSE(PiecewiseLinearFromTable(Table{}, {"f.xml", 5}, "FUNCTION.XY 'k'", e).has_value());
  EXPECT_EQ(testing::Lines(e),
            std::vector<std::string>{"f.xml:5: error: FUNCTION.XY 'k' has no table rows"});
}

// A deck with functions, good and bad; line numbers are those of the raw string.
constexpr const char* kFunctionDeck = R"(<MADYMO RELEASE="R7.6">
<CONTROL_ANALYSIS.TIME TIME_END="0.1" TIME_STEP="1e-5"/>
<SYSTEM.MODEL ID="1" NAME="Sys">
<FUNCTION.XY ID="1" NAME="good">
<TABLE TYPE="XY_PAIR">
<![CDATA[
|    XI         YI    |
   0.0000E+00 0.0000E+00
   5.0000E-03 5.0000E+01
   1.0000E-02 2.0000E+02
]]>
</TABLE>
</FUNCTION.XY>
<FUNCTION.XY ID="2" NAME="decreasing">
<TABLE TYPE="XY_PAIR">
<![CDATA[
| XI YI |
0.0 0.0
0.2 1.0
0.1 2.0
]]>
</TABLE>
</FUNCTION.XY>
<FUNCTION.XY ID="3" NAME="empty">
</FUNCTION.XY>
<FUNCTION.ENCRYPTED ID="4" NAME="secret">
<![CDATA[ 0x5f3a9c ]]>
</FUNCTION.ENCRYPTED>
<FUNCTION.XY ID="5" NAME="badrow">
<TABLE TYPE="XY_PAIR">
<![CDATA[
| XI YI |
0.0 0.0
0.1 x
]]>
</TABLE>
</FUNCTION.XY>
<FUNC_USAGE.2D FUNC="good" X_SCALE="0.001" Y_OFFSET="2*3" DESCRIPTION="Convert mm to m"/>
<FUNC_MOD FUNC="good" X_SCALE="0"/>
</SYSTEM.MODEL>
</MADYMO>
)";

// Reads FUNCTION.XY `name` from kFunctionDeck; the diagnostics go to `lines`.
std::optional<PiecewiseLinear> ReadFunction(const std::string& name,
                                            std::vector<std::string>* lines) {
  Diagnostics d;
  const Deck deck = ReadDeckFromText(kFunctionDeck, "deck.xml", {}, d);
  const DeckIndex index(deck, d);
  EXPECT_TRUE(d.empty()) << testing::Lines(d).front();
  std::optional<PiecewiseLinear> f;
  for (ElementIndex e = 0; e < static_cast<ElementIndex>(index.elements().size()); ++e) {
    if (index.at(e).node->Value("NAME") == name) f = FunctionFromDeck(index, e, d);
  }
  *lines = testing::Lines(d);
  return f;
}

// A good table reads with the deck's numbers.
TEST(FunctionTest, FromDeckGoodTable) {
  std::vector<std::string> lines;
  const auto f = ReadFunction("good", &lines);
  ASSERT_TRUE(f.has_value());
  EXPECT_TRUE(lines.empty());
  EXPECT_EQ(f->size(), 3u);
  EXPECT_DOUBLE_EQ(f->Evaluate(0.0075), 125.0);
}

// Bad functions give nullopt and one diagnostic each at the exact file:line.
TEST(FunctionTest, FromDeckErrorsCarryFileAndLine) {
  std::vector<std::string> lines;
  EXPECT_FALSE(ReadFunction("decreasing", &lines).has_value());
  EXPECT_EQ(lines,
            std::vector<std::string>{
                "deck.xml:20: error: abscissae of FUNCTION.XY 'decreasing' must increase: XI = 0.1 "
                "follows XI = 0.2"});
  EXPECT_FALSE(ReadFunction("empty", &lines).has_value());
  EXPECT_EQ(lines, std::vector<std::string>{
                       "deck.xml:24: error: FUNCTION.XY 'empty' needs a child <TABLE>"});
  EXPECT_FALSE(ReadFunction("secret", &lines).has_value());
  EXPECT_EQ(
      lines,
      std::vector<std::string>{
          "deck.xml:26: error: FUNCTION.ENCRYPTED 'secret' holds vendor-encrypted data, which "
          "cannot be read; supply an open FUNCTION.XY with the same NAME and ID instead"});
  EXPECT_FALSE(ReadFunction("badrow", &lines).has_value());
  EXPECT_EQ(lines, std::vector<std::string>{
                       "deck.xml:34: error: column YI needs a finite number, got 'x'"});
}

// The checker reports the same problems with the same text, so both merge into one line.
TEST(FunctionTest, FromDeckMessagesMergeWithTheCheckers) {
  Diagnostics d;
  const Deck deck = ReadDeckFromText(kFunctionDeck, "deck.xml", {}, d);
  CheckDeck(deck, d);
  const size_t checked = testing::Lines(d).size();
  const DeckIndex index(deck, d);
  for (ElementIndex e : index.ElementsNamed("FUNCTION.XY")) FunctionFromDeck(index, e, d);
  for (ElementIndex e : index.ElementsNamed("FUNCTION.ENCRYPTED")) FunctionFromDeck(index, e, d);
  EXPECT_EQ(testing::Lines(d).size(), checked);
}

// Passing an element that is not a function is API misuse.
TEST(FunctionTest, FromDeckOnANonFunctionThrows) {
  Diagnostics d;
  const Deck deck = ReadDeckFromText(kFunctionDeck, "deck.xml", {}, d);
  const DeckIndex index(deck, d);
  EXPECT_THROW(FunctionFromDeck(index, index.root(), d), std::invalid_argument);
  EXPECT_THROW(FunctionScaleFromDeck(index, index.root(), d), std::invalid_argument);
}

// FUNC_USAGE.2D and FUNC_MOD scales read with defaults and expressions; X_SCALE = 0 is an error.
TEST(FunctionTest, ScaleFromDeck) {
  Diagnostics d;
  const Deck deck = ReadDeckFromText(kFunctionDeck, "deck.xml", {}, d);
  const DeckIndex index(deck, d);
  const auto usage = FunctionScaleFromDeck(index, index.ElementsNamed("FUNC_USAGE.2D").at(0), d);
  ASSERT_TRUE(usage.has_value());
  EXPECT_EQ(usage->x_scale, 0.001);
  EXPECT_EQ(usage->y_scale, 1.0);
  EXPECT_EQ(usage->x_offset, 0.0);
  EXPECT_EQ(usage->y_offset, 6.0);
  EXPECT_TRUE(d.empty());
  EXPECT_FALSE(FunctionScaleFromDeck(index, index.ElementsNamed("FUNC_MOD").at(0), d).has_value());
  EXPECT_EQ(testing::Lines(d),
            std::vector<std::string>{
                "deck.xml:39: error: X_SCALE of FUNC_MOD must not be 0 (it divides x)"});
}

}  // namespace
}  // namespace manikin
