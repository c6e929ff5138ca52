#pragma once
// The joint types of the deck language, defined once (STYLE.md §4): for each JOINT.* element
// its enum value, the primitives it is built from in the order the motion is applied, the
// D/R degrees of freedom INITIAL.JOINT_POS names, and which degree of freedom each
// primitive coordinate carries. The schema rows of the JOINT.* elements, the checker, the
// JNTPOS reader and writer, the solver's joint coordinates and the deck compiler read this
// table; models/joint_types.json is written from it (WriteJointTypesJson) for the Python
// model generators, with a test that fails when the committed file is stale.

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string_view>
#include <vector>

namespace manikin {

// The JOINT.* elements, in the order of the table (JointTypes()).
enum class JointType : uint8_t {
  kFree,         // JOINT.FREE
  kSpherical,    // JOINT.SPHE
  kRevolute,     // JOINT.REVO
  kUniversal,    // JOINT.UNIV
  kTranslation,  // JOINT.TRAN
  kCylindrical,  // JOINT.CYLI
  kBracket,      // JOINT.BRAC
  kFreeRotDisp,  // JOINT.FREE_ROT_DISP
  kUnivTran,     // JOINT.UNIV_TRAN
};

// The motion one joint primitive allows, in the coordinates of the link it moves
// (docs/theory/dynamics.md). The solver's coordinates of each primitive:
enum class Primitive : uint8_t {
  kFixed,      // no motion (JOINT.BRAC)
  kRevoluteX,  // rotation about x: q = angle [rad], v = rate [rad/s]
  kRevoluteY,
  kRevoluteZ,
  kPrismaticX,  // translation along x: q = distance [m], v = rate [m/s]
  kPrismaticY,
  kPrismaticZ,
  kSpherical,  // q = unit quaternion (w x y z), v = angular velocity in the link frame [rad/s]
  kFree,       // q = (d [m] in the input frame, quaternion), v = [w; v_origin] in the link frame
};

// Upper-case name of a primitive as in models/joint_types.json ("REVOLUTE_X", "FREE").
std::string_view PrimitiveName(Primitive p);

// One primitive of a joint type and the degrees of freedom (indices into JointTypeInfo::dofs)
// its coordinates carry: for a scalar primitive dof[0]; for a spherical one dof[0..2] = the
// three rotations; for a free one dof[0..2] the translations and dof[3..5] the rotations
// (the order of its position coordinates). -1 where a coordinate carries none.
struct JointPrimitive {
  Primitive primitive = Primitive::kFixed;
  std::array<int8_t, 6> dof = {-1, -1, -1, -1, -1, -1};
};

struct JointTypeInfo {
  JointType type = JointType::kBracket;
  std::string_view element;  // the deck element, e.g. "JOINT.UNIV"
  std::string_view meaning;  // one line for docs/deck-reference.md
  // Degrees of freedom in the order INITIAL.JOINT_POS names them and RESTRAINT.JOINT numbers
  // them (Q1, Q2, ...): D1..D3 translations [m], R1..R3 successive rotations [rad].
  std::vector<std::string_view> dofs;
  int q_count = 0;  // generalised coordinates Q1..Qn INITIAL.JOINT_POS may give
  // The primitives in the order the motion is applied (frame 1 -> frame 2).
  std::vector<JointPrimitive> primitives;
  // The primitives when a MOTION.JOINT_* element drives the joint, where they differ (the
  // same degrees of freedom as scalar axes a function can drive); empty: `primitives`.
  std::vector<JointPrimitive> driven_primitives;

  // The primitives for a joint that is (or is not) driven by a MOTION element.
  const std::vector<JointPrimitive>& PrimitivesFor(bool driven) const {
    return driven && !driven_primitives.empty() ? driven_primitives : primitives;
  }
};

// The whole table, indexed by JointType.
const std::vector<JointTypeInfo>& JointTypes();
// The row of one type.
const JointTypeInfo& GetJointType(JointType type);
// The deck element of a type, e.g. "JOINT.SPHE".
std::string_view JointTypeName(JointType type);
// nullptr when `element` is not a joint element.
const JointTypeInfo* FindJointType(std::string_view element);

// Writes models/joint_types.json: every row of the table, for the Python model generators.
void WriteJointTypesJson(std::ostream& out);

}  // namespace manikin
