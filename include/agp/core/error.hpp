#pragma once
// Errors at the library's boundaries (files, settings, user-given states) throw agp::Error with a
// message that names the offending input and its value (Drake's DEMAND style). Planners never
// throw on a bad query: they return a PlanStatus. AGP_ASSERT guards internal invariants.

#include <sstream>
#include <stdexcept>
#include <string>

namespace agp {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

namespace internal {
[[noreturn]] void throw_error(const char* file, int line, const std::string& message);
[[noreturn]] void assert_failed(const char* file, int line, const char* condition,
                                const std::string& message);
}  // namespace internal

}  // namespace agp

// Throws agp::Error unless `condition` holds; `message` is a stream expression, e.g.
//   AGP_DEMAND(r > 0, "sphere radius must be positive, got " << r);
#define AGP_DEMAND(condition, message)                                   \
  do {                                                                   \
    if (!(condition)) {                                                  \
      std::ostringstream agp_demand_os_;                                 \
      agp_demand_os_ << message;                                         \
      ::agp::internal::throw_error(__FILE__, __LINE__, agp_demand_os_.str()); \
    }                                                                    \
  } while (false)

// Throws agp::Error unconditionally with a streamed message.
#define AGP_THROW(message)                                               \
  do {                                                                   \
    std::ostringstream agp_throw_os_;                                    \
    agp_throw_os_ << message;                                            \
    ::agp::internal::throw_error(__FILE__, __LINE__, agp_throw_os_.str()); \
  } while (false)

// Internal invariant: aborts with the condition and message. Kept in release builds off the
// hot path; use AGP_DEBUG_ASSERT inside inner loops.
#define AGP_ASSERT(condition, message)                                            \
  do {                                                                            \
    if (!(condition)) {                                                           \
      std::ostringstream agp_assert_os_;                                          \
      agp_assert_os_ << message;                                                  \
      ::agp::internal::assert_failed(__FILE__, __LINE__, #condition, agp_assert_os_.str()); \
    }                                                                             \
  } while (false)

#ifdef NDEBUG
#define AGP_DEBUG_ASSERT(condition, message) \
  do {                                       \
  } while (false)
#else
#define AGP_DEBUG_ASSERT(condition, message) AGP_ASSERT(condition, message)
#endif
