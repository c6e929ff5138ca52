#include "xml_scan.h"

#include <vector>

namespace manikin {

namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool IsNameStart(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == ':' ||
         static_cast<unsigned char>(c) >= 0x80;
}
bool IsNameChar(char c) { return IsNameStart(c) || (c >= '0' && c <= '9') || c == '.' || c == '-'; }

class Scanner {
 public:
  explicit Scanner(std::string_view s) : s_(s) {}

  XmlScanError Run() {
    while (pos_ < s_.size() && !err_.found) {
      if (s_[pos_] == '<') {
        Markup();
      } else if (s_[pos_] == '&') {
        Entity();
      } else {
        if (open_.empty() && !IsSpace(s_[pos_])) {
          Fail(pos_, seen_root_ ? "text after the end of the root element"
                                : "text before the first element");
          break;
        }
        ++pos_;
      }
    }
    if (!err_.found && !open_.empty()) {
      const Open& o = open_.back();
      Fail(s_.size(), "element <" + o.name + "> opened at line " + std::to_string(o.line) +
                          " is never closed: the file looks truncated");
    }
    if (!err_.found && !seen_root_) Fail(s_.size(), "no root element");
    return err_;
  }

 private:
  struct Open {
    std::string name;
    int line;
  };

  void Fail(size_t at, std::string message) {
    if (err_.found) return;
    err_.found = true;
    err_.line = 1;
    size_t line_start = 0;
    for (size_t i = 0; i < at && i < s_.size(); ++i) {
      if (s_[i] == '\n') {
        ++err_.line;
        line_start = i + 1;
      }
    }
    err_.column = static_cast<int>(at - line_start) + 1;
    err_.message = std::move(message);
  }

  // Line of a position; positions asked for only grow, so the count is carried forward
  // and the whole scan stays linear in the file size.
  int LineAt(size_t at) {
    for (; line_pos_ < at && line_pos_ < s_.size(); ++line_pos_) line_ += s_[line_pos_] == '\n';
    return line_;
  }

  bool StartsWith(std::string_view p) const { return s_.substr(pos_, p.size()) == p; }

  // Skips to just after `end`; fails with `what` when the file ends first.
  void SkipPast(std::string_view end, size_t from, const std::string& what) {
    const size_t k = s_.find(end, pos_);
    if (k == std::string_view::npos) {
      Fail(from, what + " starting here is never closed with '" + std::string(end) +
                     "': the file looks truncated");
      pos_ = s_.size();
      return;
    }
    pos_ = k + end.size();
  }

  void Entity() {
    const size_t at = pos_;
    size_t k = pos_ + 1;
    while (k < s_.size() && k - pos_ < 12 && s_[k] != ';' && !IsSpace(s_[k]) && s_[k] != '<') ++k;
    if (k >= s_.size() || s_[k] != ';') {
      Fail(at, "'&' must start an entity such as &amp; (write &amp; for a literal '&')");
      return;
    }
    pos_ = k + 1;
  }

  std::string Name() {
    const size_t b = pos_;
    if (pos_ < s_.size() && IsNameStart(s_[pos_])) {
      while (pos_ < s_.size() && IsNameChar(s_[pos_])) ++pos_;
    }
    return std::string(s_.substr(b, pos_ - b));
  }

  void SkipSpace() {
    while (pos_ < s_.size() && IsSpace(s_[pos_])) ++pos_;
  }

  void Markup() {
    const size_t at = pos_;
    if (StartsWith("<!--")) return SkipPast("-->", at, "comment");
    if (StartsWith("<![CDATA[")) {
      if (open_.empty()) return Fail(at, "CDATA outside the root element");
      return SkipPast("]]>", at, "CDATA section");
    }
    if (StartsWith("<?")) return SkipPast("?>", at, "processing instruction");
    if (StartsWith("<!")) return SkipPast(">", at, "declaration");
    if (StartsWith("</")) {
      pos_ += 2;
      const std::string name = Name();
      SkipSpace();
      if (pos_ >= s_.size() || s_[pos_] != '>') {
        return Fail(pos_, "expected '>' to end the closing tag </" + name + ">");
      }
      ++pos_;
      if (open_.empty()) return Fail(at, "closing tag </" + name + "> without an open element");
      if (open_.back().name != name) {
        return Fail(at, "closing tag </" + name + "> does not match <" + open_.back().name +
                            "> opened at line " + std::to_string(open_.back().line));
      }
      open_.pop_back();
      return;
    }
    // Start tag.
    ++pos_;
    const std::string name = Name();
    if (name.empty()) return Fail(pos_, "'<' must start an element name (write &lt; for '<')");
    if (open_.empty() && seen_root_) return Fail(at, "a second root element <" + name + ">");
    std::vector<std::string> seen;
    for (;;) {
      const size_t before = pos_;
      SkipSpace();
      if (pos_ >= s_.size()) {
        return Fail(at,
                    "start tag <" + name + "> is never closed with '>': the file looks truncated");
      }
      const char c = s_[pos_];
      if (c == '/' || c == '>') {
        const bool empty = c == '/';
        if (empty && (pos_ + 1 >= s_.size() || s_[pos_ + 1] != '>')) {
          return Fail(pos_, "expected '/>' to end <" + name + ">");
        }
        pos_ += empty ? 2 : 1;
        seen_root_ = true;
        if (!empty) open_.push_back({name, LineAt(at)});
        return;
      }
      if (pos_ == before)
        return Fail(pos_, "expected white space before the next attribute of <" + name + ">");
      const size_t attr_at = pos_;
      const std::string attr = Name();
      if (attr.empty()) {
        return Fail(pos_, std::string("unexpected '") + c + "' in the start tag <" + name + ">");
      }
      for (const std::string& a : seen) {
        if (a == attr) return Fail(attr_at, "attribute " + attr + " given twice in <" + name + ">");
      }
      seen.push_back(attr);
      SkipSpace();
      if (pos_ >= s_.size()) {
        return Fail(at,
                    "start tag <" + name + "> is never closed with '>': the file looks truncated");
      }
      if (s_[pos_] != '=') {
        return Fail(pos_, "expected '=' after attribute name " + attr);
      }
      ++pos_;
      SkipSpace();
      if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\'')) {
        return Fail(pos_, "the value of attribute " + attr + " must be in quotes");
      }
      const char q = s_[pos_];
      const size_t value_at = pos_;
      ++pos_;
      while (pos_ < s_.size() && s_[pos_] != q) {
        if (s_[pos_] == '<')
          return Fail(pos_, "'<' inside the value of attribute " + attr + " (write &lt;)");
        if (s_[pos_] == '&') {
          Entity();
          if (err_.found) return;
          continue;
        }
        ++pos_;
      }
      if (pos_ >= s_.size()) {
        return Fail(value_at, "the value of attribute " + attr + " is never closed with " + q +
                                  ": the file looks truncated");
      }
      ++pos_;
    }
  }

  std::string_view s_;
  size_t pos_ = 0;
  bool seen_root_ = false;
  std::vector<Open> open_;
  XmlScanError err_;
  size_t line_pos_ = 0;
  int line_ = 1;
};

}  // namespace

XmlScanError ScanXmlForError(std::string_view text) { return Scanner(text).Run(); }

}  // namespace manikin
