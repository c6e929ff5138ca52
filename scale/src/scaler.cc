// The scaler (docs/theory/scaling.md): the similitude laws applied to every number of a deck by
// body part, with copies of the characteristics and functions that serve parts with different
// factors.

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <iomanip>
#include <set>
#include <sstream>

#include <Eigen/Dense>

#include "manikin/core/deck_index.h"
#include "manikin/core/expression.h"
#include "manikin/core/number.h"
#include "manikin/core/schema.h"
#include "manikin/core/text.h"
#include "manikin/scale/scale.h"
#include "manikin/sim/compile.h"
#include "manikin/sim/dynamics.h"
#include "manikin/sim/model.h"
#include "scale_internal.h"

#include "scale_laws.h"
#include "scaler.h"

namespace manikin::scale {

namespace {

// ---------------------------------------------------------------- the scaler

struct CharUse {
  ElementIndex ch = kNoElement;
  Node* referrer = nullptr;  // node holding the reference (rewritten when a copy serves it)
  std::string attr;
  bool rotational = false;
  int part = -1;  // -1: reference space (unit law)
};

struct FuncUse {
  ElementIndex fn = kNoElement;
  Node* referrer = nullptr;
  std::string attr;
  double fx = 1, fy = 1;
  std::string suffix;  // for a copy's name
};

struct DefineUse {
  double factor = 1;
  std::string first_use;  // where it was first used, for the message when another use differs
};

class Scaler {
 public:
  Scaler(const ParModel& par, const std::vector<PartFactors>& factors, double modulus_ratio,
         Deck& deck, Diagnostics& diag)
      : par_(par), deck_(deck), diag_(diag), index_(deck, index_diag_) {
    for (const PartFactors& f : factors) laws_.push_back(MakeLaw(f, modulus_ratio));
    for (const Diagnostic& d : index_diag_.items()) {
      if (d.severity == Severity::kError) diag_.Add(d);
    }
  }

  bool Run(std::vector<std::string>* notes) {
    notes_ = notes;
    if (!MapBodies()) return false;
    for (ElementIndex e = 0; e < static_cast<ElementIndex>(index_.elements().size()); ++e)
      Element(e);
    if (diag_.HasErrors()) return false;
    ScaleCharacteristics();
    ScaleFunctions();
    ScaleDefines();
    InsertCopies();
    return !diag_.HasErrors();
  }

  std::vector<DefineChange> defines;
  const std::map<std::string, double>* define_overrides = nullptr;
  const std::map<std::string, std::string>* define_sources = nullptr;
  const std::map<std::string, int>* define_lines = nullptr;
  std::string target_path;

 private:
  // ---- helpers
  SourceLoc Loc(ElementIndex e) const { return index_.Loc(e); }
  Node& Mutable(ElementIndex e) { return const_cast<Node&>(*index_.at(e).node); }
  const Node& N(ElementIndex e) const { return *index_.at(e).node; }
  void Note(std::string s) {
    if (notes_ && std::find(notes_->begin(), notes_->end(), s) == notes_->end())
      notes_->push_back(std::move(s));
  }

  // The element a reference attribute of `node` names, resolved from `from` (the element
  // itself, or the original of a copy); kNoElement when absent or unresolved (an error).
  ElementIndex RefOn(ElementIndex from, const Node& node, std::string_view attr, uint32_t classes) {
    const std::string_view v = node.Value(attr);
    if (v.empty()) return kNoElement;
    const auto r = index_.Resolve(from, Trim(v), classes);
    if (r.element == kNoElement) {
      diag_.Error(Loc(from), index_.Describe(from) + " " + std::string(attr) + ": " + r.error);
    }
    return r.element;
  }
  ElementIndex Ref(ElementIndex from, std::string_view attr, uint32_t classes) {
    return RefOn(from, N(from), attr, classes);
  }

  bool MapBodies() {
    std::map<std::string, int> wanted;
    for (size_t p = 0; p < par_.parts.size(); ++p) {
      for (const std::string& b : par_.parts[p].bodies) {
        if (wanted.count(b)) {
          diag_.Error({par_.path, par_.parts[p].line},
                      "body '" + b + "' is in two parts: " + par_.parts[wanted[b]].name + " and " +
                          par_.parts[p].name);
        }
        wanted[b] = static_cast<int>(p);
      }
    }
    std::set<std::string> found;
    for (ElementIndex e : index_.ElementsNamed("BODY.RIGID")) {
      const std::string name(N(e).Value("NAME"));
      const auto it = wanted.find(name);
      if (it == wanted.end()) {
        diag_.Error({par_.path, 0}, "body '" + name + "' of " + FormatLoc(Loc(e)) +
                                        " is in no PART of the parameter model");
        continue;
      }
      body_part_[e] = it->second;
      found.insert(name);
    }
    for (const auto& [b, p] : wanted) {
      if (!found.count(b)) {
        diag_.Error({par_.path, par_.parts[p].line},
                    "PART '" + par_.parts[p].name + "' lists body '" + b + "', which the deck " +
                        par_.user_file + " does not have");
      }
    }
    return !diag_.HasErrors();
  }

  int BodyPart(ElementIndex body) const {
    const auto it = body_part_.find(body);
    return it == body_part_.end() ? -1 : it->second;
  }
  const Law& LawOf(int part) const { return part < 0 ? kUnit : laws_[part]; }

