// Importing a JNTPOS frame into a user file's INITIAL.JOINT_POS elements (jntpos_import.h).

#include "manikin/core/jntpos_import.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "manikin/core/deck_index.h"
#include "manikin/core/deck_reader.h"
#include "manikin/core/output_file.h"
#include "manikin/core/text.h"

namespace manikin {

namespace {

// The index of the frame (JNTPOS or controller state) whose time is nearest `t`; the
// later one on a tie. `frames` is not empty.
template <typename Frame>
size_t NearestFrame(const std::vector<Frame>& frames, double t) {
  size_t k = 0;
  for (size_t i = 1; i < frames.size(); ++i) {
    if (std::abs(frames[i].time - t) <= std::abs(frames[k].time - t)) k = i;
  }
  return k;
}

struct Edit {
  size_t begin = 0, end = 0;  // byte range of the text replaced (begin == end: an insertion)
  std::string text;
};

// Where `name="value"` sits on line `line` (1-based) of `text`: the byte range of the value
// and of the whole attribute, or false.
bool FindAttribute(const std::string& text, const std::vector<size_t>& line_start, int line,
                   const std::string& name, size_t* value_begin, size_t* value_end,
                   size_t* attr_begin) {
  if (line < 1 || static_cast<size_t>(line) > line_start.size()) return false;
  const size_t from = line_start[line - 1];
  const size_t to = static_cast<size_t>(line) < line_start.size() ? line_start[line] : text.size();
  for (size_t p = text.find(name, from); p != std::string::npos && p < to;
       p = text.find(name, p + 1)) {
    if (p > from && !std::isspace(static_cast<unsigned char>(text[p - 1]))) continue;
    size_t q = p + name.size();
    while (q < to && (text[q] == ' ' || text[q] == '\t')) ++q;
    if (q >= to || text[q] != '=') continue;
    ++q;
    while (q < to && (text[q] == ' ' || text[q] == '\t')) ++q;
    if (q >= to || (text[q] != '"' && text[q] != '\'')) continue;
    const char quote = text[q];
    const size_t close = text.find(quote, q + 1);
    if (close == std::string::npos) return false;
    *attr_begin = p;
    *value_begin = q + 1;
    *value_end = close;
    return true;
  }
  return false;
}

// The deck's ranges of motion: (joint path, DOF) -> range and where it is written.
struct MotionRange {
  double lo, hi;
  std::string where;
};
using MotionRanges = std::map<std::pair<std::string, std::string>, MotionRange>;

MotionRanges RangesOfMotion(const DeckIndex& ix) {
  MotionRanges ranges;
  for (ElementIndex e : ix.ElementsNamed("RANGE_OF_MOTION")) {
    const Node& n = *ix.at(e).node;
    const ElementIndex j = ix.Resolve(e, Trim(n.Value("JOINT")), kRefJoint).element;
    const EvalResult lo = ix.EvaluateScalar(e, n.Value("MIN")),
                     hi = ix.EvaluateScalar(e, n.Value("MAX"));
    if (j == kNoElement || !lo.ok || !hi.ok) continue;  // the checker reports these
    const SourceLoc loc = ix.Loc(e);
    std::string src(n.Value("SOURCE"));
    ranges[{ix.Path(j), std::string(Trim(n.Value("DOF")))}] = {
        lo.values[0], hi.values[0], FormatLoc(loc) + (src.empty() ? "" : ", " + src)};
  }
  return ranges;
}

// What one import works on and collects: the user file's text and index, the edits to it,
// the result and whether an edit could not be placed.
struct Import {
  const std::string& deck_path;
  const std::string& text;
  const DeckIndex& ix;
  Diagnostics& diag;
  std::vector<size_t> line_start;  // byte offset of each line
  JntposImport result;
  std::vector<Edit> edits;
  std::set<std::string> positioned;  // joint paths with an INITIAL.JOINT_POS
  bool failed = false;

