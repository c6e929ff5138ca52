#include "manikin/core/jntpos.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "manikin/core/joint_types.h"
#include "manikin/core/number.h"
#include "manikin/core/text.h"
#include "output_text.h"

namespace manikin {

namespace {

constexpr std::string_view kVersionLine = "# manikin jntpos 1";
constexpr std::string_view kVersionPrefix = "# manikin jntpos ";

// The joint elements of the joint table, for "did you mean".
const std::vector<std::string>& JointTypeNames() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> v;
    for (const JointTypeInfo& j : JointTypes()) v.emplace_back(j.element);
    return v;
  }();
  return kNames;
}

// "D1 R1", or "none".
std::string DofList(const JointTypeInfo& info) {
  std::string s;
  for (std::string_view d : info.dofs) {
    if (!s.empty()) s += ' ';
    s += d;
  }
  return s.empty() ? "none" : s;
}

bool HasDof(const JointTypeInfo& info, std::string_view dof) {
  return std::find(info.dofs.begin(), info.dofs.end(), dof) != info.dofs.end();
}

bool HasBlank(std::string_view s) { return s.find_first_of(" \t\r\n") != std::string_view::npos; }

// ---------------------------------------------------------------- reading

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  ReadResult<std::vector<JntposFrame>> Read(std::string_view text) {
    const output::Lines split = output::SplitLines(text);
    const std::vector<std::string_view>& lines = split.lines;
    if (lines.empty()) {
      return Fail(1, "empty file; expected the version line '" + std::string(kVersionLine) + "'");
    }
    for (size_t i = 0; i < lines.size(); ++i) {
      line_ = static_cast<int>(i) + 1;
      const std::string_view line = lines[i];
      if (split.partial_last && i + 1 == lines.size()) {
        if (i == 0) return Fail(1, "the file ends in the version line");
        if (!Trim(line).empty()) {
          Warn(line_,
               "the last line has no end of line (the writer stopped while writing it); "
               "dropped it");
        }
        break;
      }
      if (i == 0) {
        if (!CheckVersion(line)) return std::move(result_);
        continue;
      }
      const std::string_view trimmed = Trim(line);
      if (trimmed.empty() || trimmed[0] == '#') continue;
      const std::vector<std::string_view> tokens = SplitWhitespace(trimmed);
      const bool ok = tokens[0] == "frame" ? FrameLine(tokens) : JointLine(tokens);
      if (!ok) return std::move(result_);
    }
    // A last frame with fewer joints than it declares is one the writer did not finish.
    if (open_frame_ && frame_.joints.size() < declared_) {
      Warn(frame_line_, "the last frame (time " + FormatRoundTrip(frame_.time) + ") lists " +
                            std::to_string(frame_.joints.size()) + " of its " +
                            std::to_string(declared_) +
                            " joints (the writer stopped while writing it); dropped it");
    } else if (open_frame_) {
      frames_.push_back(std::move(frame_));
    }
    result_.value = std::move(frames_);
    return std::move(result_);
  }

 private:
  bool CheckVersion(std::string_view line) {
    if (Trim(line) == kVersionLine) return true;
    if (line.substr(0, kVersionPrefix.size()) == kVersionPrefix) {
      return Error("JNTPOS format version '" + Quote(Trim(line.substr(kVersionPrefix.size()))) +
                   "' is not supported (this reader reads version 1)");
    }
    return Error("not a Manikin JNTPOS file: the first line is '" + Quote(line) + "', expected '" +
                 std::string(kVersionLine) + "'");
  }

  // `frame time=<s> joints=<n>`: closes the previous frame and opens a new one.
  bool FrameLine(const std::vector<std::string_view>& tokens) {
    if (tokens.size() != 3 || tokens[1].substr(0, 5) != "time=" ||
        tokens[2].substr(0, 7) != "joints=") {
      return Error("expected 'frame time=<s> joints=<n>', found '" + Quote(JoinTokens(tokens)) +
                   "'");
    }
    const std::string_view time_text = tokens[1].substr(5), count_text = tokens[2].substr(7);
    const std::optional<double> time = ParseRoundTrip(time_text);
    if (!time) return Error("frame time '" + Quote(time_text) + "' is not a number");
    if (!std::isfinite(*time)) return Error("frame time '" + Quote(time_text) + "' is not finite");
    const std::optional<long long> count = ParseInteger(count_text);
    if (!count || *count < 0)
      return Error("frame joints '" + Quote(count_text) + "' is not a count");
    if (open_frame_) {
      if (frame_.joints.size() < declared_) {
        return Error("truncated frame: the frame at line " + std::to_string(frame_line_) +
                     " (time " + FormatRoundTrip(frame_.time) +
                     ") declares joints=" + std::to_string(declared_) + " but lists " +
                     std::to_string(frame_.joints.size()));
      }
      frames_.push_back(std::move(frame_));
    }
    const std::optional<double> previous =
        frames_.empty() ? std::nullopt : std::optional<double>(frames_.back().time);
    if (previous && !(*time > *previous)) {
      return Error("frame time " + std::string(time_text) +
                   " is not after the previous frame's time " + FormatRoundTrip(*previous));
    }
    frame_ = JntposFrame{*time, {}};
    frame_.joints.reserve(static_cast<size_t>(std::min<long long>(*count, 100000)));
    declared_ = static_cast<size_t>(*count);
    frame_line_ = line_;
    open_frame_ = true;
    seen_.clear();
    return true;
  }

  // `<path> <type> NAME=value ...`
  bool JointLine(const std::vector<std::string_view>& tokens) {
    const std::string_view path = tokens[0];
    if (path[0] != '/') {
      return Error(
          "expected a joint line '/System/Name_jnt JOINT.TYPE D1=... R1=...' or a 'frame' "
          "line, found '" +
          Quote(JoinTokens(tokens)) + "'");
    }
    if (!open_frame_)
      return Error("joint '" + Quote(path) + "' comes before the first 'frame' line");
    if (frame_.joints.size() == declared_) {
      return Error("the frame at line " + std::to_string(frame_line_) + " declares joints=" +
                   std::to_string(declared_) + "; joint '" + Quote(path) + "' is one more");
    }
    if (tokens.size() < 2) return Error("joint '" + Quote(path) + "' has no joint type");
    const JointTypeInfo* info = FindJointType(tokens[1]);
    if (info == nullptr) {
      return Error("joint '" + Quote(path) + "': unknown joint type '" + Quote(tokens[1]) + "'" +
                   DidYouMean(tokens[1], JointTypeNames()));
    }
    if (auto [it, inserted] = seen_.emplace(std::string(path), line_); !inserted) {
      return Error("duplicate joint '" + Quote(path) + "' in the frame at line " +
                   std::to_string(frame_line_) + " (first on line " + std::to_string(it->second) +
                   ")");
    }
    JointDofs joint{std::string(path), std::string(tokens[1]), {}};
    for (size_t k = 2; k < tokens.size(); ++k) {
      const std::string_view tok = tokens[k];
      const size_t eq = tok.find('=');
      if (eq == std::string_view::npos) {
        return Error("joint '" + Quote(path) + "': expected NAME=value, found '" + Quote(tok) +
                     "'");
      }
      const std::string_view name = tok.substr(0, eq), value_text = tok.substr(eq + 1);
      if (!HasDof(*info, name)) {
        return Error("joint '" + Quote(path) + "' of type " + joint.type +
                     " has no degree of freedom '" + Quote(name) + "' (it has " + DofList(*info) +
                     ")");
      }
      for (const auto& [other, unused] : joint.dofs) {
        if (other == name) return Error("joint '" + Quote(path) + "' lists " + other + " twice");
      }
      const std::optional<double> value = ParseRoundTrip(value_text);
      if (!value) {
        return Error("joint '" + Quote(path) + "': " + std::string(name) + " value '" +
                     Quote(value_text) + "' is not a number");
      }
      if (!std::isfinite(*value)) {
        return Error("joint '" + Quote(path) + "': " + std::string(name) + " value '" +
                     Quote(value_text) + "' is not finite");
      }
      joint.dofs.emplace_back(std::string(name), *value);
    }
    if (joint.dofs.size() != info->dofs.size()) {
      std::string missing;
      for (std::string_view d : info->dofs) {
        const bool listed = std::any_of(joint.dofs.begin(), joint.dofs.end(),
                                        [&](const auto& p) { return p.first == d; });
        if (!listed) missing += (missing.empty() ? "" : " ") + std::string(d);
      }
      return Error("joint '" + Quote(path) + "' of type " + joint.type + " lacks " + missing);
    }
    frame_.joints.push_back(std::move(joint));
    return true;
  }

  static std::string JoinTokens(const std::vector<std::string_view>& tokens) {
    std::string s;
    for (std::string_view t : tokens) s += (s.empty() ? "" : " ") + std::string(t);
    return s;
  }

  // Records an error at the current line; returns false so that callers can `return Error(...)`.
  bool Error(std::string message) {
    result_.AddError({file_, line_}, std::move(message));
    return false;
  }
  void Warn(int line, std::string message) {
    result_.AddWarning({file_, line}, std::move(message));
  }
  ReadResult<std::vector<JntposFrame>> Fail(int line, std::string message) {
    line_ = line;
    Error(std::move(message));
    return std::move(result_);
  }

  std::string file_;
  ReadResult<std::vector<JntposFrame>> result_;
  std::vector<JntposFrame> frames_;  // the complete frames
  JntposFrame frame_;                // the frame being read
  bool open_frame_ = false;
  size_t declared_ = 0;  // joints= of the frame being read
  int frame_line_ = 0;
  int line_ = 0;
  std::unordered_map<std::string, int> seen_;  // joint paths of the frame being read -> line
};

}  // namespace

