#include "manikin/core/time_history.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "manikin/core/text.h"
#include "output_text.h"

namespace manikin {

namespace {

constexpr std::string_view kVersionLine = "# manikin time-history 1";
constexpr std::string_view kVersionPrefix = "# manikin time-history ";
constexpr const char* kHeaderLabels[] = {"signal", "component", "unit", "filter"};
// Room for one cell: the longest shortest round-trip form of a double
// (`-2.2250738585072014e-308`, 24 characters) and what WriteRoundTrip may write past it.
constexpr size_t kMaxCell = output::kRoundTripRoom;

// ---------------------------------------------------------------- CSV cells

// A cell needs quotes when it holds a separator, a quote or surrounding blanks (which the
// reader would otherwise trim).
bool NeedsQuotes(std::string_view s) {
  if (s.find_first_of(",\"") != std::string_view::npos) return true;
  return !s.empty() &&
         (s.front() == ' ' || s.front() == '\t' || s.back() == ' ' || s.back() == '\t');
}

}  // namespace

void AppendCsvCell(std::string& out, std::string_view cell) {
  if (!NeedsQuotes(cell)) {
    out += cell;
    return;
  }
  out += '"';
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

std::string SplitCsvCells(std::string_view line, std::vector<std::string>& cells) {
  cells.clear();
  size_t i = 0;
  while (true) {
    std::string cell;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i < line.size() && line[i] == '"') {
      ++i;
      while (true) {
        if (i >= line.size()) return "unterminated quoted cell " + std::to_string(cells.size() + 1);
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cell += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        cell += line[i++];
      }
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < line.size() && line[i] != ',') {
        return "text after the closing quote of cell " + std::to_string(cells.size() + 1);
      }
    } else {
      const size_t comma = line.find(',', i);
      const size_t end = comma == std::string_view::npos ? line.size() : comma;
      cell = std::string(Trim(line.substr(i, end - i)));
      i = end;
    }
    cells.push_back(std::move(cell));
    if (i >= line.size()) return "";
    ++i;  // the comma
  }
}