  // The part of the body an object child (CRDSYS_OBJECT_n.MB / POINT_OBJECT_n.MB) of `e` names.
  int ChildPart(ElementIndex e, std::string_view tag) {
    const ElementIndex c = index_.FindChild(e, tag);
    if (c == kNoElement) return -1;
    return BodyPart(Ref(c, "BODY", kRefBody));
  }
  int JointPart(ElementIndex joint) {
    if (joint == kNoElement) return -1;
    const std::string name(N(joint).Value("NAME"));
    const auto it = par_.joint_part.find(name);
    if (it != par_.joint_part.end()) return PartIndex(it->second);
    return ChildPart(joint, "CRDSYS_OBJECT_2.MB");
  }

  // Records that DEFINE `name` (used from `from`) scales by `factor`.
  void UseDefine(ElementIndex from, const std::string& name, double factor) {
    const ElementIndex def = index_.DefineElement(from, name);
    const std::string use = index_.Describe(from) + " (" + FormatLoc(Loc(from)) + ")";
    if (def == kNoElement) {
      diag_.Error(Loc(from), "DEFINE '" + name + "' used by " + use + " was not found");
      return;
    }
    auto it = define_uses_.find({name, def});
    if (it == define_uses_.end()) {
      define_uses_[{name, def}] = {factor, use};
    } else if (std::abs(it->second.factor / factor - 1) > 1e-9) {
      diag_.Error(Loc(from), "DEFINE '" + name + "' is used where it scales by " +
                                 FormatNumber(factor) + " (" + use + ") and by " +
                                 FormatNumber(it->second.factor) + " (" + it->second.first_use +
                                 "): give each use its own DEFINE");
    }
  }

  // Multiplies the components of an attribute. A whole-value #name scales the DEFINE.
  void ScaleValue(ElementIndex ctx, Node& node, std::string_view attr,
                  const std::vector<double>& f) {
    Attribute* a = node.FindAttribute(attr);
    handled_.insert(std::string(attr));
    if (!a) return;
    const std::string_view v = Trim(a->value);
    if (v.size() > 1 && v[0] == '#' && IsVariableName(v.substr(1))) {
      bool same = true;
      for (double x : f) same = same && std::abs(x / f[0] - 1) < 1e-12;
      if (!same) {
        diag_.Error(Loc(ctx),
                    index_.Describe(ctx) + " " + std::string(attr) + " = " + std::string(v) +
                        ": a DEFINE cannot take different factors per component; write the values");
        return;
      }
      UseDefine(ctx, std::string(v.substr(1)), f[0]);
      return;
    }
    const EvalResult r = index_.EvaluateList(ctx, v);
    if (!r.ok) {
      diag_.Error(Loc(ctx), index_.Describe(ctx) + " " + std::string(attr) + ": " + r.error);
      return;
    }
    if (f.size() != 1 && r.values.size() != f.size()) {
      diag_.Error(Loc(ctx), index_.Describe(ctx) + " " + std::string(attr) + " has " +
                                std::to_string(r.values.size()) + " values, expected " +
                                std::to_string(f.size()));
      return;
    }
    bool changed = false;
    std::string out;
    for (size_t i = 0; i < r.values.size(); ++i) {
      const double x = r.values[i] * (f.size() == 1 ? f[0] : f[i]);
      changed = changed || x != r.values[i];
      out += (i ? " " : "") + DeckNumber(x);
    }
    if (!changed) return;
    if (v.find_first_not_of("0123456789.eE+- \t\n") != std::string_view::npos) {
      Note("expressions in scaled values are written as their scaled numbers (e.g. " +
           index_.Describe(ctx) + " " + std::string(attr) + ")");
    }
    a->value = out;
  }
  void ScaleUnit(ElementIndex ctx, Node& node, std::string_view attr, const Law& law,
                 bool rotational = false) {
    const ElementSpec* spec = index_.at(ctx).spec;
    const AttributeSpec* as = spec ? FindAttributeSpec(*spec, attr) : nullptr;
    if (!as) return;
    const double f = law.OfUnit(UnitAlternative(as->unit, rotational));
    ScaleValue(ctx, node, attr, {f});
  }
  void ScaleVector(ElementIndex ctx, std::string_view attr, const Eigen::Vector3d& g) {
    ScaleValue(ctx, Mutable(ctx), attr, {g[0], g[1], g[2]});
  }

  void UseChar(ElementIndex from, Node& referrer, const std::string& attr, bool rotational,
               int part, uint32_t classes) {
    handled_.insert(attr);
    const ElementIndex ch = RefOn(from, referrer, attr, classes);
    if (ch != kNoElement) char_uses_.push_back({ch, &referrer, attr, rotational, part});
  }
  void UseFunc(ElementIndex from, Node& referrer, const std::string& attr, double fx, double fy,
               std::string suffix) {
    handled_.insert(attr);
    const ElementIndex fn = RefOn(from, referrer, attr, kRefFunction);
    if (fn == kNoElement) return;
    if (N(fn).name != "FUNCTION.XY") {
      diag_.Error(Loc(fn), index_.Describe(fn) + " cannot be scaled (only FUNCTION.XY tables can)");
      return;
    }
    func_uses_.push_back({fn, &referrer, attr, fx, fy, std::move(suffix)});
  }

  // ---- elements

