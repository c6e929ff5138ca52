#include "manikin/core/check.h"

#include <cmath>
#include <set>

#include "manikin/core/expression.h"
#include "manikin/core/number.h"
#include "manikin/core/table.h"
#include "manikin/core/text.h"

namespace manikin {

namespace {

std::vector<std::string> AllElementNames() {
  std::vector<std::string> v;
  for (const ElementSpec& e : Schema()) v.emplace_back(e.name);
  return v;
}

std::vector<std::string> Choices(std::string_view choices) {
  std::vector<std::string> v;
  size_t b = 0;
  for (size_t i = 0; i <= choices.size(); ++i) {
    if (i == choices.size() || choices[i] == '|') {
      v.emplace_back(choices.substr(b, i - b));
      b = i + 1;
    }
  }
  return v;
}

std::string Join(const std::vector<std::string>& v, std::string_view sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? std::string(sep) : "") + v[i];
  return s;
}

std::string NumberText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

class SchemaChecker {
 public:
  SchemaChecker(const DeckIndex& index, Diagnostics& diag) : ix_(index), diag_(diag) {}

  void Run() {
    for (ElementIndex e = 0; e < static_cast<ElementIndex>(ix_.elements().size()); ++e) Element(e);
    // One line for all the references a missing include file leaves unresolvable, instead
    // of one error each.
    if (unchecked_ > 0 && !ix_.unread_includes().empty()) {
      const ElementIndex inc = ix_.unread_includes().front();
      diag_.Warning(ix_.Loc(inc), std::to_string(unchecked_) + " reference" +
                                      (unchecked_ == 1 ? "" : "s") + " that may point into '" +
                                      std::string(Trim(ix_.at(inc).node->Value("FILE"))) +
                                      "' (not read) " + (unchecked_ == 1 ? "was" : "were") +
                                      " not checked");
    }
  }

 private:
  // Reports a reference that did not resolve, unless a missing include file may hold it.
  void Reference(const SourceLoc& loc, const std::string& attribute,
                 const DeckIndex::Resolution& r) {
    if (r.error.empty()) return;
    if (r.unchecked) {
      ++unchecked_;
      return;
    }
    diag_.Error(loc, attribute + ": " + r.error);
  }

  void Element(ElementIndex e) {
    const IndexedElement& x = ix_.at(e);
    const Node& n = *x.node;
    const ElementSpec* parent = x.parent == kNoElement ? nullptr : ix_.at(x.parent).spec;

    if (!x.spec) {
      std::vector<std::string> candidates;
      if (parent) {
        for (std::string_view c : parent->children) candidates.emplace_back(c);
      }
      std::string hint = DidYouMean(n.name, candidates);
      if (hint.empty()) hint = DidYouMean(n.name, AllElementNames());
      diag_.Error(ix_.Loc(e), "unknown element <" + Quote(n.name) + ">" + hint);
      return;
    }
    const ElementSpec& spec = *x.spec;
    if (parent) {
      bool allowed = false;
      for (std::string_view c : parent->children) allowed = allowed || c == n.name;
      if (!allowed) {
        diag_.Error(ix_.Loc(e),
                    "<" + n.name + "> is not allowed inside <" + ix_.at(x.parent).node->name + ">");
      }
    }

    // Attributes: known, present when required, well typed.
    for (const Attribute& a : n.attributes) {
      const AttributeSpec* as = FindAttributeSpec(spec, a.name);
      if (!as) {
        std::vector<std::string> names;
        for (const AttributeSpec& s : spec.attributes) names.emplace_back(s.name);
        diag_.Error(ix_.Loc(e, a), "unknown attribute " + Quote(a.name) + " of <" + n.name + ">" +
                                       DidYouMean(a.name, names));
        continue;
      }
      Value(e, a, *as);
    }
    for (const AttributeSpec& as : spec.attributes) {
      if (as.required && !n.Has(as.name)) {
        diag_.Error(ix_.Loc(e), ix_.Describe(e) + " needs the attribute " + std::string(as.name) +
                                    " (" + std::string(as.meaning) + ")");
      }
    }

    // Children that must be there exactly once.
    for (std::string_view group : spec.required_children) {
      const std::vector<std::string> alternatives = Choices(group);
      int count = 0;
      for (ElementIndex c : x.children) {
        for (const std::string& alt : alternatives) count += ix_.at(c).node->name == alt;
      }
      if (count != 1) {
        diag_.Error(ix_.Loc(e), ix_.Describe(e) +
                                    (count == 0 ? " needs a child "
                                                : " has " + std::to_string(count) +
                                                      " children; it takes exactly one ") +
                                    "<" + Join(alternatives, "> or <") + ">");
      }
    }

    Content(e, spec);
    if (n.name == "CHARACTERISTIC.ENCRYPTED" || n.name == "FUNCTION.ENCRYPTED") {
      diag_.Error(ix_.Loc(e),
                  ix_.Describe(e) +
                      " holds vendor-encrypted data, which cannot be "
                      "read; supply an open " +
                      std::string(n.name == "FUNCTION.ENCRYPTED"
                                      ? "FUNCTION.XY"
                                      : "CHARACTERISTIC.LOAD or CHARACTERISTIC.CONTACT") +
                      " with the same NAME and ID instead");
    }
    // A name is one word: lists (JOINT_LIST, SURFACE_LIST, ...) and the JNTPOS file separate
    // names by blanks (the run's JNTPOS writer refused such a joint with an exception).
    if (const std::string_view name = Trim(n.Value("NAME"));
        n.Has("NAME") && name.find_first_of(" \t\r\n") != std::string_view::npos) {
      diag_.Error(ix_.Loc(e, *n.FindAttribute("NAME")),
                  ix_.Describe(e) + ": NAME '" + Quote(name) +
                      "' contains a blank; a name is one word, since lists such as JOINT_LIST "
                      "separate names by blanks");
    }
    if (n.name == "DEFINE") {
      const std::string_view var = Trim(n.Value("VAR_NAME"));
      if (n.Has("VAR_NAME") && !IsVariableName(var)) {
        diag_.Error(ix_.Loc(e, *n.FindAttribute("VAR_NAME")),
                    "VAR_NAME '" + Quote(var) +
                        "' is not a valid variable name (a letter or '_' "
                        "followed by letters, digits and '_')");
      }
    }
  }

