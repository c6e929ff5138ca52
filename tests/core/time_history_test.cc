#include "manikin/core/time_history.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "test_util.h"

namespace manikin {
namespace {

using testing::TempDir;

// The values that break naive printing: short decimals, extremes, subnormals, signed zero.
std::vector<double> HardValues() {
  const double inf = std::numeric_limits<double>::infinity();
  return {0.1,
          1e-300,
          -0.0,
          0.0,
          5e-324,  // smallest subnormal
          2.2250738585072014e-308,
          std::numeric_limits<double>::max(),
          -std::numeric_limits<double>::max(),
          std::numbers::pi,
          1.0 / 3.0,
          -123456789.123456789,
          1e22,
          inf,
          -inf,
          std::numeric_limits<double>::quiet_NaN()};
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::vector<TimeHistoryColumn> HeadColumns() {
  return {{"/Ped/Head_bod", "X", "m/s^2", "CFC1000"},
          {"/Ped/Head_bod", "Y", "m/s^2", "CFC1000"},
          {"/Ped/Head_bod", "R", "m/s^2", "NONE"}};
}

TEST(TimeHistoryTest, WriterAndReaderAgreeBitForBit) {
  TempDir dir;
  const std::string path = dir.path() + "/head.csv";
  const std::vector<double> hard = HardValues();
  // Awkward header texts: a comma, a quote, surrounding blanks, an empty component.
  std::vector<TimeHistoryColumn> columns = {{"Belt, shoulder", "F", "N", "CFC60"},
                                            {"say \"hi\"", "", "-", "NONE"},
                                            {" padded ", "X", "m/s^2", "CFC1000"}};
  TimeHistoryWriter w;
  ASSERT_EQ(w.Open(path, columns), "");
  for (size_t r = 0; r < hard.size(); ++r) {
    const double row[3] = {hard[r], hard[(r + 5) % hard.size()], -hard[r]};
    ASSERT_EQ(w.Append(1e-5 * static_cast<double>(r) + 0.1, row), "");
  }
  ASSERT_EQ(w.Close(), "");

  const ReadResult<TimeHistory> r = ReadTimeHistory(path);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r.diagnostics.empty());
  const TimeHistory& th = *r.value;
  ASSERT_EQ(th.columns.size(), 3u);
  for (size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(th.columns[c].signal, columns[c].signal);
    EXPECT_EQ(th.columns[c].component, columns[c].component);
    EXPECT_EQ(th.columns[c].unit, columns[c].unit);
    EXPECT_EQ(th.columns[c].filter, columns[c].filter);
  }
  ASSERT_EQ(th.time.size(), hard.size());
  for (size_t row = 0; row < hard.size(); ++row) {
    EXPECT_TRUE(SameBits(th.time[row], 1e-5 * static_cast<double>(row) + 0.1));
    EXPECT_TRUE(SameBits(th.values[0][row], hard[row])) << row;
    EXPECT_TRUE(SameBits(th.values[1][row], hard[(row + 5) % hard.size()])) << row;
    EXPECT_TRUE(SameBits(th.values[2][row], -hard[row])) << row;
  }
}

// The text of a double is std::to_chars' shortest form, character for character (the
// writer has its own faster conversion): over random bit patterns, short decimals and their
// neighbours, powers of two and their neighbours, and the times of output grids.
TEST(TimeHistoryTest, NumbersAreTheShortestFormOfToChars) {
  long checked = 0, differ = 0;
  auto check = [&](double x) {
    char buf[64];
    const std::string expected(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
    const std::string text = FormatRoundTrip(x);
    ++checked;
    if (text != expected && ++differ <= 10)
      ADD_FAILURE() << "'" << text << "' instead of '" << expected << "'";
  };
  std::mt19937_64 random(15);
  for (int i = 0; i < 500000; ++i) {
    const uint64_t bits = random();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    check(x);
  }
  for (int m = 1; m < 3000; ++m) {
    for (int e = -30; e <= 30; ++e) {
      const double x = m * std::pow(10.0, e);
      check(x);
      check(-x);
      check(std::nextafter(x, 0.0));
      check(std::nextafter(x, INFINITY));
    }
  }
  for (int e = -1074; e <= 1023; ++e) {
    const double x = std::ldexp(1.0, e);
    check(x);
    check(std::nextafter(x, 0.0));
    check(std::nextafter(x, INFINITY));
  }
  for (int i = 0; i <= 100000; ++i) {
    check(i / 1e5);
    check(i * 1e-4);
    check(i / 3.0);
  }
  for (double x : HardValues()) check(x);
  EXPECT_EQ(differ, 0) << "of " << checked;
}

TEST(TimeHistoryTest, TheFileLooksAsDocumented) {
  TempDir dir;
  const std::string path = dir.path() + "/head.csv";
  TimeHistoryWriter w;
  ASSERT_EQ(w.Open(path, HeadColumns()), "");
  const double row0[] = {0, 0, 0};
  const double row1[] = {0.1, -0.0125, 9.81};
  ASSERT_EQ(w.Append(0, row0), "");
  ASSERT_EQ(w.Append(1e-5, row1), "");
  ASSERT_EQ(w.Close(), "");
  std::ifstream f(path);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text,
            "# manikin time-history 1\n"
            "signal,/Ped/Head_bod,/Ped/Head_bod,/Ped/Head_bod\n"
            "component,X,Y,R\n"
            "unit,m/s^2,m/s^2,m/s^2\n"
            "filter,CFC1000,CFC1000,NONE\n"
            "0,0,0,0\n"
            "1e-05,0.1,-0.0125,9.81\n");
}

TEST(TimeHistoryTest, ReadableAfterFlushAndAfterDestructionWithoutClose) {
  TempDir dir;
  const std::string path = dir.path() + "/open.csv";
  {
    TimeHistoryWriter w;
    ASSERT_EQ(w.Open(path, HeadColumns()), "");
    // Header only: an empty run.
    ReadResult<TimeHistory> r = ReadTimeHistory(path);
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_EQ(r.value->columns.size(), 3u);
    EXPECT_TRUE(r.value->time.empty());
    EXPECT_EQ(r.value->values, std::vector<std::vector<double>>(3));
    for (int i = 0; i < 3; ++i) {
      const double v[] = {double(i), 2.0 * i, 3.0 * i};
      ASSERT_EQ(w.Append(i * 1e-3, v), "");
    }
    ASSERT_EQ(w.Flush(), "");
    r = ReadTimeHistory(path);
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_EQ(r.value->time.size(), 3u);
    EXPECT_TRUE(r.diagnostics.empty());
    const double v[] = {7, 8, 9};
    ASSERT_EQ(w.Append(0.004, v), "");
    EXPECT_EQ(w.row_count(), 4u);
  }  // destroyed without Close
  const ReadResult<TimeHistory> r = ReadTimeHistory(path);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r.value->time.size(), 4u);
  EXPECT_EQ(r.value->values[2][3], 9.0);
}

// A run that dies (no destructor, no stdio flush at exit) keeps every row up to its last
// flush; the rows appended after it are still in the buffer.
TEST(TimeHistoryTest, AProcessThatDiesKeepsEveryFlushedRow) {
  TempDir dir;
  const std::string path = dir.path() + "/killed.csv";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    TimeHistoryWriter w;
    if (!w.Open(path, HeadColumns()).empty()) _exit(2);
    for (int i = 0; i < 6; ++i) {
      const double v[] = {0.5 * i, 1, 2};
      w.Append(i * 1e-4, v);
      if (i == 4 && !w.Flush().empty()) _exit(3);
    }
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const ReadResult<TimeHistory> r = ReadTimeHistory(path);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r.value->time.size(), 5u);
  EXPECT_EQ(r.value->values[0][4], 2.0);
}

