#pragma once
// Helpers shared by the core tests: decks written inline, checked, and their
// diagnostics compared as text (`file:line: error: message`).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "manikin/core/check.h"
#include "manikin/core/deck_reader.h"

namespace manikin::testing {

inline std::string SourceDir() { return MANIKIN_SOURCE_DIR; }

// The decks of a corpus folder (tests/data/bad-decks, tests/data/compile-rejects): its .xml
// files but the include files (*_inc.xml), sorted.
inline std::vector<std::filesystem::path> CorpusDecks(const std::string& dir) {
  std::vector<std::filesystem::path> decks;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".xml" && !name.ends_with("_inc.xml")) decks.push_back(e.path());
  }
  std::sort(decks.begin(), decks.end());
  return decks;
}

// The non-empty lines of the .expected file beside a corpus deck; nullopt when it has none.
inline std::optional<std::vector<std::string>> ExpectedLines(const std::filesystem::path& deck) {
  std::ifstream in(std::filesystem::path(deck).replace_extension(".expected"));
  if (!in) return std::nullopt;
  std::vector<std::string> expected;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) expected.push_back(line);
  }
  return expected;
}

// The diagnostics in compiler form, with the folder `dir` taken out of their paths.
inline std::vector<std::string> FormattedRelative(const Diagnostics& d, const std::string& dir) {
  std::vector<std::string> out;
  for (const Diagnostic& x : d.items()) {
    std::string s = FormatDiagnostic(x);
    for (size_t at; (at = s.find(dir)) != std::string::npos;) s.erase(at, dir.size());
    out.push_back(std::move(s));
  }
  return out;
}

// Diagnostics as formatted lines, sorted.
inline std::vector<std::string> Lines(Diagnostics d) {
  d.SortAndUnique();
  std::vector<std::string> out;
  for (const Diagnostic& x : d.items()) out.push_back(FormatDiagnostic(x));
  return out;
}

// Reads and checks an inline deck named `deck.xml`.
inline std::vector<std::string> CheckText(const std::string& text) {
  Diagnostics d;
  const Deck deck = ReadDeckFromText(text, "deck.xml", {}, d);
  CheckDeck(deck, d);
  return Lines(d);
}

// A scratch directory for files of one test, removed at the end.
class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("manikin_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string Write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
  static inline int counter_ = 0;
};

// A minimal valid deck around `system_body`: one SYSTEM.MODEL named Sys.
inline std::string Wrap(const std::string& system_body, const std::string& top = "") {
  return "<MADYMO RELEASE=\"R7.6\">\n"
         "<CONTROL_ANALYSIS.TIME TIME_END=\"0.1\" TIME_STEP=\"1e-5\"/>\n" +
         top + "<SYSTEM.MODEL ID=\"1\" NAME=\"Sys\">\n" + system_body +
         "</SYSTEM.MODEL>\n</MADYMO>\n";
}

// A body hanging from the reference space by a free joint, valid on its own.
inline std::string Body(const std::string& name, int id) {
  const std::string i = std::to_string(id);
  return "<BODY.RIGID ID=\"" + i + "\" NAME=\"" + name +
         "\" MASS=\"1\" INERTIA=\"1 1 1 0 0 0\"/>\n"
         "<JOINT.FREE ID=\"" +
         i + "\" NAME=\"" + name +
         "_jnt\"><CRDSYS_OBJECT_1.REF/>"
         "<CRDSYS_OBJECT_2.MB BODY=\"" +
         name + "\"/></JOINT.FREE>\n";
}

}  // namespace manikin::testing