namespace {

void CheckHeaderText(std::string_view what, size_t column, std::string_view text) {
  if (text.find_first_of("\r\n") != std::string_view::npos) {
    throw std::invalid_argument("TimeHistoryWriter::Open: the " + std::string(what) +
                                " of column " + std::to_string(column + 1) + " ('" + Quote(text) +
                                "') contains an end of line");
  }
}

// ---------------------------------------------------------------- reading

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  ReadResult<TimeHistory> Read(std::string_view text) {
    const output::Lines split = output::SplitLines(text);
    const std::vector<std::string_view>& lines = split.lines;
    if (lines.empty() || (lines.size() == 1 && split.partial_last && lines[0].empty())) {
      return Fail(1, "empty file; expected the version line '" + std::string(kVersionLine) + "'");
    }
    TimeHistory th;
    size_t header_rows = 0;  // header rows read so far
    size_t ncell = 0;        // cells per row: time + one per column
    std::vector<std::string> cells;
    for (size_t i = 0; i < lines.size(); ++i) {
      const int line_no = static_cast<int>(i) + 1;
      const std::string_view line = lines[i];
      const bool partial = split.partial_last && i + 1 == lines.size();
      // The version line.
      if (i == 0) {
        if (partial) return Fail(1, "the file ends in the version line");
        if (Trim(line) == kVersionLine) continue;
        if (line.substr(0, kVersionPrefix.size()) == kVersionPrefix) {
          return Fail(1, "time-history format version '" +
                             Quote(Trim(line.substr(kVersionPrefix.size()))) +
                             "' is not supported (this reader reads version 1)");
        }
        return Fail(1, "not a Manikin time-history file: the first line is '" + Quote(line) +
                           "', expected '" + std::string(kVersionLine) + "'");
      }
      // A row the writer did not finish: an incomplete header is an error, a data row is
      // dropped.
      if (partial) {
        if (header_rows < 4) {
          return Fail(line_no, "the file ends inside the header: the " +
                                   std::string(kHeaderLabels[header_rows]) + " row is incomplete");
        }
        if (!Trim(line).empty()) {
          Warn(line_no,
               "the last line has no end of line (the writer stopped while writing it); "
               "dropped it");
        }
        break;
      }
      // Comments and blank lines.
      const std::string_view trimmed = Trim(line);
      if (trimmed.empty() || trimmed[0] == '#') continue;
      if (std::string why = SplitCsvCells(line, cells); !why.empty()) return Fail(line_no, why);
      // The four header rows.
      if (header_rows < 4) {
        const char* label = kHeaderLabels[header_rows];
        if (cells[0] != label) {
          return Fail(line_no, "expected the '" + std::string(label) +
                                   "' header row, found a row starting with '" + Quote(cells[0]) +
                                   "'");
        }
        if (header_rows == 0) {
          ncell = cells.size();
          th.columns.resize(ncell - 1);
        } else if (cells.size() != ncell) {
          return Fail(line_no, "the " + std::string(label) + " row has " +
                                   std::to_string(cells.size()) + " cells; the signal row has " +
                                   std::to_string(ncell));
        }
        for (size_t c = 1; c < ncell; ++c) {
          TimeHistoryColumn& col = th.columns[c - 1];
          std::string* field[] = {&col.signal, &col.component, &col.unit, &col.filter};
          *field[header_rows] = std::move(cells[c]);
        }
        ++header_rows;
        if (header_rows == 4) th.values.assign(ncell - 1, {});
        continue;
      }
      // A data row: time, then one value per column.
      if (cells.size() != ncell) {
        return Fail(line_no, "expected " + std::to_string(ncell) + " values, found " +
                                 std::to_string(cells.size()));
      }
      for (size_t c = 0; c < ncell; ++c) {
        const std::optional<double> v = ParseRoundTrip(cells[c]);
        if (!v) {
          return Fail(line_no, "'" + Quote(cells[c]) + "' in column " + std::to_string(c + 1) +
                                   " (" + ColumnName(th, c) + ") is not a number");
        }
        if (c == 0) {
          if (!std::isfinite(*v))
            return Fail(line_no, "time '" + Quote(cells[c]) + "' is not finite");
          if (!th.time.empty() && !(*v > th.time.back())) {
            return Fail(line_no, "time " + cells[c] + " is not after the previous row's time " +
                                     FormatRoundTrip(th.time.back()));
          }
          th.time.push_back(*v);
        } else {
          th.values[c - 1].push_back(*v);
        }
      }
    }
    if (header_rows < 4) {
      return Fail(static_cast<int>(lines.size()), "the file ends inside the header: the " +
                                                      std::string(kHeaderLabels[header_rows]) +
                                                      " row is missing");
    }
    result_.value = std::move(th);
    return std::move(result_);
  }

 private:
  static std::string ColumnName(const TimeHistory& th, size_t cell) {
    if (cell == 0) return "time";
    const TimeHistoryColumn& col = th.columns[cell - 1];
    return col.component.empty() ? col.signal : col.signal + " " + col.component;
  }

  ReadResult<TimeHistory> Fail(int line, std::string message) {
    result_.AddError({file_, line}, std::move(message));
    result_.value.reset();
    return std::move(result_);
  }
  void Warn(int line, std::string message) {
    result_.AddWarning({file_, line}, std::move(message));
  }

  std::string file_;
  ReadResult<TimeHistory> result_;
};

}  // namespace

int TimeHistory::FindColumn(std::string_view signal, std::string_view component) const {
  for (size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].signal == signal && columns[c].component == component)
      return static_cast<int>(c);
  }
  return -1;
}

// ---------------------------------------------------------------- writing

TimeHistoryWriter::~TimeHistoryWriter() { Close(); }

