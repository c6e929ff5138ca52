// Robustness: the reader and the checker on thousands of damaged decks (bytes flipped,
// cut, duplicated, markup characters inserted). Every run must end with diagnostics or
// none — never a crash, a hang or a sanitizer finding (this test also runs under ASan and
// UBSan in `make test`). The generator is seeded, so a failure reproduces.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "manikin/core/check.h"
#include "test_util.h"

namespace manikin {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Mutate(std::string s, std::mt19937& rng) {
  static const std::string kPieces[] = {"<",
                                        ">",
                                        "\"",
                                        "/>",
                                        "</",
                                        "&",
                                        "#",
                                        "#x",
                                        "(",
                                        ")",
                                        "1e999",
                                        "-",
                                        "|",
                                        "]]>",
                                        "<![CDATA[",
                                        "\n",
                                        "\xff",
                                        "\xc3",
                                        std::string(1, '\0'),
                                        "..",
                                        "/",
                                        "NAN",
                                        "*",
                                        "^"};
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < edits && !s.empty(); ++k) {
    const size_t at = rng() % s.size();
    switch (rng() % 5) {
      case 0:
        s[at] = static_cast<char>(rng() % 256);
        break;
      case 1:
        s.resize(at);
        break;
      case 2:
        s.insert(at, kPieces[rng() % std::size(kPieces)]);
        break;
      case 3:
        s.erase(at, 1 + rng() % 20);
        break;
      case 4:
        s.insert(at, s.substr(rng() % s.size(), rng() % 200));
        break;
    }
  }
  return s;
}

TEST(MutationTest, DamagedDecksNeverCrash) {
  const std::string dir = testing::SourceDir() + "/models/";
  const std::string deck = ReadAll(dir + "e_double_pendulum.xml");
  const std::string inc = ReadAll(dir + "e_double_pendulum_inc.xml");
  ASSERT_FALSE(deck.empty());
  std::mt19937 rng(20261212);
  testing::TempDir tmp;
  int with_errors = 0;
  const int kRuns = 1500;
  for (int i = 0; i < kRuns; ++i) {
    // Damage the deck, its include, or both.
    const int which = static_cast<int>(rng() % 3);
    tmp.Write("e_double_pendulum_inc.xml", which == 0 ? inc : Mutate(inc, rng));
    const std::string text = which == 1 ? deck : Mutate(deck, rng);
    Diagnostics d;
    const Deck parsed = ReadDeckFromText(text, tmp.path() + "/deck.xml", {}, d);
    CheckDeck(parsed, d);
    with_errors += d.HasErrors();
    for (const Diagnostic& x : d.items()) ASSERT_FALSE(x.message.empty());
  }
  // Most damage is noticed (some edits land in comments and are harmless).
  EXPECT_GT(with_errors, kRuns / 2);
}

}  // namespace
}  // namespace manikin
