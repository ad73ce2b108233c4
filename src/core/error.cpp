#include "agp/core/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace agp::internal {

void throw_error(const char* /*file*/, int /*line*/, const std::string& message) {
  // The message is for users: it names the input, not our source line.
  throw Error(message);
}

void assert_failed(const char* file, int line, const char* condition, const std::string& message) {
  std::fprintf(stderr, "agp internal error at %s:%d: assertion '%s' failed: %s\n", file, line,
               condition, message.c_str());
  std::abort();
}

}  // namespace agp::internal
