// MANIKIN_ASSERT as this build has it: active in Debug and sanitizer builds (and with the
// CMake option MANIKIN_ASSERTS), compiled away otherwise. assert_enabled_test.cc forces it on.

#include "manikin/core/assert.h"

#include <gtest/gtest.h>

#include <string>
#include <string_view>

namespace manikin {
namespace {

#if defined(MANIKIN_ENABLE_ASSERTS) || !defined(NDEBUG)
constexpr bool kExpectActive = true;
#else
constexpr bool kExpectActive = false;
#endif

TEST(AssertTest, IsActiveExactlyInTheBuildsThatSaySo) {
  EXPECT_EQ(MANIKIN_ASSERT_ENABLED == 1, kExpectActive);
  // The condition is evaluated only when active; the message only when it fails.
  int conditions = 0, messages = 0;
  auto condition = [&] { return ++conditions > 0; };
  auto message = [&] { return ++messages, std::string_view("never printed"); };
  MANIKIN_ASSERT(condition(), message());
  EXPECT_EQ(conditions, kExpectActive ? 1 : 0);
  EXPECT_EQ(messages, 0);
}

TEST(AssertTest, AFalseConditionAbortsWithFileLineAndConditionWhenActive) {
  if constexpr (kExpectActive) {
    EXPECT_DEATH(
        MANIKIN_ASSERT(1 + 1 == 3, "arithmetic is broken"),
        "assert_test\\.cc:[0-9]+: internal error: MANIKIN_ASSERT\\(1 \\+ 1 == 3\\) failed: "
        "arithmetic is broken");
  } else {
    // Compiled away: a false condition is not even evaluated, so the test goes on.
    int evaluated = 0;
    MANIKIN_ASSERT(++evaluated < 0, "not evaluated in this build");
    EXPECT_EQ(evaluated, 0);
  }
}

}  // namespace
}  // namespace manikin
