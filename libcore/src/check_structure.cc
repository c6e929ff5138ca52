// Structure, physics and human-model checks of CheckDeck (see check.h). The schema checks
// have already reported malformed values, so these read values quietly and skip what does
// not evaluate.

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>

#include "manikin/core/check.h"
#include "manikin/core/text.h"

namespace manikin {

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The evaluated numbers of an attribute, or nullopt when absent or malformed.
std::optional<std::vector<double>> Numbers(const DeckIndex& ix, ElementIndex e,
                                           std::string_view attr, size_t count) {
  const Attribute* a = ix.at(e).node->FindAttribute(attr);
  if (!a) return std::nullopt;
  const EvalResult r = ix.EvaluateList(e, a->value);
  if (!r.ok || (count > 0 && r.values.size() != count)) return std::nullopt;
  for (double v : r.values) {
    if (!std::isfinite(v)) return std::nullopt;
  }
  return r.values;
}

std::optional<double> Number(const DeckIndex& ix, ElementIndex e, std::string_view attr) {
  const auto v = Numbers(ix, e, attr, 1);
  return v ? std::optional<double>((*v)[0]) : std::nullopt;
}

ElementIndex ResolveQuietly(const DeckIndex& ix, ElementIndex e, std::string_view attr,
                            uint32_t cls) {
  const Attribute* a = ix.at(e).node->FindAttribute(attr);
  if (!a) return kNoElement;
  const std::string v = ix.SubstituteText(e, a->value, nullptr);
  return ix.Resolve(e, v, cls).element;
}

bool IsJoint(const IndexedElement& x) { return x.node->name.rfind("JOINT.", 0) == 0 && x.spec; }

Eigen::Vector3d Vec(const std::vector<double>& v, size_t offset = 0) {
  return {v[offset], v[offset + 1], v[offset + 2]};
}

// The joint tree as the deck states it: for every joint its parent body (kNoElement when it
// hangs from the reference space) and for every body the joints it is the child of.
struct JointTree {
  std::map<ElementIndex, ElementIndex> parent_body_of_joint;
  std::map<ElementIndex, bool> joint_on_ref;
  std::map<ElementIndex, std::vector<ElementIndex>> joints_of_body;
  std::map<ElementIndex, ElementIndex> parent_joint;  // body -> the joint it hangs from
};

// Resolves every joint's two bodies; a joint that connects a body to itself is an error.
JointTree CollectJointTree(const DeckIndex& ix, Diagnostics& diag) {
  const int n = static_cast<int>(ix.elements().size());
  JointTree t;
  for (ElementIndex j = 0; j < n; ++j) {
    if (!IsJoint(ix.at(j))) continue;
    const ElementIndex c1 = ix.FindChild(j, "CRDSYS_OBJECT_1.MB");
    const ElementIndex r1 = ix.FindChild(j, "CRDSYS_OBJECT_1.REF");
    const ElementIndex c2 = ix.FindChild(j, "CRDSYS_OBJECT_2.MB");
    ElementIndex parent = kNoElement;
    bool resolved_parent = false;
    if (c1 != kNoElement) {
      parent = ResolveQuietly(ix, c1, "BODY", kRefBody);
      resolved_parent = parent != kNoElement;
    } else if (r1 != kNoElement) {
      // Hanging from the reference space, or from the body a named coordinate system sits on.
      resolved_parent = true;
      t.joint_on_ref[j] = true;
      const ElementIndex cs = ResolveQuietly(ix, r1, "CRDSYS_REF", kRefCrdsys);
      if (cs != kNoElement && ix.at(cs).node->name == "CRDSYS_OBJECT.MB") {
        parent = ResolveQuietly(ix, cs, "BODY", kRefBody);
        t.joint_on_ref[j] = false;
      }
    }
    if (resolved_parent) t.parent_body_of_joint[j] = parent;
    if (c2 == kNoElement) continue;
    const ElementIndex child = ResolveQuietly(ix, c2, "BODY", kRefBody);
    if (child == kNoElement) continue;
    if (child == parent) {
      diag.Error(ix.Loc(j), ix.Describe(j) + " connects " + ix.Describe(child) + " to itself");
      continue;
    }
    t.joints_of_body[child].push_back(j);
  }
  return t;
}

// Every body hangs from exactly one joint; fills t.parent_joint.
void CheckOneParentJoint(const DeckIndex& ix, JointTree& t, Diagnostics& diag) {
  const int n = static_cast<int>(ix.elements().size());
  for (ElementIndex b = 0; b < n; ++b) {
    if (ix.at(b).node->name != "BODY.RIGID") continue;
    const auto it = t.joints_of_body.find(b);
    if (it == t.joints_of_body.end()) {
      diag.Error(ix.Loc(b), ix.Describe(b) +
                                " has no joint: every body hangs from a joint "
                                "(its CRDSYS_OBJECT_2.MB) to a parent body or the "
                                "reference space");
      continue;
    }
    t.parent_joint[b] = it->second[0];
    for (size_t k = 1; k < it->second.size(); ++k) {
      diag.Error(ix.Loc(it->second[k]), ix.Describe(it->second[k]) + " makes " + ix.Describe(b) +
                                            " the child of a second joint; it already hangs from " +
                                            ix.Describe(it->second[0]) + " (" +
                                            FormatLoc(ix.Loc(it->second[0])) +
                                            "); a body has one parent joint");
    }
  }
}

// The names of the bodies of a cycle, from where it closes: "A -> B -> A".
std::string CycleText(const DeckIndex& ix, const std::vector<ElementIndex>& chain,
                      ElementIndex closing) {
  std::string text;
  bool in_cycle = false;
  for (ElementIndex c : chain) {
    in_cycle = in_cycle || c == closing;
    if (in_cycle)
      text += Trim(ix.at(c).node->Value("NAME")).empty()
                  ? ix.at(c).node->name + " -> "
                  : std::string(Trim(ix.at(c).node->Value("NAME"))) + " -> ";
  }
  return text + std::string(Trim(ix.at(closing).node->Value("NAME")));
}

// Follows each body's chain of parents: it must end in the reference space; a cycle is
// reported once, from the body where it closes.
void CheckChainsReachReference(const DeckIndex& ix, const JointTree& t, Diagnostics& diag) {
  enum State { kUnknown, kVisiting, kConnected, kDisconnected };
  std::map<ElementIndex, State> state;
  for (const auto& [start, unused] : t.parent_joint) {
    (void)unused;
    std::vector<ElementIndex> chain;
    ElementIndex b = start;
    State result = kDisconnected;
    for (;;) {
      const State s = state.count(b) ? state[b] : kUnknown;
      if (s == kConnected || s == kDisconnected) {
        result = s;
        break;
      }
      if (s == kVisiting) {
        diag.Error(ix.Loc(t.parent_joint.at(b)),
                   "joint cycle: " + CycleText(ix, chain, b) +
                       " (bodies that hang from each other never reach the reference space)");
        result = kDisconnected;
        break;
      }
      state[b] = kVisiting;
      chain.push_back(b);
      const auto pj = t.parent_joint.find(b);
      if (pj == t.parent_joint.end()) {
        result = kDisconnected;  // no joint: already reported
        break;
      }
      const auto pb = t.parent_body_of_joint.find(pj->second);
      if (pb == t.parent_body_of_joint.end()) {
        result = kDisconnected;  // unresolved parent: reported by the schema check
        break;
      }
      if (pb->second == kNoElement) {
        const auto on_ref = t.joint_on_ref.find(pj->second);
        result = on_ref != t.joint_on_ref.end() && on_ref->second ? kConnected : kDisconnected;
        break;
      }
      b = pb->second;
    }
    for (ElementIndex c : chain) state[c] = result;
  }
}

// A system with bodies needs a joint to the reference space or another system.
void CheckSystemsConnect(const DeckIndex& ix, const JointTree& t, Diagnostics& diag) {
  const int n = static_cast<int>(ix.elements().size());
  for (ElementIndex s = 0; s < n; ++s) {
    if (ix.at(s).node->name != "SYSTEM.MODEL") continue;
    bool has_body = false, has_root = false;
    for (ElementIndex e = 0; e < n; ++e) {
      if (ix.at(e).system != s) continue;
      has_body = has_body || ix.at(e).node->name == "BODY.RIGID";
      if (!IsJoint(ix.at(e))) continue;
      if (ix.FindChild(e, "CRDSYS_OBJECT_1.REF") != kNoElement) has_root = true;
      const auto pb = t.parent_body_of_joint.find(e);
      if (pb != t.parent_body_of_joint.end() && pb->second != kNoElement &&
          ix.at(pb->second).system != s) {
        has_root = true;
      }
    }
    if (has_body && !has_root) {
      diag.Error(ix.Loc(s), ix.Describe(s) +
                                " does not connect to the reference space: none of "
                                "its joints has a CRDSYS_OBJECT_1.REF or a parent "
                                "body in another system");
    }
  }
}

// Range of motion stated by the model, per (joint, DOF).
struct Rom {
  double min, max;
  SourceLoc loc;
};
using RomTable = std::map<std::pair<ElementIndex, std::string>, Rom>;

// The RANGE_OF_MOTION elements: MIN at most MAX, the DOF one of the joint's.
RomTable CollectRangesOfMotion(const DeckIndex& ix, Diagnostics& diag) {
  const int n = static_cast<int>(ix.elements().size());
  RomTable rom;
  for (ElementIndex e = 0; e < n; ++e) {
    if (ix.at(e).node->name != "RANGE_OF_MOTION") continue;
    const auto lo = Number(ix, e, "MIN"), hi = Number(ix, e, "MAX");
    const ElementIndex j = ResolveQuietly(ix, e, "JOINT", kRefJoint);
    const std::string dof(Trim(ix.at(e).node->Value("DOF")));
    if (!lo || !hi || j == kNoElement) continue;
    if (*lo > *hi) {
      diag.Error(ix.Loc(e), "RANGE_OF_MOTION MIN " + Num(*lo) + " is above MAX " + Num(*hi));
      continue;
    }
    const JointTypeInfo* jt = FindJointType(ix.at(j).node->name);
    if (jt && std::find(jt->dofs.begin(), jt->dofs.end(), dof) == jt->dofs.end()) {
      diag.Error(ix.Loc(e), "DOF " + dof + " does not apply to " + ix.Describe(j));
      continue;
    }
    rom[{j, dof}] = {*lo, *hi, ix.Loc(e)};
  }
  return rom;
}

// The inertia tensor: symmetric positive definite, and its principal moments obey the
// triangle inequality (none larger than the sum of the other two; equality is a lamina).
// Published data rounded to two or three digits break the inequality by a few percent
// (a thin body's moments, each rounded, no longer add up): that is a warning with the amount,
// and the run goes on, since any positive definite tensor is a well-posed rigid body. Beyond
// kTriangleTolerance of the largest moment no rounding explains it (a typing error, a wrong
// unit or exponent): an error.
void CheckInertia(const DeckIndex& ix, ElementIndex e, Diagnostics& diag) {
  constexpr double kTriangleTolerance = 0.10;  // [-] of the largest principal moment
  const auto in = Numbers(ix, e, "INERTIA", 6);
  if (!in) return;
  const std::vector<double>& v = *in;
  Eigen::Matrix3d J;
  J << v[0], v[3], v[5], v[3], v[1], v[4], v[5], v[4], v[2];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(J);
  const Eigen::Vector3d p = es.eigenvalues();  // ascending
  const SourceLoc loc = ix.Loc(e, *ix.at(e).node->FindAttribute("INERTIA"));
  if (p.minCoeff() <= 0) {
    diag.Error(loc, "inertia of " + ix.Describe(e) +
                        " is not positive definite (principal moments " + Num(p[0]) + ", " +
                        Num(p[1]) + ", " + Num(p[2]) + " kg*m^2)");
    return;
  }
  const double excess = p[2] - (p[0] + p[1]);  // [kg*m^2]
  if (!(excess > 1e-9 * p[2])) return;
  // A tensor given without products of inertia names its axes; otherwise the principal ones.
  std::string a = "I1", b = "I2", c = "I3";
  std::array<double, 3> m = {p[0], p[1], p[2]};
  if (v[3] == 0 && v[4] == 0 && v[5] == 0) {
    std::array<int, 3> axis = {0, 1, 2};
    std::sort(axis.begin(), axis.end(), [&](int i, int k) { return v[i] < v[k]; });
    static const char* kNames[3] = {"Ixx", "Iyy", "Izz"};
    a = kNames[std::min(axis[0], axis[1])], b = kNames[std::max(axis[0], axis[1])];
    c = kNames[axis[2]];
    m = {v[std::min(axis[0], axis[1])], v[std::max(axis[0], axis[1])], v[axis[2]]};
  }
  char percent[32];
  std::snprintf(percent, sizeof percent, "%.2g", 100 * excess / p[2]);
  const std::string what = "inertia of " + ix.Describe(e) +
                           " breaks the triangle inequality: " + a + " + " + b + " < " + c +
                           " by " + percent + " % (" + Num(m[0]) + " + " + Num(m[1]) + " < " +
                           Num(m[2]) + " kg*m^2)";
  if (excess > kTriangleTolerance * p[2]) {
    diag.Error(loc, what + ", more than the " + Num(100 * kTriangleTolerance) +
                        " % that rounded published data explain; no mass distribution has it");
  } else {
    diag.Warning(loc, what +
                          "; no mass distribution has it, but rounded published data do, "
                          "and the body is simulated as given");
  }
}

// A plane's three points span a plane.
void CheckPlane(const DeckIndex& ix, ElementIndex e, Diagnostics& diag) {
  const auto a = Numbers(ix, e, "POINT_1", 3), b = Numbers(ix, e, "POINT_2", 3),
             c = Numbers(ix, e, "POINT_3", 3);
  if (!a || !b || !c) return;
  const Eigen::Vector3d u = Vec(*b) - Vec(*a), w = Vec(*c) - Vec(*a);
  const double scale = std::max({u.squaredNorm(), w.squaredNorm(), 1e-300});
  if (u.cross(w).norm() <= 1e-9 * scale) {
    diag.Error(ix.Loc(e), ix.Describe(e) +
                              " is degenerate: POINT_1, POINT_2 and POINT_3 are "
                              "collinear or coincide, so they span no plane");
  }
}

// The analysed time is not empty, and a step fits in it.
void CheckAnalysisTime(const DeckIndex& ix, ElementIndex e, Diagnostics& diag) {
  const double t0 = Number(ix, e, "TIME_START").value_or(0.0);
  const auto t1 = Number(ix, e, "TIME_END");
  const auto dt = Number(ix, e, "TIME_STEP");
  if (t1 && *t1 <= t0) {
    diag.Error(ix.Loc(e), "TIME_END " + Num(*t1) + " s is not after TIME_START " + Num(t0) + " s");
  } else if (t1 && dt && *dt > 0 && *dt > *t1 - t0) {
    diag.Warning(ix.Loc(e), "TIME_STEP " + Num(*dt) + " s is longer than the analysed time " +
                                Num(*t1 - t0) + " s");
  }
}

// An orientation matrix is a rotation (to the few digits decks carry) and two orientation
// vectors span a frame.
void CheckOrientation(const DeckIndex& ix, ElementIndex e, Diagnostics& diag) {
  if (ix.at(e).node->name == "ORIENTATION.MATRIX") {
    const auto m = Numbers(ix, e, "MATRIX", 9);
    if (!m) return;
    Eigen::Matrix3d R;
    R << (*m)[0], (*m)[1], (*m)[2], (*m)[3], (*m)[4], (*m)[5], (*m)[6], (*m)[7], (*m)[8];
    const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (err > 1e-3 || R.determinant() < 0) {
      diag.Error(ix.Loc(e), "MATRIX of " + ix.Describe(e) +
                                " is not a rotation (largest error "
                                "of R^T R - I is " +
                                Num(err) + ", det " + Num(R.determinant()) + ")");
    }
    return;
  }
  const auto a = Numbers(ix, e, "VECTOR_1", 3), b = Numbers(ix, e, "VECTOR_2", 3);
  if (!a || !b) return;
  const Eigen::Vector3d x = Vec(*a), y = Vec(*b);
  if (x.norm() == 0 || y.norm() == 0 || x.cross(y).norm() <= 1e-9 * x.norm() * y.norm()) {
    diag.Error(ix.Loc(e), ix.Describe(e) +
                              ": VECTOR_1 and VECTOR_2 must be non-zero and not "
                              "parallel");
  }
}

// FUNC_MOD and FUNC_USAGE.2D: X_SCALE divides the function's argument, so it must not be 0
// (the message of FunctionScaleFromDeck, function.h).
void CheckFunctionScale(const DeckIndex& ix, ElementIndex e, Diagnostics& diag) {
  if (Number(ix, e, "X_SCALE") != 0.0) return;
  diag.Error(ix.Loc(e, *ix.at(e).node->FindAttribute("X_SCALE")),
             "X_SCALE of " + ix.Describe(e) + " must not be 0 (it divides x)");
}

// INITIAL.JOINT_POS: only the joint's degrees of freedom and generalised coordinates, inside
// the stated range of motion (a warning), ORIENT only on a joint with rotations.
void CheckInitialJointPos(const DeckIndex& ix, ElementIndex e, const RomTable& rom,
                          Diagnostics& diag) {
  const Node& node = *ix.at(e).node;
  const ElementIndex j = ResolveQuietly(ix, e, "JOINT", kRefJoint);
  if (j == kNoElement) return;
  const JointTypeInfo* jt = FindJointType(ix.at(j).node->name);
  if (!jt) return;
  std::string dofs;
  for (std::string_view d : jt->dofs) dofs += (dofs.empty() ? "" : " ") + std::string(d);
  if (dofs.empty()) dofs = "none";
  for (const Attribute& a : node.attributes) {
    const std::string& an = a.name;
    const bool is_dof =
        an.size() == 2 && (an[0] == 'D' || an[0] == 'R') && an[1] >= '1' && an[1] <= '3';
    const bool is_q = an.size() == 2 && an[0] == 'Q' && an[1] >= '1' && an[1] <= '7';
    if (is_dof && std::find(jt->dofs.begin(), jt->dofs.end(), an) == jt->dofs.end()) {
      diag.Error(ix.Loc(e, a), an + " does not apply to " + ix.Describe(j) + " (" +
                                   ix.at(j).node->name + " has the degrees of freedom: " + dofs +
                                   ")");
    } else if (is_q && an[1] - '0' > jt->q_count) {
      diag.Error(ix.Loc(e, a), an + " does not apply to " + ix.Describe(j) + ", which has " +
                                   std::to_string(jt->q_count) + " generalised coordinates");
    } else if (is_dof) {
      const auto it = rom.find({j, an});
      const auto v = Number(ix, e, an);
      if (it != rom.end() && v && (*v < it->second.min || *v > it->second.max)) {
        diag.Warning(ix.Loc(e, a), an + " = " + Num(*v) + " of " + ix.Describe(j) +
                                       " is outside the range of motion [" + Num(it->second.min) +
                                       ", " + Num(it->second.max) + "] stated at " +
                                       FormatLoc(it->second.loc));
      }
    }
  }
  if (node.Has("ORIENT") && std::none_of(jt->dofs.begin(), jt->dofs.end(),
                                         [](std::string_view d) { return d[0] == 'R'; })) {
    diag.Error(ix.Loc(e, *node.FindAttribute("ORIENT")),
               "ORIENT does not apply to " + ix.Describe(j) + ", which has no rotations");
  }
}

}  // namespace