  bool Find(int line, const std::string& name, size_t* vb, size_t* ve, size_t* ab) const {
    return FindAttribute(text, line_start, line, name, vb, ve, ab);
  }
};

// Whether INITIAL.JOINT_POS `n` gives a D or R that the joint's frame `jd` lacks (each is
// recorded as differing).
bool HasForeignDofs(const Node& n, const JointDofs& jd, const std::string& path,
                    JntposImport& result) {
  bool differs = false;
  for (const Attribute& a : n.attributes) {
    if (a.name.size() == 2 && (a.name[0] == 'D' || a.name[0] == 'R') && a.name[1] >= '1' &&
        a.name[1] <= '3' && std::none_of(jd.dofs.begin(), jd.dofs.end(), [&](const auto& d) {
          return d.first == a.name;
        })) {
      result.dof_differs.push_back(path + ": the element has " + a.name +
                                   ", the joint's frame in the JNTPOS file has not");
      differs = true;
    }
  }
  return differs;
}

// The edits of INITIAL.JOINT_POS `e` for the joint's frame `jd`: each value written is
// replaced, the ones missing are added after the last attribute in the element's layout.
void EditJointPosition(Import& im, ElementIndex e, const JointDofs& jd, const std::string& path,
                       const MotionRanges& ranges) {
  const Node& n = *im.ix.at(e).node;
  const std::string& text = im.text;
  const Attribute& last = n.attributes.back();
  size_t last_vb = 0, last_ve = 0, last_ab = 0;
  if (!im.Find(last.line, last.name, &last_vb, &last_ve, &last_ab)) {
    im.diag.Error({im.deck_path, last.line},
                  "cannot find attribute " + last.name + " on its line to write after it");
    im.failed = true;
    return;
  }
  // The layout of the element: one attribute per line (insert on a new line, indented
  // like the last attribute) or several on a line (insert after the last one).
  const size_t line_begin = im.line_start[last.line - 1];
  const bool own_line = text.find_first_not_of(" \t", line_begin) == last_ab;
  const std::string indent = text.substr(line_begin, last_ab - line_begin);
  const size_t nl = text.find('\n', last_ab);
  const std::string eol = nl != std::string::npos && nl > 0 && text[nl - 1] == '\r' ? "\r\n" : "\n";
  std::string added;
  for (const auto& [dof, value] : jd.dofs) {
    const std::string v = FormatRoundTrip(value);
    if (const auto r = ranges.find({path, dof});
        r != ranges.end() && (value < r->second.lo || value > r->second.hi)) {
      im.result.outside_range.push_back(
          path + " " + dof + " = " + v + " is outside its range of motion [" +
          FormatRoundTrip(r->second.lo) + ", " + FormatRoundTrip(r->second.hi) + "] (" +
          r->second.where + ")");
    }
    if (const Attribute* a = n.FindAttribute(dof)) {
      size_t vb = 0, ve = 0, ab = 0;
      if (!im.Find(a->line, dof, &vb, &ve, &ab)) {
        im.diag.Error({im.deck_path, a->line},
                      "cannot find attribute " + dof + " on its line to replace its value");
        im.failed = true;
        continue;
      }
      im.edits.push_back({vb, ve, v});
    } else {
      added += own_line ? eol + indent + dof + "=\"" + v + "\"" : " " + dof + "=\"" + v + "\"";
    }
  }
  if (!added.empty()) im.edits.push_back({last_ve + 1, last_ve + 1, added});
  ++im.result.updated;
}

// Every INITIAL.JOINT_POS of the user file from the frame's joints.
void EditJointPositions(Import& im, const JntposFrame& frame) {
  std::map<std::string, const JointDofs*> by_path;
  for (const JointDofs& j : frame.joints) by_path[j.path] = &j;
  const MotionRanges ranges = RangesOfMotion(im.ix);
  const DeckIndex& ix = im.ix;
  for (ElementIndex e : ix.ElementsNamed("INITIAL.JOINT_POS")) {
    if (ix.at(e).document != 0) continue;  // only the user file is written
    const Node& n = *ix.at(e).node;
    const Attribute* joint_attr = n.FindAttribute("JOINT");
    if (!joint_attr) continue;
    const ElementIndex j =
        ix.Resolve(e, ix.SubstituteText(e, joint_attr->value, nullptr), kRefJoint).element;
    if (j == kNoElement) {
      im.result.missing.push_back(std::string(Trim(joint_attr->value)) + " (does not resolve in " +
                                  im.deck_path + ")");
      continue;
    }
    const std::string path = ix.Path(j);
    im.positioned.insert(path);
    const auto it = by_path.find(path);
    if (it == by_path.end()) {
      im.result.missing.push_back(path);
      continue;
    }
    const JointDofs& jd = *it->second;
    if (jd.type != ix.at(j).node->name) {
      im.result.dof_differs.push_back(path + " is " + ix.at(j).node->name + " in the deck, " +
                                      jd.type + " in the JNTPOS file");
      continue;
    }
    if (HasForeignDofs(n, jd, path, im.result)) continue;
    EditJointPosition(im, e, jd, path, ranges);
  }
}

// Controller states into SIGNAL.CONSTANT VALUE, from the control frame nearest `time`.
// False when the control file has no frame.
bool EditControlSignals(Import& im, const std::vector<ControlFrame>& cf,
                        const std::string& control_file, double time) {
  if (cf.empty()) {
    im.diag.Error({control_file, 0}, "the control file has no complete frame to import");
    return false;
  }
  const size_t c = NearestFrame(cf, time);
  im.result.control_time = cf[c].time;
  std::map<std::string, double> levels(cf[c].signals.begin(), cf[c].signals.end());
  std::set<std::string> used;
  for (ElementIndex e : im.ix.ElementsNamed("SIGNAL.CONSTANT")) {
    if (im.ix.at(e).document != 0) continue;
    const std::string path = im.ix.Path(e);
    const auto it = levels.find(path);
    if (it == levels.end()) {
      im.result.control_missing.push_back(path);
      continue;
    }
    used.insert(path);
    const Attribute* a = im.ix.at(e).node->FindAttribute("VALUE");
    size_t vb = 0, ve = 0, ab = 0;
    if (!a || !im.Find(a->line, "VALUE", &vb, &ve, &ab)) {
      im.diag.Error(im.ix.Loc(e),
                    "cannot find the VALUE of SIGNAL.CONSTANT '" + path + "' on its line");
      im.failed = true;
      continue;
    }
    im.edits.push_back({vb, ve, FormatRoundTrip(it->second)});
    ++im.result.control_updated;
  }
  for (const auto& [path, v] : cf[c].signals) {
    if (!used.count(path)) im.result.control_unused.push_back(path);
  }
  return true;
}

}  // namespace

std::optional<JntposImport> ImportJointPositions(const std::string& deck_path,
                                                 const std::vector<JntposFrame>& frames,
                                                 const JntposImportOptions& options,
                                                 Diagnostics& diag) {
  if (frames.empty()) {
    diag.Error({deck_path, 0}, "the JNTPOS file has no complete frame to import");
    return std::nullopt;
  }
  // The frame: the last, or the one nearest the time asked for.
  const JntposFrame& frame =
      frames[options.time ? NearestFrame(frames, *options.time) : frames.size() - 1];
  std::ifstream in(deck_path, std::ios::binary);
  if (!in) {
    diag.Error({deck_path, 0}, "cannot open the user file");
    return std::nullopt;
  }
  std::ostringstream raw;
  raw << in.rdbuf();
  const std::string text = raw.str();
  ReadOptions ro;
  ro.include_dirs = options.include_dirs;
  const int errors_before = diag.error_count();
  const Deck deck = ReadDeckFromText(text, deck_path, ro, diag);
  if (diag.error_count() > errors_before) return std::nullopt;
  const DeckIndex ix(deck, diag);

  Import im{deck_path, text, ix, diag};
  im.line_start = {0};
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') im.line_start.push_back(i + 1);
  }
  im.result.frame_time = frame.time;
  EditJointPositions(im, frame);
  if (options.control &&
      !EditControlSignals(im, *options.control, options.control_file, frame.time)) {
    return std::nullopt;
  }
  if (im.failed) return std::nullopt;
  for (const JointDofs& j : frame.joints) {
    if (!im.positioned.count(j.path) && !j.dofs.empty()) im.result.not_positioned.push_back(j.path);
  }
  // Apply the edits from the end, so that earlier offsets stay valid.
  std::sort(im.edits.begin(), im.edits.end(),
            [](const Edit& a, const Edit& b) { return a.begin > b.begin; });
  im.result.text = text;
  for (const Edit& ed : im.edits) im.result.text.replace(ed.begin, ed.end - ed.begin, ed.text);
  return std::move(im.result);
}

}  // namespace manikin
