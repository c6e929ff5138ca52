#include "manikin/core/schema.h"

#include <cmath>
#include <cstdio>
#include <unordered_map>

namespace manikin {

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::string Range::Text() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string(lo_open ? "(" : "[") + Num(lo) + ", " + Num(hi) + (hi_open ? ")" : "]");
  }
  if (has_lo) return std::string(lo_open ? "> " : ">= ") + Num(lo);
  if (has_hi) return std::string(hi_open ? "< " : "<= ") + Num(hi);
  return "";
}

const ElementSpec* FindElementSpec(std::string_view name) {
  static const std::unordered_map<std::string_view, const ElementSpec*> kByName = [] {
    std::unordered_map<std::string_view, const ElementSpec*> m;
    for (const ElementSpec& e : Schema()) m.emplace(e.name, &e);
    return m;
  }();
  const auto it = kByName.find(name);
  return it == kByName.end() ? nullptr : it->second;
}

const AttributeSpec* FindAttributeSpec(const ElementSpec& e, std::string_view name) {
  for (const AttributeSpec& a : e.attributes) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

std::string_view ValueTypeName(ValueType t) {
  switch (t) {
    case ValueType::kString:
      return "text";
    case ValueType::kInteger:
      return "integer";
    case ValueType::kReal:
      return "real";
    case ValueType::kReals:
      return "reals";
    case ValueType::kRealList:
      return "real list";
    case ValueType::kEnum:
      return "choice";
    case ValueType::kRef:
      return "reference";
    case ValueType::kRefList:
      return "reference list";
    case ValueType::kFile:
      return "file";
    case ValueType::kLogic:
      return "logic expression";
  }
  return "?";
}

std::string_view RefClassName(uint32_t c) {
  switch (c) {
    case kRefSystem:
      return "system";
    case kRefBody:
      return "body";
    case kRefJoint:
      return "joint";
    case kRefSurface:
      return "surface";
    case kRefGroupMb:
      return "multibody surface group";
    case kRefGroupFe:
      return "FE group";
    case kRefCharLoad:
      return "load characteristic";
    case kRefCharContact:
      return "contact characteristic";
    case kRefFunction:
      return "function";
    case kRefOrientation:
      return "orientation";
    case kRefCrdsys:
      return "coordinate system";
    case kRefPoint:
      return "point";
    case kRefRestraint:
      return "restraint";
    case kRefContact:
      return "contact";
    case kRefSwitch:
      return "switch";
    case kRefSensor:
      return "sensor";
    case kRefOutputBody:
      return "body output";
    case kRefOutputBodyRel:
      return "relative body output";
    case kRefOutputJoint:
      return "joint constraint output";
    case kRefOutputContact:
      return "contact output";
    case kRefOutputRestraint:
      return "restraint output";
    case kRefOutputSensor:
      return "sensor output";
    case kRefOutputSwitch:
      return "switch output";
    case kRefOutputJointDof:
      return "joint DOF output";
    case kRefInjury:
      return "injury criterion";
    case kRefBelt:
      return "belt";
    case kRefFeModel:
      return "FE model";
    case kRefPart:
      return "FE part";
    case kRefMaterial:
      return "material";
    case kRefProperty:
      return "property";
    case kRefDefineGroup:
      return "define group";
    default:
      return "element";
  }
}

std::string RefClassList(uint32_t classes) {
  std::vector<std::string_view> names;
  for (uint32_t bit = 1; bit != 0; bit <<= 1) {
    if (classes & bit) names.push_back(RefClassName(bit));
  }
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
    s += names[i];
  }
  return s.empty() ? "element" : s;
}

}  // namespace manikin
