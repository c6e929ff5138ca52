#include "cli.h"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace manikin::cli {

void PrintDiagnostics(const std::vector<Diagnostic>& items, Format format) {
  if (format == Format::kJson) {
    WriteDiagnosticsJson(items, std::cout);
    return;
  }
  for (const Diagnostic& d : items) std::cerr << FormatDiagnostic(d) << "\n";
}

int UsageError(const std::string& tool, const std::string& message) {
  std::cerr << tool << ": " << message << "\n"
            << "Try '" << tool << " --help'.\n";
  return kExitUsage;
}

std::optional<double> ParseNumberArgument(const char* s) {
  if (!s) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

namespace {

std::vector<std::string> SplitNames(const std::string& names) {
  std::vector<std::string> out;
  std::istringstream in(names);
  for (std::string n; std::getline(in, n, ',');) out.push_back(n);
  return out;
}

bool IsLong(const std::string& s) { return s.size() > 2 && s[0] == '-' && s[1] == '-'; }

}  // namespace

ArgParser::ArgParser(std::string tool, std::string usage)
    : tool_(std::move(tool)), usage_(std::move(usage)) {}

ArgParser& ArgParser::Flag(const std::string& names, bool* out) {
  options_.push_back({SplitNames(names), Kind::kFlag, "", out});
  return *this;
}

ArgParser& ArgParser::Value(const std::string& names, const std::string& what, std::string* out) {
  options_.push_back({SplitNames(names), Kind::kValue, what, out});
  return *this;
}

ArgParser& ArgParser::Number(const std::string& names, const std::string& what,
                             std::optional<double>* out) {
  options_.push_back({SplitNames(names), Kind::kNumber, what, out});
  return *this;
}

ArgParser& ArgParser::Repeated(const std::string& names, const std::string& what,
                               std::vector<std::string>* out, bool joinable) {
  options_.push_back({SplitNames(names), Kind::kRepeated, what, out, joinable});
  return *this;
}

ArgParser& ArgParser::Positional(const std::string& what, std::string* out) {
  positionals_.emplace_back(what, out);
  return *this;
}

ArgParser::Option* ArgParser::Find(const std::string& name) {
  for (Option& o : options_) {
    for (const std::string& n : o.names) {
      if (n == name) return &o;
    }
  }
  return nullptr;
}

const ArgParser::Option* ArgParser::Find(const std::string& name) const {
  return const_cast<ArgParser*>(this)->Find(name);
}

bool ArgParser::Given(const std::string& name) const {
  const Option* o = Find(name);
  return o && o->given;
}

std::optional<int> ArgParser::Take(Option& o, const std::string& spelling, const char* value) {
  const std::string shown = spelling + (value ? std::string(" '") + value + "'" : "");
  switch (o.kind) {
    case Kind::kFlag:
      *static_cast<bool*>(o.out) = true;
      break;
    case Kind::kRepeated:
      static_cast<std::vector<std::string>*>(o.out)->push_back(value);
      break;
    case Kind::kValue:
    case Kind::kNumber:
      if (o.given) {
        return UsageError(tool_, spelling + " given twice (" + o.first + ", then " + shown +
                                     "); it takes one value");
      }
      if (o.kind == Kind::kValue) {
        *static_cast<std::string*>(o.out) = value;
      } else {
        const std::optional<double> v = ParseNumberArgument(value);
        if (!v) {
          const bool comma = std::string(value).find(',') != std::string::npos;
          return UsageError(tool_,
                            spelling + " '" + value + "' is not a number (" + o.what + ")" +
                                (comma ? "; numbers take a decimal point: 0.5, not 0,5" : ""));
        }
        *static_cast<std::optional<double>*>(o.out) = v;
      }
      break;
  }
  if (!o.given) o.first = shown;
  o.given = true;
  return std::nullopt;
}

std::optional<int> ArgParser::Parse(int argc, const char* const* argv) {
  bool options_end = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool option = !options_end && a.size() > 1 && a[0] == '-';
    if (!option) {
      if (positional_count_ >= positionals_.size()) {
        if (positionals_.empty()) return UsageError(tool_, "unexpected argument '" + a + "'");
        std::string taken;
        for (const auto& p : positionals_)
          taken += (taken.empty() ? "" : ", ") + ("'" + *p.second + "'");
        return UsageError(
            tool_,
            "too many arguments: '" + a + "' after " + taken + " (" + positionals_.back().first +
                (positionals_.size() == 1 ? " is one argument" : " is the last argument") + ")");
      }
      *positionals_[positional_count_++].second = a;
      continue;
    }
    if (a == "--") {
      options_end = true;
      continue;
    }
    if (a == "-h" || a == "--help") {
      std::cout << usage_;
      return kExitOk;
    }
    // The option itself: exact, "--name=value", or a joinable short option "-Ivalue".
    std::string spelling = a;
    const char* inline_value = nullptr;
    Option* o = Find(a);
    if (!o && IsLong(a) && a.find('=') != std::string::npos) {
      spelling = a.substr(0, a.find('='));
      o = Find(spelling);
      if (o) inline_value = argv[i] + spelling.size() + 1;
    }
    if (!o && !IsLong(a) && a.size() > 2) {
      Option* j = Find(a.substr(0, 2));
      if (j && j->joinable) o = j, spelling = a.substr(0, 2), inline_value = argv[i] + 2;
    }
    if (!o) return UsageError(tool_, "unknown option '" + a + "'");
    if (o->kind == Kind::kFlag) {
      if (inline_value) return UsageError(tool_, spelling + " takes no value");
      if (const auto rc = Take(*o, spelling, nullptr)) return rc;
      continue;
    }
    const char* value = inline_value;
    if (!value) {
      if (i + 1 >= argc) return UsageError(tool_, spelling + " needs " + o->what);
      value = argv[++i];
    }
    if (const auto rc = Take(*o, spelling, value)) return rc;
  }
  return std::nullopt;
}

}  // namespace manikin::cli