  // The restraints and their components: characteristics and friction loads by the part of
  // the joint or of the child frame. False for an element that is not one of them.
  bool RestraintElement(ElementIndex e, Node& n) {
    const IndexedElement& ie = index_.at(e);
    const std::string& tag = ie.node->name;
    if (tag == "RESTRAINT.JOINT") {
      const ElementIndex j = Ref(e, "JOINT", kRefJoint);
      const int p = JointPart(j);
      const JointTypeInfo* jt = j == kNoElement ? nullptr : FindJointType(N(j).name);
      for (int i = 1; i <= 6; ++i) {
        const std::string q = "Q" + std::to_string(i);
        const bool rot = jt && i <= static_cast<int>(jt->dofs.size()) && jt->dofs[i - 1][0] == 'R';
        UseChar(e, n, q + "_CHAR", rot, p, kRefCharLoad);
        ScaleUnit(e, n, q + "_FRIC_LOAD", LawOf(p), rot);
      }
    } else if (tag == "COMP_SIX_DOF") {
      const ElementIndex res = ie.parent;
      const int p = JointPart(res == kNoElement ? kNoElement : Ref(res, "JOINT", kRefJoint));
      const bool rot = Trim(n.Value("LOAD_TYPE")).substr(0, 1) == "R";
      UseChar(e, n, "CHAR", rot, p, kRefCharLoad);
      ScaleUnit(e, n, "FRIC_LOAD", LawOf(p), rot);
    } else if (tag == "RESTRAINT.CARDAN") {
      const int p = ChildPart(e, "CRDSYS_OBJECT_2.MB");
      for (const char* a : {"R1_CHAR", "R2_CHAR", "R3_CHAR"})
        UseChar(e, n, a, true, p, kRefCharLoad);
      for (const char* a : {"R1_FRIC_TORQUE", "R2_FRIC_TORQUE", "R3_FRIC_TORQUE"})
        ScaleUnit(e, n, a, LawOf(p));
      if (n.Has("RAMP"))
        Note("RESTRAINT.CARDAN RAMP times are kept: they are a start-up device, not body time");
      handled_.insert("RAMP");
    } else if (tag == "RESTRAINT.POINT") {
      int p = ChildPart(e, "POINT_OBJECT_2.MB");
      if (p < 0) p = ChildPart(e, "CRDSYS_OBJECT_1.MB");
      for (const char* a : {"D1_CHAR", "D2_CHAR", "D3_CHAR"})
        UseChar(e, n, a, false, p, kRefCharLoad);
    } else if (tag == "RESTRAINT.KELVIN") {
      int p = ChildPart(e, "POINT_OBJECT_2.MB");
      if (p < 0) p = ChildPart(e, "POINT_OBJECT_1.MB");
      UseChar(e, n, "CHAR", false, p, kRefCharLoad);
      for (const Attribute& a : n.attributes) {
        if (a.name != "CHAR" && a.name != "NAME" && a.name != "ID")
          ScaleUnit(e, n, a.name, LawOf(p));
      }
    } else if (tag == "RESTRAINT.FLEX_TORS") {
      const int p = ChildPart(e, "CRDSYS_OBJECT_2.MB");
      ScaleUnit(e, n, "DAMP_COEF", LawOf(p), true);
      ScaleUnit(e, n, "FRIC_TORQUE", LawOf(p), true);
      UseChar(e, n, "BENDING_CHAR", true, p, kRefCharLoad);
      UseChar(e, n, "TORSION_CHAR", true, p, kRefCharLoad);
      UseFunc(e, n, "BENDING_TORQUE_FUNC", 1, 1, "");
    } else {
      return false;
    }
    return true;
  }

