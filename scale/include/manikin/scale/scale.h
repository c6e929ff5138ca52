#pragma once
// Anthropometric scaling of a parameter model (manikin-scale; docs/theory/scaling.md,
// the .par and target formats in docs/file-formats.md).
//
// A parameter model (.par) is a reference deck (a _usr.xml with its include) plus the
// description of its anthropometry: which bodies make up each of the body parts, which of
// the 35 anthropometric dimensions govern each part's depth (x), breadth (y) and length (z),
// how the dimensions are measured on the model, and where the model stands on the ground.
//
// Scaling turns a target (35 dimensions, 14 x 4 factors, or a regression from stature,
// weight and sex) into factors per part, then applies one similitude law per quantity to
// every number of the deck: geometry per body and direction, mass and the full inertia
// tensor, restraint and contact characteristics, friction, damping, fracture levels. The
// deck is changed as a tree and written back with its layout, comments and references.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "manikin/core/deck.h"
#include "manikin/core/diagnostics.h"

namespace manikin::scale {

// ---------------------------------------------------------------- the 35 dimensions

enum class DimensionKind { kMass, kHeight, kLength, kBreadth, kDepth, kCircumference };

struct DimensionDef {
  int number = 0;         // 1..35, the order of docs/anthropometry.md
  std::string_view key;   // identifier used in files: "stature", "seated_height", ...
  std::string_view name;  // "Standing Height"
  DimensionKind kind = DimensionKind::kLength;
  std::string_view definition;  // how it is measured (our paraphrase of the survey definitions)
};

const std::vector<DimensionDef>& Dimensions();
const DimensionDef* FindDimension(std::string_view key);
// "kg" for the weight, "m" otherwise.
std::string_view DimensionUnit(const DimensionDef& d);

// ---------------------------------------------------------------- the parameter model

// The 14 body parts and their order in factor files and reports.
const std::vector<std::string_view>& PartNames();
// The index of a part in PartNames(), or -1.
int PartIndex(std::string_view name);

struct PartSpec {
  std::string name;
  int line = 0;
  std::vector<std::string> bodies;     // BODY.RIGID names
  std::array<std::string, 3> governs;  // dimension keys for depth (x), breadth (y), length (z)
};

// A named posture: joint positions written over the deck's INITIAL.JOINT_POS (in the
// joint's own DOF order) before a measurement.
struct PostureSpec {
  std::string name;
  int line = 0;
  std::vector<std::pair<std::string, std::map<std::string, std::string>>>
      joints;  // joint -> DOF -> value
};

// How one dimension is measured on the model: the extent of some surfaces along the model
// axes in a posture. HEIGHT: top of TOP above the bottom of BOTTOM (z); BREADTH: y extent of
// SURFACES; DEPTH: x extent of SURFACES; LENGTH_X: front of TOP ahead of the back of BOTTOM.
// ADJUST lists the part directions ("LegUp.length") the fit changes to reach the target.
struct MeasureSpec {
  std::string dimension;
  int line = 0;
  std::string type;     // HEIGHT | BREADTH | DEPTH | LENGTH_X | MASS
  std::string posture;  // "" = the deck's own posture
  std::vector<std::string> top, bottom, surfaces;
  std::vector<std::pair<int, int>> adjust;  // (part index, direction 0..2)
};

struct ParModel {
  std::string path;        // the .par file
  std::string user_file;   // the reference _usr.xml, resolved relative to the .par
  std::string model_name;  // NAME of the scaled model's SYSTEM.MODEL, e.g. "Pedestrian_50th"
  std::string sex;         // M | F
  std::map<std::string, double> reference;  // dimension key -> value (SI)
  std::map<std::string, std::string> reference_source;
  std::vector<PartSpec> parts;  // in PartNames() order
  std::vector<PostureSpec> postures;
  std::vector<MeasureSpec> measures;
  std::map<std::string, std::string>
      joint_part;  // joint name -> part name (default: child body's part)
  // Ground: after scaling, the joint's translation DOF is set so that the lowest point of
  // the surfaces is where it was in the reference model.
  std::string ground_joint, ground_dof;
  std::vector<std::string> ground_surfaces;
  int ground_line = 0;
};

std::optional<ParModel> ReadParModel(const std::string& path, Diagnostics& diag);

// ---------------------------------------------------------------- targets and factors

struct PartFactors {
  std::array<double, 3> geometry{1.0, 1.0, 1.0};  // depth x, breadth y, length z
  double mass = 1.0;
};

enum class TargetOrigin { kGiven, kRegression, kEstimated, kReference };
std::string_view TargetOriginName(TargetOrigin o);

struct Target {
  enum class Mode { kAnthropometry, kFactors, kRegression } mode = Mode::kAnthropometry;
  std::string source;                    // file or "regression M 1.74 m 75.7 kg"
  std::map<std::string, double> values;  // dimension key -> target value
  std::map<std::string, TargetOrigin> origin;
  std::map<std::string, int> line;            // line of the dimension's row in the target file
  std::map<std::string, double> residual_sd;  // regression: 1-sigma scatter [m]
  std::vector<PartFactors> factors;           // kFactors: one per part (PartNames order)
  std::map<std::string, double> defines;      // DEFINE overrides (VAR_NAME -> value)
  std::map<std::string, std::string> define_source;
  std::map<std::string, int> define_line;  // line of the define row in the target file
  std::string model_name;                  // NAME for the scaled SYSTEM.MODEL ("" keeps)
  std::string sex;                         // for the regression / report
  std::optional<double> age;               // [year]
  // Material factor: the ratio of the target's elastic moduli (and strengths) to the
  // reference's, for all parts; 1 (off) unless asked for (docs/theory/scaling.md).
  double modulus_ratio = 1.0;
};

// A target anthropometry file: CSV `dimension,value,unit[,source]` with optional
// `define,NAME,value,unit[,source]` and `name,NAME` rows. Missing dimensions are estimated
// from the reference (FillTarget).
std::optional<Target> ReadTargetFile(const std::string& path, Diagnostics& diag);
// A factor file: CSV `part,depth,breadth,length,mass` with one row per body part.
std::optional<Target> ReadFactorFile(const std::string& path, Diagnostics& diag);

struct RegressionInput {
  std::string sex;     // M | F
  double stature = 0;  // [m]
  double weight = 0;   // [kg]
  std::optional<double> age;
};
// Targets from the embedded public regression (models/scaling/regression_adult.csv).
// Errors outside the fitted data, warnings near its edges and for children.
std::optional<Target> RegressionTarget(const RegressionInput& in, Diagnostics& diag);

// Completes a target against the parameter model: every dimension not given is estimated
// from the reference (heights and lengths with stature, breadths, depths and girths with
// sqrt(weight/stature)). Checks plausible human ranges; errors name the file and the value.
bool FillTarget(const ParModel& par, Target& target, Diagnostics& diag);

// ---------------------------------------------------------------- scaling

struct MeasuredDimension {
  std::string key;
  double reference = 0;  // stated in the .par
  double target = 0;
  double measured_reference = 0;  // measured on the reference model (NaN: no MEASURE)
  double achieved = 0;            // measured on the scaled model
  double achieved_stated = 0;     // reference * achieved / measured_reference: compare with target
  bool measured = false;
};

struct DefineChange {
  std::string name;
  double reference = 0, by_law = 0, written = 0;
  std::string source;  // "law: moment of LegUp" or the target's source
};

struct ScaleResult {
  Deck deck;                                     // the scaled user file and its include
  std::string reference_inc;                     // the reference include file, as read
  std::vector<PartFactors> factors;              // final, per part
  std::vector<double> part_mass_ref, part_mass;  // [kg]
  double time_factor_body = 1.0;                 // mass-weighted mean time factor (report)
  std::vector<MeasuredDimension> measured;
  std::vector<DefineChange> defines;
  std::vector<std::string> notes;  // what the report should say (cloned characteristics, ...)
  double weight_ref = 0, weight = 0;
  int fit_iterations = 0;
};

struct ScaleOptions {
  std::string usr_name, inc_name;  // file names of the written pair (no directory)
  bool fit = true;                 // fit the measured dimensions to their targets
};

// Scales the parameter model's deck to the target. nullopt with errors in `diag` when the
// .par and the deck disagree (unknown bodies, a body in no part, a law missing for a value).
std::optional<ScaleResult> ScaleModel(const ParModel& par, const Target& target,
                                      const ScaleOptions& options, Diagnostics& diag);

// Measures the .par's dimensions on a deck (reference or scaled). Keys without a MEASURE
// are absent from the map.
std::map<std::string, double> MeasureDeck(const ParModel& par, const Deck& deck, Diagnostics& diag);

// A scenario deck (e.g. models/e_ped50el.xml) for the scaled model: the system that includes
// the reference include file takes the scaled include, the scaled DEFINE values and the
// scaled translations of its INITIAL.JOINT_POS; its rotations (the scenario's posture) stay.
std::optional<Document> ScaleScenario(const ScaleResult& r, const std::string& reference_inc,
                                      const Deck& scenario, const std::string& inc_name,
                                      Diagnostics& diag);

// The report, as text and as CSV (docs/file-formats.md, "Scaling report").
std::string ReportText(const ParModel& par, const Target& target, const ScaleResult& r);
std::string ReportCsv(const Target& target, const ScaleResult& r);

}  // namespace manikin::scale
