// Generates docs/deck-reference.md from the schema table. A test compares the committed
// page with this output, so the page cannot go stale (`make docs` rewrites it).

#include <map>
#include <ostream>
#include <vector>

#include "manikin/core/schema.h"

namespace manikin {

namespace {

std::string Anchor(std::string_view name) {
  std::string a;
  for (char c : name) {
    if ((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_') {
      a += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    }
  }
  return a;
}

std::string TypeText(const AttributeSpec& a) {
  switch (a.type) {
    case ValueType::kReals:
      return std::to_string(a.count) + " reals";
    case ValueType::kEnum: {
      std::string s;
      for (char c : a.choices) s += c == '|' ? std::string(", ") : std::string(1, c);
      return "one of " + s;
    }
    case ValueType::kRef:
      return "reference to a " + RefClassList(a.refs);
    case ValueType::kRefList:
      return "references to " + RefClassList(a.refs) + (a.allow_all ? " (or ALL)" : "");
    default:
      return std::string(ValueTypeName(a.type));
  }
}

std::string Cell(std::string_view s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out.empty() ? "" : out;
}

}  // namespace

void WriteDeckReference(std::ostream& out) {
  out << "# Deck reference\n\n"
      << "<!-- Generated from libcore/src/schema_table.cc by `make docs`; do not edit. -->\n\n"
      << "Every element and attribute Manikin reads. Units are SI. Numbers accept expressions "
         "and `#DEFINE` references (see [deck-language.md](deck-language.md)). An attribute "
         "not listed here is an error.\n\n";

  // Table of contents by group, in table order.
  std::vector<std::string_view> groups;
  std::map<std::string_view, std::vector<const ElementSpec*>> by_group;
  for (const ElementSpec& e : Schema()) {
    if (!by_group.count(e.group)) groups.push_back(e.group);
    by_group[e.group].push_back(&e);
  }
  for (std::string_view g : groups) {
    out << "- **" << g << "**:";
    bool first = true;
    for (const ElementSpec* e : by_group[g]) {
      out << (first ? " " : ", ") << "[" << e->name << "](#" << Anchor(e->name) << ")";
      first = false;
    }
    out << "\n";
  }

  for (std::string_view g : groups) {
    out << "\n## " << g << "\n";
    for (const ElementSpec* e : by_group[g]) {
      out << "\n### " << e->name << "\n\n" << e->meaning << ".\n";
      if (e->ref_class != kRefNone)
        out << "\nReferred to as: " << RefClassList(e->ref_class) << ".\n";
      if (!e->attributes.empty()) {
        out << "\n| attribute | type | unit | default | range | required | meaning |\n"
            << "|---|---|---|---|---|---|---|\n";
        for (const AttributeSpec& a : e->attributes) {
          out << "| `" << a.name << "` | " << Cell(TypeText(a)) << " | " << Cell(a.unit) << " | "
              << Cell(a.default_value) << " | " << a.range.Text() << " | "
              << (a.required ? "yes" : "") << " | " << Cell(a.meaning) << " |\n";
        }
      }
      switch (e->content) {
        case Content::kTable:
          out << "\nContent: a CDATA table.\n";
          break;
        case Content::kText:
          out << "\nContent: text or CDATA.\n";
          break;
        case Content::kElements:
          break;
      }
      if (!e->children.empty()) {
        out << "\nChildren:";
        bool first = true;
        for (std::string_view c : e->children) {
          out << (first ? " " : ", ") << "`" << c << "`";
          first = false;
        }
        out << ".\n";
      }
      if (!e->required_children.empty()) {
        out << "\nRequired children (exactly one of each):";
        for (std::string_view c : e->required_children) out << " `" << c << "`";
        out << ".\n";
      }
    }
  }
  out << "\n## Tables\n\n| TYPE | header | integer columns |\n|---|---|---|\n";
  for (const char* t : {"XY_PAIR", "COORDINATE.CARTESIAN", "ELEMENT.TRIAD3", "ELEMENT.QUAD4"}) {
    const TableSpec* ts = FindTableSpec(t);
    std::string ints;
    for (size_t i = 0; i < ts->integer_column.size(); ++i)
      ints += ts->integer_column[i] ? "I" : "R";
    out << "| " << t << " | " << Cell("`| " + std::string(ts->header) + " |`") << " | " << ints
        << " |\n";
  }
  out << "\n## Joint degrees of freedom\n\n| joint | DOFs (INITIAL.JOINT_POS) | Q count | "
         "primitives (in the order applied: DOFs carried) |\n|---|---|---|---|\n";
  for (const JointTypeInfo& j : JointTypes()) {
    std::string d, prims;
    for (std::string_view x : j.dofs) d += (d.empty() ? "" : " ") + std::string(x);
    for (const JointPrimitive& p : j.primitives) {
      std::string carried;
      for (int8_t k : p.dof) {
        if (k >= 0) carried += (carried.empty() ? "" : " ") + std::string(j.dofs[k]);
      }
      prims += (prims.empty() ? "" : ", ") + std::string(PrimitiveName(p.primitive)) +
               (carried.empty() ? "" : ": " + carried);
    }
    out << "| " << j.element << " | " << (d.empty() ? "none" : d) << " | " << j.q_count << " | "
        << prims << " |\n";
  }
}

}  // namespace manikin
