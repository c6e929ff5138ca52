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
#include "manikin/scale/scale.h"
#include "manikin/sim/compile.h"
#include "manikin/sim/dynamics.h"
#include "manikin/sim/model.h"
#include "scale_internal.h"
#include "scale_laws.h"
#include "scaler.h"

namespace manikin::scale {

namespace {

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
  if (!ScaleDeckNumbers(par, factors, target, t.deck, t.defines, &t.notes, diag))
    return std::nullopt;
  std::optional<Posed> placed;
  if (!PlaceOnGround(par, t.deck, ground_level, placed, diag)) return std::nullopt;
  t.measured = Measure(par, t.deck, std::move(placed), diag);
  if (diag.HasErrors()) return std::nullopt;
  return t;
}

}  // namespace

namespace {

// The mass of each part of the reference (the bodies its PART lists) and their sum.
void ReferenceMasses(const ParModel& par, const sim::Model& model, ScaleResult& r) {
  const size_t np = PartNames().size();
  r.part_mass_ref.assign(np, 0.0);
  for (int b = 0; b < model.nbody(); ++b) {
    for (size_t p = 0; p < np; ++p) {
      const auto& bodies = par.parts[p].bodies;
      if (std::find(bodies.begin(), bodies.end(), model.body_name[b]) != bodies.end()) {
        r.part_mass_ref[p] += model.body_mass[b];
      }
    }
  }
  for (double m : r.part_mass_ref) r.weight_ref += m;
}

// The scaled deck's names and headers: the file names asked for, the INCLUDE and the system
// name, and a header comment that says where the files come from.
void NameScaledFiles(const ParModel& par, const Target& target, const ScaleOptions& options,
                     Deck& deck) {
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
  rename(deck.documents[0].node);
  // The files say where they come from (the reference's header comment is replaced).
  for (Document& doc : deck.documents) {
    const bool usr = &doc == &deck.documents[0];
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
  if (!options.inc_name.empty()) deck.documents[1].path = options.inc_name;
  if (!options.usr_name.empty()) deck.documents[0].path = options.usr_name;
}

// The figures of the result: factors, part masses, the time factor and each dimension as
// stated, targeted and achieved.
void ResultFigures(const ParModel& par, const Target& target, const std::vector<PartFactors>& f,
                   const std::map<std::string, double>& ref_measured,
                   const std::map<std::string, double>& measured, ScaleResult& r) {
  const size_t np = PartNames().size();
  auto ref_value = [&](const std::string& key) { return par.reference.at(key); };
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
    const auto it = measured.find(key);
    md.measured = it != measured.end();
    md.achieved = md.measured ? it->second : NAN;
    md.measured_reference = md.measured ? ref_measured.at(key) : NAN;
    // The achieved dimension in the stated terms: the measured change applied to the stated
    // reference (equal to the measured value where the model measures what the .par states).
    md.achieved_stated = md.measured ? md.reference * md.achieved / md.measured_reference : NAN;
    r.measured.push_back(md);
  }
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
  ReferenceMasses(par, ref_pose->model, r);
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
  NameScaledFiles(par, target, options, trial->deck);
  r.reference_inc = reference.documents[1].path;

  ResultFigures(par, target, f, ref_measured, trial->measured, r);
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
