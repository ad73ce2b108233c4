// agp's checker behind OMPL's validity interfaces (see agp_ompl/validity.hpp).

#include "ompl/agp_ompl/validity.hpp"

#include <ompl/base/SpaceInformation.h>

#include <algorithm>
#include <cmath>

#include "agp/core/error.hpp"

namespace agp {

namespace ob = ompl::base;

CheckerPool::CheckerPool(const OmplStateMap& map, const ConfigSpace& space, CheckerRef primary,
                         OmplThreading threading, int worker_slots)
    : map_(map), space_(space), primary_(primary), threading_(threading) {
  AGP_DEMAND(primary_.valid(), "OMPL adapter: no checker given");
  AGP_DEMAND(threading_ != OmplThreading::kClonePerThread || primary_.clonable(),
             "OMPL adapter: per-thread checker copies need a copy-constructible checker; use "
             "OmplThreading::kSerialized");
  AGP_DEMAND(worker_slots >= 0, "OMPL adapter: worker_slots = " << worker_slots);
  // Two spares beyond the planners' threads: a worker's slot stays claimed until the next
  // query, so a thread started late in a query never finds the pool empty.
  const int n = threading_ == OmplThreading::kClonePerThread ? 1 + worker_slots + 2 : 1;
  for (int i = 0; i < n; ++i) {
    slots_.push_back(std::make_unique<Slot>());
    init_slot(*slots_.back(), primary_);
  }
  owner_ = std::this_thread::get_id();
}

CheckerPool::~CheckerPool() {
  for (auto& s : slots_) {
    if (s->scratch != nullptr) map_.space()->freeState(s->scratch);
  }
}

void CheckerPool::init_slot(Slot& slot, CheckerRef checker) {
  slot.checker = checker;
  slot.qa.assign(static_cast<std::size_t>(map_.nq()), 0.0);
  slot.qb.assign(static_cast<std::size_t>(map_.nq()), 0.0);
  slot.scratch = map_.space()->allocState();
  slot.base = checker.counts();
}

void CheckerPool::begin_query() {
  owner_ = std::this_thread::get_id();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    Slot& s = *slots_[i];
    if (i > 0) {
      s.owner.store(std::thread::id{}, std::memory_order_relaxed);
      // A fresh copy per query: the environment (and attached object) may have changed.
      s.owned = primary_.clone();
      s.checker = s.owned.ref();
    }
    s.base = s.checker.counts();
    s.calls = {};
  }
}

CheckCounts CheckerPool::counts_since_begin() const {
  CheckCounts total;
  for (const auto& s : slots_) total += s->checker.counts() - s->base;
  return total;
}

OmplCallCounts CheckerPool::calls_since_begin() const {
  OmplCallCounts total;
  for (const auto& s : slots_) total += s->calls;
  return total;
}

CheckerPool::Slot& CheckerPool::claim(std::thread::id me) {
  for (std::size_t i = 1; i < slots_.size(); ++i) {
    if (slots_[i]->owner.load(std::memory_order_acquire) == me) return *slots_[i];
  }
  AGP_ASSERT(threading_ == OmplThreading::kClonePerThread,
             "OMPL called the checker from a second thread, but this peer runs single-threaded");
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 1; i < slots_.size(); ++i) {
    std::thread::id none{};
    if (slots_[i]->owner.compare_exchange_strong(none, me, std::memory_order_acq_rel)) {
      return *slots_[i];
    }
  }
  AGP_ASSERT(false, "OMPL ran more threads than the " << slots_.size() - 1
                                                      << " checker copies of this peer");
  return *slots_[0];  // not reached
}

OmplValidityChecker::OmplValidityChecker(const ob::SpaceInformationPtr& si, CheckerPool& pool)
    : ob::StateValidityChecker(si), pool_(pool) {}

bool OmplValidityChecker::isValid(const ob::State* state) const {
  return pool_.with_slot([&](CheckerPool::Slot& s) {
    ++s.calls.state_checks;
    pool_.map().from_ompl(state, s.qa);
    if (pool_.limits_needed() && !pool_.within_limits(s.qa)) return false;
    return s.checker.is_valid(s.qa);
  });
}

OmplMotionValidator::OmplMotionValidator(const ob::SpaceInformationPtr& si, CheckerPool& pool,
                                         double resolution, bool check_first_state)
    : ob::MotionValidator(si),
      pool_(pool),
      resolution_(resolution),
      check_first_state_(check_first_state) {
  AGP_DEMAND(resolution_ > 0.0 && std::isfinite(resolution_),
             "OMPL motion validator: resolution = " << resolution_);
}

bool OmplMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  return pool_.with_slot([&](CheckerPool::Slot& s) {
    ++s.calls.motion_checks;
    pool_.map().from_ompl(s1, s.qa);
    pool_.map().from_ompl(s2, s.qb);
    if (check_first_state_) {
      if (pool_.limits_needed() && !pool_.within_limits(s.qa)) return false;
      if (!s.checker.is_valid(s.qa)) return false;
    }
    // OMPL's contract: s1 is valid, s2 is not known to be; the checker's edge test assumes both
    // endpoints valid, so s2 is checked as a state first.
    if (pool_.limits_needed() && !pool_.within_limits(s.qb)) return false;
    if (!s.checker.is_valid(s.qb)) return false;
    return s.checker.is_motion_valid(s.qa, s.qb);
  });
}

bool OmplMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                      std::pair<ob::State*, double>& last_valid) const {
  const ob::StateSpace& space = *si_->getStateSpace();
  return pool_.with_slot([&](CheckerPool::Slot& s) {
    ++s.calls.motion_checks;
    const double d = space.distance(s1, s2);
    if (!std::isfinite(d)) {
      last_valid.second = 0.0;
      if (last_valid.first != nullptr) space.copyState(last_valid.first, s1);
      return false;
    }
    // The checker's own query when it has one (its resolution, its batches); with ball joints
    // out of limits at s2 the stepping below also tests the limits.
    const bool limits = pool_.limits_needed();
    pool_.map().from_ompl(s1, s.qa);
    if (check_first_state_ &&
        ((limits && !pool_.within_limits(s.qa)) || !s.checker.is_valid(s.qa))) {
      last_valid.second = 0.0;
      if (last_valid.first != nullptr) space.copyState(last_valid.first, s1);
      return false;
    }
    if (s.checker.has_last_valid()) {
      pool_.map().from_ompl(s2, s.qb);
      if (!limits || pool_.within_limits(s.qb)) {
        double fraction = 0.0;
        if (s.checker.last_valid(s.qa, s.qb, fraction)) return true;
        last_valid.second = fraction;
        if (last_valid.first != nullptr) space.interpolate(s1, s2, fraction, last_valid.first);
        return false;
      }
    }
    // Stepping from s1 (not bisection): the answer must be the LAST valid point before the
    // first invalid one, which a coarse-to-fine order cannot give without checking every step.
    const int n = std::max(1, static_cast<int>(std::ceil(d / resolution_)));
    for (int i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      if (i < n) {
        space.interpolate(s1, s2, t, s.scratch);
        pool_.map().from_ompl(s.scratch, s.qb);
      } else {
        pool_.map().from_ompl(s2, s.qb);
      }
      const bool ok =
          (!pool_.limits_needed() || pool_.within_limits(s.qb)) && s.checker.is_valid(s.qb);
      if (!ok) {
        last_valid.second = static_cast<double>(i - 1) / n;
        if (last_valid.first != nullptr) {
          space.interpolate(s1, s2, last_valid.second, last_valid.first);
        }
        return false;
      }
    }
    return true;
  });
}

}  // namespace agp
