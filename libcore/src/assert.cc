#include "manikin/core/assert.h"

#include <cstdio>
#include <cstdlib>

namespace manikin::internal {

void AssertionFailed(const char* condition, std::string_view message, const char* file, int line) {
  // One fprintf and a flush, so that the line is whole on stderr before the abort.
  std::fprintf(stderr, "%s:%d: internal error: MANIKIN_ASSERT(%s) failed: %.*s\n", file, line,
               condition, static_cast<int>(message.size()), message.data());
  std::fflush(stderr);
  std::abort();
}

}  // namespace manikin::internal
