#include "manikin/core/table.h"

#include <cmath>

#include "manikin/core/number.h"
#include "manikin/core/text.h"

namespace manikin {

Table ParseTable(std::string_view text, const TableSpec& spec, const SourceLoc& start,
                 Diagnostics& diag) {
  Table t;
  const size_t columns = spec.integer_column.size();
  int line = start.line;
  bool have_header = false;
  bool row_error = false;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = Trim(text.substr(pos, end - pos));
    const SourceLoc loc{start.file, line};
    if (!raw.empty()) {
      if (!have_header) {
        if (raw.size() < 2 || raw.front() != '|' || raw.back() != '|') {
          diag.Error(loc, "a " + std::string(spec.type) +
                              " table starts with a header line such as "
                              "'| " +
                              std::string(spec.header) + " |', not '" + Quote(raw) + "'");
          return t;
        }
        for (std::string_view h : SplitWhitespace(raw.substr(1, raw.size() - 2)))
          t.header.emplace_back(h);
        if (t.header.size() != columns) {
          diag.Error(loc, "the header of a " + std::string(spec.type) + " table names " +
                              std::to_string(t.header.size()) + " columns; it has " +
                              std::to_string(columns) + " (" + std::string(spec.header) + ")");
          return t;
        }
        have_header = true;
      } else {
        const std::vector<std::string_view> cells = SplitWhitespace(raw);
        TableRow row;
        row.line = line;
        bool ok = true;
        if (cells.size() != columns) {
          diag.Error(loc, "table row has " + std::to_string(cells.size()) + " values; the " +
                              std::string(spec.type) + " table has " + std::to_string(columns) +
                              " columns (" + std::string(spec.header) + ")");
          ok = false;
        }
        for (size_t c = 0; ok && c < cells.size(); ++c) {
          if (spec.integer_column[c]) {
            const auto v = ParseInteger(cells[c]);
            if (!v) {
              diag.Error(loc, "column " + t.header[c] + " needs an integer, got '" +
                                  Quote(cells[c]) + "'");
              ok = false;
            } else {
              row.values.push_back(static_cast<double>(*v));
            }
          } else {
            const auto v = ParseNumber(cells[c]);
            if (!v || !std::isfinite(*v)) {
              diag.Error(loc, "column " + t.header[c] + " needs a finite number, got '" +
                                  Quote(cells[c]) + "'");
              ok = false;
            } else {
              row.values.push_back(*v);
            }
          }
        }
        if (ok) {
          t.rows.push_back(std::move(row));
        } else {
          row_error = true;
        }
      }
    }
    if (end == text.size()) break;
    pos = end + 1;
    ++line;
  }
  if (!have_header) {
    diag.Error(start, "empty " + std::string(spec.type) + " table: expected a header line '| " +
                          std::string(spec.header) + " |' and rows");
  } else if (t.rows.empty() && !row_error) {
    diag.Error(start, "the " + std::string(spec.type) + " table has a header but no rows");
  }
  return t;
}

}  // namespace manikin