void CheckStructure(const DeckIndex& ix, Diagnostics& diag) {
  JointTree tree = CollectJointTree(ix, diag);
  CheckOneParentJoint(ix, tree, diag);
  CheckChainsReachReference(ix, tree, diag);
  CheckSystemsConnect(ix, tree, diag);
}

void CheckPhysics(const DeckIndex& ix, Diagnostics& diag) {
  const RomTable rom = CollectRangesOfMotion(ix, diag);
  const int n = static_cast<int>(ix.elements().size());
  for (ElementIndex e = 0; e < n; ++e) {
    const std::string& tag = ix.at(e).node->name;
    if (tag == "BODY.RIGID") {
      CheckInertia(ix, e, diag);
    } else if (tag == "SURFACE.PLANE") {
      CheckPlane(ix, e, diag);
    } else if (tag == "CONTROL_ANALYSIS.TIME") {
      CheckAnalysisTime(ix, e, diag);
    } else if (tag == "ORIENTATION.MATRIX" || tag == "ORIENTATION.VECTOR") {
      CheckOrientation(ix, e, diag);
    } else if (tag == "INITIAL.JOINT_POS") {
      CheckInitialJointPos(ix, e, rom, diag);
    } else if (tag == "FUNC_MOD" || tag == "FUNC_USAGE.2D") {
      CheckFunctionScale(ix, e, diag);
    }
  }
}

