#pragma once
// A non-owning, type-erased reference to one of agp's validity checkers (agp::CollisionChecker
// or any type with the same query shape), so that the OMPL adapter wraps the SAME checker the
// agp planners use: no second collision model. OMPL already makes a virtual call per state, so
// one indirect call here costs nothing measurable next to it; agp's own planners keep using the
// checker through templates.
//
// The checker is not thread-safe. Lightning and Thunder run two planners in two threads
// (ompl::tools::ParallelPlan); for them the adapter clones the checker once per worker thread
// when the checker type is copyable (see validity.hpp), otherwise it serialises the calls.

#include <concepts>
#include <cstdint>
#include <memory>
#include <type_traits>

#include "agp/core/types.hpp"

namespace agp {

// The checker's cost counters, read through the checker's counters() (collision helper's
// CollisionCounters: config_checks, motion_checks, motion_configs). Missing fields read 0.
struct CheckCounts {
  std::uint64_t config_checks = 0;   // single configurations checked (is_valid)
  std::uint64_t motion_checks = 0;   // edges checked (is_motion_valid)
  std::uint64_t motion_configs = 0;  // configurations checked inside edges
  // Machine-independent cost: every configuration the checker looked at.
  std::uint64_t collision_checks() const { return config_checks + motion_configs; }
  CheckCounts operator-(const CheckCounts& o) const {
    return {config_checks - o.config_checks, motion_checks - o.motion_checks,
            motion_configs - o.motion_configs};
  }
  CheckCounts& operator+=(const CheckCounts& o) {
    config_checks += o.config_checks;
    motion_checks += o.motion_checks;
    motion_configs += o.motion_configs;
    return *this;
  }
};

// What the adapter needs of a checker: state and edge queries on GROUP configurations and a
// counters() snapshot with at least config_checks.
template <class C>
concept OmplCheckable = requires(C& c, const C& cc, ConfigView q) {
  { c.is_valid(q) } -> std::convertible_to<bool>;
  { c.is_motion_valid(q, q) } -> std::convertible_to<bool>;
  { cc.counters().config_checks } -> std::convertible_to<std::uint64_t>;
};

class OwnedChecker;

class CheckerRef {
 public:
  CheckerRef() = default;

  template <OmplCheckable C>
  requires(!std::same_as<std::remove_cvref_t<C>, CheckerRef>) explicit CheckerRef(C& checker)
      : object_(&checker), table_(&table_for<C>) {}

  bool valid() const { return object_ != nullptr; }
  bool is_valid(ConfigView q) const { return table_->is_valid(object_, q); }
  bool is_motion_valid(ConfigView a, ConfigView b) const {
    return table_->is_motion_valid(object_, a, b);
  }
  CheckCounts counts() const { return table_->counts(object_); }
  // The checker's own "how far is the edge valid" query (CollisionChecker::last_valid: checks
  // t = i/n, i = 1..n, b included, in order), if it has one.
  bool has_last_valid() const { return table_->last_valid != nullptr; }
  // Returns whether the whole edge (b included) is valid; `fraction` = the largest checked t
  // with every checked configuration in (0, t] valid. Requires has_last_valid().
  bool last_valid(ConfigView a, ConfigView b, double& fraction) const {
    return table_->last_valid(object_, a, b, &fraction);
  }
  // The checker's own edge resolution (edge_resolution() or settings().edge_resolution, as
  // agp/planning/concepts.hpp reads it) if it exposes one, else 0.
  double edge_resolution() const { return table_->edge_resolution(object_); }
  // True when the checker type is copy-constructible, so that each thread can own a copy.
  bool clonable() const { return table_->clone != nullptr; }
  inline OwnedChecker clone() const;
  const void* address() const { return object_; }

 private:
  friend class OwnedChecker;
  struct Table {
    bool (*is_valid)(void*, ConfigView);
    bool (*is_motion_valid)(void*, ConfigView, ConfigView);
    CheckCounts (*counts)(const void*);
    bool (*last_valid)(void*, ConfigView, ConfigView, double*);  // nullptr when absent
    double (*edge_resolution)(const void*);
    void* (*clone)(const void*);  // nullptr when not copyable
    void (*destroy)(void*);
  };

