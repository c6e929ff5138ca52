#pragma once
// Diagnostics: how problems in user input are reported (STYLE.md §6, §7).
//
// Every problem in a deck becomes a Diagnostic carrying the file and line it was found at.
// Readers and checkers keep going after an error, so one run reports every problem; the
// tool sorts them by file and line and prints them in compiler form
// (`deck.xml:35: error: ...`). API misuse is an exception, never a Diagnostic.

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace manikin {

enum class Severity { kWarning, kError };

// Where something was written: a file path as given to the reader, a 1-based line (0 when
// the problem concerns the whole file) and a 1-based column (0 when not known; data files
// such as a CSV give the column of the offending cell).
struct SourceLoc {
  std::string file;
  int line = 0;
  int column = 0;
};

struct Diagnostic {
  Severity severity = Severity::kError;
  SourceLoc loc;
  std::string message;
};

// An ordered collection of diagnostics with convenience adders.
class Diagnostics {
 public:
  void Error(const SourceLoc& loc, std::string message);
  void Warning(const SourceLoc& loc, std::string message);
  void Add(Diagnostic d);

  const std::vector<Diagnostic>& items() const { return items_; }
  int error_count() const { return errors_; }
  int warning_count() const { return warnings_; }
  bool HasErrors() const { return errors_ > 0; }
  bool empty() const { return items_.empty(); }

  // Sorts by file, then line, then severity (errors first), keeping insertion order
  // otherwise, and drops exact duplicates (the same message at the same place).
  void SortAndUnique();

 private:
  std::vector<Diagnostic> items_;
  int errors_ = 0;
  int warnings_ = 0;
};

// `file:line` (or `file` when line is 0, `file:line:column` when the column is known): where
// an element is written, inside messages.
std::string FormatLoc(const SourceLoc& loc);
// `file:line: error: message` (or `file: error: message` when line is 0;
// `file:line:column: error: message` when the column is known).
std::string FormatDiagnostic(const Diagnostic& d);
// The diagnostics as a JSON array of {file, line, severity, message} objects.
void WriteDiagnosticsJson(const std::vector<Diagnostic>& items, std::ostream& out);
// Escapes a string for inclusion in a JSON string literal (without the quotes).
std::string JsonEscape(std::string_view s);

}  // namespace manikin
