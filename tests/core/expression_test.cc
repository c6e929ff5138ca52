#include "manikin/core/expression.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

namespace manikin {
namespace {

VariableLookup Vars(std::map<std::string, std::vector<double>> m) {
  return [m](std::string_view name) {
    VariableValue v;
    const auto it = m.find(std::string(name));
    if (it != m.end()) {
      v.found = true;
      v.values = it->second;
    }
    return v;
  };
}

double Eval(const std::string& s, const VariableLookup& vars = nullptr) {
  const EvalResult r = EvaluateScalar(s, vars);
  EXPECT_TRUE(r.ok) << s << ": " << r.error;
  return r.ok ? r.values[0] : std::nan("");
}

TEST(ExpressionTest, PrecedenceAndAssociativity) {
  EXPECT_DOUBLE_EQ(Eval("1+2*3"), 7);
  EXPECT_DOUBLE_EQ(Eval("(1+2)*3"), 9);
  EXPECT_DOUBLE_EQ(Eval("2^3^2"), 512);  // right-associative
  EXPECT_DOUBLE_EQ(Eval("-2^2"), -4);    // power binds tighter than unary minus
  EXPECT_DOUBLE_EQ(Eval("2^-1"), 0.5);
  EXPECT_DOUBLE_EQ(Eval("8/4/2"), 1);  // left-associative
  EXPECT_DOUBLE_EQ(Eval("--3"), 3);
  EXPECT_DOUBLE_EQ(Eval(" 1.5E+01 - .5 "), 14.5);
}

TEST(ExpressionTest, Functions) {
  EXPECT_NEAR(Eval("cos(pi/3)"), 0.5, 1e-15);
  EXPECT_NEAR(Eval("sin(pi/6)+tan(0)"), 0.5, 1e-15);
  EXPECT_NEAR(Eval("asin(1)+acos(1)+atan(1)"), std::numbers::pi / 2 + std::numbers::pi / 4, 1e-15);
  EXPECT_NEAR(Eval("atan2(1, -1)"), 3 * std::numbers::pi / 4, 1e-15);
  EXPECT_DOUBLE_EQ(Eval("sqrt(16)+exp(0)+log(1)+abs(-2)"), 7);
  EXPECT_DOUBLE_EQ(Eval("min(3, 1, 2)+max(3, 1, 2)"), 4);
}

TEST(ExpressionTest, Variables) {
  const VariableLookup vars = Vars({{"a", {2}}, {"b", {0.5}}, {"v", {1, 2, 3}}});
  EXPECT_NEAR(Eval("#a*cos(#b+pi/3)", vars), 2 * std::cos(0.5 + std::numbers::pi / 3), 1e-15);
  const EvalResult v = EvaluateList("#v", vars);
  ASSERT_TRUE(v.ok);
  EXPECT_EQ(v.values, (std::vector<double>{1, 2, 3}));
  const EvalResult w = EvaluateList("0 #v -#a", vars);
  ASSERT_TRUE(w.ok) << w.error;
  EXPECT_EQ(w.values, (std::vector<double>{0, 1, 2, 3, -2}));
}

TEST(ExpressionTest, ListComponentsAndSigns) {
  const auto list = [](const char* s) { return EvaluateList(s, nullptr).values; };
  EXPECT_EQ(list("1 -2"), (std::vector<double>{1, -2}));
  EXPECT_EQ(list("1 - 2"), (std::vector<double>{-1}));
  EXPECT_EQ(list("1-2"), (std::vector<double>{-1}));
  EXPECT_EQ(list("1 * 2 3"), (std::vector<double>{2, 3}));
  EXPECT_EQ(list("1\n   2\n 3"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(list("(1 -2) 3"), (std::vector<double>{-1, 3}));
}

TEST(ExpressionTest, Errors) {
  const VariableLookup vars = Vars({{"v", {1, 2}}});
  struct Case {
    const char* text;
    const char* error;
  };
  for (const Case& c : std::vector<Case>{
           {"", "empty value at column 1"},
           {"1+", "unexpected end of expression at column 3"},
           {"(1", "missing ')' at column 3"},
           {"1 2", "unexpected '2' at column 3"},
           {"#x", "unknown variable '#x' (no DEFINE named 'x' is visible here) at column 1"},
           {"2*#v",
            "DEFINE 'v' holds 2 values; only a single value can be used in arithmetic at column 3"},
           {"foo(1)", "unknown function 'foo' at column 1"},
           {"cosine", "unknown name 'cosine' (variables are written '#cosine') at column 1"},
           {"atan2(1)", "function atan2 takes 2 arguments, got 1 at column 1"},
           {"1.2.3", "bad number '1.2.3' at column 4"},
           {"1 $", "unexpected '$' at column 3"},
       }) {
    const EvalResult r = EvaluateScalar(c.text, vars);
    EXPECT_FALSE(r.ok) << c.text;
    EXPECT_EQ(r.error, c.error) << c.text;
  }
}

TEST(ExpressionTest, DeepNestingIsAnErrorNotACrash) {
  const std::string deep = std::string(100000, '(') + "1" + std::string(100000, ')');
  const EvalResult r = EvaluateScalar(deep, nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("nested too deeply"), std::string::npos);
  const EvalResult m = EvaluateScalar(std::string(100000, '-') + "1", nullptr);
  EXPECT_FALSE(m.ok);
}

TEST(ExpressionTest, ReferencedVariables) {
  EXPECT_EQ(ReferencedVariables("#a*cos(#b_2+pi) #a"), (std::vector<std::string>{"a", "b_2", "a"}));
}

}  // namespace
}  // namespace manikin
