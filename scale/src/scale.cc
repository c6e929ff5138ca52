// Scaling a deck by body part (docs/theory/scaling.md): the similitude laws applied to every
// number of the model, copies of characteristics and functions that serve parts with
// different factors, the ground, measuring on the model, and the fit of the measured
// dimensions to their targets.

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
#include "manikin/sim/compile.h"
#include "manikin/sim/dynamics.h"
#include "manikin/sim/model.h"
#include "manikin/scale/scale.h"
#include "scale_internal.h"

namespace manikin::scale {

namespace {

// ---------------------------------------------------------------- units and laws

// Exponents of length, mass and time of a unit.
struct Dim {
  double L = 0, M = 0, T = 0;
};

// "N*m*s/rad", "kg*m^2", "m/s^2": each '/' divides by the factor that follows it.
std::optional<Dim> ParseUnit(std::string_view u) {
  Dim d;
  if (u.empty()) return d;
  size_t i = 0;
  int sign = 1;
  while (i <= u.size()) {
    size_t j = u.find_first_of("*/", i);
    if (j == std::string_view::npos) j = u.size();
    std::string_view tok = u.substr(i, j - i);
    double power = 1;
    const size_t caret = tok.find('^');
    if (caret != std::string_view::npos) {
      const auto p = ParseNumber(tok.substr(caret + 1));
      if (!p) return std::nullopt;
      power = *p;
      tok = tok.substr(0, caret);
    }
    Dim b;
    if (tok == "m")
      b = {1, 0, 0};
    else if (tok == "kg")
      b = {0, 1, 0};
    else if (tok == "s")
      b = {0, 0, 1};
    else if (tok == "N")
      b = {1, 1, -2};
    else if (tok == "J")
      b = {2, 1, -2};
    else if (tok == "Pa")
      b = {-1, 1, -2};
    else if (tok == "rad" || tok == "1")
      b = {0, 0, 0};
    else
      return std::nullopt;
    d.L += sign * power * b.L;
    d.M += sign * power * b.M;
    d.T += sign * power * b.T;
    if (j >= u.size()) break;
    sign = u[j] == '/' ? -1 : 1;
    i = j + 1;
  }
  return d;
}

// "N/m|N*m/rad": the translational or the rotational alternative.
std::string_view UnitAlternative(std::string_view unit, bool rotational) {
  const size_t bar = unit.find('|');
  if (bar == std::string_view::npos) return unit;
  return rotational ? unit.substr(bar + 1) : unit.substr(0, bar);
}

// The laws of one part: geometry per direction, and the mean length factor lambda, mass
// factor mu and time factor tau = sqrt(mu / (lambda e)), where e is the ratio of the
// material moduli (1 unless material factors are asked for): forces then scale as
// e lambda^2 (docs/theory/scaling.md).
struct Law {
  Eigen::Vector3d g = Eigen::Vector3d::Ones();
  double lambda = 1, mu = 1, tau = 1;