  void Element(ElementIndex e) {
    const IndexedElement& ie = index_.at(e);
    const std::string& tag = ie.node->name;
    handled_.clear();
    Node& n = Mutable(e);
    bool kept = false;
    if (tag == "BODY.RIGID") {
      Body(e);
    } else if (tag == "CRDSYS_OBJECT_1.MB" || tag == "CRDSYS_OBJECT_2.MB" ||
               tag == "POINT_OBJECT_1.MB" || tag == "POINT_OBJECT_2.MB") {
      const int p = BodyPart(Ref(e, "BODY", kRefBody));
      ScaleVector(e, "POS", LawOf(p).g);
    } else if (tag == "SURFACE.ELLIPSOID") {
      Ellipsoid(e);
    } else if (tag == "SURFACE.PLANE") {
      const int p = BodyPart(Ref(e, "BODY", kRefBody));
      for (const char* a : {"POINT_1", "POINT_2", "POINT_3"}) ScaleVector(e, a, LawOf(p).g);
      UseChar(e, n, "CHAR", false, p, kRefCharContact);
    } else if (tag == "SURFACE.CYLINDER") {
      Cylinder(e);
    } else if (tag == "INITIAL.JOINT_POS") {
      const ElementIndex j = Ref(e, "JOINT", kRefJoint);
      const Law& l = LawOf(JointPart(j));
      for (const char* a : {"D1", "D2", "D3"}) ScaleValue(e, n, a, {l.lambda});
      for (const char* a : {"R1", "R2", "R3", "ORIENT", "Q1", "Q2", "Q3", "Q4", "Q5", "Q6", "Q7"})
        handled_.insert(a);
      for (const char* a : {"Q1", "Q2", "Q3"}) {
        if (n.Has(a) && j != kNoElement && N(j).name.find("FREE") != std::string::npos) {
          diag_.Error(Loc(e),
                      index_.Describe(e) + " gives " + a +
                          " of a free joint: write D1..D3 so that the scaler can scale them");
        }
      }
    } else if (tag == "INITIAL.JOINT_VEL") {
      const Law& l = LawOf(JointPart(Ref(e, "JOINT", kRefJoint)));
      for (const char* a : {"V1", "V2", "V3"}) ScaleValue(e, n, a, {l.lambda / l.tau});
      for (const char* a : {"V4", "V5", "V6"}) ScaleValue(e, n, a, {1 / l.tau});
    } else if (RestraintElement(e, n)) {
      // scaled there
    } else if (tag == "CONTACT.MB_MB") {
      const int p = ContactPart(e);
      const Law& l = LawOf(p);
      ScaleUnit(e, n, "DAMP_COEF", l);
      UseFunc(e, n, "DAMP_AMP_FUNC", l.lambda, 1, PartSuffix(p));
      UseFunc(e, n, "FRIC_FUNC", l.lambda / l.tau, 1, PartSuffix(p));
      handled_.insert("BOUNDARY_WIDTH");
      const std::string_view bw = Trim(n.Value("BOUNDARY_WIDTH"));
      if (!bw.empty() && bw != "INF") ScaleValue(e, n, "BOUNDARY_WIDTH", {l.lambda});
    } else if (tag == "CONTACT_FORCE.CHAR") {
      const int p = ie.parent == kNoElement ? -1 : ContactPart(ie.parent);
      const Law& l = LawOf(p);
      UseChar(e, n, "USER_CHAR", false, p, kRefCharContact);
      UseFunc(e, n, "FRIC_FUNC", l.lambda / l.tau, 1, PartSuffix(p));
    } else if (tag == "SWITCH.SENSOR") {
      SwitchSensor(e);
    } else if (tag == "RANGE_OF_MOTION") {
      const Law& l = LawOf(JointPart(Ref(e, "JOINT", kRefJoint)));
      const bool rot = Trim(n.Value("DOF")).substr(0, 1) == "R";
      for (const char* a : {"MIN", "MAX"}) ScaleValue(e, n, a, {rot ? 1.0 : l.lambda});
    } else if (tag == "SWITCH.TIME") {
      if (n.Has("TIME")) Note("SWITCH.TIME times are kept: they belong to the scenario");
      kept = true;
    } else if (tag.rfind("INJURY.", 0) == 0) {
      if (tag == "INJURY.NIJ" || tag == "INJURY.NKM" || tag == "INJURY.CTI") {
        Note(tag + " intercepts and offsets are kept: choose the rows of the target's size");
      }
      kept = true;
    } else if (tag.rfind("CONTROL_", 0) == 0 || tag.rfind("TIME_HISTORY", 0) == 0 ||
               tag.rfind("OUTPUT_", 0) == 0 ||
               (tag.size() > 4 && tag.compare(tag.size() - 4, 4, ".REF") == 0)) {
      kept = true;  // analysis control, output, and objects of the reference space
    } else if (tag == "DEFINE") {
      kept = true;  // scaled through its uses
    } else if (tag == "CHARACTERISTIC.LOAD" || tag == "CHARACTERISTIC.CONTACT" ||
               tag == "FUNCTION.XY" || tag == "TABLE") {
      kept = true;  // scaled through their uses
    } else if (tag == "MOTION.JOINT_POS" || tag == "MOTION.JOINT_VEL" ||
               tag == "MOTION.JOINT_ACC" || tag == "LOAD.SYSTEM_ACC" || tag == "BELT" ||
               tag == "FE_MODEL" || tag.rfind("CHARACTERISTIC.", 0) == 0 ||
               tag == "FUNCTION.ENCRYPTED") {
      diag_.Error(Loc(e), index_.Describe(e) +
                              ": the scaler has no law for this element; a parameter model holds "
                              "the body model only (put scenario loads in the scenario deck)");
      return;
    }
    if (kept) return;
    // Whatever has a unit and was not handled above has no law: refuse rather than leave a
    // value unscaled silently.
    if (!ie.spec) return;
    for (const Attribute& a : n.attributes) {
      if (handled_.count(a.name)) continue;
      const AttributeSpec* as = FindAttributeSpec(*ie.spec, a.name);
      if (!as || as->unit.empty() || as->unit == "rad" || as->unit == "-") continue;
      diag_.Error(Loc(e), index_.Describe(e) + " " + a.name + " [" + std::string(as->unit) +
                              "]: the scaler has no law for this attribute");
    }
  }

  std::string PartSuffix(int p) const { return p < 0 ? "Ref" : std::string(PartNames()[p]); }

  void Body(ElementIndex e) {
    Node& n = Mutable(e);
    const int p = BodyPart(e);
    const Law& l = LawOf(p);
    ScaleValue(e, n, "MASS", {l.mu});
    ScaleVector(e, "CENTRE_OF_GRAVITY", l.g);
    handled_.insert("INERTIA");
    handled_.insert("ORIENT_INERTIA");
    const EvalResult r = index_.EvaluateList(e, n.Value("INERTIA"));
    if (!r.ok || r.values.size() != 6) {
      diag_.Error(Loc(e), index_.Describe(e) + " INERTIA: " + (r.ok ? "needs 6 values" : r.error));
      return;
    }
    const auto& v = r.values;
    Eigen::Matrix3d I;
    I << v[0], v[3], v[5], v[3], v[1], v[4], v[5], v[4], v[2];
    const ElementIndex o = Ref(e, "ORIENT_INERTIA", kRefOrientation);
    const Eigen::Matrix3d R =
        o == kNoElement ? Eigen::Matrix3d::Identity() : sim::CompileOrientation(index_, o);
    // Second moments J = integral r r^T dm = tr(I)/2 - I map exactly under x' = S x with the
    // mass scaled by mu: J' = mu S J S (docs/theory/scaling.md).
    const Eigen::Matrix3d Ib = R * I * R.transpose();
    const Eigen::Matrix3d J = 0.5 * Ib.trace() * Eigen::Matrix3d::Identity() - Ib;
    const Eigen::Matrix3d S = l.g.asDiagonal();
    const Eigen::Matrix3d J2 = l.mu * S * J * S;
    const Eigen::Matrix3d I2b = J2.trace() * Eigen::Matrix3d::Identity() - J2;
    const Eigen::Matrix3d I2 = R.transpose() * I2b * R;
    const double w[6] = {I2(0, 0), I2(1, 1), I2(2, 2), I2(0, 1), I2(1, 2), I2(0, 2)};
    std::string out;
    for (int i = 0; i < 6; ++i)
      out += (i ? " " : "") + DeckNumber(std::abs(w[i]) < 1e-15 * I2.trace() ? 0.0 : w[i]);
    n.SetValue("INERTIA", out);
  }

