#pragma once
// Shared command-line code of the manikin-* tools: exit codes, diagnostic output and one
// argument parser, so that every tool answers --help, rejects an unknown option and a
// repeated single-value option the same way (exit status 2).

#include <optional>
#include <string>
#include <vector>

#include "manikin/core/diagnostics.h"

namespace manikin::cli {

// Exit codes of every tool (DESIGN.md §1).
constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;  // the input or the run failed
constexpr int kExitUsage = 2;   // bad command line

enum class Format { kText, kJson };

// Prints diagnostics to stderr (text) or stdout (JSON array).
void PrintDiagnostics(const std::vector<Diagnostic>& items, Format format);

// Prints "tool: message" and the usage hint to stderr; returns kExitUsage.
int UsageError(const std::string& tool, const std::string& message);

// A command-line number: the whole argument a finite decimal number ("1.5", "-2e-3"),
// else nullopt.
std::optional<double> ParseNumberArgument(const char* s);

// The command line of one tool. Options are declared with the variables they fill, then
// Parse() walks argv once:
//   - "-h" and "--help" print the usage text and end with kExitOk;
//   - a flag may be given more than once (it stays on);
//   - a single-value option given twice is an error naming both values (the tool would
//     otherwise keep one of them silently);
//   - a repeatable option collects every value in order;
//   - a long option takes its value as the next argument or after '=' ("--format=json"),
//     a short one also joined ("-Idir" where declared joinable);
//   - an unknown option, a missing value, or more positional arguments than declared are
//     errors; "--" ends the options (a file name that starts with '-').
// Errors print "tool: message" and the --help hint and end with kExitUsage.
class ArgParser {
 public:
  ArgParser(std::string tool, std::string usage);

  // NAMES is a comma-separated list of spellings, e.g. "-q,--quiet".
  ArgParser& Flag(const std::string& names, bool* out);
  ArgParser& Value(const std::string& names, const std::string& what, std::string* out);
  // A number (ParseNumberArgument); "--end 'x' is not a number" otherwise.
  ArgParser& Number(const std::string& names, const std::string& what, std::optional<double>* out);
  ArgParser& Repeated(const std::string& names, const std::string& what,
                      std::vector<std::string>* out, bool joinable = false);
  // Positional arguments, filled in order; WHAT names each in the "too many" message.
  ArgParser& Positional(const std::string& what, std::string* out);

  // nullopt: go on. Otherwise the tool's exit code (help printed, or a usage error).
  std::optional<int> Parse(int argc, const char* const* argv);
  std::optional<int> Parse(int argc, char** argv) {
    return Parse(argc, const_cast<const char* const*>(argv));
  }

  // True when the option was on the command line (any spelling).
  bool Given(const std::string& name) const;

  const std::string& tool() const { return tool_; }

 private:
  enum class Kind { kFlag, kValue, kNumber, kRepeated };
  struct Option {
    std::vector<std::string> names;
    Kind kind;
    std::string what;
    void* out;
    bool joinable = false;
    bool given = false;
    std::string first;  // the spelling and value first given (for the repeat message)
  };
  Option* Find(const std::string& name);
  const Option* Find(const std::string& name) const;
  std::optional<int> Take(Option& o, const std::string& spelling, const char* value);

  std::string tool_, usage_;
  std::vector<Option> options_;
  std::vector<std::pair<std::string, std::string*>> positionals_;
  size_t positional_count_ = 0;
};

}  // namespace manikin::cli