  void Content(ElementIndex e, const ElementSpec& spec) {
    const IndexedElement& x = ix_.at(e);
    const Node& n = *x.node;
    if (spec.content == Content::kText) return;
    int text_line = n.line;
    const std::string text = n.ContentText(text_line);
    if (spec.content == Content::kElements) {
      if (!text.empty()) {
        diag_.Error(ix_.LocAt(x.document, text_line),
                    "unexpected text '" + Quote(Trim(text), 30) + "' inside <" + n.name + ">");
      }
      return;
    }
    // A table: TABLE gives its layout in TYPE, the FE table elements by their own name.
    std::string type = n.name == "TABLE" ? std::string(Trim(n.Value("TYPE"))) : n.name;
    const TableSpec* ts = FindTableSpec(type);
    if (!ts) return;  // bad TYPE is reported with the attribute
    const Table t = ParseTable(text, *ts, ix_.LocAt(x.document, text_line), diag_);
    // Functions need strictly increasing abscissae.
    if (type == "XY_PAIR" && x.parent != kNoElement &&
        ix_.at(x.parent).node->name == "FUNCTION.XY") {
      for (size_t i = 1; i < t.rows.size(); ++i) {
        if (!(t.rows[i].values[0] > t.rows[i - 1].values[0])) {
          diag_.Error(ix_.LocAt(x.document, t.rows[i].line),
                      "abscissae of " + ix_.Describe(x.parent) +
                          " must increase: XI = " + NumberText(t.rows[i].values[0]) +
                          " follows XI = " + NumberText(t.rows[i - 1].values[0]));
          break;
        }
      }
    }
  }

  void Numbers(ElementIndex e, const Attribute& a, const AttributeSpec& as, const EvalResult& r) {
    const SourceLoc loc = ix_.Loc(e, a);
    if (!r.ok) {
      diag_.Error(loc, "bad value of " + a.name + " '" + Quote(Trim(a.value)) + "': " + r.error);
      return;
    }
    const bool scalar = as.type == ValueType::kReal || as.type == ValueType::kInteger;
    if (scalar && r.values.size() != 1) {
      diag_.Error(loc, a.name + " takes one value, got " + std::to_string(r.values.size()) + " ('" +
                           Quote(Trim(a.value)) + "')");
      return;
    }
    if (as.type == ValueType::kReals && static_cast<int>(r.values.size()) != as.count) {
      diag_.Error(loc, a.name + " takes " + std::to_string(as.count) + " values, got " +
                           std::to_string(r.values.size()) + " ('" + Quote(Trim(a.value)) + "')");
      return;
    }
    for (size_t i = 0; i < r.values.size(); ++i) {
      const double v = r.values[i];
      const std::string which =
          r.values.size() > 1 ? " (value " + std::to_string(i + 1) + ")" : std::string();
      if (!std::isfinite(v)) {
        diag_.Error(loc,
                    a.name + which + " is not a finite number ('" + Quote(Trim(a.value)) + "')");
        return;
      }
      if (as.type == ValueType::kInteger && v != std::floor(v)) {
        diag_.Error(loc, a.name + " must be an integer, got " + NumberText(v));
        return;
      }
      if (!as.range.Contains(v)) {
        diag_.Error(loc, a.name + which + " must be " + as.range.Text() + ", got " + NumberText(v));
        return;
      }
    }
  }

