// The joint table (joint_types.h): the only definition of the JOINT.* elements.

#include "manikin/core/joint_types.h"

#include <ostream>
#include <string>

namespace manikin {

namespace {

using P = Primitive;

// A primitive carrying degrees of freedom d0, d1, ... (indices into the row's dofs).
JointPrimitive Prim(Primitive p, std::initializer_list<int> dofs = {}) {
  JointPrimitive jp;
  jp.primitive = p;
  int k = 0;
  for (int d : dofs) jp.dof[k++] = static_cast<int8_t>(d);
  return jp;
}

std::vector<JointTypeInfo> BuildJointTypes() {
  // One row per joint element, in JointType order. The degree-of-freedom indices of the
  // primitives refer to the row's `dofs`.
  std::vector<JointTypeInfo> t;
  t.push_back({JointType::kFree,
               "JOINT.FREE",
               "Six degrees of freedom: D1 D2 D3 translation, R1 R2 R3 rotation",
               {"D1", "D2", "D3", "R1", "R2", "R3"},
               7,
               {Prim(P::kFree, {0, 1, 2, 3, 4, 5})},
               // Translation in frame 1, then rotation: the same motion as scalar axes.
               {Prim(P::kPrismaticX, {0}), Prim(P::kPrismaticY, {1}), Prim(P::kPrismaticZ, {2}),
                Prim(P::kSpherical, {3, 4, 5})}});
  t.push_back({JointType::kSpherical,
               "JOINT.SPHE",
               "Spherical joint: three rotations R1 R2 R3",
               {"R1", "R2", "R3"},
               4,
               {Prim(P::kSpherical, {0, 1, 2})},
               {}});
  t.push_back({JointType::kRevolute,
               "JOINT.REVO",
               "Revolute joint: one rotation R1 about the local x axis",
               {"R1"},
               1,
               {Prim(P::kRevoluteX, {0})},
               {}});
  t.push_back({JointType::kUniversal,
               "JOINT.UNIV",
               "Universal joint: rotations R1 (x) and R2 (y)",
               {"R1", "R2"},
               2,
               {Prim(P::kRevoluteX, {0}), Prim(P::kRevoluteY, {1})},
               {}});
  t.push_back({JointType::kTranslation,
               "JOINT.TRAN",
               "Translational joint: one translation D1 along x",
               {"D1"},
               1,
               {Prim(P::kPrismaticX, {0})},
               {}});
  t.push_back({JointType::kCylindrical,
               "JOINT.CYLI",
               "Cylindrical joint: translation D1 along and rotation R1 about x",
               {"D1", "R1"},
               2,
               {Prim(P::kPrismaticX, {0}), Prim(P::kRevoluteX, {1})},
               {}});
  t.push_back({JointType::kBracket,
               "JOINT.BRAC",
               "Bracket joint: no degrees of freedom (rigid connection)",
               {},
               0,
               {Prim(P::kFixed)},
               {}});
  t.push_back({JointType::kFreeRotDisp,
               "JOINT.FREE_ROT_DISP",
               "Six degrees of freedom with the rotations applied before the translations",
               {"D1", "D2", "D3", "R1", "R2", "R3"},
               7,
               {Prim(P::kSpherical, {3, 4, 5}), Prim(P::kPrismaticX, {0}),
                Prim(P::kPrismaticY, {1}), Prim(P::kPrismaticZ, {2})},
               {}});
  t.push_back({JointType::kUnivTran,
               "JOINT.UNIV_TRAN",
               "Universal joint followed by a translation: R1 R2 D1",
               {"R1", "R2", "D1"},
               3,
               {Prim(P::kRevoluteX, {0}), Prim(P::kRevoluteY, {1}), Prim(P::kPrismaticX, {2})},
               {}});
  return t;
}

// A JSON list of strings: ["D1", "R1"].
std::string JsonNames(const std::vector<std::string_view>& names) {
  std::string s = "[";
  for (size_t k = 0; k < names.size(); ++k) {
    s += (k ? ", \"" : "\"") + std::string(names[k]) + "\"";
  }
  return s + "]";
}

// The primitives of one row as a JSON list of objects.
void WritePrimitivesJson(std::ostream& out, const JointTypeInfo& j,
                         const std::vector<JointPrimitive>& prims) {
  out << "[";
  for (size_t k = 0; k < prims.size(); ++k) {
    std::vector<std::string_view> dofs;
    for (int8_t d : prims[k].dof) {
      if (d >= 0) dofs.push_back(j.dofs[d]);
    }
    out << (k ? ",\n        " : "\n        ") << "{\"primitive\": \""
        << PrimitiveName(prims[k].primitive) << "\", \"dofs\": " << JsonNames(dofs) << "}";
  }
  out << (prims.empty() ? "]" : "\n      ]");
}

}  // namespace

std::string_view PrimitiveName(Primitive p) {
  switch (p) {
    case Primitive::kFixed:
      return "FIXED";
    case Primitive::kRevoluteX:
      return "REVOLUTE_X";
    case Primitive::kRevoluteY:
      return "REVOLUTE_Y";
    case Primitive::kRevoluteZ:
      return "REVOLUTE_Z";
    case Primitive::kPrismaticX:
      return "PRISMATIC_X";
    case Primitive::kPrismaticY:
      return "PRISMATIC_Y";
    case Primitive::kPrismaticZ:
      return "PRISMATIC_Z";
    case Primitive::kSpherical:
      return "SPHERICAL";
    case Primitive::kFree:
      return "FREE";
  }
  return "?";
}

const std::vector<JointTypeInfo>& JointTypes() {
  static const std::vector<JointTypeInfo> kTypes = BuildJointTypes();
  return kTypes;
}

const JointTypeInfo& GetJointType(JointType type) {
  return JointTypes()[static_cast<size_t>(type)];
}

std::string_view JointTypeName(JointType type) { return GetJointType(type).element; }

const JointTypeInfo* FindJointType(std::string_view element) {
  for (const JointTypeInfo& j : JointTypes()) {
    if (j.element == element) return &j;
  }
  return nullptr;
}

void WriteJointTypesJson(std::ostream& out) {
  out << "{\n  \"comment\": \"Generated from the joint table libcore/src/joint_types.cc by "
         "`manikin-deckref --joint-types models/joint_types.json`; do not edit. Primitives are "
         "in the order the motion is applied (frame 1 to frame 2), each with the degrees of "
         "freedom its coordinates carry (docs/theory/dynamics.md).\",\n  \"joint_types\": [";
  const std::vector<JointTypeInfo>& types = JointTypes();
  for (size_t k = 0; k < types.size(); ++k) {
    const JointTypeInfo& j = types[k];
    out << (k ? ",\n" : "\n") << "    {\n      \"element\": \"" << j.element << "\",\n"
        << "      \"dofs\": " << JsonNames(j.dofs) << ",\n"
        << "      \"q_count\": " << j.q_count << ",\n      \"primitives\": ";
    WritePrimitivesJson(out, j, j.primitives);
    out << ",\n      \"driven_primitives\": ";
    WritePrimitivesJson(out, j, j.PrimitivesFor(true));
    out << "\n    }";
  }
  out << "\n  ]\n}\n";
}

}  // namespace manikin
