// The bad-deck corpus: every tests/data/bad-decks/<name>.xml comes with <name>.expected,
// the exact diagnostics the checker must produce (one per line, `file:line: kind: text`,
// with paths relative to the corpus directory). Nothing more, nothing less.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "manikin/core/check.h"
#include "test_util.h"

namespace manikin {
namespace {

TEST(BadDecksTest, EachDeckGivesExactlyItsExpectedDiagnostics) {
  const std::string dir = testing::SourceDir() + "/tests/data/bad-decks/";
  const std::vector<std::filesystem::path> decks = testing::CorpusDecks(dir);
  ASSERT_GE(decks.size(), 20u);
  for (const auto& deck : decks) {
    SCOPED_TRACE(deck.filename().string());
    const std::optional<std::vector<std::string>> expected = testing::ExpectedLines(deck);
    ASSERT_TRUE(expected) << "missing .expected file";
    EXPECT_EQ(testing::FormattedRelative(CheckDeckFile(deck.string(), {}), dir), *expected);
    EXPECT_FALSE(expected->empty()) << "a bad deck must produce a diagnostic";
  }
}

}  // namespace
}  // namespace manikin
