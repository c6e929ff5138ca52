// MANIKIN_ASSERT forced on (as the CMake option MANIKIN_ASSERTS does), so that its failure
// report is tested in every build type, Release included.

#ifndef MANIKIN_ENABLE_ASSERTS
#define MANIKIN_ENABLE_ASSERTS 1
#endif
#include <gtest/gtest.h>

#include <csignal>
#include <string>

#include "manikin/core/assert.h"

namespace manikin {
namespace {

static_assert(MANIKIN_ASSERT_ENABLED == 1, "MANIKIN_ENABLE_ASSERTS turns MANIKIN_ASSERT on");

int Checked(int i, int n) {
  MANIKIN_ASSERT(i >= 0 && i < n, "index " + std::to_string(i) + " of " + std::to_string(n));
  return i;
}

TEST(AssertEnabledTest, ATrueConditionPasses) { EXPECT_EQ(Checked(2, 3), 2); }

TEST(AssertEnabledTest, AFalseConditionPrintsFileLineConditionAndMessageAndAborts) {
  // The line of the MANIKIN_ASSERT in Checked above.
  EXPECT_DEATH(Checked(3, 3),
               "assert_enabled_test\\.cc:20: internal error: MANIKIN_ASSERT\\(i >= 0 && i < n\\) "
               "failed: index 3 of 3");
}

TEST(AssertEnabledTest, AbortsRatherThanThrowing) {
  EXPECT_EXIT(Checked(-1, 3), testing::KilledBySignal(SIGABRT), "index -1 of 3");
}

}  // namespace
}  // namespace manikin
