// Every deck under models/ is a test (STYLE.md §15): each user deck checks with no error
// and no warning.

#include <gtest/gtest.h>

#include <filesystem>

#include "manikin/core/check.h"
#include "test_util.h"

namespace manikin {
namespace {

TEST(ModelsTest, EveryUserDeckChecksClean) {
  int decks = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(testing::SourceDir() + "/models")) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".xml" || name.ends_with("_inc.xml")) continue;
    const Diagnostics d = CheckDeckFile(entry.path().string(), {});
    for (const Diagnostic& x : d.items()) ADD_FAILURE() << FormatDiagnostic(x);
    ++decks;
  }
  EXPECT_GT(decks, 0);
}

}  // namespace
}  // namespace manikin