  double Of(const Dim& d) const {
    return std::pow(lambda, d.L) * std::pow(mu, d.M) * std::pow(tau, d.T);
  }
  double OfUnit(std::string_view unit) const {
    const auto d = ParseUnit(unit);
    return d ? Of(*d) : NAN;
  }
  std::string Key() const { return DeckNumber(lambda) + "/" + DeckNumber(mu); }
  // The same factor in every direction (then any orientation of a shape scales exactly).
  bool Uniform() const { return (g.array() - g[0]).abs().maxCoeff() < 1e-12 * g[0]; }
};

Law MakeLaw(const PartFactors& f, double modulus_ratio) {
  Law l;
  l.g = Eigen::Vector3d(f.geometry[0], f.geometry[1], f.geometry[2]);
  l.lambda = std::cbrt(l.g.prod());
  l.mu = f.mass;
  l.tau = std::sqrt(l.mu / (l.lambda * modulus_ratio));
  return l;
}

const Law kUnit{};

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
    } else if (tag == "RESTRAINT.JOINT") {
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

// ---------------------------------------------------------------- measuring

struct Posed {
  sim::Model model;
  sim::Kinematics kin;
};

std::optional<Posed> Pose(const Deck& deck, Diagnostics& diag) {
  Diagnostics d;
  DeckIndex index(deck, d);
  auto model = sim::CompileDeck(index, d);
  for (const Diagnostic& x : d.items()) {
    if (x.severity == Severity::kError) diag.Add(x);
  }
  if (!model) return std::nullopt;
  Posed p{std::move(*model), {}};
  const sim::State s = sim::MakeInitialState(p.model);
  sim::ForwardKinematics(p.model, s, p.kin);
  return p;
}

// Extent of a surface along the world direction n: max over the surface of n . x.
std::optional<double> Support(const Posed& p, const sim::Surface& s, const Eigen::Vector3d& n) {
  const sim::LinkIndex link = s.frame.link;
  Eigen::Matrix3d R_WL = Eigen::Matrix3d::Identity();
  Eigen::Vector3d o_W = Eigen::Vector3d::Zero();
  if (link >= 0) {
    const SpatialTransform& X = p.kin.X_link_world[link];
    R_WL = X.E.transpose();
    o_W = X.r;
  }
  if (s.kind == sim::SurfaceKind::kEllipsoid) {
    const Eigen::Matrix3d R = R_WL * s.frame.R_LF;
    const Eigen::Vector3d c = o_W + R_WL * s.frame.p_LoFo_L;
    const Eigen::Vector3d m = R.transpose() * n;
    // Support of |x/a|^d + ... = 1: the dual norm with exponent q = d / (d - 1).
    const double q = s.degree / (s.degree - 1);
    double sum = 0;
    for (int i = 0; i < 3; ++i) sum += std::pow(std::abs(s.semi_axes[i] * m[i]), q);
    return n.dot(c) + std::pow(sum, 1 / q);
  }
  if (s.kind == sim::SurfaceKind::kPlane) {
    const auto& P = s.points;
    double best = -INFINITY;
    for (const Eigen::Vector3d& x : {P[0], P[1], P[2], Eigen::Vector3d(P[1] + P[2] - P[0])}) {
      best = std::max(best, n.dot(o_W + R_WL * x));
    }
    return best;
  }
  return std::nullopt;
}

// max over surfaces of n . x (the surfaces by name).
std::optional<double> Extent(const Posed& p, const std::vector<std::string>& names,
                             const Eigen::Vector3d& n, const std::string& what, Diagnostics& diag,
                             const SourceLoc& loc) {
  double best = -INFINITY;
  for (const std::string& name : names) {
    const auto it = std::find_if(p.model.surfaces.begin(), p.model.surfaces.end(),
                                 [&](const sim::Surface& s) { return s.name == name; });
    if (it == p.model.surfaces.end()) {
      diag.Error(loc, what + ": surface '" + name + "' is not in the deck");
      return std::nullopt;
    }
    const auto v = Support(p, *it, n);
    if (!v) {
      diag.Error(loc, what + ": surface '" + name + "' is not an ellipsoid or a plane");
      return std::nullopt;
    }
    best = std::max(best, *v);
  }
  return best;
}

// Sets joint positions in a copy of the deck (the posture's JOINT_POS over the deck's
// INITIAL.JOINT_POS of the same joints).
bool ApplyPosture(const ParModel& par, const PostureSpec& ps, Deck& deck, Diagnostics& diag) {
  std::function<void(Node&, std::set<std::string>&)> walk = [&](Node& n,
                                                                std::set<std::string>& done) {
    for (Node& c : n.children) {
      if (c.kind != NodeKind::kElement) continue;
      if (c.name == "INITIAL.JOINT_POS") {
        const std::string j(Trim(c.Value("JOINT")));
        for (const auto& [joint, dofs] : ps.joints) {
          if (joint != j) continue;
          for (const auto& [dof, v] : dofs) c.SetValue(dof, v);
          done.insert(j);
        }
      }
      walk(c, done);
    }
  };
  std::set<std::string> done;
  for (Document& d : deck.documents) walk(d.node, done);
  bool ok = true;
  for (const auto& [joint, dofs] : ps.joints) {
    if (!done.count(joint)) {
      diag.Error({par.path, ps.line}, "POSTURE '" + ps.name + "': joint '" + joint +
                                          "' has no INITIAL.JOINT_POS in the deck");
      ok = false;
    }
  }
  return ok;
}

// The lowest point of the ground surfaces in the deck's own posture.
std::optional<double> GroundLevel(const ParModel& par, const Posed& p, Diagnostics& diag) {
  const auto top = Extent(p, par.ground_surfaces, Eigen::Vector3d(0, 0, -1), "GROUND", diag,
                          {par.path, par.ground_line});
  if (!top) return std::nullopt;
  return -*top;
}

Attribute* GroundAttribute(const ParModel& par, Deck& deck) {
  std::function<Attribute*(Node&)> walk = [&](Node& n) -> Attribute* {
    for (Node& c : n.children) {
      if (c.kind != NodeKind::kElement) continue;
      if (c.name == "INITIAL.JOINT_POS" && Trim(c.Value("JOINT")) == par.ground_joint) {
        Attribute* a = c.FindAttribute(par.ground_dof);
        if (!a) {
          c.SetValue(par.ground_dof, "0");
          a = c.FindAttribute(par.ground_dof);
        }
        return a;
      }
      if (Attribute* a = walk(c)) return a;
    }
    return nullptr;
  };
  for (Document& d : deck.documents) {
    if (Attribute* a = walk(d.node)) return a;
  }
  return nullptr;
}

// Moves the ground joint so that the ground surfaces' lowest point is at `level`. `posed`
// receives the deck as last posed when that is the deck as left (for the measurements).
bool PlaceOnGround(const ParModel& par, Deck& deck, double level, std::optional<Posed>& posed,
                   Diagnostics& diag) {
  posed.reset();
  if (par.ground_joint.empty()) return true;
  Attribute* a = GroundAttribute(par, deck);
  if (!a) {
    diag.Error({par.path, par.ground_line},
               "GROUND joint '" + par.ground_joint + "' has no INITIAL.JOINT_POS in the deck");
    return false;
  }
  const auto d0 = ParseNumber(Trim(a->value));
  if (!d0) {
    diag.Error({par.path, par.ground_line}, "GROUND: " + par.ground_dof + " of '" +
                                                par.ground_joint + "' is '" + a->value +
                                                "', not a number");
    return false;
  }
  // Secant steps on the lowest point against the DOF. The level is linear in it while the
  // lowest surface stays the same, so the second step usually lands within 1e-9 m; each
  // step is one compilation. A step below the 9 digits the deck is written with ends it.
  auto level_at = [&](double d) -> std::optional<double> {
    a->value = DeckNumber(d);
    posed = Pose(deck, diag);
    return posed ? GroundLevel(par, *posed, diag) : std::nullopt;
  };
  double d_prev = *d0, d = *d0 + 0.01;
  auto z_prev = level_at(d_prev);
  if (!z_prev) return false;
  if (std::abs(*z_prev - level) < 1e-9) return true;
  for (int it = 0; it < 6; ++it) {
    const auto z = level_at(d);
    if (!z) return false;
    if (std::abs(*z - level) < 1e-9) return true;
    const double slope = (*z - *z_prev) / (d - d_prev);
    if (std::abs(slope) < 1e-6) {
      diag.Error({par.path, par.ground_line}, "GROUND: moving " + par.ground_dof + " of '" +
                                                  par.ground_joint +
                                                  "' does not move the ground surfaces vertically");
      return false;
    }
    d_prev = d;
    z_prev = z;
    d += (level - *z) / slope;
    if (DeckNumber(d) == DeckNumber(d_prev)) return true;
  }
  a->value = DeckNumber(d);
  posed.reset();  // this last value was not posed
  return true;
}

// MeasureDeck, with the deck in its own posture already posed when `own` is given.
std::map<std::string, double> Measure(const ParModel& par, const Deck& deck,
                                      std::optional<Posed> own, Diagnostics& diag) {
  std::map<std::string, double> out;
  std::map<std::string, Posed> posed;
  if (own) posed.emplace("", std::move(*own));
  for (const MeasureSpec& m : par.measures) {
    const SourceLoc loc{par.path, m.line};
    if (!posed.count(m.posture)) {
      Deck copy = deck;
      if (!m.posture.empty()) {
        const auto it = std::find_if(par.postures.begin(), par.postures.end(),
                                     [&](const PostureSpec& p) { return p.name == m.posture; });
        if (!ApplyPosture(par, *it, copy, diag)) return out;
      }
      auto p = Pose(copy, diag);
      if (!p) return out;
      posed.emplace(m.posture, std::move(*p));
    }
    const Posed& p = posed.at(m.posture);
    std::optional<double> v;
    const std::string what = "MEASURE '" + m.dimension + "'";
    if (m.type == "MASS") {
      double total = 0;
      for (double mass : p.model.body_mass) total += mass;
      v = total;
    } else if (m.type == "HEIGHT" || m.type == "LENGTH_X") {
      const Eigen::Vector3d n =
          m.type == "HEIGHT" ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(1, 0, 0);
      const auto hi = Extent(p, m.top, n, what, diag, loc);
      const auto lo = Extent(p, m.bottom, -n, what, diag, loc);
      if (hi && lo) v = *hi + *lo;
    } else {
      const Eigen::Vector3d n =
          m.type == "BREADTH" ? Eigen::Vector3d(0, 1, 0) : Eigen::Vector3d(1, 0, 0);
      const auto hi = Extent(p, m.surfaces, n, what, diag, loc);
      const auto lo = Extent(p, m.surfaces, -n, what, diag, loc);
      if (hi && lo) v = *hi + *lo;
    }
    if (v) out[m.dimension] = *v;
  }
  return out;
}

}  // namespace

std::map<std::string, double> MeasureDeck(const ParModel& par, const Deck& deck,
                                          Diagnostics& diag) {
  return Measure(par, deck, std::nullopt, diag);
}

namespace {

// One scaling of the reference deck with the given factors: scaled, placed on the ground and
// measured.
struct Trial {
  Deck deck;
  std::map<std::string, double> measured;
  std::vector<DefineChange> defines;
  std::vector<std::string> notes;
};

std::optional<Trial> Apply(const ParModel& par, const Deck& reference,
                           const std::vector<PartFactors>& factors, const Target& target,
                           double ground_level, Diagnostics& diag) {
  Trial t{reference, {}, {}, {}};
  Scaler s(par, factors, target.modulus_ratio, t.deck, diag);
  s.define_overrides = &target.defines;
  s.define_sources = &target.define_source;
  s.define_lines = &target.define_line;
  s.target_path = target.source;
  if (!s.Run(&t.notes)) return std::nullopt;
  t.defines = s.defines;
  std::optional<Posed> placed;
  if (!PlaceOnGround(par, t.deck, ground_level, placed, diag)) return std::nullopt;
  t.measured = Measure(par, t.deck, std::move(placed), diag);
  if (diag.HasErrors()) return std::nullopt;
  return t;
}

}  // namespace

std::optional<ScaleResult> ScaleModel(const ParModel& par, const Target& target,
                                      const ScaleOptions& options, Diagnostics& diag) {
  ReadOptions ro;
  Deck reference = ReadDeck(par.user_file, ro, diag);
  if (diag.HasErrors()) return std::nullopt;
  if (reference.documents.size() != 2) {
    diag.Error(
        {par.user_file, 0},
        "the reference user file must include exactly one include file (the _inc.xml), it has " +
            std::to_string(reference.documents.size() - 1));
    return std::nullopt;
  }
  // The reference as measured: its masses per part, its ground level, its dimensions.
  auto ref_pose = Pose(reference, diag);
  if (!ref_pose) return std::nullopt;
  ScaleResult r;
  const size_t np = PartNames().size();
  r.part_mass_ref.assign(np, 0.0);
  for (int b = 0; b < ref_pose->model.nbody(); ++b) {
    for (size_t p = 0; p < np; ++p) {
      const auto& bodies = par.parts[p].bodies;
      if (std::find(bodies.begin(), bodies.end(), ref_pose->model.body_name[b]) != bodies.end()) {
        r.part_mass_ref[p] += ref_pose->model.body_mass[b];
      }
    }
  }
  for (double m : r.part_mass_ref) r.weight_ref += m;
  double ground = 0;
  if (!par.ground_joint.empty()) {
    const auto g = GroundLevel(par, *ref_pose, diag);
    if (!g) return std::nullopt;
    ground = *g;
  }
  const std::map<std::string, double> ref_measured = MeasureDeck(par, reference, diag);
  if (diag.HasErrors()) return std::nullopt;
  for (const auto& [key, v] : ref_measured) {
    const double stated = par.reference.at(key);
    if (std::abs(v / stated - 1) > 0.02) {
      r.notes.push_back("the reference model measures " + key + " = " + FormatNumber(v) +
                        " where the .par states " + FormatNumber(stated) +
                        " (its surfaces are contact surfaces, not skin): the factors use the "
                        "stated values, the fit and the report the measured change");
    }
  }
  auto ref_value = [&](const std::string& key) { return par.reference.at(key); };
  // What a dimension should measure on the scaled model: the measured reference changed as
  // the stated anthropometry changes.
  auto goal_of = [&](const std::string& key) {
    return target.values.at(key) * ref_measured.at(key) / par.reference.at(key);
  };

  // Initial factors: from the governing dimensions (or the factor file).
  std::vector<PartFactors> f(np);
  if (target.mode == Target::Mode::kFactors) {
    f = target.factors;
  } else {
    for (size_t p = 0; p < np; ++p) {
      for (int k = 0; k < 3; ++k) {
        const std::string& key = par.parts[p].governs[k];
        f[p].geometry[k] = target.values.at(key) / ref_value(key);
      }
    }
  }
  const bool fit_mass = target.mode != Target::Mode::kFactors;
  auto normalise_mass = [&](std::vector<PartFactors>& fs) {
    if (!fit_mass) return;
    double m = 0;
    for (size_t p = 0; p < np; ++p)
      m += r.part_mass_ref[p] * fs[p].geometry[0] * fs[p].geometry[1] * fs[p].geometry[2];
    const double k = target.values.at("weight") / m;
    for (size_t p = 0; p < np; ++p)
      fs[p].mass = k * fs[p].geometry[0] * fs[p].geometry[1] * fs[p].geometry[2];
  };
  normalise_mass(f);
  auto trial = Apply(par, reference, f, target, ground, diag);
  if (!trial) return std::nullopt;

  // The fit: each measured dimension with a given (or regression) target moves the part
  // directions it ADJUSTs by one common multiplier, found by a secant step; sweeps repeat
  // until all agree to 1e-4 (docs/theory/scaling.md, "Fit").
  if (options.fit && target.mode != Target::Mode::kFactors) {
    for (int sweep = 0; sweep < 8; ++sweep) {
      double worst = 0;
      for (const MeasureSpec& m : par.measures) {
        if (m.adjust.empty() || !trial->measured.count(m.dimension)) continue;
        const auto o = target.origin.find(m.dimension);
        if (o == target.origin.end() || o->second == TargetOrigin::kEstimated) continue;
        const double goal = goal_of(m.dimension);
        const double a0 = trial->measured.at(m.dimension);
        worst = std::max(worst, std::abs(a0 / goal - 1));
        if (std::abs(a0 / goal - 1) < 1e-5) continue;
        std::vector<PartFactors> f1 = f;
        for (const auto& [p, k] : m.adjust) f1[p].geometry[k] *= 1.01;
        normalise_mass(f1);
        auto t1 = Apply(par, reference, f1, target, ground, diag);
        if (!t1) return std::nullopt;
        const double slope = (t1->measured.at(m.dimension) - a0) / 0.01;
        if (std::abs(slope) < 1e-9) {
          diag.Error({par.path, m.line},
                     "MEASURE '" + m.dimension + "': its ADJUST parts do not change it");
          return std::nullopt;
        }
        const double step = std::clamp((goal - a0) / slope, -0.5, 1.0);
        for (const auto& [p, k] : m.adjust) f[p].geometry[k] *= 1 + step;
        normalise_mass(f);
        trial = Apply(par, reference, f, target, ground, diag);
        if (!trial) return std::nullopt;
        ++r.fit_iterations;
      }
      if (worst < 1e-4) break;
    }
  }
  // Names of the written files: the user file's INCLUDE points at the new include file, and
  // the system takes the target's name.
  const std::string model_name = !target.model_name.empty() ? target.model_name : par.model_name;
  std::function<void(Node&)> rename = [&](Node& x) {
    for (Node& c : x.children) {
      if (c.kind != NodeKind::kElement) continue;
      if (c.name == "INCLUDE" && !options.inc_name.empty()) c.SetValue("FILE", options.inc_name);
      if (c.name == "SYSTEM.MODEL" && !model_name.empty()) c.SetValue("NAME", model_name);
      rename(c);
    }
  };
  rename(trial->deck.documents[0].node);
  // The files say where they come from (the reference's header comment is replaced).
  for (Document& doc : trial->deck.documents) {
    const bool usr = &doc == &trial->deck.documents[0];
    const std::string text = std::string("\n  ") + (usr ? "User file" : "Include file") +
                             " of a scaled model: generated by manikin-scale from " + par.path +
                             "\n  with the target " + target.source +
                             ". Regenerate it (docs/tools/manikin-scale.md); do not edit.\n";
    auto it = std::find_if(doc.node.children.begin(), doc.node.children.end(), [](const Node& n) {
      return n.kind == NodeKind::kComment || n.kind == NodeKind::kElement;
    });
    if (it != doc.node.children.end() && it->kind == NodeKind::kComment) {
      it->text = text;
    } else {
      Node c{NodeKind::kComment};
      c.text = text;
      doc.node.children.insert(it, c);
    }
  }
  r.reference_inc = reference.documents[1].path;
  if (!options.inc_name.empty()) trial->deck.documents[1].path = options.inc_name;
  if (!options.usr_name.empty()) trial->deck.documents[0].path = options.usr_name;

  r.factors = f;
  r.part_mass.assign(np, 0.0);
  for (size_t p = 0; p < np; ++p) {
    r.part_mass[p] = r.part_mass_ref[p] * f[p].mass;
    r.weight += r.part_mass[p];
  }
  double tw = 0;
  for (size_t p = 0; p < np; ++p) {
    const Law l = MakeLaw(f[p], target.modulus_ratio);
    tw += r.part_mass_ref[p] * l.tau;
  }
  r.time_factor_body = tw / r.weight_ref;
  for (const DimensionDef& d : Dimensions()) {
    const std::string key(d.key);
    MeasuredDimension md;
    md.key = key;
    md.reference = ref_value(key);
    md.target = target.mode == Target::Mode::kFactors ? NAN : target.values.at(key);
    const auto it = trial->measured.find(key);
    md.measured = it != trial->measured.end();
    md.achieved = md.measured ? it->second : NAN;
    md.measured_reference = md.measured ? ref_measured.at(key) : NAN;
    // The achieved dimension in the stated terms: the measured change applied to the stated
    // reference (equal to the measured value where the model measures what the .par states).
    md.achieved_stated = md.measured ? md.reference * md.achieved / md.measured_reference : NAN;
    r.measured.push_back(md);
  }
  r.defines = trial->defines;
  r.notes.insert(r.notes.end(), trial->notes.begin(), trial->notes.end());
  r.deck = std::move(trial->deck);
  return r;
}

}  // namespace manikin::scale