std::string TimeHistoryWriter::Open(const std::string& path,
                                    std::vector<TimeHistoryColumn> columns) {
  for (size_t c = 0; c < columns.size(); ++c) {
    CheckHeaderText("signal", c, columns[c].signal);
    CheckHeaderText("component", c, columns[c].component);
    CheckHeaderText("unit", c, columns[c].unit);
    CheckHeaderText("filter", c, columns[c].filter);
  }
  Close();
  columns_ = std::move(columns);
  rows_ = 0;
  last_time_ = 0;
  if (std::string error = file_.Open(path); !error.empty()) return error;

  // The version line and the four header rows, flushed at once.
  std::string header(kVersionLine);
  header += '\n';
  for (int r = 0; r < 4; ++r) {
    header += kHeaderLabels[r];
    for (const TimeHistoryColumn& col : columns_) {
      const std::string* field[] = {&col.signal, &col.component, &col.unit, &col.filter};
      header += ',';
      AppendCsvCell(header, *field[r]);
    }
    header += '\n';
  }
  row_.assign((columns_.size() + 1) * (kMaxCell + 1), '\0');
  return file_.Write(header, true);
}

std::string TimeHistoryWriter::Append(double time, std::span<const double> values) {
  if (!file_.is_open()) throw std::logic_error("TimeHistoryWriter::Append: the writer is not open");
  if (values.size() != columns_.size()) {
    throw std::invalid_argument("TimeHistoryWriter::Append: " + std::to_string(values.size()) +
                                " values for " + std::to_string(columns_.size()) + " columns of " +
                                file_.path());
  }
  if (!std::isfinite(time) || (rows_ > 0 && !(time > last_time_))) {
    throw std::invalid_argument("TimeHistoryWriter::Append: time " + FormatRoundTrip(time) +
                                (rows_ > 0 ? " after " + FormatRoundTrip(last_time_) : "") +
                                " in " + file_.path() + " is not finite or not increasing");
  }
  // The row is printed straight into the reused row buffer, which Open sized for the
  // longest row (kMaxCell per cell), and handed to the file's buffer without a flush.
  char* const begin = row_.data();
  char* p = output::WriteRoundTrip(begin, time);
  for (double v : values) {
    *p++ = ',';
    p = output::WriteRoundTrip(p, v);
  }
  *p++ = '\n';
  if (std::string error =
          file_.Write(std::string_view(begin, static_cast<size_t>(p - begin)), false);
      !error.empty())
    return error;
  ++rows_;
  last_time_ = time;
  return "";
}

std::string TimeHistoryWriter::Flush() { return file_.Flush(); }

std::string TimeHistoryWriter::Close() { return file_.Close(); }

std::string WriteTimeHistory(const std::string& path, const TimeHistory& history) {
  const size_t ncol = history.columns.size(), nrow = history.time.size();
  if (history.values.size() != ncol) {
    throw std::invalid_argument("WriteTimeHistory: " + std::to_string(history.values.size()) +
                                " value columns for " + std::to_string(ncol) + " column headers");
  }
  for (size_t c = 0; c < ncol; ++c) {
    if (history.values[c].size() != nrow) {
      throw std::invalid_argument("WriteTimeHistory: column " + std::to_string(c + 1) + " has " +
                                  std::to_string(history.values[c].size()) + " values for " +
                                  std::to_string(nrow) + " times");
    }
  }
  // Written to a temporary name and renamed, so that a reader never sees half a file.
  namespace fs = std::filesystem;
  const std::string tmp = path + ".tmp";
  TimeHistoryWriter w;
  std::string error = w.Open(tmp, history.columns);
  std::vector<double> row(ncol);
  for (size_t r = 0; r < nrow && error.empty(); ++r) {
    for (size_t c = 0; c < ncol; ++c) row[c] = history.values[c][r];
    error = w.Append(history.time[r], row);
  }
  if (std::string closed = w.Close(); error.empty()) error = closed;
  std::error_code ec;
  if (error.empty()) {
    fs::rename(tmp, path, ec);
    if (ec) error = "cannot write " + path + ": " + ec.message();
  }
  if (!error.empty()) fs::remove(tmp, ec);
  return error;
}

ReadResult<TimeHistory> ReadTimeHistoryText(std::string_view text, const std::string& file_name) {
  return Reader(file_name).Read(text);
}

ReadResult<TimeHistory> ReadTimeHistory(const std::string& path) {
  std::string why;
  const std::optional<std::string> text = output::ReadFile(path, why);
  if (!text) {
    ReadResult<TimeHistory> r;
    r.AddError({path, 0}, why);
    return r;
  }
  return ReadTimeHistoryText(*text, path);
}

}  // namespace manikin
