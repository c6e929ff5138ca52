// The 35 dimensions, the parameter model (.par) reader, and the three kinds of target:
// an anthropometry file, a factor file and the public regression
// (docs/theory/scaling.md, docs/file-formats.md).

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "manikin/core/deck_reader.h"
#include "manikin/core/number.h"
#include "manikin/core/text.h"
#include "manikin/core/time_history.h"
#include "manikin/scale/scale.h"
#include "scale_internal.h"

namespace manikin::scale {

extern const char* const
    kRegressionAdultCsv;  // scale_data.cc (models/scaling/regression_adult.csv)
extern const char* const
    kRegressionChildCsv;  // scale_data.cc (models/scaling/regression_child.csv)

namespace {
using DK = DimensionKind;
}  // namespace

const std::vector<DimensionDef>& Dimensions() {
  // Definitions are ours, written after the survey conventions of ANSUR II (Gordon et al.
  // 2014, NATICK/TR-15/007) and the GEBOD dimension list; docs/anthropometry.md.
  static const std::vector<DimensionDef> kDims = {
      {1, "weight", "Weight", DK::kMass,
       "Body mass in light clothing (the model's total mass, shoes included)"},
      {2, "stature", "Standing Height", DK::kHeight,
       "Floor to the top of the head, standing erect, head in the Frankfort plane"},
      {3, "shoulder_height", "Shoulder Height", DK::kHeight, "Floor to the acromion, standing"},
      {4, "armpit_height", "Armpit Height", DK::kHeight, "Floor to the armpit fold, standing"},
      {5, "waist_height", "Waist Height", DK::kHeight, "Floor to the waist at the navel, standing"},
      {6, "seated_height", "Seated Height", DK::kHeight,
       "Seat surface to the top of the head, sitting erect"},
      {7, "head_length", "Head Length", DK::kDepth,
       "Brow ridge (glabella) to the back of the head, greatest length"},
      {8, "head_breadth", "Head Breadth", DK::kBreadth,
       "Greatest breadth of the head above the ears"},
      {9, "head_height", "Head to Chin Height", DK::kLength,
       "Top of the head to the bottom of the chin (menton)"},
      {10, "neck_circumference", "Neck Circumference", DK::kCircumference,
       "Neck girth just below the larynx"},
      {11, "shoulder_breadth_biacromial", "Shoulder Breadth, Biacromial", DK::kBreadth,
       "Acromion to acromion, bony shoulder breadth"},
      {12, "chest_depth", "Chest Depth", DK::kDepth,
       "Horizontal depth of the chest at nipple level"},
      {13, "chest_breadth", "Chest Breadth", DK::kBreadth,
       "Horizontal breadth of the chest at nipple level"},
      {14, "waist_depth", "Waist Depth", DK::kDepth, "Horizontal depth of the torso at the navel"},
      {15, "waist_breadth", "Waist Breadth", DK::kBreadth,
       "Horizontal breadth of the torso at the navel"},
      {16, "buttock_depth", "Buttock Depth", DK::kDepth,
       "Horizontal depth at the greatest protrusion of the buttocks, standing"},
      {17, "hip_breadth", "Hip Breadth, Standing", DK::kBreadth,
       "Greatest breadth across the hips, standing"},
      {18, "shoulder_elbow_length", "Shoulder to Elbow Length", DK::kLength,
       "Acromion to the underside of the elbow, upper arm hanging, elbow at 90 degrees"},
      {19, "forearm_hand_length", "Forearm-Hand Length", DK::kLength,
       "Back of the elbow to the tip of the middle finger, elbow at 90 degrees"},
      {20, "biceps_circumference", "Biceps Circumference", DK::kCircumference,
       "Girth of the upper arm at the biceps"},
      {21, "elbow_circumference", "Elbow Circumference", DK::kCircumference,
       "Girth around the elbow"},
      {22, "forearm_circumference", "Forearm Circumference", DK::kCircumference,
       "Greatest girth of the forearm"},
      {23, "wrist_circumference", "Wrist Circumference", DK::kCircumference,
       "Girth of the wrist at the styloid processes"},
      {24, "knee_height_sitting", "Knee Height, Seated", DK::kHeight,
       "Floor to the top of the knee, sitting with thighs horizontal and feet flat"},
      {25, "thigh_circumference", "Thigh Circumference", DK::kCircumference,
       "Girth of the thigh just below the buttock fold"},
      {26, "upper_leg_circumference", "Upper Leg Circumference", DK::kCircumference,
       "Girth of the thigh at mid-thigh"},
      {27, "knee_circumference", "Knee Circumference", DK::kCircumference,
       "Girth of the knee at mid-patella"},
      {28, "calf_circumference", "Calf Circumference", DK::kCircumference,
       "Greatest girth of the calf"},
      {29, "ankle_circumference", "Ankle Circumference", DK::kCircumference,
       "Least girth of the leg above the ankle bones"},
      {30, "ankle_height", "Ankle Height, Outside", DK::kHeight,
       "Floor to the outer ankle bone (lateral malleolus)"},
      {31, "foot_breadth", "Foot Breadth", DK::kBreadth,
       "Greatest horizontal breadth of the foot, standing"},
      {32, "foot_length", "Foot Length", DK::kDepth,
       "Back of the heel to the tip of the longest toe, standing"},
      {33, "shoulder_breadth", "Shoulder Breadth", DK::kBreadth,
       "Greatest breadth across the shoulders (deltoid muscles), standing; seed Table 5.1"},
      {34, "buttock_knee_length", "Buttock-Knee Length", DK::kDepth,
       "Back of the buttocks to the front of the knee, sitting"},
      {35, "hip_breadth_sitting", "Hip Breadth, Sitting", DK::kBreadth,
       "Greatest breadth across the hips or thighs, sitting"},
  };
  return kDims;
}

const DimensionDef* FindDimension(std::string_view key) {
  for (const DimensionDef& d : Dimensions()) {
    if (d.key == key) return &d;
  }
  return nullptr;
}

std::string_view DimensionUnit(const DimensionDef& d) { return d.kind == DK::kMass ? "kg" : "m"; }

const std::vector<std::string_view>& PartNames() {
  static const std::vector<std::string_view> kParts = {
      "Head",     "Neck",     "Shoulder", "Thorax",   "Abdomen",  "Lumbar", "Pelvis",
      "UpperArm", "LowerArm", "Hand",     "UpperLeg", "LowerLeg", "Foot",   "Shoe"};
  return kParts;
}

std::string_view TargetOriginName(TargetOrigin o) {
  switch (o) {
    case TargetOrigin::kGiven:
      return "given";
    case TargetOrigin::kRegression:
      return "regression";
    case TargetOrigin::kEstimated:
      return "estimated";
    case TargetOrigin::kReference:
      return "reference";
  }
  return "?";
}

int PartIndex(std::string_view name) {
  const auto& p = PartNames();
  const auto it = std::find(p.begin(), p.end(), name);
  return it == p.end() ? -1 : static_cast<int>(it - p.begin());
}

namespace {

std::string PartList() {
  std::string s;
  for (std::string_view p : PartNames()) s += (s.empty() ? "" : " ") + std::string(p);
  return s;
}

std::vector<std::string> Words(std::string_view s) {
  std::vector<std::string> out;
  std::istringstream in{std::string(s)};
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// A number in SI from a value and its unit; nullopt for an unknown unit.
std::optional<double> ToSi(double v, std::string_view unit, DK kind) {
  if (kind == DK::kMass) {
    if (unit == "kg") return v;
    if (unit == "g") return v * 1e-3;
    if (unit == "lb") return v * 0.45359237;
    if (unit == "N") return v / 9.80665;
    return std::nullopt;
  }
  if (unit == "m") return v;
  if (unit == "mm") return v * 1e-3;
  if (unit == "cm") return v * 1e-2;
  if (unit == "in") return v * 0.0254;
  return std::nullopt;
}

std::vector<std::string> ReadLines(const std::string& path, Diagnostics& diag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    diag.Error({path, 0}, "cannot open the file");
    return {};
  }
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines.push_back(l);
  }
  if (lines.empty()) diag.Error({path, 0}, "the file is empty");
  return lines;
}

bool Blank(std::string_view l) {
  const std::string_view t = Trim(l);
  return t.empty() || t[0] == '#';
}

struct CsvRow {
  int line = 0;
  std::vector<std::string> cells;
};

// The non-blank, non-comment rows of a CSV file split into cells (errors for unreadable
// files and malformed quoting, with the line); nullopt when the file cannot be read.
std::optional<std::vector<CsvRow>> ReadCsvRows(const std::string& path, Diagnostics& diag) {
  const std::vector<std::string> lines = ReadLines(path, diag);
  if (lines.empty()) return std::nullopt;
  std::vector<CsvRow> rows;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (Blank(lines[i])) continue;
    CsvRow r{static_cast<int>(i + 1), {}};
    if (const std::string e = SplitCsvCells(lines[i], r.cells); !e.empty()) {
      diag.Error({path, r.line}, e);
      continue;
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string JoinCells(const std::vector<std::string>& cells) {
  std::string s;
  for (const std::string& c : cells) s += (s.empty() ? "" : ",") + c;
  return s;
}

}  // namespace

// ---------------------------------------------------------------- .par

namespace {

// Reports a problem at a line of the parameter model.
using ErrorAt = std::function<void(int line, std::string message)>;

// A DIMENSION of the reference anthropometry: its value in SI and its source.
void ReadDimension(const Node& n, ParModel& par, const ErrorAt& err) {
  const std::string key(n.Value("KEY"));
  const DimensionDef* def = FindDimension(key);
  if (!def) {
    err(n.line,
        "DIMENSION KEY '" + key + "' is not one of the 35 dimensions (docs/anthropometry.md)");
    return;
  }
  const auto v = ParseNumber(Trim(n.Value("VALUE")));
  const auto si = v ? ToSi(*v, Trim(n.Value("UNIT")), def->kind) : std::nullopt;
  if (!v || !si || !(*si > 0)) {
    err(n.line, "DIMENSION '" + key + "': VALUE '" + std::string(n.Value("VALUE")) + "' UNIT '" +
                    std::string(n.Value("UNIT")) +
                    "' is not a positive value in kg, g, lb, N, m, cm, mm or in");
    return;
  }
  if (par.reference.count(key)) err(n.line, "DIMENSION '" + key + "' is given twice");
  par.reference[key] = *si;
  par.reference_source[key] = std::string(n.Value("SOURCE"));
}

// A MEASURE: how a dimension is measured on the model and which part directions it adjusts.
MeasureSpec ReadMeasure(const Node& n, const ParModel& par, const ErrorAt& err) {
  MeasureSpec m;
  m.dimension = std::string(n.Value("DIMENSION"));
  m.line = n.line;
  m.type = std::string(n.Value("TYPE"));
  m.posture = std::string(n.Value("POSTURE"));
  m.top = Words(n.Value("TOP"));
  m.bottom = Words(n.Value("BOTTOM"));
  m.surfaces = Words(n.Value("SURFACES"));
  if (!FindDimension(m.dimension))
    err(n.line, "MEASURE DIMENSION '" + m.dimension + "' is not a dimension key");
  const bool two = m.type == "HEIGHT" || m.type == "LENGTH_X";
  const bool one = m.type == "BREADTH" || m.type == "DEPTH";
  if (!two && !one && m.type != "MASS") {
    err(n.line, "MEASURE TYPE '" + m.type + "' is not HEIGHT, LENGTH_X, BREADTH, DEPTH or MASS");
  }
  if (two && (m.top.empty() || m.bottom.empty()))
    err(n.line, "MEASURE " + m.type + " needs TOP and BOTTOM surfaces");
  if (one && m.surfaces.empty()) err(n.line, "MEASURE " + m.type + " needs SURFACES");
  if (!m.posture.empty() &&
      std::none_of(par.postures.begin(), par.postures.end(),
                   [&](const PostureSpec& p) { return p.name == m.posture; })) {
    err(n.line, "MEASURE POSTURE '" + m.posture + "' is not a POSTURE of this file");
  }
  for (const std::string& w : Words(n.Value("ADJUST"))) {
    const size_t dot = w.find('.');
    const int p = dot == std::string::npos ? -1 : PartIndex(w.substr(0, dot));
    const std::string dir = dot == std::string::npos ? "" : w.substr(dot + 1);
    const int k = dir == "depth" ? 0 : dir == "breadth" ? 1 : dir == "length" ? 2 : -1;
    if (p < 0 || k < 0) {
      err(n.line, "MEASURE ADJUST '" + w + "' is not PART.depth|breadth|length");
      continue;
    }
    m.adjust.emplace_back(p, k);
  }
  return m;
}

}  // namespace

std::optional<ParModel> ReadParModel(const std::string& path, Diagnostics& diag) {
  ReadOptions ro;
  ro.resolve_includes = false;
  ro.root_element = "MANIKIN_PARAMETER_MODEL";
  Diagnostics read_diag;
  const Deck d = ReadDeck(path, ro, read_diag);
  for (const Diagnostic& x : read_diag.items()) diag.Add(x);
  if (read_diag.HasErrors() || d.documents.empty() || !d.main().root()) return std::nullopt;
  const Node& root = *d.main().root();  // <MANIKIN_PARAMETER_MODEL>: the reader checked
  const int errors0 = diag.error_count();
  const ErrorAt err = [&](int line, std::string m) { diag.Error({path, line}, std::move(m)); };
  if (root.Value("VERSION") != "1") {
    err(root.line, "VERSION '" + std::string(root.Value("VERSION")) + "' is not 1");
  }
  ParModel par;
  par.path = path;
  const std::string usr(root.Value("USER_FILE"));
  if (usr.empty()) err(root.line, "USER_FILE is missing (the reference _usr.xml)");
  par.user_file =
      (std::filesystem::path(path).parent_path() / usr).string();  // an absolute USER_FILE stays
  par.model_name = std::string(root.Value("MODEL_NAME"));
  par.sex = std::string(root.Value("SEX"));
  if (par.sex != "M" && par.sex != "F") err(root.line, "SEX '" + par.sex + "' is not M or F");
  par.parts.resize(PartNames().size());
  std::vector<bool> part_seen(PartNames().size(), false);
  std::vector<const Node*> measure_nodes;
  for (const Node& n : root.children) {
    if (n.kind != NodeKind::kElement) continue;
    if (n.name == "DIMENSION") {
      ReadDimension(n, par, err);
    } else if (n.name == "PART") {
      const std::string name(n.Value("NAME"));
      const int p = PartIndex(name);
      if (p < 0) {
        err(n.line, "PART NAME '" + name + "' is not one of the 14 parts: " + PartList());
        continue;
      }
      if (part_seen[p]) err(n.line, "PART '" + name + "' is given twice");
      part_seen[p] = true;
      PartSpec& ps = par.parts[p];
      ps.name = name;
      ps.line = n.line;
      ps.bodies = Words(n.Value("BODIES"));
      const char* dirs[3] = {"DEPTH", "BREADTH", "LENGTH"};
      for (int k = 0; k < 3; ++k) {
        ps.governs[k] = Trim(n.Value(dirs[k]));
        if (!FindDimension(ps.governs[k]) || ps.governs[k] == "weight") {
          err(n.line, "PART '" + name + "' " + dirs[k] + " '" + ps.governs[k] +
                          "' is not a dimension key (docs/anthropometry.md)");
        }
      }
    } else if (n.name == "POSTURE") {
      PostureSpec ps;
      ps.name = std::string(n.Value("NAME"));
      ps.line = n.line;
      for (const Node& j : n.children) {
        if (j.kind != NodeKind::kElement) continue;
        if (j.name != "JOINT_POS") {
          err(j.line, "<" + j.name + "> in a POSTURE: only JOINT_POS is allowed");
          continue;
        }
        std::map<std::string, std::string> dofs;
        for (const Attribute& a : j.attributes) {
          if (a.name != "JOINT") dofs[a.name] = a.value;
        }
        ps.joints.emplace_back(std::string(j.Value("JOINT")), dofs);
      }
      par.postures.push_back(std::move(ps));
    } else if (n.name == "MEASURE") {
      measure_nodes.push_back(&n);
    } else if (n.name == "JOINT_PART") {
      const std::string part(n.Value("PART"));
      if (PartIndex(part) < 0)
        err(n.line, "JOINT_PART PART '" + part + "' is not a part: " + PartList());
      par.joint_part[std::string(n.Value("JOINT"))] = part;
    } else if (n.name == "GROUND") {
      par.ground_joint = std::string(n.Value("JOINT"));
      par.ground_dof = std::string(n.Value("DOF"));
      par.ground_surfaces = Words(n.Value("SURFACES"));
      par.ground_line = n.line;
      if (par.ground_dof != "D1" && par.ground_dof != "D2" && par.ground_dof != "D3") {
        err(n.line, "GROUND DOF '" + par.ground_dof + "' is not D1, D2 or D3");
      }
      if (par.ground_surfaces.empty()) err(n.line, "GROUND has no SURFACES");
    } else if (n.name != "COMMENT") {
      err(n.line, "<" + n.name + "> is not part of a parameter model (docs/file-formats.md)");
    }
  }
  for (size_t p = 0; p < part_seen.size(); ++p) {
    if (!part_seen[p]) err(root.line, "PART '" + std::string(PartNames()[p]) + "' is missing");
  }
  for (const DimensionDef& def : Dimensions()) {
    if (!par.reference.count(std::string(def.key))) {
      err(root.line, "DIMENSION '" + std::string(def.key) + "' (#" + std::to_string(def.number) +
                         ") is missing: the reference anthropometry needs all 35");
    }
  }
  for (const Node* n : measure_nodes) par.measures.push_back(ReadMeasure(*n, par, err));
  if (diag.error_count() > errors0) return std::nullopt;
  return par;
}

// ---------------------------------------------------------------- target files

std::optional<Target> ReadTargetFile(const std::string& path, Diagnostics& diag) {
  const int errors0 = diag.error_count();
  const auto rows = ReadCsvRows(path, diag);
  if (!rows) return std::nullopt;
  Target t;
  t.mode = Target::Mode::kAnthropometry;
  t.source = path;
  if (rows->empty() || (*rows)[0].cells.size() < 3 || (*rows)[0].cells[0] != "dimension" ||
      (*rows)[0].cells[1] != "value" || (*rows)[0].cells[2] != "unit") {
    diag.Error({path, rows->empty() ? 0 : (*rows)[0].line},
               rows->empty() ? std::string("the file has no header line 'dimension,value,unit'")
                             : "the header is '" + JoinCells((*rows)[0].cells) +
                                   "', expected 'dimension,value,unit[,source]'");
    return std::nullopt;
  }
  for (size_t i = 1; i < rows->size(); ++i) {
    const int line = (*rows)[i].line;
    const std::vector<std::string>& cells = (*rows)[i].cells;
    if (cells[0] == "name") {
      if (cells.size() < 2 || cells[1].empty())
        diag.Error({path, line}, "'name' needs the model's system name");
      else
        t.model_name = cells[1];
      continue;
    }
    if (cells[0] == "sex") {
      if (cells.size() < 2 || (cells[1] != "M" && cells[1] != "F"))
        diag.Error({path, line}, "'sex' needs M or F");
      else
        t.sex = cells[1];
      continue;
    }
    if (cells[0] == "age") {
      const auto v = cells.size() >= 2 ? ParseNumber(cells[1]) : std::nullopt;
      if (!v || !(*v >= 0 && *v < 120))
        diag.Error({path, line}, "'age' needs an age in years (0 .. 120)");
      else
        t.age = *v;
      continue;
    }
    if (cells[0] == "define") {
      // define,NAME,value,unit[,source]
      if (cells.size() < 4) {
        diag.Error({path, line}, "a 'define' row is 'define,NAME,value,unit[,source]'");
        continue;
      }
      const auto v = ParseNumber(cells[2]);
      const std::string& u = cells[3];
      double f = 1.0;
      if (u == "N" || u == "N*m" || u == "Nm" || u == "m" || u == "kg" || u == "s" || u == "")
        f = 1.0;
      else if (u == "kN" || u == "kN*m")
        f = 1e3;
      else if (u == "mm")
        f = 1e-3;
      else {
        diag.Error({path, line}, "define '" + cells[1] + "': unit '" + u +
                                     "' is not N, kN, N*m, kN*m, m, mm, kg or s");
        continue;
      }
      if (!v) {
        diag.Error({path, line},
                   "define '" + cells[1] + "': value '" + cells[2] + "' is not a number");
        continue;
      }
      t.defines[cells[1]] = *v * f;
      t.define_source[cells[1]] = cells.size() > 4 ? cells[4] : path;
      t.define_line[cells[1]] = line;
      continue;
    }
    const DimensionDef* def = FindDimension(cells[0]);
    if (!def) {
      diag.Error({path, line},
                 "'" + cells[0] + "' is not one of the 35 dimension keys (docs/anthropometry.md)");
      continue;
    }
    if (cells.size() < 3) {
      diag.Error({path, line}, "'" + cells[0] + "': the row needs a value and a unit");
      continue;
    }
    const auto v = ParseNumber(cells[1]);
    if (!v || !std::isfinite(*v)) {
      diag.Error({path, line}, "'" + cells[0] + "': value '" + cells[1] + "' is not a number");
      continue;
    }
    const auto si = ToSi(*v, cells[2], def->kind);
    if (!si) {
      diag.Error({path, line}, "'" + cells[0] + "': unit '" + cells[2] + "' is not " +
                                   (def->kind == DK::kMass ? "kg, g, lb or N" : "m, cm, mm or in"));
      continue;
    }
    if (t.values.count(cells[0])) diag.Error({path, line}, "'" + cells[0] + "' is given twice");
    t.values[cells[0]] = *si;
    t.origin[cells[0]] = TargetOrigin::kGiven;
    t.line[cells[0]] = line;
  }
  if (diag.error_count() > errors0) return std::nullopt;
  return t;
}

std::optional<Target> ReadFactorFile(const std::string& path, Diagnostics& diag) {
  const int errors0 = diag.error_count();
  const auto rows = ReadCsvRows(path, diag);
  if (!rows) return std::nullopt;
  Target t;
  t.mode = Target::Mode::kFactors;
  t.source = path;
  t.factors.resize(PartNames().size());
  std::vector<int> seen(PartNames().size(), 0);
  const std::vector<std::string> want = {"part", "depth", "breadth", "length", "mass"};
  if (rows->empty() || (*rows)[0].cells != want) {
    diag.Error({path, rows->empty() ? 0 : (*rows)[0].line},
               rows->empty()
                   ? std::string("the file has no header line 'part,depth,breadth,length,mass'")
                   : "the header is '" + JoinCells((*rows)[0].cells) +
                         "', expected 'part,depth,breadth,length,mass'");
    return std::nullopt;
  }
  for (size_t i = 1; i < rows->size(); ++i) {
    const int line = (*rows)[i].line;
    const std::vector<std::string>& cells = (*rows)[i].cells;
    const int p = PartIndex(cells[0]);
    if (p < 0) {
      diag.Error({path, line}, "'" + cells[0] + "' is not a body part: " + PartList());
      continue;
    }
    if (cells.size() != 5) {
      diag.Error({path, line}, "part '" + cells[0] +
                                   "' needs 4 factors (depth, breadth, length, mass), has " +
                                   std::to_string(cells.size() - 1));
      continue;
    }
    double f[4];
    bool ok = true;
    for (int k = 0; k < 4; ++k) {
      const auto v = ParseNumber(cells[k + 1]);
      if (!v || !(*v > 0) || !std::isfinite(*v)) {
        diag.Error({path, line},
                   "part '" + cells[0] + "': factor '" + cells[k + 1] + "' must be a number > 0");
        ok = false;
      } else if (*v < 0.1 || *v > 10) {
        diag.Error({path, line}, "part '" + cells[0] + "': factor " + cells[k + 1] +
                                     " is outside the plausible range 0.1 .. 10");
        ok = false;
      } else {
        f[k] = *v;
      }
    }
    if (!ok) continue;
    if (seen[p]++) diag.Error({path, line}, "part '" + cells[0] + "' is given twice");
    t.factors[p].geometry = {f[0], f[1], f[2]};
    t.factors[p].mass = f[3];
  }
  for (size_t p = 0; p < seen.size(); ++p) {
    if (!seen[p])
      diag.Error({path, 0},
                 "part '" + std::string(PartNames()[p]) + "' has no factors (all 14 are needed)");
  }
  if (diag.error_count() > errors0) return std::nullopt;
  return t;
}

// ---------------------------------------------------------------- regression

namespace {

// Stature and weight within plausible human ranges; errors at their locations (`option`
// prefixes the names: "--" for the command line).
bool PlausibleStatureAndWeight(double h, const SourceLoc& h_at, double w, const SourceLoc& w_at,
                               const std::string& option, Diagnostics& diag) {
  bool ok = true;
  if (!(h > 0.5 && h < 2.5)) {
    diag.Error(h_at, option + "stature " + FormatNumber(h) +
                         " m is outside plausible human statures (0.5 .. 2.5 m)");
    ok = false;
  }
  if (!(w > 5 && w < 250)) {
    diag.Error(w_at, option + "weight " + FormatNumber(w) +
                         " kg is outside plausible human weights (5 .. 250 kg)");
    ok = false;
  }
  return ok;
}

struct RegressionRow {
  std::string sex, key;
  double b0 = 0, b1 = 0, b2 = 0, r2 = 0, sd = 0;
  double h_min = 0, h_max = 0, w_min = 0, w_max = 0;
  double b3 = 0, age_min = 0, age_max = 0;  // the child table's age term and range
};

std::string KeyForName(std::string_view name) {
  // The regression table names dimensions as Dimensions() does, except the two shoulder
  // breadths (the table's "Shoulder Breadth" is biacromial, "Shoulder Breadth, Bideltoid"
  // the Table 5.1 meaning).
  if (name == "Shoulder Breadth") return "shoulder_breadth_biacromial";
  if (name == "Shoulder Breadth, Bideltoid") return "shoulder_breadth";
  for (const DimensionDef& d : Dimensions()) {
    if (d.name == name) return std::string(d.key);
  }
  return "";
}

std::vector<RegressionRow> ParseRegression(const char* csv_text) {
  std::vector<RegressionRow> v;
  std::istringstream in(csv_text);
  std::vector<std::string> c;
  bool header = true;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    if (Blank(l)) continue;
    if (header) {
      header = false;
      continue;
    }
    if (!SplitCsvCells(l, c).empty() || c.size() < 12) continue;
    RegressionRow r;
    r.sex = c[0] == "male" ? "M" : "F";
    r.key = KeyForName(c[1]);
    auto num = [&](int k) { return ParseNumber(c[k]).value_or(NAN); };
    r.b0 = num(2), r.b1 = num(3), r.b2 = num(4), r.r2 = num(5), r.sd = num(6);
    r.h_min = num(8), r.h_max = num(9), r.w_min = num(10), r.w_max = num(11);
    if (c.size() >= 16) r.b3 = num(13), r.age_min = num(14), r.age_max = num(15);
    if (!r.key.empty()) v.push_back(r);
  }
  return v;
}

const std::vector<RegressionRow>& RegressionRows(bool child) {
  static const std::vector<RegressionRow> adult = ParseRegression(kRegressionAdultCsv);
  static const std::vector<RegressionRow> children = ParseRegression(kRegressionChildCsv);
  return child ? children : adult;
}

}  // namespace

std::optional<Target> RegressionTarget(const RegressionInput& in, Diagnostics& diag) {
  const SourceLoc here{"regression", 0};
  if (in.sex != "M" && in.sex != "F") {
    diag.Error(here, "--sex '" + in.sex + "' is not M or F");
    return std::nullopt;
  }
  if (!PlausibleStatureAndWeight(in.stature, here, in.weight, here, "--", diag))
    return std::nullopt;
  Target t;
  t.mode = Target::Mode::kRegression;
  t.sex = in.sex;
  t.age = in.age;
  t.source = "regression " + in.sex + " " + FormatNumber(in.stature) + " m " +
             FormatNumber(in.weight) + " kg";
  t.values["stature"] = in.stature;
  t.values["weight"] = in.weight;
  t.origin["stature"] = t.origin["weight"] = TargetOrigin::kGiven;
  bool range_warned = false;
  const bool child = in.age && *in.age < 17;
  if (child) {
    t.source += " age " + FormatNumber(*in.age) + " y";
    diag.Warning(
        here,
        "age " + FormatNumber(*in.age) +
            " y: the child regression (Snyder et al. 1977) predicts only seated height, knee "
            "height, "
            "buttock-knee length, forearm-hand length and foot length; the other dimensions are "
            "estimated from stature and weight. Child targets from a regression are less reliable "
            "(seed 2.1): give the child's measured anthropometry with --anthropometry where known");
  }
  for (const RegressionRow& r : RegressionRows(child)) {
    if (r.sex != in.sex) continue;
    if (!range_warned) {
      range_warned = true;
      if (child && (*in.age < r.age_min || *in.age > r.age_max)) {
        diag.Warning(here, "age " + FormatNumber(*in.age) + " y lies outside the child data (" +
                               FormatNumber(r.age_min) + " .. " + FormatNumber(r.age_max) +
                               " y): the predicted dimensions are extrapolated");
      }
      if (in.stature < r.h_min || in.stature > r.h_max || in.weight < r.w_min ||
          in.weight > r.w_max) {
        diag.Warning(here, "stature " + FormatNumber(in.stature) + " m, weight " +
                               FormatNumber(in.weight) +
                               " kg lies outside the data the regression was fitted on (" + in.sex +
                               ": " + FormatNumber(r.h_min) + " .. " + FormatNumber(r.h_max) +
                               " m, " + FormatNumber(r.w_min) + " .. " + FormatNumber(r.w_max) +
                               " kg): the predicted dimensions are extrapolated");
      }
      const double bmi = in.weight / (in.stature * in.stature);
      if (!child && (bmi < 16 || bmi > 43)) {
        diag.Warning(here, "BMI " + FormatNumber(bmi) +
                               " kg/m^2 is outside the fitted data (about 16 .. 43)");
      }
    }
    t.values[r.key] = r.b0 + r.b1 * in.stature + r.b2 * in.weight + (child ? r.b3 * *in.age : 0.0);
    t.origin[r.key] = TargetOrigin::kRegression;
    t.residual_sd[r.key] = r.sd;
  }
  return t;
}

bool FillTarget(const ParModel& par, Target& target, Diagnostics& diag) {
  const SourceLoc loc{target.source, 0};
  // Where a given dimension is written (its row of the target file), for the messages.
  auto at = [&](const std::string& key) {
    const auto it = target.line.find(key);
    return SourceLoc{target.source, it == target.line.end() ? 0 : it->second};
  };
  if (target.mode == Target::Mode::kFactors) return true;
  const double h_ref = par.reference.at("stature"), w_ref = par.reference.at("weight");
  if (!target.values.count("stature") || !target.values.count("weight")) {
    diag.Error(
        loc,
        "the target needs at least 'stature' and 'weight' (the other dimensions can be estimated)");
    return false;
  }
  const double h = target.values.at("stature"), w = target.values.at("weight");
  if (!PlausibleStatureAndWeight(h, at("stature"), w, at("weight"), "", diag)) return false;
  bool ok = true;
  // A target of known sex takes its missing dimensions from the regression (the child one
  // below 17 years).
  if (target.mode == Target::Mode::kAnthropometry && !target.sex.empty()) {
    Diagnostics rd;
    const auto reg = RegressionTarget({target.sex, h, w, target.age}, rd);
    for (const Diagnostic& d : rd.items()) diag.Add({d.severity, loc, d.message});
    if (!reg) return false;
    for (const auto& [key, v] : reg->values) {
      if (target.values.count(key)) continue;
      target.values[key] = v;
      target.origin[key] = TargetOrigin::kRegression;
      target.residual_sd[key] = reg->residual_sd.at(key);
    }
  }
  const double r_len = h / h_ref;
  const double r_girth = std::sqrt((w / w_ref) / r_len);
  for (const DimensionDef& d : Dimensions()) {
    const std::string key(d.key);
    // What stature and weight alone give: heights and lengths with stature, breadths,
    // depths and girths with sqrt(weight / stature).
    const double estimate =
        par.reference.at(key) * (d.kind == DK::kHeight || d.kind == DK::kLength ? r_len : r_girth);
    if (!target.values.count(key)) {
      target.values[key] = estimate;
      target.origin[key] = TargetOrigin::kEstimated;
      continue;
    }
    // Plausible: no length above the stature, and within a factor of 4 of the estimate.
    const double v = target.values.at(key);
    if (d.kind != DK::kMass && (!(v > 0) || v > h || v < estimate / 4 || v > estimate * 4)) {
      diag.Error(at(key), "'" + key + "' = " + FormatNumber(v) +
                              " m is not plausible for a body of " + FormatNumber(h) + " m and " +
                              FormatNumber(w) + " kg (about " + FormatNumber(estimate) +
                              " m expected; check the unit)");
      ok = false;
    }
  }
  return ok;
}

}  // namespace manikin::scale