// ---------------------------------------------------------------- writing

JntposWriter::~JntposWriter() { Close(); }

std::string JntposWriter::Open(const std::string& path) {
  Close();
  frames_ = 0;
  last_time_ = 0;
  if (std::string error = file_.Open(path); !error.empty()) return error;
  return file_.Write(std::string(kVersionLine) + "\n", true);
}

std::string JntposWriter::Append(const JntposFrame& frame) {
  if (!file_.is_open()) throw std::logic_error("JntposWriter::Append: the writer is not open");
  auto misuse = [&](const std::string& what) {
    return std::invalid_argument("JntposWriter::Append: frame at time " +
                                 FormatRoundTrip(frame.time) + " for " + file_.path() + ": " +
                                 what);
  };
  if (!std::isfinite(frame.time)) throw misuse("the time is not finite");
  if (frames_ > 0 && !(frame.time > last_time_)) {
    throw misuse("the time is not after the previous frame's " + FormatRoundTrip(last_time_));
  }
  // Check every joint, then print the frame into one buffer.
  std::unordered_set<std::string_view> paths;
  text_.clear();
  text_ += "frame time=";
  AppendRoundTrip(text_, frame.time);
  text_ += " joints=" + std::to_string(frame.joints.size()) + "\n";
  for (const JointDofs& j : frame.joints) {
    if (j.path.empty() || j.path[0] != '/' || HasBlank(j.path)) {
      throw misuse("joint path '" + Quote(j.path) + "' is not a full path without blanks");
    }
    if (!paths.insert(j.path).second) throw misuse("joint '" + j.path + "' is listed twice");
    const JointTypeInfo* info = FindJointType(j.type);
    if (info == nullptr)
      throw misuse("joint '" + j.path + "' has unknown type '" + Quote(j.type) + "'");
    for (size_t k = 0; k < j.dofs.size(); ++k) {
      const std::string& name = j.dofs[k].first;
      if (!HasDof(*info, name)) {
        throw misuse("joint '" + j.path + "' of type " + j.type + " has no degree of freedom '" +
                     Quote(name) + "' (it has " + DofList(*info) + ")");
      }
      for (size_t m = 0; m < k; ++m) {
        if (j.dofs[m].first == name)
          throw misuse("joint '" + j.path + "' lists " + name + " twice");
      }
      if (!std::isfinite(j.dofs[k].second))
        throw misuse("joint '" + j.path + "' " + name + " is not finite");
    }
    if (j.dofs.size() != info->dofs.size()) {
      throw misuse("joint '" + j.path + "' of type " + j.type + " has " +
                   std::to_string(j.dofs.size()) + " degrees of freedom; the type has " +
                   std::to_string(info->dofs.size()) + " (" + DofList(*info) + ")");
    }
    text_ += j.path;
    text_ += ' ';
    text_ += j.type;
    for (const auto& [name, value] : j.dofs) {
      text_ += ' ';
      text_ += name;
      text_ += '=';
      AppendRoundTrip(text_, value);
    }
    text_ += '\n';
  }
  if (std::string error = file_.Write(text_, true); !error.empty()) return error;
  ++frames_;
  last_time_ = frame.time;
  return "";
}

std::string JntposWriter::Close() { return file_.Close(); }

ReadResult<std::vector<JntposFrame>> ReadJntposText(std::string_view text,
                                                    const std::string& file_name) {
  return Reader(file_name).Read(text);
}

ReadResult<std::vector<JntposFrame>> ReadJntpos(const std::string& path) {
  std::string why;
  const std::optional<std::string> text = output::ReadFile(path, why);
  if (!text) {
    ReadResult<std::vector<JntposFrame>> r;
    r.AddError({path, 0}, why);
    return r;
  }
  return ReadJntposText(*text, path);
}

const JntposFrame* FindLastFrame(const std::vector<JntposFrame>& frames) {
  return frames.empty() ? nullptr : &frames.back();
}

const JntposFrame* FindNearestFrame(const std::vector<JntposFrame>& frames, double time) {
  if (std::isnan(time)) throw std::invalid_argument("FindNearestFrame: the time is NaN");
  const JntposFrame* best = nullptr;
  for (const JntposFrame& f : frames) {
    if (best == nullptr || std::abs(f.time - time) < std::abs(best->time - time)) best = &f;
  }
  return best;
}

}  // namespace manikin
