#include "manikin/core/diagnostics.h"

#include <algorithm>
#include <cstdio>
#include <ostream>

namespace manikin {

void Diagnostics::Error(const SourceLoc& loc, std::string message) {
  Add({Severity::kError, loc, std::move(message)});
}

void Diagnostics::Warning(const SourceLoc& loc, std::string message) {
  Add({Severity::kWarning, loc, std::move(message)});
}

void Diagnostics::Add(Diagnostic d) {
  (d.severity == Severity::kError ? errors_ : warnings_)++;
  items_.push_back(std::move(d));
}

void Diagnostics::SortAndUnique() {
  std::stable_sort(items_.begin(), items_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    if (a.loc.file != b.loc.file) return a.loc.file < b.loc.file;
    if (a.loc.line != b.loc.line) return a.loc.line < b.loc.line;
    if (a.loc.column != b.loc.column) return a.loc.column < b.loc.column;
    return a.severity == Severity::kError && b.severity != Severity::kError;
  });
  auto same = [](const Diagnostic& a, const Diagnostic& b) {
    return a.severity == b.severity && a.loc.file == b.loc.file && a.loc.line == b.loc.line &&
           a.loc.column == b.loc.column && a.message == b.message;
  };
  items_.erase(std::unique(items_.begin(), items_.end(), same), items_.end());
  errors_ = warnings_ = 0;
  for (const Diagnostic& d : items_) (d.severity == Severity::kError ? errors_ : warnings_)++;
}

std::string FormatLoc(const SourceLoc& loc) {
  std::string s = loc.file.empty() ? std::string("<input>") : loc.file;
  if (loc.line > 0) s += ":" + std::to_string(loc.line);
  if (loc.line > 0 && loc.column > 0) s += ":" + std::to_string(loc.column);
  return s;
}

std::string FormatDiagnostic(const Diagnostic& d) {
  std::string s = FormatLoc(d.loc);
  s += d.severity == Severity::kError ? ": error: " : ": warning: ";
  s += d.message;
  return s;
}

std::string JsonEscape(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 8);
  for (unsigned char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out;
}

void WriteDiagnosticsJson(const std::vector<Diagnostic>& items, std::ostream& out) {
  out << "[";
  for (size_t i = 0; i < items.size(); ++i) {
    const Diagnostic& d = items[i];
    out << (i ? ",\n " : "\n ") << "{\"file\": \"" << JsonEscape(d.loc.file)
        << "\", \"line\": " << d.loc.line;
    if (d.loc.column > 0) out << ", \"column\": " << d.loc.column;
    out << ", \"severity\": \"" << (d.severity == Severity::kError ? "error" : "warning")
        << "\", \"message\": \"" << JsonEscape(d.message) << "\"}";
  }
  out << (items.empty() ? "]\n" : "\n]\n");
}

}  // namespace manikin