  void Value(ElementIndex e, const Attribute& a, const AttributeSpec& as) {
    const SourceLoc loc = ix_.Loc(e, a);
    switch (as.type) {
      case ValueType::kString:
      case ValueType::kFile:
        return;
      case ValueType::kInteger:
        if (a.value.find('#') == std::string::npos && !ParseInteger(Trim(a.value))) {
          const EvalResult r = ix_.EvaluateList(e, a.value);
          if (!r.ok) {
            return diag_.Error(loc,
                               a.name + " must be an integer, got '" + Quote(Trim(a.value)) + "'");
          }
        }
        [[fallthrough]];
      case ValueType::kReal:
        // Read as a list like every numeric attribute, so that "1 -2" is two values (an
        // error here) everywhere, not -1 in one place and two values in another.
      case ValueType::kReals:
      case ValueType::kRealList:
        return Numbers(e, a, as, ix_.EvaluateList(e, a.value));
      case ValueType::kEnum: {
        std::string err;
        const std::string v = ix_.SubstituteText(e, a.value, &err);
        if (!err.empty()) return diag_.Error(loc, "bad value of " + a.name + ": " + err);
        const std::vector<std::string> choices = Choices(as.choices);
        for (const std::string& c : choices) {
          if (v == c) return;
        }
        diag_.Error(loc, a.name + " must be one of " + Join(choices, ", ") + "; got '" + Quote(v) +
                             "'" + DidYouMean(v, choices));
        return;
      }
      case ValueType::kRef: {
        std::string err;
        const std::string v = ix_.SubstituteText(e, a.value, &err);
        if (!err.empty()) return diag_.Error(loc, "bad value of " + a.name + ": " + err);
        Reference(loc, a.name, ix_.Resolve(e, v, as.refs));
        return;
      }
      case ValueType::kRefList: {
        std::string err;
        const std::string v = ix_.SubstituteText(e, a.value, &err);
        if (!err.empty()) return diag_.Error(loc, "bad value of " + a.name + ": " + err);
        const std::vector<std::string_view> items = SplitWhitespace(v);
        if (items.empty())
          return diag_.Error(loc, a.name + " is empty; it lists " + RefClassList(as.refs));
        for (std::string_view item : items) {
          if (item == "ALL") {
            if (!as.allow_all) diag_.Error(loc, a.name + " does not accept ALL");
            continue;
          }
          std::string item_err;
          const std::string resolved = ix_.SubstituteText(e, item, &item_err);
          if (!item_err.empty()) {
            diag_.Error(loc, a.name + ": " + item_err);
            continue;
          }
          Reference(loc, a.name, ix_.Resolve(e, resolved, as.refs));
        }
        return;
      }
      case ValueType::kLogic:
        return LogicExpression(e, a);
    }
  }

  // LOGIC_EXPRESSION: operands (switch IDs or names) joined by AND / OR, with NOT and
  // parentheses. Checked as a token sequence: operand and operator must alternate and the
  // parentheses must balance.
  void LogicExpression(ElementIndex e, const Attribute& a) {
    const SourceLoc loc = ix_.Loc(e, a);
    std::string spaced;
    for (char c : a.value) {
      if (c == '(' || c == ')') {
        spaced += ' ';
        spaced += c;
        spaced += ' ';
      } else {
        spaced += c;
      }
    }
    int depth = 0;
    bool expect_operand = true;
    const std::vector<std::string_view> tokens = SplitWhitespace(spaced);
    if (tokens.empty()) return diag_.Error(loc, a.name + " is empty");
    for (std::string_view t : tokens) {
      if (t == "(") {
        if (!expect_operand) return diag_.Error(loc, a.name + ": '(' where AND or OR is expected");
        ++depth;
      } else if (t == ")") {
        if (expect_operand || depth == 0) return diag_.Error(loc, a.name + ": unexpected ')'");
        --depth;
      } else if (t == "AND" || t == "OR") {
        if (expect_operand)
          return diag_.Error(loc, a.name + ": " + std::string(t) + " without a left operand");
        expect_operand = true;
      } else if (t == "NOT") {
        if (!expect_operand) return diag_.Error(loc, a.name + ": NOT where AND or OR is expected");
      } else {
        if (!expect_operand) {
          return diag_.Error(loc, a.name + ": '" + Quote(t) +
                                      "' follows an operand; join "
                                      "switches with AND or OR");
        }
        Reference(loc, a.name, ix_.Resolve(e, t, kRefSwitch));
        expect_operand = false;
      }
    }
    if (expect_operand) return diag_.Error(loc, a.name + ": the expression ends with an operator");
    if (depth != 0) diag_.Error(loc, a.name + ": unbalanced parentheses");
  }

  const DeckIndex& ix_;
  Diagnostics& diag_;
  int unchecked_ = 0;
};

}  // namespace

void CheckSchema(const DeckIndex& index, Diagnostics& diag) { SchemaChecker(index, diag).Run(); }

void CheckDeck(const Deck& deck, Diagnostics& diag) {
  const DeckIndex index(deck, diag);
  if (index.root() == kNoElement) return;
  CheckSchema(index, diag);
  CheckStructure(index, diag);
  CheckPhysics(index, diag);
  CheckHumanModelRules(index, diag);
}

Diagnostics CheckDeckFile(const std::string& path, const ReadOptions& options) {
  Diagnostics diag;
  const Deck deck = ReadDeck(path, options, diag);
  CheckDeck(deck, diag);
  diag.SortAndUnique();
  return diag;
}

}  // namespace manikin
