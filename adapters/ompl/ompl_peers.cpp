// OMPL 1.5.2's RRTConnect, Lightning and Thunder on agp's checker (see agp_ompl/ompl_peers.hpp).

#include "ompl/agp_ompl/ompl_peers.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/experience/LightningRetrieveRepair.h>
#include <ompl/geometric/planners/experience/ThunderRetrieveRepair.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/tools/lightning/Lightning.h>
#include <ompl/tools/thunder/SPARSdb.h>
#include <ompl/tools/thunder/Thunder.h>
#include <ompl/tools/thunder/ThunderDB.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <time.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>
#include <streambuf>

#include "agp/core/error.hpp"
#include "agp/planning/path.hpp"
#include "ompl/agp_ompl/state_space.hpp"
#include "ompl/agp_ompl/validity.hpp"

namespace agp {

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;

namespace {

constexpr double kDefaultEdgeResolution = 0.05;  // CollisionSettings' default
// Lightning and Thunder run their scratch and recall planners in two threads.
constexpr int kExperienceThreads = 2;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double cpu_now_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Wraps the space's default sampler to count uniform samples: OMPL's RRTConnect draws exactly
// one per iteration and exposes no iteration counter of its own.
class CountingSampler final : public ob::StateSampler {
 public:
  CountingSampler(const ob::StateSpace* space, ob::StateSamplerPtr inner,
                  std::shared_ptr<std::atomic<std::uint64_t>> counter)
      : ob::StateSampler(space), inner_(std::move(inner)), counter_(std::move(counter)) {}
  void sampleUniform(ob::State* state) override {
    counter_->fetch_add(1, std::memory_order_relaxed);
    inner_->sampleUniform(state);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    inner_->sampleUniformNear(state, near, distance);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override {
    inner_->sampleGaussian(state, mean, std_dev);
  }

 private:
  ob::StateSamplerPtr inner_;
  std::shared_ptr<std::atomic<std::uint64_t>> counter_;
};

// Thunder's setup prints SPARSdb's settings on std::cout; a library must not write there.
class NullBuffer final : public std::streambuf {
 protected:
  int overflow(int c) override { return c; }
};

PlanStatus status_from_ompl(const ob::PlannerStatus& s) {
  switch (ob::PlannerStatus::StatusType(s)) {
    case ob::PlannerStatus::EXACT_SOLUTION:
      return PlanStatus::kSolved;
    case ob::PlannerStatus::INVALID_START:
      return PlanStatus::kInvalidStart;
    case ob::PlannerStatus::INVALID_GOAL:
    case ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE:
      return PlanStatus::kInvalidGoal;
    default:
      return PlanStatus::kTimeout;  // timeout, approximate solution, crash, abort
  }
}

OmplExperienceStats stats_of(const ot::ExperienceSetup* e) {
  OmplExperienceStats out;
  if (e == nullptr) return out;
  const auto& s = e->getStats();
  const auto count = [](double v) { return static_cast<std::uint64_t>(std::llround(v)); };
  out.problems = count(s.numProblems_);
  out.from_recall = count(s.numSolutionsFromRecall_);
  out.from_recall_saved = count(s.numSolutionsFromRecallSaved_);
  out.from_scratch = count(s.numSolutionsFromScratch_);
  out.failed = count(s.numSolutionsFailed_);
  out.timed_out = count(s.numSolutionsTimedout_);
  out.approximate = count(s.numSolutionsApproximate_);
  return out;
}

}  // namespace

std::string_view to_string(OmplPeer peer) {
  switch (peer) {
    case OmplPeer::kRRTConnect:
      return "ompl-rrtconnect";
    case OmplPeer::kLightning:
      return "ompl-lightning";
    case OmplPeer::kThunder:
      return "ompl-thunder";
  }
  return "ompl-unknown";
}

std::optional<OmplPeer> parse_ompl_peer(std::string_view name) {
  for (OmplPeer p : {OmplPeer::kRRTConnect, OmplPeer::kLightning, OmplPeer::kThunder}) {
    if (name == to_string(p)) return p;
  }
  return std::nullopt;
}

void OmplPeerSettings::validate() const {
  AGP_DEMAND(range >= 0.0 && std::isfinite(range),
             "OmplPeerSettings.range must be >= 0 (0: OMPL's default) and finite, got " << range);
  AGP_DEMAND(time_limit_s > 0.0 && std::isfinite(time_limit_s),
             "OmplPeerSettings.time_limit_s must be > 0 and finite, got " << time_limit_s);
  AGP_DEMAND(edge_resolution >= 0.0 && std::isfinite(edge_resolution),
             "OmplPeerSettings.edge_resolution must be >= 0 (0: the checker's) and finite, got "
                 << edge_resolution);
  AGP_DEMAND(
      validation_divisor == 0.0 || (validation_divisor >= 1.0 && std::isfinite(validation_divisor)),
      "OmplPeerSettings.validation_divisor must be 0 (off) or finite and >= 1, got "
          << validation_divisor);
}

std::uint32_t seed_ompl_once(std::uint64_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    std::uint32_t s = static_cast<std::uint32_t>(seed ^ (seed >> 32));
    if (s == 0) s = 1;  // OMPL rejects 0
    ompl::RNG::setSeed(s);
  });
  return ompl::RNG::getSeed();
}

