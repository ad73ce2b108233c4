#pragma once
// The OMPL peers of agp's planners (issue 3, item 7): OMPL 1.5.2's RRTConnect (Kuffner and
// LaValle 2000), Lightning (Berenson, Abbeel and Goldberg, ICRA 2012) and Thunder (Coleman,
// Sucan, Moll, Okada and Correll, ICRA 2015), run on agp's OWN checker (wrapped once through
// CheckerRef: no second collision model) and agp's configuration space metric, so that
// `agp bench` compares them with agp's RRT-Connect and AGP on the same checks and time limit.
//
// One OmplPlannerPeer is built per task sequence. Lightning's path library and Thunder's
// sparse roadmap start empty and are kept in memory across solve() calls of the peer object
// (nothing is read from or written to files), as AGP keeps its task database.
//
// Limitations that come from OMPL (docs/ompl.md): OMPL's random seed is process-global and only
// takes effect before OMPL's first random number generator exists (seed_ompl_once);
// Lightning and Thunder always run their "from scratch" and "from recall" planners in two
// threads and always simplify the path; OMPL's RRTConnect exposes no iteration counter (we count
// the planner's uniform samples instead). Thunder's roadmap caches edge validity forever (the
// peer drops the cache before every query, since our environment changes between tasks) and
// inserts states it never checked (its motion validator also checks the first state); its
// insertion order comes from std::random_device, so it is never reproducible. OMPL cannot
// repair a path that fails agp's fine re-validation: see OmplPeerResult::fine_valid.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "agp/core/status.hpp"
#include "agp/core/types.hpp"
#include "agp/model/config_space.hpp"
#include "ompl/agp_ompl/checker_ref.hpp"

namespace agp {

enum class OmplPeer : std::uint8_t { kRRTConnect, kLightning, kThunder };

// "ompl-rrtconnect", "ompl-lightning", "ompl-thunder" (the names of `agp bench --planners`).
std::string_view to_string(OmplPeer peer);
std::optional<OmplPeer> parse_ompl_peer(std::string_view name);

// How Lightning's and Thunder's two planner threads reach the (not thread-safe) checker.
enum class OmplExperienceThreads : std::uint8_t {
  kClonePerThread,  // each thread checks with its own copy of the checker (OMPL's design: the
                    // two planners really run in parallel); needs a copyable checker
  kSerialized,      // both threads share the one checker behind a mutex (one core at a time)
};

// Which of Lightning's and Thunder's two planners run (ExperienceSetup::enablePlanningFrom*).
enum class OmplExperienceMode : std::uint8_t {
  kScratchAndRecall,  // as published: both in parallel, the first answer wins
  kRecallOnly,        // only the retrieve-repair planner (fails when nothing is stored)
  kScratchOnly,       // only RRTConnect, still storing its paths
};

struct OmplPeerSettings {
  // Largest step of RRTConnect's extend (also inside Lightning's and Thunder's planners and
  // their repair planners), in ConfigSpace's metric: the meaning and default of agp's
  // PlannerSettings::range. 0: OMPL's own default (SelfConfig: 20% of the maximum extent).
  double range = 1.0;
  // Time limit of solve(start, goal) (seconds); solve(start, goal, t) overrides it. Default as
  // agp's PlannerSettings (thesis 2.4's 5-second allowance).
  double time_limit_s = 5.0;
  // 0 = no limit. Counted in uniform samples drawn by the planners (one per RRTConnect
  // iteration), so that a query can be bounded without the clock.
  std::uint64_t max_iterations = 0;
  // Step of the OMPL motion validator's lastValid overload and of OMPL's own path
  // interpolation (longest valid segment), in the space metric. 0: the checker's own
  // settings().edge_resolution if it has one, else 0.05.
  double edge_resolution = 0.0;
  // OMPL's process-global seed (seed_ompl_once), applied when the first peer is built.
  std::uint64_t seed = 1;
  // RRTConnect only: simplify the path with OMPL's PathSimplifier within the remaining time
  // (on by default, as agp's planners). Lightning and Thunder always simplify (OMPL's design).
  bool simplify = true;
  // Fine re-validation of the returned path, as agp's planners do (agp/planning/path.hpp): every
  // waypoint and every edge state by state at edge_resolution / validation_divisor with our
  // checker. OMPL cannot repair a path that fails it, so the path is still returned, with
  // fine_valid = false (agp's planners would have searched on): count `solved && fine_valid`
  // as a success when comparing. 0 switches it off.
  double validation_divisor = 4.0;
  OmplExperienceThreads experience_threads = OmplExperienceThreads::kClonePerThread;
  OmplExperienceMode experience_mode = OmplExperienceMode::kScratchAndRecall;
  // Silence OMPL's console output (process-global: ompl::msg::setLogLevel(LOG_NONE)); Lightning
  // and Thunder report every query at INFO level, which costs time in a benchmark loop.
  bool quiet = true;

