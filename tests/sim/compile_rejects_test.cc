// The compile-rejection corpus: every tests/data/compile-rejects/<name>.xml is a deck that
// the checks of the deck language accept (CheckDeckFile: no errors, no warnings) and the
// solver's compile step rejects (manikin-check runs both, so it reports these errors as
// manikin-sim does: tests/tools/check_sim_agree_test.sh), with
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

#include "../core/test_util.h"
#include "manikin/core/check.h"
#include "manikin/sim/compile.h"

namespace manikin::sim {
namespace {

using testing::FormattedRelative;

TEST(CompileRejectsTest, EachDeckChecksCleanAndCompilesToExactlyItsExpectedErrors) {
  const std::string dir = std::string(MANIKIN_SOURCE_DIR) + "/tests/data/compile-rejects/";
  const std::vector<std::filesystem::path> decks = testing::CorpusDecks(dir);
  ASSERT_GE(decks.size(), 13u);
  for (const auto& deck : decks) {
    SCOPED_TRACE(deck.filename().string());
    const std::optional<std::vector<std::string>> expected = testing::ExpectedLines(deck);
    ASSERT_TRUE(expected) << "missing .expected file";
    // What the checks of the deck language say: nothing.
    EXPECT_EQ(FormattedRelative(CheckDeckFile(deck.string(), {}), dir), std::vector<std::string>{});
    // What manikin-sim's compiler says: exactly the expected lines, at least one error.
    Diagnostics diag;
    const std::optional<Model> model = CompileDeckFile(deck.string(), {}, diag);
    EXPECT_FALSE(model.has_value()) << "the compiler accepted the deck";
    EXPECT_EQ(FormattedRelative(diag, dir), *expected);
    EXPECT_TRUE(std::any_of(expected->begin(), expected->end(), [](const std::string& l) {
      return l.find(": error: ") != std::string::npos;
    })) << "a rejected deck must produce an error";
  }
}

}  // namespace
}  // namespace manikin::sim
