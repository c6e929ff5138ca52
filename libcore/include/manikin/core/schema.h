#pragma once
// The schema table: the single definition of the deck language (STYLE.md §4).
//
// Every element and attribute the reader accepts is listed here with its type, unit,
// default, range, whether it is required and what it means. The checker validates against
// this table, and docs/deck-reference.md is generated from it (WriteDeckReference).
// To add an element, add it to the table in schema_table.cc; nothing else needs to know.

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "manikin/core/joint_types.h"  // the JOINT.* elements (FindJointType)

namespace manikin {

enum class ValueType {
  kString,    // free text
  kInteger,   // an integer (expressions allowed when they evaluate to a whole number)
  kReal,      // one number or expression
  kReals,     // exactly `count` numbers or expressions
  kRealList,  // one or more numbers or expressions
  kEnum,      // one of `choices`
  kRef,       // a reference to one element of the classes in `refs`
  kRefList,   // white-space separated references (or ALL when allow_all)
  kFile,      // a file path, relative to the file it is written in
  kLogic,     // a logic expression of switches: IDs or names with AND, OR, NOT, ( )
};

// What an element can be referred to as. A reference attribute lists the classes it
// accepts; a name that exists only in another class is a "wrongly typed" reference.
enum RefClass : uint32_t {
  kRefNone = 0,
  kRefSystem = 1u << 0,
  kRefBody = 1u << 1,
  kRefJoint = 1u << 2,
  kRefSurface = 1u << 3,  // SURFACE.ELLIPSOID / .PLANE / .CYLINDER
  kRefGroupMb = 1u << 4,
  kRefGroupFe = 1u << 5,
  kRefCharLoad = 1u << 6,     // CHARACTERISTIC.LOAD (and .ENCRYPTED)
  kRefCharContact = 1u << 7,  // CHARACTERISTIC.CONTACT (and .ENCRYPTED)
  kRefFunction = 1u << 8,     // FUNCTION.XY (and .ENCRYPTED)
  kRefOrientation = 1u << 9,
  kRefCrdsys = 1u << 10,  // CRDSYS_OBJECT.MB / .REF
  kRefPoint = 1u << 11,   // POINT_OBJECT.MB / .REF
  kRefRestraint = 1u << 12,
  kRefContact = 1u << 13,
  kRefSwitch = 1u << 14,
  kRefSensor = 1u << 15,
  kRefOutputBody = 1u << 16,
  kRefOutputBodyRel = 1u << 17,
  kRefOutputJoint = 1u << 18,  // OUTPUT_JOINT_CONSTRAINT
  kRefOutputContact = 1u << 19,
  kRefOutputRestraint = 1u << 20,
  kRefOutputSensor = 1u << 21,
  kRefOutputSwitch = 1u << 22,
  kRefOutputJointDof = 1u << 23,
  kRefInjury = 1u << 24,
  kRefBelt = 1u << 25,
  kRefFeModel = 1u << 26,
  kRefPart = 1u << 27,
  kRefMaterial = 1u << 28,
  kRefProperty = 1u << 29,
  kRefDefineGroup = 1u << 30,
};

// Human-readable name of one reference class ("body", "joint", ...).
std::string_view RefClassName(uint32_t one_class);
// "a body or a joint" for a set of classes.
std::string RefClassList(uint32_t classes);

// A closed or open interval; infinite bounds mean unbounded.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  bool Contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  bool bounded() const { return lo > -kInf || hi < kInf; }
  // "> 0", ">= 2", "[0, 1]" or "" when unbounded.
  std::string Text() const;

  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

struct AttributeSpec {
  std::string_view name;
  ValueType type = ValueType::kString;
  int count = 1;          // values for kReals
  std::string_view unit;  // SI unit, "" when dimensionless or not a number
  std::string_view default_value;
  Range range;  // for numbers (applies to every component)
  bool required = false;
  std::string_view choices;  // for kEnum: "EULER|RUNGE_KUTTA"
  uint32_t refs = kRefNone;  // for kRef / kRefList
  bool allow_all = false;    // kRefList accepts the keyword ALL
  std::string_view meaning;

  // Modifiers, so that the table reads as one line per attribute.
  AttributeSpec Required() const {
    AttributeSpec a = *this;
    a.required = true;
    return a;
  }
  AttributeSpec Default(std::string_view d) const {
    AttributeSpec a = *this;
    a.default_value = d;
    return a;
  }
  AttributeSpec In(Range r) const {
    AttributeSpec a = *this;
    a.range = r;
    return a;
  }
  AttributeSpec All() const {
    AttributeSpec a = *this;
    a.allow_all = true;
    return a;
  }
};

// What an element holds besides attributes.
enum class Content {
  kElements,  // child elements (and COMMENTs) only
  kTable,     // a CDATA table with a `| ... |` header line
  kText,      // free text or CDATA (COMMENT, RUNID, encrypted data)
};

struct ElementSpec {
  std::string_view name;
  std::string_view meaning;
  uint32_t ref_class = kRefNone;  // what the element is, when it can be referred to
  std::vector<AttributeSpec> attributes;
  std::vector<std::string_view> children;  // element names allowed inside
  // Each entry is a set of alternatives ("CRDSYS_OBJECT_1.MB|CRDSYS_OBJECT_1.REF") of
  // which exactly one must appear as a child.
  std::vector<std::string_view> required_children;
  Content content = Content::kElements;
  bool is_system = false;  // SYSTEM.*: a scope for DEFINEs and numeric IDs
  std::string_view group;  // section of docs/deck-reference.md
};

// The whole table, in documentation order.
const std::vector<ElementSpec>& Schema();
// nullptr when the element is not part of the language.
const ElementSpec* FindElementSpec(std::string_view name);
const AttributeSpec* FindAttributeSpec(const ElementSpec& e, std::string_view name);
std::string_view ValueTypeName(ValueType t);

// Columns of the CDATA tables: the table type and the kind of each column.
struct TableSpec {
  std::string_view type;             // XY_PAIR, COORDINATE.CARTESIAN, ELEMENT.TRIAD3, ...
  std::vector<bool> integer_column;  // true where the column holds integers (IDs, nodes)
  std::string_view header;           // the canonical header, e.g. "XI YI"
};
const TableSpec* FindTableSpec(std::string_view type);

// Writes docs/deck-reference.md.
void WriteDeckReference(std::ostream& out);

}  // namespace manikin