  void validate() const;  // throws agp::Error naming the field and value
};

struct OmplPeerResult {
  PlanStatus status = PlanStatus::kInvalidInput;
  std::string message;  // why, when not solved (OMPL's status or the exception caught)
  int nq = 0;
  std::vector<double> path;  // waypoints, nq doubles each, start first and goal last
  double path_length = 0.0;  // in the space metric
  // Fine re-validation (settings.validation_divisor): done, passed, and the first failing edge
  // (path waypoint index i: the edge i -> i+1) when it did not pass.
  bool fine_validated = false;
  bool fine_valid = false;
  std::size_t first_invalid_edge = 0;

  double time_s = 0.0;       // whole query: checks of start/goal, OMPL, simplification, learning,
                             // fine re-validation (what agp's planners include in theirs)
  double plan_time_s = 0.0;  // OMPL's planning (Lightning/Thunder: both threads, wall)
  double simplify_time_s = 0.0;  // OMPL's path simplification
  double learn_time_s = 0.0;     // adding the path to the experience (LightningDB / SPARSdb)
  double validate_time_s = 0.0;  // fine re-validation
  double cpu_time_s = 0.0;       // process CPU time over the query (> time_s with 2 threads)

  CheckCounts checks;                    // agp checker counters over the query (all threads)
  std::uint64_t collision_checks = 0;    // checks.collision_checks()
  std::uint64_t ompl_state_checks = 0;   // OMPL isValid calls reaching our checker
  std::uint64_t ompl_motion_checks = 0;  // OMPL checkMotion calls reaching our validator
  std::uint64_t iterations = 0;          // uniform samples drawn (RRTConnect iterations)
  std::uint64_t tree_nodes = 0;          // vertices of the planners' PlannerData

  bool from_recall = false;           // Lightning/Thunder: answered by the retrieve-repair planner
  std::string solution_planner;       // OMPL's name of the planner that found the path
  std::uint64_t experience_size = 0;  // after the query (see OmplPlannerPeer::experience_size)
  std::uint32_t ompl_seed = 0;        // OMPL's process seed in effect

  std::size_t num_waypoints() const {
    return nq > 0 ? path.size() / static_cast<std::size_t>(nq) : 0;
  }
  ConfigView waypoint(std::size_t i) const {
    return ConfigView(path).subspan(i * static_cast<std::size_t>(nq), static_cast<std::size_t>(nq));
  }
};

// Lightning's and Thunder's own bookkeeping (ompl::tools::ExperienceSetup::ExperienceStats).
struct OmplExperienceStats {
  std::uint64_t problems = 0;
  std::uint64_t from_recall = 0;
  std::uint64_t from_recall_saved = 0;
  std::uint64_t from_scratch = 0;
  std::uint64_t failed = 0;
  std::uint64_t timed_out = 0;
  std::uint64_t approximate = 0;
};

class OmplPlannerPeer {
 public:
  // `space` and `checker` must outlive the peer; the checker is the one agp's planners use
  // (its environment may change between solve() calls).
  OmplPlannerPeer(OmplPeer peer, const ConfigSpace& space, CheckerRef checker,
                  const OmplPeerSettings& settings = {});
  template <OmplCheckable C>
  OmplPlannerPeer(OmplPeer peer, const ConfigSpace& space, C& checker,
                  const OmplPeerSettings& settings = {})
      : OmplPlannerPeer(peer, space, CheckerRef(checker), settings) {}
  ~OmplPlannerPeer();
  // A moved-from peer may only be destroyed or assigned to.
  OmplPlannerPeer(OmplPlannerPeer&&) noexcept;
  OmplPlannerPeer& operator=(OmplPlannerPeer&&) noexcept;

  // Never throws on a bad query: start/goal are validated first (size, finite, within limits,
  // collision-free by our checker) and answer kInvalidStart/kInvalidGoal at once; a time limit
  // <= 0 or not finite answers kInvalidInput.
  OmplPeerResult solve(ConfigView start, ConfigView goal, double time_limit_s);
  OmplPeerResult solve(ConfigView start, ConfigView goal);

  // Lightning: paths in the LightningDB. Thunder: vertices of the SPARSdb roadmap (what OMPL's
  // Thunder::getExperiencesCount() reports). RRTConnect: 0.
  std::uint64_t experience_size() const;
  OmplExperienceStats experience_stats() const;
  // Switches the planners Lightning/Thunder run from the next query on (experience kept).
  void set_experience_mode(OmplExperienceMode mode);

  OmplPeer peer() const;
  const OmplPeerSettings& settings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Sets OMPL's process-global seed once, before any OMPL random generator exists (later calls
// and calls after OMPL started drawing numbers cannot change it: OMPL's rule). OMPL seeds are
// 32-bit and non-zero: the seed used is the 64-bit seed folded to 32 bits, 0 mapped to 1.
// Returns the seed in effect (ompl::RNG::getSeed()).
std::uint32_t seed_ompl_once(std::uint64_t seed);

}  // namespace agp