struct OmplPlannerPeer::Impl {
  Impl(OmplPeer p, const ConfigSpace& s, CheckerRef c, const OmplPeerSettings& st)
      : peer(p), space(s), checker(c), settings(st) {}

  OmplPeer peer;
  const ConfigSpace& space;
  CheckerRef checker;
  OmplPeerSettings settings;
  std::uint32_t ompl_seed = 0;
  double resolution = 0.0;  // edge resolution (space metric)
  std::unique_ptr<OmplStateMap> map;
  std::unique_ptr<CheckerPool> pool;
  std::shared_ptr<std::atomic<std::uint64_t>> samples =
      std::make_shared<std::atomic<std::uint64_t>>(0);
  std::shared_ptr<og::SimpleSetup> setup;  // SimpleSetup, Lightning or Thunder
  ot::ExperienceSetup* experience = nullptr;
  ot::Lightning* lightning = nullptr;
  ot::Thunder* thunder = nullptr;

  std::shared_ptr<og::RRTConnect> make_rrt_connect() const {
    auto planner = std::make_shared<og::RRTConnect>(setup->getSpaceInformation());
    if (settings.range > 0.0) planner->setRange(settings.range);
    return planner;
  }

  OmplPeerResult solve(ConfigView start, ConfigView goal, double time_limit_s);
  // Runs OMPL's setup now (outside any timed query), hiding what it prints on std::cout.
  void quiet_setup() {
    NullBuffer null_buffer;
    std::streambuf* cout_buffer = std::cout.rdbuf(&null_buffer);
    try {
      setup->setup();
    } catch (...) {
      std::cout.rdbuf(cout_buffer);
      throw;
    }
    std::cout.rdbuf(cout_buffer);
  }
  void apply_experience_mode(OmplExperienceMode mode) {
    if (experience == nullptr) return;
    experience->enablePlanningFromScratch(mode != OmplExperienceMode::kRecallOnly);
    experience->enablePlanningFromRecall(mode != OmplExperienceMode::kScratchOnly);
  }
  void run_ompl(ConfigView start, ConfigView goal, double time_limit_s, OmplPeerResult& r);
};

