// Reading controller-state files (control_file.h).

#include "manikin/core/control_file.h"

#include <cmath>
#include <set>

#include "manikin/core/number.h"
#include "manikin/core/text.h"
#include "output_text.h"

namespace manikin {

ReadResult<std::vector<ControlFrame>> ReadControlText(std::string_view text,
                                                      const std::string& file_name) {
  ReadResult<std::vector<ControlFrame>> r;
  std::vector<ControlFrame> frames;
  ControlFrame frame;
  bool open = false;
  size_t declared = 0;
  int frame_line = 0;
  std::set<std::string> seen;
  int line = 0;
  size_t pos = 0;
  bool version = false;
  auto fail = [&](std::string m) {
    r.AddError({file_name, line}, std::move(m));
    return r;
  };
  auto close = [&]() {
    frames.push_back(std::move(frame));
    frame = {};
    open = false;
  };
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    const bool complete = end != std::string_view::npos;
    if (!complete) end = text.size();
    std::string_view l = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    if (!complete && !l.empty()) {
      r.AddWarning({file_name, line}, "the last line is unfinished and was dropped");
      break;
    }
    const std::string_view t = Trim(l);
    if (!version) {
      if (t != "# manikin control 1")
        return fail("the first line is '" + Quote(t) + "', expected '# manikin control 1'");
      version = true;
      continue;
    }
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string_view> w = SplitWhitespace(t);
    if (w[0] == "frame") {
      if (open && frame.signals.size() != declared) {
        line = frame_line;
        return fail("the frame declares signals=" + std::to_string(declared) + " but lists " +
                    std::to_string(frame.signals.size()));
      }
      if (open) close();
      if (w.size() != 3 || w[1].substr(0, 5) != "time=" || w[2].substr(0, 8) != "signals=") {
        return fail("expected 'frame time=T signals=N', found '" + Quote(t) + "'");
      }
      const auto time = ParseNumber(w[1].substr(5));
      const auto n = ParseInteger(w[2].substr(8));
      if (!time || !std::isfinite(*time))
        return fail("time '" + Quote(w[1].substr(5)) + "' is not a number");
      if (!n || *n < 0) return fail("signals '" + Quote(w[2].substr(8)) + "' is not a count");
      if (!frames.empty() && !(*time > frames.back().time))
        return fail("time " + std::string(w[1].substr(5)) + " is not after the previous frame's");
      frame.time = *time;
      declared = static_cast<size_t>(*n);
      frame_line = line;
      open = true;
      seen.clear();
      continue;
    }
    if (!open) return fail("a signal line before the first 'frame' line");
    if (w.size() != 2 || w[0][0] != '/')
      return fail("expected '/System/.../Signal VALUE', found '" + Quote(t) + "'");
    const auto v = ParseNumber(w[1]);
    if (!v || !std::isfinite(*v))
      return fail("signal '" + std::string(w[0]) + "': value '" + Quote(w[1]) +
                  "' is not a number");
    if (!seen.insert(std::string(w[0])).second)
      return fail("signal '" + std::string(w[0]) + "' is listed twice in the frame");
    frame.signals.emplace_back(std::string(w[0]), *v);
  }
  if (!version) {
    line = 0;
    return fail("the file is empty");
  }
  if (open) {
    if (frame.signals.size() == declared) {
      close();
    } else {
      r.AddWarning({file_name, frame_line},
                   "the last frame is unfinished (" + std::to_string(frame.signals.size()) +
                       " of " + std::to_string(declared) + " signals) and was dropped");
    }
  }
  r.value = std::move(frames);
  return r;
}

ReadResult<std::vector<ControlFrame>> ReadControlFile(const std::string& path) {
  std::string why;
  const std::optional<std::string> text = output::ReadFile(path, why);
  if (!text) {
    ReadResult<std::vector<ControlFrame>> r;
    r.AddError({path, 0}, why);
    return r;
  }
  return ReadControlText(*text, path);
}

}  // namespace manikin
