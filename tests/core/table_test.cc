#include "manikin/core/table.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace manikin {
namespace {

TEST(TableTest, XyPairsWithFortranNumbersAndRowLines) {
  Diagnostics d;
  const Table t =
      ParseTable("\n|    XI         YI    |\n  0.0000E+00 0.0\n\t5.0E-03\t5.0D+01\n  .1 2.\n",
                 *FindTableSpec("XY_PAIR"), {"f.xml", 10}, d);
  EXPECT_TRUE(d.empty());
  EXPECT_EQ(t.header, (std::vector<std::string>{"XI", "YI"}));
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[1].line, 13);
  EXPECT_DOUBLE_EQ(t.rows[1].values[1], 50.0);
  EXPECT_DOUBLE_EQ(t.rows[2].values[0], 0.1);
}

TEST(TableTest, Errors) {
  const TableSpec& xy = *FindTableSpec("XY_PAIR");
  const TableSpec& tri = *FindTableSpec("ELEMENT.TRIAD3");
  auto errors = [](std::string_view text, const TableSpec& spec) {
    Diagnostics d;
    ParseTable(text, spec, {"f.xml", 1}, d);
    return testing::Lines(d);
  };
  EXPECT_EQ(errors("\n0 0\n", xy),
            std::vector<std::string>{"f.xml:2: error: a XY_PAIR table starts with a header line "
                                     "such as '| XI YI |', not '0 0'"});
  EXPECT_EQ(errors("| XI YI ZI |\n", xy),
            std::vector<std::string>{
                "f.xml:1: error: the header of a XY_PAIR table names 3 columns; it has 2 (XI YI)"});
  EXPECT_EQ(errors("| XI YI |\n1 2 3\n1 x\n", xy),
            (std::vector<std::string>{
                "f.xml:2: error: table row has 3 values; the XY_PAIR table has 2 columns (XI YI)",
                "f.xml:3: error: column YI needs a finite number, got 'x'"}));
  EXPECT_EQ(errors("| ID PART N1 N2 N3 |\n1 2 3 4 5.5\n", tri),
            std::vector<std::string>{"f.xml:2: error: column N3 needs an integer, got '5.5'"});
  EXPECT_EQ(errors("| XI YI |\n", xy),
            std::vector<std::string>{"f.xml:1: error: the XY_PAIR table has a header but no rows"});
  EXPECT_EQ(
      errors("  \n", xy),
      std::vector<std::string>{
          "f.xml:1: error: empty XY_PAIR table: expected a header line '| XI YI |' and rows"});
}

}  // namespace
}  // namespace manikin
