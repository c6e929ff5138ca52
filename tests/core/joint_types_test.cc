#include "manikin/core/joint_types.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "manikin/core/schema.h"
#include "test_util.h"

namespace manikin {
namespace {

// models/joint_types.json is written from the table for the Python generators; a stale file
// fails here.
TEST(JointTypesTest, JsonIsUpToDate) {
  std::ostringstream expected;
  WriteJointTypesJson(expected);
  std::ifstream in(testing::SourceDir() + "/models/joint_types.json");
  ASSERT_TRUE(in) << "models/joint_types.json is missing";
  std::stringstream actual;
  actual << in.rdbuf();
  EXPECT_TRUE(actual.str() == expected.str())
      << "models/joint_types.json is stale: run `manikin-deckref --joint-types "
         "models/joint_types.json` and commit the result";
}

// The number of velocity coordinates a primitive has (translations first for free).
int Coordinates(Primitive p) {
  switch (p) {
    case Primitive::kFixed:
      return 0;
    case Primitive::kSpherical:
      return 3;
    case Primitive::kFree:
      return 6;
    default:
      return 1;
  }
}

// Which kind of degree of freedom ('D' or 'R') coordinate k of primitive p carries, and for
// a scalar axis which one (1..3 = x, y, z).
std::pair<char, int> Carries(Primitive p, int k) {
  switch (p) {
    case Primitive::kRevoluteX:
    case Primitive::kRevoluteY:
    case Primitive::kRevoluteZ:
      return {'R', static_cast<int>(p) - static_cast<int>(Primitive::kRevoluteX) + 1};
    case Primitive::kPrismaticX:
    case Primitive::kPrismaticY:
    case Primitive::kPrismaticZ:
      return {'D', static_cast<int>(p) - static_cast<int>(Primitive::kPrismaticX) + 1};
    case Primitive::kSpherical:
      return {'R', k + 1};
    case Primitive::kFree:
      return {k < 3 ? 'D' : 'R', k % 3 + 1};
    default:
      return {'?', 0};
  }
}

// Every row: indexed by its enum, one schema element, each degree of freedom carried by
// exactly one primitive coordinate of the matching kind (a prismatic axis carries the D of
// its axis; a spherical or free primitive the three rotations in order), in both the plain
// and the driven form.
TEST(JointTypesTest, TableIsConsistent) {
  std::set<std::string_view> elements;
  for (size_t t = 0; t < JointTypes().size(); ++t) {
    const JointTypeInfo& j = JointTypes()[t];
    SCOPED_TRACE(std::string(j.element));
    EXPECT_EQ(static_cast<size_t>(j.type), t);
    EXPECT_EQ(&GetJointType(j.type), &j);
    EXPECT_EQ(FindJointType(j.element), &j);
    EXPECT_EQ(JointTypeName(j.type), j.element);
    EXPECT_TRUE(elements.insert(j.element).second);
    const ElementSpec* spec = FindElementSpec(j.element);
    ASSERT_NE(spec, nullptr);
    EXPECT_EQ(spec->meaning, j.meaning);
    EXPECT_EQ(spec->ref_class, kRefJoint);
    EXPECT_FALSE(j.primitives.empty());
    for (const bool driven : {false, true}) {
      std::vector<int> seen(j.dofs.size(), 0);
      for (const JointPrimitive& p : j.PrimitivesFor(driven)) {
        for (int k = 0; k < 6; ++k) {
          const int d = p.dof[k];
          if (k >= Coordinates(p.primitive)) {
            EXPECT_EQ(d, -1) << PrimitiveName(p.primitive) << " coordinate " << k;
            continue;
          }
          ASSERT_GE(d, 0) << PrimitiveName(p.primitive) << " coordinate " << k;
          ASSERT_LT(d, static_cast<int>(j.dofs.size()));
          ++seen[d];
          const auto [kind, axis] = Carries(p.primitive, k);
          EXPECT_EQ(j.dofs[d][0], kind) << PrimitiveName(p.primitive) << " " << j.dofs[d];
          // Scalar translations carry the D of their axis; rotations go in order R1, R2, R3.
          if (kind == 'D' || p.primitive == Primitive::kSpherical ||
              p.primitive == Primitive::kFree) {
            EXPECT_EQ(j.dofs[d][1] - '0', axis) << PrimitiveName(p.primitive) << " " << j.dofs[d];
          }
        }
      }
      for (size_t d = 0; d < j.dofs.size(); ++d) EXPECT_EQ(seen[d], 1) << j.dofs[d];
    }
  }
  EXPECT_EQ(FindJointType("JOINT.NONE"), nullptr);
  EXPECT_EQ(FindJointType("BODY.RIGID"), nullptr);
}

// The successive rotations of scalar revolute axes are R1, R2, ... in the order applied.
TEST(JointTypesTest, ScalarRotationsAreNumberedInOrder) {
  for (const JointTypeInfo& j : JointTypes()) {
    int next = 1;
    for (const JointPrimitive& p : j.primitives) {
      if (p.primitive < Primitive::kRevoluteX || p.primitive > Primitive::kRevoluteZ) continue;
      EXPECT_EQ(j.dofs[p.dof[0]], "R" + std::to_string(next++)) << j.element;
    }
  }
}

}  // namespace
}  // namespace manikin