OmplPlannerPeer::OmplPlannerPeer(OmplPeer peer, const ConfigSpace& space, CheckerRef checker,
                                 const OmplPeerSettings& settings)
    : impl_(std::make_unique<Impl>(peer, space, checker, settings)) {
  settings.validate();
  AGP_DEMAND(checker.valid(), "OmplPlannerPeer: no checker given");
  Impl& m = *impl_;
  if (settings.quiet) ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  // Before any OMPL object exists: OMPL derives every generator's seed from the first one.
  m.ompl_seed = seed_ompl_once(settings.seed);

  m.map = std::make_unique<OmplStateMap>(space);
  const ob::StateSpacePtr& ompl_space = m.map->space();
  double resolution = settings.edge_resolution;
  if (resolution <= 0.0) resolution = checker.edge_resolution();
  if (resolution <= 0.0) resolution = kDefaultEdgeResolution;
  m.resolution = resolution;
  const double extent = ompl_space->getMaximumExtent();
  AGP_DEMAND(extent > 0.0 && std::isfinite(extent),
             "OmplPlannerPeer: the space's maximum extent is " << extent);
  ompl_space->setLongestValidSegmentFraction(std::min(1.0, resolution / extent));
  auto counter = m.samples;
  ompl_space->setStateSamplerAllocator([counter](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<CountingSampler>(s, s->allocDefaultStateSampler(), counter);
  });

  OmplThreading threading = OmplThreading::kSingleThread;
  if (peer != OmplPeer::kRRTConnect) {
    threading = settings.experience_threads == OmplExperienceThreads::kClonePerThread
                    ? OmplThreading::kClonePerThread
                    : OmplThreading::kSerialized;
  }
  m.pool = std::make_unique<CheckerPool>(*m.map, space, checker, threading, kExperienceThreads);

  switch (peer) {
    case OmplPeer::kRRTConnect:
      m.setup = std::make_shared<og::SimpleSetup>(ompl_space);
      break;
    case OmplPeer::kLightning: {
      auto l = std::make_shared<ot::Lightning>(ompl_space);
      m.lightning = l.get();
      m.experience = l.get();
      m.setup = l;
      break;
    }
    case OmplPeer::kThunder: {
      auto t = std::make_shared<ot::Thunder>(ompl_space);
      m.thunder = t.get();
      m.experience = t.get();
      m.setup = t;
      break;
    }
  }
  const ob::SpaceInformationPtr& si = m.setup->getSpaceInformation();
  si->setStateValidityChecker(std::make_shared<OmplValidityChecker>(si, *m.pool));
  // Thunder's SPARSdb inserts states interpolated along a solution path as roadmap vertices
  // without checking them, then connects them with checkMotion(vertex, other), which by OMPL's
  // contract does not check its first state: a state between two of the checker's samples that
  // is in collision would become a roadmap vertex with "valid" edges. Thunder's motion
  // validator therefore also checks s1 (one configuration more per edge of ~d/resolution).
  si->setMotionValidator(
      std::make_shared<OmplMotionValidator>(si, *m.pool, resolution, peer == OmplPeer::kThunder));

  m.setup->setPlanner(m.make_rrt_connect());
  // The repair planner of the retrieve-repair step is RRTConnect with the same range.
  if (m.experience != nullptr) m.experience->setRepairPlanner(m.make_rrt_connect());

  // Set everything up now, outside any timed query. Thunder tries to load its roadmap from
  // its file path at setup: point it at a file that cannot exist (inside a fresh, empty
  // directory removed right after), so that no experience is ever read from disk.
  std::filesystem::path temp_dir;
  if (m.thunder != nullptr) {
    std::string tmpl = (std::filesystem::temp_directory_path() / "agp-thunder-XXXXXX").string();
    if (mkdtemp(tmpl.data()) != nullptr) {
      temp_dir = tmpl;
      m.thunder->setFilePath((temp_dir / "experience.db").string());
    }
  }
  m.apply_experience_mode(settings.experience_mode);
  try {
    m.quiet_setup();
  } catch (...) {
    if (!temp_dir.empty()) std::filesystem::remove_all(temp_dir);
    throw;
  }
  if (!temp_dir.empty()) std::filesystem::remove_all(temp_dir);
}

OmplPlannerPeer::~OmplPlannerPeer() = default;
OmplPlannerPeer::OmplPlannerPeer(OmplPlannerPeer&&) noexcept = default;
OmplPlannerPeer& OmplPlannerPeer::operator=(OmplPlannerPeer&&) noexcept = default;

OmplPeerResult OmplPlannerPeer::solve(ConfigView start, ConfigView goal, double time_limit_s) {
  return impl_->solve(start, goal, time_limit_s);
}

