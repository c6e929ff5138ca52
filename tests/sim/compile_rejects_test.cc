// The compile-rejection corpus: every tests/data/compile-rejects/<name>.xml is a deck that
// manikin-check accepts (no errors, no warnings) and the solver's compiler rejects, with
// <name>.expected the exact diagnostics CompileDeckFile gives (one per line,
// `file:line: kind: text`, paths relative to the corpus directory). Nothing more, nothing
// less. The corpus README lists every rejection of the compiler and its deck, or why none
// can reach it.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "manikin/core/check.h"
#include "manikin/sim/compile.h"

namespace manikin::sim {
namespace {

std::string Relative(std::string s, const std::string& dir) {
  for (size_t at; (at = s.find(dir)) != std::string::npos;) s.erase(at, dir.size());
  return s;
}

std::vector<std::string> Formatted(const Diagnostics& d, const std::string& dir) {
  std::vector<std::string> out;
  for (const Diagnostic& x : d.items()) out.push_back(Relative(FormatDiagnostic(x), dir));
  return out;
}

TEST(CompileRejectsTest, EachDeckChecksCleanAndCompilesToExactlyItsExpectedErrors) {
  const std::string dir = std::string(MANIKIN_SOURCE_DIR) + "/tests/data/compile-rejects/";
  std::vector<std::filesystem::path> decks;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".xml") decks.push_back(e.path());
  }
  std::sort(decks.begin(), decks.end());
  ASSERT_GE(decks.size(), 13u);
  for (const auto& deck : decks) {
    SCOPED_TRACE(deck.filename().string());
    std::ifstream in(std::filesystem::path(deck).replace_extension(".expected"));
    ASSERT_TRUE(in) << "missing .expected file";
    std::vector<std::string> expected;
    for (std::string line; std::getline(in, line);) {
      if (!line.empty()) expected.push_back(line);
    }
    // What manikin-check says: nothing.
    const Diagnostics checked = CheckDeckFile(deck.string(), {});
    EXPECT_EQ(Formatted(checked, dir), std::vector<std::string>{});
    // What manikin-sim's compiler says: exactly the expected lines, at least one error.
    Diagnostics diag;
    const std::optional<Model> model = CompileDeckFile(deck.string(), {}, diag);
    EXPECT_FALSE(model.has_value()) << "the compiler accepted the deck";
    EXPECT_EQ(Formatted(diag, dir), expected);
    EXPECT_TRUE(std::any_of(expected.begin(), expected.end(), [](const std::string& l) {
      return l.find(": error: ") != std::string::npos;
    })) << "a rejected deck must produce an error";
  }
}

}  // namespace
}  // namespace manikin::sim
