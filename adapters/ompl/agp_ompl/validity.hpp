#pragma once
// agp's checker as OMPL's StateValidityChecker and MotionValidator.
//
// State validity = within the group's limits (only tested when the group has ball joints: SO3
// has no bounds, and OMPL keeps real coordinates inside their bounds itself) and collision-free
// by agp's checker. Motion validity (checkMotion(s1, s2)): OMPL's contract is that s1 is valid
// and s2 is not yet known, so s2 is checked as a state, then the edge by the checker's own
// is_motion_valid (its resolution, coarse to fine). The lastValid overload uses the checker's
// last_valid() when it has one (CollisionChecker does), else steps from s1 at the edge
// resolution, and reports the last valid fraction.
//
// Threads: OMPL calls the checkers from whichever thread runs a planner. CheckerPool gives each
// thread its own slot (scratch buffers, preallocated: no allocation per check) and, in
// kClonePerThread mode, its own copy of the checker, re-copied from the primary at the start of
// every query so that a changed environment is seen. The primary checker serves the thread that
// called begin_query() (the caller of OmplPlannerPeer::solve). kSerialized shares the primary
// behind a mutex. kSingleThread (RRTConnect) has no lock and asserts that only the owner calls.

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "agp/model/config_space.hpp"
#include "ompl/agp_ompl/checker_ref.hpp"
#include "ompl/agp_ompl/state_space.hpp"

namespace agp {

enum class OmplThreading : std::uint8_t {
  kSingleThread,    // one planner thread (the caller's): no lock, no copy
  kClonePerThread,  // each extra thread gets a copy of the checker (needs a copyable checker)
  kSerialized,      // extra threads share the caller's checker behind one mutex
};

// What OMPL asked, counted per thread slot, summed after the query.
struct OmplCallCounts {
  std::uint64_t state_checks = 0;   // isValid calls
  std::uint64_t motion_checks = 0;  // checkMotion calls (both overloads)
  OmplCallCounts& operator+=(const OmplCallCounts& o) {
    state_checks += o.state_checks;
    motion_checks += o.motion_checks;
    return *this;
  }
};

class CheckerPool {
 public:
  struct Slot {
    CheckerRef checker;
    OwnedChecker owned;  // the copy this slot checks with (kClonePerThread workers)
    std::vector<double> qa, qb;
    ompl::base::State* scratch = nullptr;  // for the lastValid stepping
    CheckCounts base;                      // checker counts at begin_query()
    OmplCallCounts calls;
    std::atomic<std::thread::id> owner{};
  };

  // `worker_slots`: threads other than the caller that may run concurrently (Lightning and
  // Thunder: 2). Ignored for kSingleThread.
  CheckerPool(const OmplStateMap& map, const ConfigSpace& space, CheckerRef primary,
              OmplThreading threading, int worker_slots);
  ~CheckerPool();
  CheckerPool(const CheckerPool&) = delete;
  CheckerPool& operator=(const CheckerPool&) = delete;

  // Called by the planning thread before OMPL runs: it becomes the primary's owner, worker
  // slots are released and (kClonePerThread) re-copied from the primary.
  void begin_query();
  // Checker counts and OMPL call counts accumulated since begin_query(), all slots.
  CheckCounts counts_since_begin() const;
  OmplCallCounts calls_since_begin() const;

  OmplThreading threading() const { return threading_; }
  const OmplStateMap& map() const { return map_; }
  bool limits_needed() const { return map_.has_ball_joints(); }
  bool within_limits(ConfigView q) const { return space_.within_limits(q); }

  // Runs f(slot) on this thread's slot, locking when the slot is shared.
  template <class F>
  auto with_slot(F&& f) -> decltype(f(std::declval<Slot&>())) {
    if (threading_ == OmplThreading::kSerialized) {
      std::lock_guard<std::mutex> lock(mutex_);
      return f(*slots_[0]);
    }
    const std::thread::id me = std::this_thread::get_id();
    if (me == owner_) return f(*slots_[0]);
    return f(claim(me));
  }

 private:
  Slot& claim(std::thread::id me);
  void init_slot(Slot& slot, CheckerRef checker);

  const OmplStateMap& map_;
  const ConfigSpace& space_;
  CheckerRef primary_;
  OmplThreading threading_;
  // slots_[0]: the caller's (kSerialized: everybody's, under mutex_); kClonePerThread:
  // slots_[1..] one per worker thread, each with its own checker copy.
  std::vector<std::unique_ptr<Slot>> slots_;
  std::thread::id owner_{};
  std::mutex mutex_;  // kSerialized calls; claiming a worker slot
};

class OmplValidityChecker final : public ompl::base::StateValidityChecker {
 public:
  OmplValidityChecker(const ompl::base::SpaceInformationPtr& si, CheckerPool& pool);
  bool isValid(const ompl::base::State* state) const override;

 private:
  CheckerPool& pool_;
};

class OmplMotionValidator final : public ompl::base::MotionValidator {
 public:
  // `resolution`: step of the lastValid overload, in the space metric.
  // `check_first_state`: also check s1 (OMPL's contract says it is valid; Thunder's SPARSdb
  // breaks it, see ompl_peers.cpp).
  OmplMotionValidator(const ompl::base::SpaceInformationPtr& si, CheckerPool& pool,
                      double resolution, bool check_first_state = false);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

 private:
  CheckerPool& pool_;
  double resolution_;
  bool check_first_state_;
};

}  // namespace agp
