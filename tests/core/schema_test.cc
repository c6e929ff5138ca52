#include "manikin/core/schema.h"

#include <gtest/gtest.h>

#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "manikin/core/number.h"
#include "test_util.h"

namespace manikin {
namespace {

// docs/deck-reference.md is generated from the table; a stale page fails here.
TEST(SchemaTest, DeckReferenceIsUpToDate) {
  std::ostringstream expected;
  WriteDeckReference(expected);
  std::ifstream in(testing::SourceDir() + "/docs/deck-reference.md");
  ASSERT_TRUE(in) << "docs/deck-reference.md is missing; run `make docs`";
  std::stringstream actual;
  actual << in.rdbuf();
  EXPECT_TRUE(actual.str() == expected.str())
      << "docs/deck-reference.md is stale: run `make docs` and commit the result";
}

TEST(SchemaTest, TableIsConsistent) {
  std::set<std::string_view> names;
  for (const ElementSpec& e : Schema()) {
    EXPECT_TRUE(names.insert(e.name).second) << "element listed twice: " << e.name;
    EXPECT_FALSE(e.meaning.empty()) << e.name;
    EXPECT_FALSE(e.group.empty()) << e.name;
    std::set<std::string_view> attrs;
    for (const AttributeSpec& a : e.attributes) {
      EXPECT_TRUE(attrs.insert(a.name).second) << e.name << " lists " << a.name << " twice";
      EXPECT_FALSE(a.meaning.empty()) << e.name << "." << a.name;
      if (a.type == ValueType::kRef || a.type == ValueType::kRefList) {
        EXPECT_NE(a.refs, 0u) << a.name;
      }
      if (a.type == ValueType::kEnum) {
        EXPECT_FALSE(a.choices.empty()) << a.name;
      }
    }
    // Every child and required child is itself an element of the language.
    for (std::string_view c : e.children)
      EXPECT_NE(FindElementSpec(c), nullptr) << e.name << " > " << c;
    for (std::string_view group : e.required_children) {
      size_t b = 0;
      for (size_t i = 0; i <= group.size(); ++i) {
        if (i == group.size() || group[i] == '|') {
          const std::string_view alt = group.substr(b, i - b);
          EXPECT_NE(std::find(e.children.begin(), e.children.end(), alt), e.children.end())
              << e.name << " requires " << alt << " but does not allow it";
          b = i + 1;
        }
      }
    }
  }
}

// Numeric defaults are what the compiler reads when an attribute is left out (its
// Number(ix, e, ATTR) takes them from here): each one a number inside the attribute's range.
TEST(SchemaTest, NumericDefaultsAreNumbersInRange) {
  int checked = 0;
  for (const ElementSpec& e : Schema()) {
    for (const AttributeSpec& a : e.attributes) {
      if (a.default_value.empty() || (a.type != ValueType::kReal && a.type != ValueType::kInteger))
        continue;
      const std::optional<double> d = ParseNumber(a.default_value);
      ASSERT_TRUE(d.has_value()) << e.name << " " << a.name << " default '" << a.default_value
                                 << "'";
      EXPECT_TRUE(a.range.Contains(*d))
          << e.name << " " << a.name << " default " << *d << " outside " << a.range.Text();
      ++checked;
    }
  }
  EXPECT_GE(checked, 26);  // the table has 26 today; fewer means the loop missed some
}

TEST(SchemaTest, CoversTheRequiredElements) {
  for (const char* n : {"CONTROL_ALLOCATION",
                        "CONTROL_ANALYSIS.TIME",
                        "CONTROL_OUTPUT",
                        "TIME_HISTORY_MB",
                        "TIME_HISTORY_CONTACT",
                        "RESULT_ANIMATION",
                        "SYSTEM.REF_SPACE",
                        "SYSTEM.MODEL",
                        "BODY.RIGID",
                        "ORIENTATION.SUCCESSIVE_ROT",
                        "ORIENTATION.MATRIX",
                        "ORIENTATION.VECTOR",
                        "CRDSYS_OBJECT.MB",
                        "POINT_OBJECT.MB",
                        "SURFACE.ELLIPSOID",
                        "SURFACE.PLANE",
                        "SURFACE.CYLINDER",
                        "GROUP_MB",
                        "JOINT.FREE",
                        "JOINT.SPHE",
                        "JOINT.REVO",
                        "JOINT.UNIV",
                        "JOINT.TRAN",
                        "JOINT.CYLI",
                        "JOINT.BRAC",
                        "JOINT.FREE_ROT_DISP",
                        "JOINT.UNIV_TRAN",
                        "INITIAL.JOINT_POS",
                        "INITIAL.JOINT_VEL",
                        "INITIAL.JOINT_STATUS",
                        "STATE.JOINT",
                        "RESTRAINT.CARDAN",
                        "RESTRAINT.JOINT",
                        "RESTRAINT.SIX_DOF",
                        "COMP_SIX_DOF",
                        "RESTRAINT.POINT",
                        "RESTRAINT.FLEX_TORS",
                        "RESTRAINT.KELVIN",
                        "CHARACTERISTIC.LOAD",
                        "CHARACTERISTIC.CONTACT",
                        "FUNCTION.XY",
                        "FUNC_USAGE.2D",
                        "FUNC_MOD",
                        "CONTACT.MB_MB",
                        "CONTACT_FORCE.CHAR",
                        "LOAD.SYSTEM_ACC",
                        "MOTION.JOINT_POS",
                        "SWITCH.TIME",
                        "SWITCH.SENSOR",
                        "SWITCH.LOGIC",
                        "SWITCH.MULTI_PORT",
                        "SENSOR.JOINT_CONSTRAINT",
                        "SENSOR.BODY",
                        "OUTPUT_BODY",
                        "OUTPUT_BODY_REL",
                        "OUTPUT_JOINT_CONSTRAINT",
                        "OUTPUT_CONTACT",
                        "OUTPUT_RESTRAINT",
                        "OUTPUT_SENSOR",
                        "OUTPUT_SWITCH",
                        "OUTPUT_JOINT_DOF",
                        "INJURY.HIC",
                        "INJURY.CONTIGUOUS_3MS",
                        "INJURY.CUMULATIVE_3MS",
                        "INJURY.VC",
                        "INJURY.LOAD_CELL",
                        "BELT",
                        "BELT_SEGMENT",
                        "BELT_TYING",
                        "FE_MODEL",
                        "COORDINATE.CARTESIAN",
                        "ELEMENT.TRIAD3",
                        "ELEMENT.QUAD4",
                        "PART",
                        "SUPPORT",
                        "GROUP_FE",
                        "CHARACTERISTIC.ENCRYPTED",
                        "FUNCTION.ENCRYPTED",
                        "DEFINE",
                        "GROUP_DEFINE",
                        "INCLUDE",
                        "DISABLE",
                        "COMMENT",
                        "RUNID",
                        "TYPEDEFS"}) {
    EXPECT_NE(FindElementSpec(n), nullptr) << n;
  }
}

}  // namespace
}  // namespace manikin