void CheckHumanModelRules(const DeckIndex& ix, Diagnostics& diag) {
  const int n = static_cast<int>(ix.elements().size());
  // Human model systems: those holding a Human_jnt or including an h_*_inc.xml model; the
  // active human models are the h_act* ones (seed §1.3.1).
  std::vector<ElementIndex> human, active;
  for (ElementIndex s = 0; s < n; ++s) {
    if (ix.at(s).node->name != "SYSTEM.MODEL") continue;
    bool is_human = false, is_active = false;
    for (ElementIndex e = 0; e < n; ++e) {
      if (ix.at(e).system != s) continue;
      const Node& node = *ix.at(e).node;
      if (IsJoint(ix.at(e)) && Trim(node.Value("NAME")) == "Human_jnt") is_human = true;
      if (node.name == "INCLUDE") {
        const std::string base =
            std::filesystem::path(std::string(Trim(node.Value("FILE")))).filename();
        if (base.rfind("h_", 0) == 0 && base.size() > 8 &&
            base.compare(base.size() - 8, 8, "_inc.xml") == 0) {
          is_human = true;
        }
        if (base.rfind("h_act", 0) == 0) is_active = true;
      }
    }
    if (is_human || is_active) human.push_back(s);
    if (is_active) active.push_back(s);
  }

  for (size_t k = 0; k < active.size(); ++k) {
    const ElementIndex s = active[k];
    if (k > 0) {
      diag.Error(ix.Loc(s),
                 ix.Describe(s) +
                     " is a second active human model; a deck holds at "
                     "most one, because its system ID must be 99 (seed §1.3.1); the first "
                     "is at " +
                     FormatLoc(ix.Loc(active[0])));
    }
    if (Number(ix, s, "ID") != 99.0) {
      diag.Error(ix.Loc(s), ix.Describe(s) +
                                " holds an active human model, whose system ID must "
                                "be 99 (seed §1.3.1); it is '" +
                                Quote(Trim(ix.at(s).node->Value("ID"))) + "'");
    }
  }

  for (ElementIndex e = 0; e < n; ++e) {
    const Node& node = *ix.at(e).node;
    if (node.name == "CONTROL_ANALYSIS.TIME" && !human.empty()) {
      const std::string method = node.Has("INT_MTH")
                                     ? ix.SubstituteText(e, node.Value("INT_MTH"), nullptr)
                                     : std::string("EULER");
      if (method != "EULER") {
        diag.Warning(ix.Loc(e), "INT_MTH is " + method +
                                    "; the human models are validated with "
                                    "EULER (seed §1.3.2)");
      }
      const auto dt = Number(ix, e, "TIME_STEP");
      if (dt && *dt > 1e-5 * (1 + 1e-9)) {
        diag.Warning(ix.Loc(e), "TIME_STEP " + Num(*dt) +
                                    " s is larger than the human models' "
                                    "recommended 1e-05 s (seed §1.3.2)");
      }
    }
    if (node.name == "CONTROL_OUTPUT") {
      const auto dt = Number(ix, e, "TIME_STEP");
      if (dt && *dt < 1e-4 * (1 - 1e-9)) {
        diag.Warning(ix.Loc(e),
                     "output TIME_STEP " + Num(*dt) +
                         " s is below 1e-04 s, which "
                         "causes problems with filtering of output signals (seed §1.3.5)");
      }
    }
  }
}

}  // namespace manikin