OmplPeerResult OmplPlannerPeer::solve(ConfigView start, ConfigView goal) {
  return impl_->solve(start, goal, impl_->settings.time_limit_s);
}

OmplPeerResult OmplPlannerPeer::Impl::solve(ConfigView start, ConfigView goal,
                                            double time_limit_s) {
  OmplPeerResult r;
  r.nq = space.nq();
  r.ompl_seed = ompl_seed;
  // Adapter bookkeeping (fresh checker copies for the worker threads) stays outside the time.
  pool->begin_query();
  const std::uint64_t samples_before = samples->load(std::memory_order_relaxed);
  const double t0 = now_s();
  const double cpu0 = cpu_now_s();

  const auto finish = [&](OmplPeerResult& res) -> OmplPeerResult& {
    res.time_s = now_s() - t0;
    res.cpu_time_s = cpu_now_s() - cpu0;
    res.checks = pool->counts_since_begin();
    res.collision_checks = res.checks.collision_checks();
    const OmplCallCounts calls = pool->calls_since_begin();
    res.ompl_state_checks = calls.state_checks;
    res.ompl_motion_checks = calls.motion_checks;
    res.iterations = samples->load(std::memory_order_relaxed) - samples_before;
    res.experience_size = experience == nullptr ? 0 : experience->getExperiencesCount();
    return res;
  };

  // Same answers as agp's planners, before any search.
  if (!(time_limit_s > 0.0) || !std::isfinite(time_limit_s)) {
    r.status = PlanStatus::kInvalidInput;
    r.message = "time limit must be > 0 and finite";
    return finish(r);
  }
  const auto state_ok = [&](ConfigView q, PlanStatus bad, const char* what) {
    if (static_cast<int>(q.size()) != space.nq()) {
      r.message = std::string(what) + " has " + std::to_string(q.size()) +
                  " values, nq = " + std::to_string(space.nq());
    } else if (!space.is_finite(q)) {
      r.message = std::string(what) + " is not finite";
    } else if (!space.within_limits(q)) {
      r.message = std::string(what) + " is out of the joint limits";
    } else if (!checker.is_valid(q)) {
      r.message = std::string(what) + " is in collision";
    } else {
      return true;
    }
    r.status = bad;
    return false;
  };
  if (!state_ok(start, PlanStatus::kInvalidStart, "start")) return finish(r);
  if (!state_ok(goal, PlanStatus::kInvalidGoal, "goal")) return finish(r);

  try {
    run_ompl(start, goal, time_limit_s, r);
  } catch (const std::exception& e) {
    r.status = PlanStatus::kInvalidInput;
    r.message = std::string("OMPL threw: ") + e.what();
    r.path.clear();
  }
  if (r.status == PlanStatus::kSolved && settings.validation_divisor > 0.0) {
    // The re-validation agp's planners apply to theirs, with the same function.
    const double tv = now_s();
    Path path(space.nq());
    path.data() = r.path;
    std::vector<double> scratch(static_cast<std::size_t>(space.nq()));
    r.first_invalid_edge = agp::first_invalid_edge(
        space, checker, path, resolution / settings.validation_divisor, scratch);
    r.fine_validated = true;
    r.fine_valid = r.first_invalid_edge == path.size();
    if (!r.fine_valid) {
      r.message = "path fails fine re-validation at edge " + std::to_string(r.first_invalid_edge);
    }
    r.validate_time_s = now_s() - tv;
  }
  finish(r);

  // Bookkeeping after the clock stopped: planner data sizes, then free the trees.
  try {
    const ob::SpaceInformationPtr& si = setup->getSpaceInformation();
    ob::PlannerData data(si);
    setup->getPlanner()->getPlannerData(data);
    r.tree_nodes = data.numVertices();
    if (lightning != nullptr || thunder != nullptr) {
      ob::PlannerData recall(si);
      if (lightning != nullptr)
        lightning->getLightningRetrieveRepairPlanner().getPlannerData(recall);
      if (thunder != nullptr) thunder->getRetrieveRepairPlanner().getPlannerData(recall);
      r.tree_nodes += recall.numVertices();
    }
    setup->clear();
  } catch (const std::exception&) {
    // Statistics only; the answer stands.
  }
  return r;
}

