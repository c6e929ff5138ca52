#include "manikin/core/expression.h"

#include <cmath>
#include <numbers>

#include "manikin/core/number.h"
#include "manikin/core/text.h"

namespace manikin {

namespace {

bool IsNameStart(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool IsNameChar(char c) { return IsNameStart(c) || (c >= '0' && c <= '9'); }
bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Thrown inside the parser only; converted to an EvalResult error at the boundary.
struct ParseError {
  std::string message;
};

// Recursive-descent parser and evaluator in one pass. Depth is bounded so that a hostile
// attribute such as 100000 '(' cannot overflow the stack.
class Parser {
 public:
  Parser(std::string_view text, const VariableLookup& lookup) : s_(text), lookup_(lookup) {}

  std::vector<double> ParseList() {
    std::vector<double> out;
    SkipSpace();
    if (AtEnd()) Fail("empty value");
    while (!AtEnd()) {
      // A lone '#name' component may expand into several values.
      const size_t save = pos_;
      if (Peek() == '#') {
        ++pos_;
        const std::string name = ReadName();
        SkipSpace();
        const bool alone = AtEnd() || !IsBinaryContinuation();
        if (alone) {
          const std::vector<double> v = Lookup(name, save);
          out.insert(out.end(), v.begin(), v.end());
          continue;
        }
        pos_ = save;
      }
      out.push_back(ParseExpr(/*top=*/true));
      SkipSpace();
    }
    return out;
  }

  double ParseSingle() {
    SkipSpace();
    if (AtEnd()) Fail("empty value");
    const double v = ParseExpr(/*top=*/false);
    SkipSpace();
    if (!AtEnd()) Fail("unexpected '" + Quote(s_.substr(pos_, 10)) + "'");
    return v;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw ParseError{what + " at column " + std::to_string(pos_ + 1)};
  }
  bool AtEnd() const { return pos_ >= s_.size(); }
  char Peek(size_t ahead = 0) const { return pos_ + ahead < s_.size() ? s_[pos_ + ahead] : '\0'; }
  void SkipSpace() {
    while (!AtEnd() && IsSpace(s_[pos_])) ++pos_;
  }
  std::string ReadName() {
    const size_t b = pos_;
    if (!IsNameStart(Peek())) Fail("expected a name after '#'");
    while (!AtEnd() && IsNameChar(s_[pos_])) ++pos_;
    return std::string(s_.substr(b, pos_ - b));
  }

  // At top level of a list, decides whether the operator at pos_ continues the current
  // component: '*', '/', '^' always do; '+'/'-' do unless they follow white space and are
  // directly followed by their operand ("1 -2" is two components).
  bool IsBinaryContinuation() const {
    const char c = Peek();
    if (c == '*' || c == '/' || c == '^') return true;
    if (c != '+' && c != '-') return false;
    const bool space_before = pos_ > 0 && IsSpace(s_[pos_ - 1]);
    const bool space_after = pos_ + 1 < s_.size() && IsSpace(s_[pos_ + 1]);
    return !(space_before && !space_after);
  }

  void Enter() {
    if (++depth_ > 200) Fail("expression nested too deeply");
  }

  double ParseExpr(bool top) {
    Enter();
    double v = ParseTerm(top);
    for (;;) {
      SkipSpace();
      const char c = Peek();
      if (c != '+' && c != '-') break;
      if (top && !IsBinaryContinuation()) break;
      ++pos_;
      const double r = ParseTerm(top);
      v = c == '+' ? v + r : v - r;
    }
    --depth_;
    return v;
  }

  double ParseTerm(bool top) {
    double v = ParseUnary(top);
    for (;;) {
      SkipSpace();
      const char c = Peek();
      if (c != '*' && c != '/') break;
      ++pos_;
      const double r = ParseUnary(top);
      v = c == '*' ? v * r : v / r;
    }
    return v;
  }

  double ParseUnary(bool top) {
    SkipSpace();
    const char c = Peek();
    if (c == '-' || c == '+') {
      Enter();
      ++pos_;
      const double v = ParseUnary(top);
      --depth_;
      return c == '-' ? -v : v;
    }
    return ParsePower(top);
  }

  double ParsePower(bool top) {
    const double base = ParsePrimary();
    SkipSpace();
    if (Peek() == '^') {
      Enter();
      ++pos_;
      const double e = ParseUnary(top);
      --depth_;
      return std::pow(base, e);
    }
    return base;
  }

  std::vector<double> Lookup(const std::string& name, size_t at) {
    const VariableValue v = lookup_ ? lookup_(name) : VariableValue{};
    if (!v.found) {
      pos_ = at;
      Fail("unknown variable '#" + name + "' (no DEFINE named '" + name + "' is visible here)");
    }
    if (!v.error.empty()) {
      pos_ = at;
      Fail("DEFINE '" + name + "' cannot be used: " + v.error);
    }
    return v.values;
  }

  double ParsePrimary() {
    SkipSpace();
    if (AtEnd()) Fail("unexpected end of expression");
    const char c = Peek();
    const size_t at = pos_;
    if (c == '(') {
      ++pos_;
      const double v = ParseExpr(false);
      SkipSpace();
      if (Peek() != ')') Fail("missing ')'");
      ++pos_;
      return v;
    }
    if (c == '#') {
      ++pos_;
      const std::string name = ReadName();
      const std::vector<double> v = Lookup(name, at);
      if (v.size() != 1) {
        pos_ = at;
        Fail("DEFINE '" + name + "' holds " + std::to_string(v.size()) +
             " values; only a single value can be used in arithmetic");
      }
      return v[0];
    }
    if ((c >= '0' && c <= '9') || c == '.') {
      const size_t n = ScanNumberLiteral(s_.substr(pos_));
      if (n == 0) Fail("bad number");
      const double v = *ParseNumber(s_.substr(pos_, n));
      pos_ += n;
      if (IsNameChar(Peek()) || Peek() == '.')
        Fail("bad number '" + Quote(s_.substr(at, 12)) + "'");
      return v;
    }
    if (IsNameStart(c)) {
      while (!AtEnd() && IsNameChar(s_[pos_])) ++pos_;
      const std::string id(s_.substr(at, pos_ - at));
      if (id == "pi" || id == "PI") return std::numbers::pi;
      return CallFunction(id, at);
    }
    Fail("unexpected '" + std::string(1, c) + "'");
  }

  double CallFunction(const std::string& id, size_t at) {
    SkipSpace();
    if (Peek() != '(') {
      pos_ = at;
      Fail("unknown name '" + id + "' (variables are written '#" + id + "')");
    }
    ++pos_;
    std::vector<double> args;
    SkipSpace();
    if (Peek() != ')') {
      for (;;) {
        args.push_back(ParseExpr(false));
        SkipSpace();
        if (Peek() == ',') {
          ++pos_;
          continue;
        }
        break;
      }
    }
    if (Peek() != ')') Fail("missing ')' after arguments of " + id);
    ++pos_;
    auto need = [&](size_t n) {
      if (args.size() != n) {
        pos_ = at;
        Fail("function " + id + " takes " + std::to_string(n) + " argument" + (n == 1 ? "" : "s") +
             ", got " + std::to_string(args.size()));
      }
    };
    using F = double (*)(double);
    static const struct {
      const char* name;
      F f;
    } kUnary[] = {{"sin", [](double x) { return std::sin(x); }},
                  {"cos", [](double x) { return std::cos(x); }},
                  {"tan", [](double x) { return std::tan(x); }},
                  {"asin", [](double x) { return std::asin(x); }},
                  {"acos", [](double x) { return std::acos(x); }},
                  {"atan", [](double x) { return std::atan(x); }},
                  {"sqrt", [](double x) { return std::sqrt(x); }},
                  {"exp", [](double x) { return std::exp(x); }},
                  {"log", [](double x) { return std::log(x); }},
                  {"abs", [](double x) { return std::fabs(x); }}};
    for (const auto& u : kUnary) {
      if (id == u.name) {
        need(1);
        return u.f(args[0]);
      }
    }
    if (id == "atan2") {
      need(2);
      return std::atan2(args[0], args[1]);
    }
    if (id == "min" || id == "max") {
      if (args.size() < 2) {
        pos_ = at;
        Fail("function " + id + " takes at least 2 arguments");
      }
      double v = args[0];
      for (double a : args) v = id == "min" ? std::fmin(v, a) : std::fmax(v, a);
      return v;
    }
    pos_ = at;
    Fail("unknown function '" + id + "'");
  }

  std::string_view s_;
  const VariableLookup& lookup_;
  size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

EvalResult EvaluateList(std::string_view text, const VariableLookup& lookup) {
  EvalResult r;
  try {
    Parser p(text, lookup);
    r.values = p.ParseList();
    r.ok = true;
  } catch (const ParseError& e) {
    r.error = e.message;
  }
  return r;
}

EvalResult EvaluateScalar(std::string_view text, const VariableLookup& lookup) {
  EvalResult r;
  try {
    Parser p(text, lookup);
    r.values = {p.ParseSingle()};
    r.ok = true;
  } catch (const ParseError& e) {
    r.error = e.message;
  }
  return r;
}

std::vector<std::string> ReferencedVariables(std::string_view text) {
  std::vector<std::string> out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '#') continue;
    size_t j = i + 1;
    if (j < text.size() && IsNameStart(text[j])) {
      while (j < text.size() && IsNameChar(text[j])) ++j;
      out.emplace_back(text.substr(i + 1, j - i - 1));
      i = j - 1;
    }
  }
  return out;
}

bool IsVariableName(std::string_view name) {
  if (name.empty() || !IsNameStart(name[0])) return false;
  for (char c : name) {
    if (!IsNameChar(c)) return false;
  }
  return true;
}

}  // namespace manikin