  template <class C>
  static CheckCounts read_counts(const void* p) {
    const C& c = *static_cast<const C*>(p);
    const auto& n = c.counters();
    CheckCounts k;
    k.config_checks = static_cast<std::uint64_t>(n.config_checks);
    if constexpr (requires { n.motion_checks; }) {
      k.motion_checks = static_cast<std::uint64_t>(n.motion_checks);
    }
    if constexpr (requires { n.motion_configs; }) {
      k.motion_configs = static_cast<std::uint64_t>(n.motion_configs);
    }
    return k;
  }

  template <class C>
  static double read_resolution(const void* p) {
    const C& c = *static_cast<const C*>(p);
    if constexpr (requires { c.edge_resolution(); }) {
      return static_cast<double>(c.edge_resolution());
    } else if constexpr (requires { c.settings().edge_resolution; }) {
      return static_cast<double>(c.settings().edge_resolution);
    } else {
      (void)c;
      return 0.0;
    }
  }

  template <class C>
  static constexpr auto last_valid_fn() {
    using Fn = bool (*)(void*, ConfigView, ConfigView, double*);
    if constexpr (requires(C & c, ConfigView q) {
                    { c.last_valid(q, q).valid } -> std::convertible_to<bool>;
                    { c.last_valid(q, q).fraction } -> std::convertible_to<double>;
                  }) {
      return Fn([](void* p, ConfigView a, ConfigView b, double* fraction) -> bool {
        const auto r = static_cast<C*>(p)->last_valid(a, b);
        *fraction = static_cast<double>(r.fraction);
        return static_cast<bool>(r.valid);
      });
    } else {
      return Fn(nullptr);
    }
  }

  template <class C>
  static constexpr Table table_for = {
      [](void* p, ConfigView q) -> bool { return static_cast<C*>(p)->is_valid(q); },
      [](void* p, ConfigView a, ConfigView b) -> bool {
        return static_cast<C*>(p)->is_motion_valid(a, b);
      },
      &read_counts<C>,
      last_valid_fn<C>(),
      &read_resolution<C>,
      std::is_copy_constructible_v<C>
          ? +[](const void* p) -> void* {
              if constexpr (std::is_copy_constructible_v<C>) {
                return new C(*static_cast<const C*>(p));
              } else {
                (void)p;
                return nullptr;
              }
            }
          : nullptr,
      [](void* p) { delete static_cast<C*>(p); },
  };

  CheckerRef(void* object, const Table* table) : object_(object), table_(table) {}

  void* object_ = nullptr;
  const Table* table_ = nullptr;
};

// A checker copy owned by the adapter (one per worker thread of Lightning/Thunder).
class OwnedChecker {
 public:
  OwnedChecker() = default;
  OwnedChecker(const OwnedChecker&) = delete;
  OwnedChecker& operator=(const OwnedChecker&) = delete;
  OwnedChecker(OwnedChecker&& o) noexcept : ref_(o.ref_) { o.ref_ = CheckerRef(); }
  OwnedChecker& operator=(OwnedChecker&& o) noexcept {
    if (this != &o) {
      reset();
      ref_ = o.ref_;
      o.ref_ = CheckerRef();
    }
    return *this;
  }
  ~OwnedChecker() { reset(); }

  const CheckerRef& ref() const { return ref_; }
  explicit operator bool() const { return ref_.valid(); }

 private:
  friend class CheckerRef;
  explicit OwnedChecker(CheckerRef ref) : ref_(ref) {}
  void reset() {
    if (ref_.valid()) ref_.table_->destroy(ref_.object_);
    ref_ = CheckerRef();
  }
  CheckerRef ref_;
};

inline OwnedChecker CheckerRef::clone() const {
  if (!valid() || table_->clone == nullptr) return OwnedChecker();
  return OwnedChecker(CheckerRef(table_->clone(object_), table_));
}

}  // namespace agp
