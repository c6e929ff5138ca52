#pragma once
// MANIKIN_ASSERT: the check of a broken internal invariant (STYLE.md §7; docs/architecture.md,
// "Errors and exceptions").
//
// An invariant is something the code itself guarantees, never something a user wrote: bad
// user input is a Diagnostic, API misuse an exception naming the function and its values.
// When the condition is false the assert prints the C++ file and line, the condition and the
// message on stderr and aborts:
//
//   libcore/src/deck_index.cc:212: internal error: MANIKIN_ASSERT(e < n) failed: element 7 of 5
//
// It is active when NDEBUG is not defined (Debug builds, hence the sanitizer build of
// `make test`) or when MANIKIN_ENABLE_ASSERTS is defined (the CMake option MANIKIN_ASSERTS
// defines it for every target that links manikin::core; MANIKIN_SANITIZE turns it on too).
// Otherwise neither the condition nor the message is evaluated; both are still compiled, so
// that an assert cannot rot in Release.

#include <string_view>

#if defined(MANIKIN_ENABLE_ASSERTS) || !defined(NDEBUG)
#define MANIKIN_ASSERT_ENABLED 1
#else
#define MANIKIN_ASSERT_ENABLED 0
#endif

namespace manikin::internal {

// Prints `file:line: internal error: MANIKIN_ASSERT(condition) failed: message` on stderr and
// calls std::abort(). Called only by MANIKIN_ASSERT.
[[noreturn]] void AssertionFailed(const char* condition, std::string_view message, const char* file,
                                  int line);

}  // namespace manikin::internal

#if MANIKIN_ASSERT_ENABLED
// Aborts with the file, line, condition and message when `condition` is false. The message
// (anything that converts to std::string_view) is evaluated only then.
#define MANIKIN_ASSERT(condition, message)                                             \
  do {                                                                                 \
    if (!(condition)) [[unlikely]]                                                     \
      ::manikin::internal::AssertionFailed(#condition, (message), __FILE__, __LINE__); \
  } while (false)
#else
// Compiled but not evaluated (sizeof of an unevaluated operand).
#define MANIKIN_ASSERT(condition, message) \
  do {                                     \
    (void)sizeof(!(condition));            \
    (void)sizeof(message);                 \
  } while (false)
#endif
