#pragma once
// Time histories: one CSV file per signal family (docs/file-formats.md, "Time histories").
//
//   # manikin time-history 1
//   signal,/Ped/Head_bod,/Ped/Head_bod,/Ped/Head_bod,/Ped/Head_bod
//   component,X,Y,Z,R
//   unit,m/s^2,m/s^2,m/s^2,m/s^2
//   filter,CFC1000,CFC1000,CFC1000,CFC1000
//   0,0,0,0,0
//   1e-05,0.1,-0.0125,9.81,9.8108
//
// After the version line come four header rows, each starting with its label, that name
// the signal, component, unit and filter of every data column; then one row per output
// time with the time [s] in the first cell. Numbers are written in the shortest form that
// reads back to the same double. The writer collects rows in its file's buffer and writes
// them in blocks (OutputFile::kBufferSize), at Flush and at Close, so a process that dies
// leaves a file with every row up to its last flush and perhaps part of the next block; the
// reader drops a last line that has no end of line (a row the writer did not finish) and
// says so in a warning.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "manikin/core/output_file.h"
#include "manikin/core/read_result.h"

namespace manikin {

// What one data column holds.
struct TimeHistoryColumn {
  std::string signal;     // e.g. "/Ped/Head_bod" or an output element's name
  std::string component;  // e.g. "X", "Y", "Z", "R" (resultant); may be empty
  std::string unit;       // e.g. "m/s^2", "N", "rad"
  std::string filter;     // "NONE", "CFC60", "CFC1000", ...
};

// The content of a time-history file.
struct TimeHistory {
  std::vector<TimeHistoryColumn> columns;   // the data columns, without time (ncol)
  std::vector<double> time;                 // [s] (nrow), strictly increasing
  std::vector<std::vector<double>> values;  // [column's unit] (ncol)(nrow): values[c][r]

  // Index of the column with this signal and component, or -1.
  int FindColumn(std::string_view signal, std::string_view component) const;
};

// Writes a time-history file row by row through a buffer (each row formatted once, into a
// reused row buffer, without allocation), flushed by Flush and Close.
//
// Write failures (disk full) are returned as messages; the first one is sticky. Misuse
// throws: Append before Open or after Close (std::logic_error), a wrong number of values,
// a time that is not finite or not after the previous one, a header text with an end of
// line (std::invalid_argument).
class TimeHistoryWriter {
 public:
  TimeHistoryWriter() = default;
  ~TimeHistoryWriter();  // closes the file
  TimeHistoryWriter(TimeHistoryWriter&&) noexcept = default;
  TimeHistoryWriter& operator=(TimeHistoryWriter&&) noexcept = default;

  // Creates (or truncates) `path` and writes the version line and the header rows.
  // Returns "" on success, else what failed ("cannot create run/x.csv: ...").
  std::string Open(const std::string& path, std::vector<TimeHistoryColumn> columns);
  // Writes one row: time [s] and one value per column, into the buffer. "" on success.
  std::string Append(double time, std::span<const double> values);
  // Hands every appended row to the operating system. "" on success.
  std::string Flush();
  // Closes the file; "" when every write succeeded. Open may be called again afterwards.
  std::string Close();

  bool is_open() const { return file_.is_open(); }
  const std::vector<TimeHistoryColumn>& columns() const { return columns_; }
  size_t row_count() const { return rows_; }

 private:
  OutputFile file_;
  std::vector<TimeHistoryColumn> columns_;
  std::string row_;  // reused row buffer
  size_t rows_ = 0;
  double last_time_ = 0;
};

// Writes a whole time history at once through TimeHistoryWriter, to a temporary name that
// is renamed to `path` when every row is written (no half file, also on failure). "" on
// success.
std::string WriteTimeHistory(const std::string& path, const TimeHistory& history);

// CSV cells as the time-history files write them (RFC 4180): AppendCsvCell quotes a cell
// that holds a comma, a quote or surrounding blanks; SplitCsvCells splits one line, trims
// unquoted cells, and returns "" or what is wrong with the quoting.
void AppendCsvCell(std::string& out, std::string_view cell);
std::string SplitCsvCells(std::string_view line, std::vector<std::string>& cells);

// Reads a time-history file written by TimeHistoryWriter or by any program that writes the
// same layout (docs/file-formats.md). The first error ends reading; a partial last line is
// dropped with a warning. Errors are in compiler form: `run.csv:17: error: expected 13
// values, found 12`.
ReadResult<TimeHistory> ReadTimeHistory(const std::string& path);
// The same for text already in memory; `file_name` is used in the diagnostics.
ReadResult<TimeHistory> ReadTimeHistoryText(std::string_view text, const std::string& file_name);

}  // namespace manikin