// Rows beyond the buffer reach the file in whole blocks without a flush: a process that
// dies leaves a readable file of the first rows, in order, its partial last row dropped.
TEST(TimeHistoryTest, AProcessThatDiesWithoutFlushKeepsTheWrittenBlocks) {
  TempDir dir;
  const std::string path = dir.path() + "/blocks.csv";
  constexpr int kRows = 20000;  // about 1.2 MB: many buffers
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    TimeHistoryWriter w;
    if (!w.Open(path, HeadColumns()).empty()) _exit(2);
    for (int i = 0; i < kRows; ++i) {
      const double v[] = {1.0 / (i + 3), -0.1 * i, std::sqrt(i + 0.5)};
      if (!w.Append(i * 1e-4, v).empty()) _exit(3);
    }
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const ReadResult<TimeHistory> r = ReadTimeHistory(path);
  ASSERT_TRUE(r.ok()) << r.error();
  const size_t n = r.value->time.size();
  EXPECT_GT(n, size_t{kRows / 2});
  EXPECT_LT(n, size_t{kRows});
  for (size_t i = 0; i < n; ++i) {
    ASSERT_EQ(r.value->time[i], static_cast<double>(i) * 1e-4);
    ASSERT_EQ(r.value->values[0][i], 1.0 / (static_cast<double>(i) + 3));
    ASSERT_EQ(r.value->values[2][i], std::sqrt(static_cast<double>(i) + 0.5));
  }
}