  // The surface's axes in its body's axes (the columns), from the ORIENT of its
  // CRDSYS_OBJECT_1.MB.
  Eigen::Matrix3d SurfaceAxes(ElementIndex crdsys) {
    const ElementIndex o = Ref(crdsys, "ORIENT", kRefOrientation);
    return o == kNoElement ? Eigen::Matrix3d::Identity() : sim::CompileOrientation(index_, o);
  }

  // The factor along each surface axis, when the shape scales exactly by factors along its
  // own axes: the part's factors are the same in every direction, or the surface axes are a
  // signed permutation of the body axes. nullopt otherwise (the surface is turned).
  static std::optional<Eigen::Vector3d> AxisFactors(const Eigen::Matrix3d& R, const Law& l) {
    if (l.Uniform()) return l.g;
    Eigen::Vector3d f;
    for (int i = 0; i < 3; ++i) {
      int k = -1, ones = 0;
      for (int j = 0; j < 3; ++j) {
        if (std::abs(std::abs(R(j, i)) - 1) < 1e-9) {
          k = j;
          ++ones;
        }
      }
      if (ones != 1) return std::nullopt;
      f[i] = l.g[k];
    }
    return f;
  }

  void Ellipsoid(ElementIndex e) {
    Node& n = Mutable(e);
    const ElementIndex c = index_.FindChild(e, "CRDSYS_OBJECT_1.MB");
    const int p = c == kNoElement ? -1 : BodyPart(Ref(c, "BODY", kRefBody));
    UseChar(e, n, "CHAR", false, p, kRefCharContact);
    if (c == kNoElement) return;
    const Law& l = LawOf(p);
    const Eigen::Matrix3d R = SurfaceAxes(c);
    if (const auto f = AxisFactors(R, l)) {
      ScaleValue(e, n, "SEMI_AXIS", {(*f)[0], (*f)[1], (*f)[2]});
      return;
    }
    // Turned against the body's axes with different factors per direction: the image of
    // the quadric x^T A x = 1 (A = R diag(1/a^2) R^T) under x' = S x is x'^T S^-1 A S^-1 x' = 1,
    // an ellipsoid again with new axes (eigenvectors) and semi-axes (1/sqrt(eigenvalues)),
    // written as a new ORIENTATION.MATRIX. Exact for degree 2; for higher degrees the same
    // axes are a close approximation (a note says so).
    const EvalResult a = index_.EvaluateList(e, n.Value("SEMI_AXIS"));
    handled_.insert("SEMI_AXIS");
    if (!a.ok || a.values.size() != 3) {
      diag_.Error(Loc(e),
                  index_.Describe(e) + " SEMI_AXIS: " + (a.ok ? "needs 3 values" : a.error));
      return;
    }
    const Eigen::Vector3d inv2(1 / (a.values[0] * a.values[0]), 1 / (a.values[1] * a.values[1]),
                               1 / (a.values[2] * a.values[2]));
    const Eigen::Matrix3d A = R * inv2.asDiagonal() * R.transpose();
    const Eigen::Matrix3d Si = l.g.cwiseInverse().asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Si * A * Si);
    Eigen::Matrix3d Q = eig.eigenvectors();
    if (Q.determinant() < 0) Q.col(2) = -Q.col(2);
    const Eigen::Vector3d axes = eig.eigenvalues().cwiseSqrt().cwiseInverse();
    n.SetValue("SEMI_AXIS",
               DeckNumber(axes[0]) + " " + DeckNumber(axes[1]) + " " + DeckNumber(axes[2]));
    const EvalResult dr = index_.EvaluateScalar(e, n.Has("DEGREE") ? n.Value("DEGREE") : "2");
    if (!dr.ok) {
      diag_.Error(Loc(e), index_.Describe(e) + " DEGREE: " + dr.error);
      return;
    }
    const double degree = dr.values[0];
    if (degree != 2) {
      Note(index_.Describe(e) + " (degree " + FormatNumber(degree) +
           ") is turned against its body and scaled with "
           "different factors per direction: its new axes are those of the degree-2 ellipsoid, an "
           "approximation");
    }
    Copy ori{&n, Node{NodeKind::kElement}};
    ori.node.name = "ORIENTATION.MATRIX";
    const std::string name =
        UniqueName("ORIENTATION.MATRIX", std::string(n.Value("NAME")) + "_scaled_ori");
    ori.node.SetValue("NAME", name);
    std::string m;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j)
        m += (m.empty() ? "" : " ") + DeckNumber(std::abs(Q(i, j)) < 1e-15 ? 0.0 : Q(i, j));
    }
    ori.node.SetValue("MATRIX", m);
    copies_.push_back(std::move(ori));
    Mutable(c).SetValue("ORIENT", name);
    Note(index_.Describe(e) + ": new axes for its scaled shape in ORIENTATION.MATRIX '" + name +
         "'");
  }

  void Cylinder(ElementIndex e) {
    Node& n = Mutable(e);
    const ElementIndex c = index_.FindChild(e, "CRDSYS_OBJECT_1.MB");
    const int p = c == kNoElement ? -1 : BodyPart(Ref(c, "BODY", kRefBody));
    const auto f = c == kNoElement ? std::optional<Eigen::Vector3d>(Eigen::Vector3d::Ones())
                                   : AxisFactors(SurfaceAxes(c), LawOf(p));
    if (!f) {
      diag_.Error(Loc(e),
                  index_.Describe(e) +
                      " is turned against its body's axes and its part has different factors "
                      "per direction: an exact scaled shape would need new axes; align the "
                      "surface with the body axes");
    } else {
      if (std::abs((*f)[0] / (*f)[1] - 1) > 0.01) {
        Note(index_.Describe(e) + ": the cross-section factors differ (" + FormatNumber((*f)[0]) +
             ", " + FormatNumber((*f)[1]) + "); the radius takes their geometric mean");
      }
      ScaleValue(e, n, "RADIUS", {std::sqrt((*f)[0] * (*f)[1])});
      ScaleValue(e, n, "LENGTH", {(*f)[2]});
    }
    UseChar(e, n, "CHAR", false, p, kRefCharContact);
  }

  // The part of a contact: that of the first surface of its master side.
  int ContactPart(ElementIndex contact) {
    const std::vector<std::string_view> words = SplitWhitespace(N(contact).Value("MASTER_SURFACE"));
    if (words.empty()) return -1;
    ElementIndex s = index_.Resolve(contact, words[0], kRefSurface | kRefGroupMb).element;
    for (int hop = 0; s != kNoElement && N(s).name == "GROUP_MB" && hop < 16; ++hop) {
      const auto members = SplitWhitespace(N(s).Value("SURFACE_LIST"));
      s = members.empty() ? kNoElement
                          : index_.Resolve(s, members[0], kRefSurface | kRefGroupMb).element;
    }
    if (s == kNoElement) return -1;
    if (N(s).name == "SURFACE.PLANE") return BodyPart(Ref(s, "BODY", kRefBody));
    return ChildPart(s, "CRDSYS_OBJECT_1.MB");
  }

  void SwitchSensor(ElementIndex e) {
    Node& n = Mutable(e);
    const ElementIndex s = Ref(e, "SENSOR", kRefSensor);
    handled_.insert("LEVEL");
    if (s == kNoElement) return;
    const Node& sn = N(s);
    const std::string type(Trim(sn.Value("SIGNAL_TYPE")));
    int p = -1;
    std::string unit;
    if (sn.name == "SENSOR.JOINT_CONSTRAINT") {
      p = JointPart(Ref(s, "JOINT", kRefJoint));
      unit = type == "TORQUE" ? "N*m" : "N";
    } else if (sn.name == "SENSOR.BODY") {
      p = ChildPart(s, "CRDSYS_OBJECT_1.MB");
      static const std::map<std::string, std::string> kUnits = {
          {"LIN_POS", "m"},   {"LIN_DISP", "m"},    {"LIN_VEL", "m/s"},    {"LIN_ACC", "m/s^2"},
          {"ANG_POS", "rad"}, {"ANG_VEL", "rad/s"}, {"ANG_ACC", "rad/s^2"}};
      const auto it = kUnits.find(type);
      unit = it == kUnits.end() ? "" : it->second;
    } else if (sn.name == "SENSOR.BODY_REL") {
      p = ChildPart(s, "POINT_OBJECT_2.MB");
      if (p < 0) p = ChildPart(s, "POINT_OBJECT_1.MB");
      unit = type == "DIST_VEL" || type == "REL_VEL" ? "m/s" : "m";
    } else {
      diag_.Error(Loc(e), index_.Describe(e) + ": the scaler has no law for a level of " +
                              index_.Describe(s));
      return;
    }
    const Law& l = LawOf(p);
    ScaleValue(e, n, "LEVEL", {l.OfUnit(unit)});
    ScaleValue(e, n, "TIME_DELAY", {l.tau});
  }

  // ---- characteristics, functions and defines, with copies where parts differ

  struct Copy {
    const Node* original;  // in the deck
    Node node;             // the copy, already scaled
  };

  std::string UniqueName(const std::string& tag, const std::string& base) {
    std::set<std::string> names;
    for (ElementIndex e : index_.ElementsNamed(tag)) names.insert(std::string(N(e).Value("NAME")));
    for (const Copy& c : copies_) names.insert(std::string(c.node.Value("NAME")));
    std::string name = base;
    for (int k = 2; names.count(name); ++k) name = base + "_" + std::to_string(k);
    return name;
  }
  std::string NextId(const std::string& tag) {
    long long id = 0;
    for (ElementIndex e : index_.ElementsNamed(tag))
      id = std::max(id, ParseInteger(Trim(N(e).Value("ID"))).value_or(0));
    for (const Copy& c : copies_) {
      if (c.node.name == tag) id = std::max(id, ParseInteger(Trim(c.node.Value("ID"))).value_or(0));
    }
    return std::to_string(id + 1);
  }

  // Groups the uses of one element by key; the first group keeps the element, the others get
  // copies (made before anything is scaled). Returns, per group, the node to scale.
  template <typename Use, typename KeyFn>
  std::vector<std::pair<Node*, std::vector<Use*>>> Group(
      ElementIndex el, std::vector<Use*>& uses, KeyFn key,
      const std::function<std::string(const Use&)>& suffix) {
    std::vector<std::string> keys;
    std::vector<std::pair<Node*, std::vector<Use*>>> groups;
    for (Use* u : uses) {
      const std::string k = key(*u);
      const auto it = std::find(keys.begin(), keys.end(), k);
      if (it == keys.end()) {
        keys.push_back(k);
        groups.push_back({nullptr, {u}});
      } else {
        groups[it - keys.begin()].second.push_back(u);
      }
    }
    const Node& orig = N(el);
    for (size_t g = 0; g < groups.size(); ++g) {
      if (g == 0) {
        groups[g].first = &Mutable(el);
        continue;
      }
      Copy c{&orig, orig};
      const std::string name = UniqueName(
          orig.name, std::string(orig.Value("NAME")) + "_" + suffix(*groups[g].second[0]));
      c.node.SetValue("NAME", name);
      if (c.node.Has("ID")) c.node.SetValue("ID", NextId(orig.name));
      copies_.push_back(std::move(c));
      groups[g].first = &copies_.back().node;  // a deque: the address stays
      for (Use* u : groups[g].second) u->referrer->SetValue(u->attr, name);
      Note(index_.Describe(el) + " serves parts with different factors: copy '" + name + "' added");
    }
    return groups;
  }

  void ScaleCharacteristics() {
    std::map<ElementIndex, std::vector<CharUse*>> by_char;
    for (CharUse& u : char_uses_) by_char[u.ch].push_back(&u);
    for (auto& [ch, uses] : by_char) {
      if (N(ch).name == "CHARACTERISTIC.ENCRYPTED") {
        diag_.Error(Loc(ch), index_.Describe(ch) + " is encrypted and cannot be scaled");
        continue;
      }
      const auto groups = Group<CharUse>(
          ch, uses,
          [&](const CharUse& u) { return LawOf(u.part).Key() + (u.rotational ? "R" : "T"); },
          [&](const CharUse& u) { return PartSuffix(u.part) + (u.rotational ? "Rot" : ""); });
      for (const auto& [node, group] : groups) {
        const CharUse& u = *group[0];
        ScaleChar(ch, *node, LawOf(u.part), u.rotational, PartSuffix(u.part));
      }
    }
  }

  void ScaleChar(ElementIndex ch, Node& node, const Law& l, bool rot, const std::string& suffix) {
    for (const Node& c : node.children) {
      if (c.kind == NodeKind::kElement && c.name == "FUNC_USAGE.2D") {
        diag_.Error(Loc(ch), index_.Describe(ch) +
                                 ": FUNC_USAGE.2D in a characteristic is not scaled yet; write the "
                                 "function directly");
        return;
      }
    }
    if (Trim(node.Value("CONTACT_MODEL")) == "STRESS") {
      diag_.Error(Loc(ch), index_.Describe(ch) + ": CONTACT_MODEL STRESS is not scaled yet");
      return;
    }
    handled_.clear();
    ScaleUnit(ch, node, "HYS_SLOPE", l, rot);
    ScaleUnit(ch, node, "ELAS_LIMIT", l, rot);
    ScaleUnit(ch, node, "DAMP_COEF", l, rot);
    const double fx = rot ? 1.0 : l.lambda;
    const double fy = l.OfUnit(rot ? "N*m" : "N");
    const std::string s = suffix + (rot ? "Rot" : "");
    UseFunc(ch, node, "LOAD_FUNC", fx, fy, s);
    UseFunc(ch, node, "UNLOAD_FUNC", fx, fy, s);
    UseFunc(ch, node, "DAMP_VEL_FUNC", fx / l.tau, fy, s);
    UseFunc(ch, node, "DAMP_AMP_FUNC", fx, 1, s);
  }

  void ScaleFunctions() {
    std::map<ElementIndex, std::vector<FuncUse*>> by_fn;
    for (FuncUse& u : func_uses_) by_fn[u.fn].push_back(&u);
    for (auto& [fn, uses] : by_fn) {
      const auto groups = Group<FuncUse>(
          fn, uses, [&](const FuncUse& u) { return DeckNumber(u.fx) + "/" + DeckNumber(u.fy); },
          [&](const FuncUse& u) { return u.suffix.empty() ? std::string("S") : u.suffix; });
      for (const auto& [node, group] : groups) ScaleTable(fn, *node, group[0]->fx, group[0]->fy);
    }
  }

  void ScaleTable(ElementIndex fn, Node& node, double fx, double fy) {
    if (fx == 1 && fy == 1) return;
    for (Node& t : node.children) {
      if (t.kind != NodeKind::kElement || t.name != "TABLE") continue;
      for (Node& text : t.children) {
        if (text.kind != NodeKind::kText || Trim(text.text).empty()) continue;
        std::istringstream in(text.text);
        std::ostringstream out;
        bool first = true;
        int row_line = text.line - 1;
        for (std::string line; std::getline(in, line);) {
          ++row_line;
          if (!first) out << '\n';
          first = false;
          const std::string_view tl = Trim(line);
          if (tl.empty() || tl[0] == '|' || tl[0] == '!' || tl[0] == '#') {
            out << line;
            continue;
          }
          const auto cells = SplitWhitespace(tl);
          const auto x = cells.size() == 2 ? ParseNumber(cells[0]) : std::nullopt;
          const auto y = cells.size() == 2 ? ParseNumber(cells[1]) : std::nullopt;
          if (!x || !y) {
            diag_.Error(index_.LocAt(index_.at(fn).document, row_line),
                        index_.Describe(fn) + ": table row '" + std::string(tl) +
                            "' is not two numbers 'x y'");
            return;
          }
          out << std::setw(19) << DeckNumber(*x * fx) << std::setw(17) << DeckNumber(*y * fy);
        }
        if (!text.text.empty() && text.text.back() == '\n') out << '\n';
        text.text = out.str();
      }
    }
  }

  void ScaleDefines() {
    std::set<std::string> used;
    for (const auto& [key, use] : define_uses_) {
      const auto& [name, define] = key;
      used.insert(name);
      Node& d = Mutable(define);
      const EvalResult r = index_.EvaluateScalar(define, d.Value("VALUE"));
      if (!r.ok) {
        diag_.Error(Loc(define), index_.Describe(define) + " VALUE: " + r.error);
        continue;
      }
      DefineChange c{name, r.values[0], r.values[0] * use.factor, r.values[0] * use.factor,
                     "scaled by " + FormatNumber(use.factor)};
      if (define_overrides && define_overrides->count(name)) {
        c.written = define_overrides->at(name);
        c.source =
            define_sources && define_sources->count(name) ? define_sources->at(name) : "target";
      }
      d.SetValue("VALUE", DeckNumber(c.written));
      defines.push_back(c);
    }
    if (define_overrides) {
      for (const auto& [name, v] : *define_overrides) {
        if (!used.count(name)) {
          const int line = define_lines && define_lines->count(name) ? define_lines->at(name) : 0;
          diag_.Error({target_path, line}, "the target sets DEFINE '" + name + "' (" +
                                               FormatNumber(v) +
                                               "), which the model does not use in a scaled value");
        }
      }
    }
  }

  // Inserts the copies after their originals (deepest containers first, later positions
  // first, so that the positions found stay valid).
  void InsertCopies() {
    struct Site {
      std::vector<size_t> path;  // child indices from the document node
      int document;
      size_t copy;
      std::string original_name;  // read before any insertion moves the original
    };
    std::vector<Site> sites;
    std::function<bool(const Node&, const Node*, std::vector<size_t>&)> find =
        [&](const Node& at, const Node* want, std::vector<size_t>& path) {
          for (size_t i = 0; i < at.children.size(); ++i) {
            path.push_back(i);
            if (&at.children[i] == want || find(at.children[i], want, path)) return true;
            path.pop_back();
          }
          return false;
        };
    for (size_t c = 0; c < copies_.size(); ++c) {
      for (size_t d = 0; d < deck_.documents.size(); ++d) {
        std::vector<size_t> path;
        if (find(deck_.documents[d].node, copies_[c].original, path)) {
          sites.push_back(
              {path, static_cast<int>(d), c, std::string(copies_[c].original->Value("NAME"))});
          break;
        }
      }
    }
    std::stable_sort(sites.begin(), sites.end(), [](const Site& a, const Site& b) {
      if (a.path.size() != b.path.size()) return a.path.size() > b.path.size();
      return a.path > b.path;
    });
    for (const Site& s : sites) {
      Node* parent = &deck_.documents[s.document].node;
      for (size_t k = 0; k + 1 < s.path.size(); ++k) parent = &parent->children[s.path[k]];
      // After the original and any copies of it inserted before (they follow in order).
      size_t at = s.path.back() + 1;
      while (at < parent->children.size() && parent->children[at].kind == NodeKind::kElement &&
             parent->children[at].name == copies_[s.copy].node.name &&
             std::string(parent->children[at].Value("NAME")).rfind(s.original_name, 0) == 0) {
        ++at;
      }
      parent->children.insert(parent->children.begin() + static_cast<long>(at),
                              copies_[s.copy].node);
    }
  }

  const ParModel& par_;
  Deck& deck_;
  Diagnostics& diag_;
  Diagnostics index_diag_;
  DeckIndex index_;
  std::vector<Law> laws_;
  std::map<ElementIndex, int> body_part_;
  std::set<std::string> handled_;
  std::vector<CharUse> char_uses_;
  std::vector<FuncUse> func_uses_;
  std::map<std::pair<std::string, ElementIndex>, DefineUse>
      define_uses_;          // (VAR_NAME, DEFINE) -> use
  std::deque<Copy> copies_;  // stable addresses: uses point into copies
  std::vector<std::string>* notes_ = nullptr;
};

}  // namespace

bool ScaleDeckNumbers(const ParModel& par, const std::vector<PartFactors>& factors,
                      const Target& target, Deck& deck, std::vector<DefineChange>& defines,
                      std::vector<std::string>* notes, Diagnostics& diag) {
  Scaler s(par, factors, target.modulus_ratio, deck, diag);
  s.define_overrides = &target.defines;
  s.define_sources = &target.define_source;
  s.define_lines = &target.define_line;
  s.target_path = target.source;
  if (!s.Run(notes)) return false;
  defines = s.defines;
  return true;
}

}  // namespace manikin::scale