void OmplPlannerPeer::Impl::run_ompl(ConfigView start, ConfigView goal, double time_limit_s,
                                     OmplPeerResult& r) {
  const ob::StateSpacePtr& ompl_space = map->space();
  ob::ScopedState<> s(ompl_space), g(ompl_space);
  map->to_ompl(start, s.get());
  map->to_ompl(goal, g.get());
  setup->clear();
  setup->setStartAndGoalStates(s, g);

  ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(time_limit_s);
  if (settings.max_iterations > 0) {
    const std::uint64_t limit = samples->load(std::memory_order_relaxed) + settings.max_iterations;
    auto counter = samples;
    ptc = ob::plannerOrTerminationCondition(ptc, ob::PlannerTerminationCondition([counter, limit] {
                                              return counter->load(std::memory_order_relaxed) >=
                                                     limit;
                                            }));
  }

  if (thunder != nullptr) {
    // SPARSdb caches which roadmap edges it found free and never re-checks them (OMPL 1.5.2),
    // which is only right in a world that never changes. Our environment changes between
    // tasks, so the cache is dropped before every query (cost: one pass over the edges).
    thunder->getExperienceDB()->getSPARSdb()->clearEdgeCollisionStates();
  }
  const OmplExperienceStats before = stats_of(experience);
  const double insertion_before =
      experience == nullptr ? 0.0 : experience->getStats().totalInsertionTime_;

  const ob::PlannerStatus status = setup->solve(ptc);
  r.plan_time_s = setup->getLastPlanComputationTime();
  const bool exact = status == ob::PlannerStatus::EXACT_SOLUTION && setup->haveExactSolutionPath();

  if (experience == nullptr) {
    if (exact && settings.simplify) {
      setup->simplifySolution(ptc);
      r.simplify_time_s = setup->getLastSimplificationTime();
    }
  } else {
    if (exact) r.simplify_time_s = setup->getLastSimplificationTime();  // inside their solve()
    if (thunder != nullptr) {
      // Thunder queues new paths; inserting them into the SPARSdb roadmap is its learning step.
      const double tl = now_s();
      thunder->doPostProcessing();
      r.learn_time_s = now_s() - tl;
    } else {
      r.learn_time_s = experience->getStats().totalInsertionTime_ - insertion_before;
    }
    const OmplExperienceStats after = stats_of(experience);
    r.from_recall = after.from_recall > before.from_recall;
  }

  r.status = exact ? PlanStatus::kSolved : status_from_ompl(status);
  if (r.status == PlanStatus::kSolved && !exact) r.status = PlanStatus::kTimeout;
  if (!exact) {
    r.message = std::string("OMPL: ") + status.asString();
    return;
  }
  r.solution_planner = setup->getSolutionPlannerName();
  const og::PathGeometric& path = setup->getSolutionPath();
  const std::size_t n = path.getStateCount();
  const auto nq = static_cast<std::size_t>(space.nq());
  r.path.assign(n * nq, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    map->from_ompl(path.getState(static_cast<unsigned int>(i)),
                   ConfigSpan(r.path).subspan(i * nq, nq));
  }
  r.path_length = path.length();
}

std::uint64_t OmplPlannerPeer::experience_size() const {
  return impl_->experience == nullptr ? 0 : impl_->experience->getExperiencesCount();
}

OmplExperienceStats OmplPlannerPeer::experience_stats() const {
  return stats_of(impl_->experience);
}

void OmplPlannerPeer::set_experience_mode(OmplExperienceMode mode) {
  impl_->settings.experience_mode = mode;
  impl_->apply_experience_mode(mode);
  impl_->quiet_setup();
}

OmplPeer OmplPlannerPeer::peer() const {
  return impl_->peer;
}
const OmplPeerSettings& OmplPlannerPeer::settings() const {
  return impl_->settings;
}

}  // namespace agp