constexpr const char* kHeader =
    "# manikin time-history 1\n"
    "signal,/Ped/Head_bod,/Ped/Head_bod,/Ped/Head_bod\n"
    "component,X,Y,Z\n"
    "unit,m/s^2,m/s^2,m/s^2\n"
    "filter,NONE,NONE,NONE\n";

TEST(TimeHistoryTest, APartialLastRowIsDroppedWithAWarning) {
  const std::string text = std::string(kHeader) + "0,1,2,3\n1e-05,4,5,6\n2e-05,7,8.2";
  const ReadResult<TimeHistory> r = ReadTimeHistoryText(text, "run.csv");
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.value->time, (std::vector<double>{0, 1e-5}));
  EXPECT_EQ(r.value->values[2], (std::vector<double>{3, 6}));
  EXPECT_EQ(r.warnings(), std::vector<std::string>{
                              "run.csv:8: warning: the last line has no end of line (the writer "
                              "stopped while writing it); dropped it"});
  EXPECT_EQ(r.error(), "");
}

TEST(TimeHistoryTest, TruncatedFileOnDisk) {
  TempDir dir;
  const std::string path = dir.path() + "/cut.csv";
  {
    TimeHistoryWriter w;
    ASSERT_EQ(w.Open(path, HeadColumns()), "");
    const double v[] = {0.1, 0.2, 0.30000000000000004};
    ASSERT_EQ(w.Append(0, v), "");
    ASSERT_EQ(w.Append(1, v), "");
  }
  // Cut the last row in the middle of its last number.
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 5);
  const ReadResult<TimeHistory> r = ReadTimeHistory(path);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.value->time.size(), 1u);
  ASSERT_EQ(r.warnings().size(), 1u);
  EXPECT_EQ(r.warnings()[0].substr(0, path.size() + 3), path + ":7:");
}

TEST(TimeHistoryTest, VersionLine) {
  auto error = [](const std::string& text) { return ReadTimeHistoryText(text, "run.csv").error(); };
  EXPECT_EQ(error("# manikin time-history 2\nsignal\ncomponent\nunit\nfilter\n"),
            "run.csv:1: error: time-history format version '2' is not supported (this reader "
            "reads version 1)");
  EXPECT_EQ(error("time,a\n0,1\n"),
            "run.csv:1: error: not a Manikin time-history file: the first line is 'time,a', "
            "expected '# manikin time-history 1'");
  EXPECT_EQ(error(""),
            "run.csv:1: error: empty file; expected the version line '# manikin time-history 1'");
  EXPECT_EQ(error("# manikin time-hist"), "run.csv:1: error: the file ends in the version line");
}

TEST(TimeHistoryTest, HeaderErrors) {
  auto error = [](const std::string& text) { return ReadTimeHistoryText(text, "run.csv").error(); };
  EXPECT_EQ(error("# manikin time-history 1\nsignal,a,b\ncomponent,X,Y\nunit,m,m\n"),
            "run.csv:4: error: the file ends inside the header: the filter row is missing");
  EXPECT_EQ(error("# manikin time-history 1\nsignal,a,b\ncomponent,X,Y\nunit,m,m\nfilt"),
            "run.csv:5: error: the file ends inside the header: the filter row is incomplete");
  EXPECT_EQ(error("# manikin time-history 1\nsignal,a,b\nunit,m,m\n"),
            "run.csv:3: error: expected the 'component' header row, found a row starting with "
            "'unit'");
  EXPECT_EQ(error("# manikin time-history 1\nsignal,a,b\ncomponent,X\nunit,m,m\nfilter,N,N\n"),
            "run.csv:3: error: the component row has 2 cells; the signal row has 3");
  EXPECT_EQ(error("# manikin time-history 1\nsignal,\"a,b\ncomponent,X\n"),
            "run.csv:2: error: unterminated quoted cell 2");
}

