#pragma once
// Termination condition: a wall-clock limit and an iteration budget, whichever comes first.
// Tests use iteration budgets (deterministic); benchmarks and users use time limits.

#include <chrono>
#include <cstdint>
#include <limits>

namespace agp {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;

  // time_limit_s <= 0 or infinite: no time limit; max_iterations == 0: no iteration limit.
  Deadline(double time_limit_s, std::uint64_t max_iterations)
      : start_(Clock::now()), max_iterations_(max_iterations) {
    if (time_limit_s > 0.0 && time_limit_s < 1e9) {
      end_ = start_ + std::chrono::duration_cast<Clock::duration>(
                          std::chrono::duration<double>(time_limit_s));
      has_time_limit_ = true;
    }
  }

  // True when iteration `iteration` may not run. The clock is read every 64 iterations only.
  bool expired(std::uint64_t iteration) const {
    if (max_iterations_ != 0 && iteration >= max_iterations_) return true;
    if (has_time_limit_ && (iteration & 63u) == 0 && Clock::now() >= end_) return true;
    return false;
  }

  bool time_expired() const { return has_time_limit_ && Clock::now() >= end_; }

  double elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  Clock::time_point start_;
  Clock::time_point end_{};
  bool has_time_limit_ = false;
  std::uint64_t max_iterations_ = 0;
};

}  // namespace agp