namespace manikin::scale {

std::optional<Document> ScaleScenario(const ScaleResult& r, const std::string& reference_inc,
                                      const Deck& scenario, const std::string& inc_name,
                                      Diagnostics& diag) {
  // What the scaled user file says: DEFINE values and the translations of INITIAL.JOINT_POS.
  std::map<std::string, std::string> defines;
  std::map<std::string, std::map<std::string, std::string>> translations;
  std::function<void(const Node&)> collect = [&](const Node& n) {
    for (const Node& c : n.children) {
      if (c.kind != NodeKind::kElement) continue;
      if (c.name == "DEFINE")
        defines[std::string(c.Value("VAR_NAME"))] = std::string(c.Value("VALUE"));
      if (c.name == "INITIAL.JOINT_POS") {
        for (const char* d : {"D1", "D2", "D3"}) {
          if (c.Has(d))
            translations[std::string(Trim(c.Value("JOINT")))][d] = std::string(c.Value(d));
        }
      }
      collect(c);
    }
  };
  collect(r.deck.documents[0].node);
  Document out = scenario.main();
  int replaced = 0;
  bool other_include = false;
  std::function<void(Node&, bool)> patch = [&](Node& n, bool in_system) {
    // The system holding the reference include is the scaled model's.
    bool holds = in_system;
    if (!holds && n.name.rfind("SYSTEM.", 0) == 0) {
      for (const Node& c : n.children) {
        if (c.kind == NodeKind::kElement && c.name == "INCLUDE" &&
            FileName(std::string(c.Value("FILE"))) == FileName(reference_inc))
          holds = true;
      }
    }
    for (Node& c : n.children) {
      if (c.kind != NodeKind::kElement) continue;
      if (c.name == "INCLUDE") {
        if (FileName(std::string(c.Value("FILE"))) == FileName(reference_inc)) {
          c.SetValue("FILE", inc_name);
          ++replaced;
        } else {
          other_include = true;
        }
      }
      if (holds && c.name == "DEFINE" && defines.count(std::string(c.Value("VAR_NAME")))) {
        c.SetValue("VALUE", defines.at(std::string(c.Value("VAR_NAME"))));
      }
      if (holds && c.name == "INITIAL.JOINT_POS") {
        const auto it = translations.find(std::string(Trim(c.Value("JOINT"))));
        if (it != translations.end()) {
          for (const auto& [d, v] : it->second) c.SetValue(d, v);
        }
      }
      patch(c, holds);
    }
  };
  patch(out.node, false);
  if (replaced != 1) {
    diag.Error({scenario.main().path, 0}, "the scenario must include the reference model's " +
                                              FileName(reference_inc) + " exactly once; it does " +
                                              std::to_string(replaced) + " times");
    return std::nullopt;
  }
  if (other_include) {
    diag.Error({scenario.main().path, 0},
               "the scenario includes other files: only the model's include is replaced, "
               "write the others into the scenario");
    return std::nullopt;
  }
  return out;
}

}  // namespace manikin::scale