TEST(TimeHistoryTest, DataErrorsNameFileLineAndValue) {
  auto error = [](const std::string& rows) {
    return ReadTimeHistoryText(std::string(kHeader) + rows, "run.lac").error();
  };
  EXPECT_EQ(error("0,1,2,3\n1e-5,1,2\n"), "run.lac:7: error: expected 4 values, found 3");
  EXPECT_EQ(error("0,1,2,3\n1e-5,1,2,3,4\n"), "run.lac:7: error: expected 4 values, found 5");
  EXPECT_EQ(error("0,1,1.2.3,3\n"),
            "run.lac:6: error: '1.2.3' in column 3 (/Ped/Head_bod Y) is not a number");
  EXPECT_EQ(error("0,1,,3\n"),
            "run.lac:6: error: '' in column 3 (/Ped/Head_bod Y) is not a number");
  EXPECT_EQ(error("x,1,2,3\n"), "run.lac:6: error: 'x' in column 1 (time) is not a number");
  EXPECT_EQ(error("0,1,2,1e999\n"),
            "run.lac:6: error: '1e999' in column 4 (/Ped/Head_bod Z) is not a number");
  EXPECT_EQ(error("nan,1,2,3\n"), "run.lac:6: error: time 'nan' is not finite");
  EXPECT_EQ(error("0,1,2,3\n0.001,1,2,3\n0.001,1,2,3\n"),
            "run.lac:8: error: time 0.001 is not after the previous row's time 0.001");
}

// What another program might write with the same layout: CR LF, blanks after separators,
// quoted cells, comment lines, explicit plus signs, %.17g and Fortran-style exponents.
TEST(TimeHistoryTest, ReadsTheLayoutWrittenByOtherPrograms) {
  const std::string text =
      "# manikin time-history 1\r\n"
      "# written by a post-processor\r\n"
      "signal, \"/Ped/Head_bod\", /Ped/Chest_bod\r\n"
      "component, R, X\r\n"
      "unit, m/s^2, m/s^2\r\n"
      "filter, CFC1000, CFC180\r\n"
      "\r\n"
      "0.00000000000000000, +1.5, -2.0E+01\r\n"
      "1.0000000000000001e-05, 0.10000000000000001, 3\r\n";
  const ReadResult<TimeHistory> r = ReadTimeHistoryText(text, "post.csv");
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r.diagnostics.empty());
  const TimeHistory& th = *r.value;
  EXPECT_EQ(th.FindColumn("/Ped/Chest_bod", "X"), 1);
  EXPECT_EQ(th.FindColumn("/Ped/Head_bod", "R"), 0);
  EXPECT_EQ(th.FindColumn("/Ped/Head_bod", "X"), -1);
  EXPECT_EQ(th.columns[1].filter, "CFC180");
  EXPECT_EQ(th.time, (std::vector<double>{0, 1e-5}));
  EXPECT_EQ(th.values[0], (std::vector<double>{1.5, 0.1}));
  EXPECT_EQ(th.values[1], (std::vector<double>{-20, 3}));
}

TEST(TimeHistoryTest, WholeHistoryAtOnce) {
  TempDir dir;
  TimeHistory th;
  th.columns = HeadColumns();
  th.time = {0, 0.5, 1};
  th.values = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  ASSERT_EQ(WriteTimeHistory(dir.path() + "/all.csv", th), "");
  const ReadResult<TimeHistory> r = ReadTimeHistory(dir.path() + "/all.csv");
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.value->time, th.time);
  EXPECT_EQ(r.value->values, th.values);
}

TEST(TimeHistoryTest, FileErrorsAndMisuse) {
  TempDir dir;
  const std::string missing = dir.path() + "/missing.csv";
  EXPECT_EQ(ReadTimeHistory(missing).error(),
            missing + ": error: cannot open: No such file or directory");
  TimeHistoryWriter w;
  EXPECT_EQ(w.Open(dir.path() + "/no/such/dir.csv", HeadColumns()),
            "cannot create " + dir.path() + "/no/such/dir.csv: No such file or directory");
  const double v3[] = {1, 2, 3};
  EXPECT_THROW(w.Append(0, v3), std::logic_error);
  ASSERT_EQ(w.Open(dir.path() + "/ok.csv", HeadColumns()), "");
  const double v2[] = {1, 2};
  EXPECT_THROW(w.Append(0, v2), std::invalid_argument);
  ASSERT_EQ(w.Append(0, v3), "");
  EXPECT_THROW(w.Append(0, v3), std::invalid_argument);
  EXPECT_THROW(w.Append(std::nan(""), v3), std::invalid_argument);
  EXPECT_THROW(w.Open(dir.path() + "/bad.csv", {{"a\nb", "X", "m", "NONE"}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace manikin
