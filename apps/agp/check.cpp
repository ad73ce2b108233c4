// agp check: the collision checker of a scenario on N random configurations (uniform within
// the group's limits, fixed seed): the fraction in collision, configuration checks per second
// and, with --compare-fcl, the same configurations checked by FCL on the original primitives
// (missed collisions, which must be 0, and the false-positive rate of the sphere model).
//
//   agp check --scenario FILE --samples N [--seed S] [--task I] [--compare-fcl] [--json]
//
// --json prints one object with exactly the keys samples, in_collision (fraction),
// checks_per_second, fcl_in_collision (fraction), missed (count), false_positive_rate
// (configurations in collision for the sphere model but not for FCL, over all samples); the
// FCL keys are null without --compare-fcl. Exit status 1 when FCL finds a collision we missed.

#include <chrono>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "agp/collision/collision_checker.hpp"
#include "agp/core/error.hpp"
#include "agp/core/random.hpp"
#include "agp/io/scenario.hpp"
#include "commands.hpp"

#ifdef AGP_HAVE_FCL
#include "fcl/agp_fcl/fcl_checker.hpp"
#endif

namespace agp::cli {

namespace {

struct CheckOptions {
  std::string scenario;
  long samples = 10000;
  std::optional<std::uint64_t> seed;
  std::optional<int> task;
  bool compare_fcl = false;
  bool json = false;
};

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

int run_check(const CheckOptions& o) {
  AGP_DEMAND(o.samples > 0 && o.samples <= 100000000,
             "--samples must be in [1, 1e8], got " << o.samples);
#ifndef AGP_HAVE_FCL
  AGP_DEMAND(!o.compare_fcl, "--compare-fcl: this agp was built without FCL (AGP_WITH_FCL=OFF)");
#endif
  const Scenario sc = load_scenario(o.scenario);
  Environment environment = sc.environment;
  if (o.task) {
    AGP_DEMAND(*o.task >= 0, "--task must be >= 0, got " << *o.task);
    environment = make_task(sc, sc.default_seed, *o.task).environment;
  }
  const std::uint64_t seed = o.seed.value_or(sc.default_seed);

  CollisionChecker checker(sc.model, sc.group, sc.collision, sc.disabled_collisions);
  checker.set_attached(sc.attached);
  checker.set_environment(environment);

  // The samples, uniform within the group's limits.
  const int nq = sc.group.nq;
  const std::size_t n = static_cast<std::size_t>(o.samples);
  std::vector<double> qs(n * static_cast<std::size_t>(nq));
  Rng rng(seed);
  for (std::size_t i = 0; i < n; ++i)
    checker.space().sample_uniform(rng,
                                   std::span<double>(qs).subspan(i * static_cast<std::size_t>(nq),
                                                                 static_cast<std::size_t>(nq)));

  // Batch path (a batch of configurations per kernel run: 8 or 16 lanes, by CPU), repeated to at
  // least 0.2 s for a stable rate; then the one-at-a-time path over the same samples.
  std::vector<std::uint8_t> valid(n);
  checker.reset_counters();
  auto t0 = Clock::now();
  std::size_t checked = 0;
  do {
    checker.check_many(qs, valid);
    checked += n;
  } while (seconds_since(t0) < 0.2);
  const double batch_rate = static_cast<double>(checked) / seconds_since(t0);
  const CollisionCounters per_pass = checker.counters();
  const double passes = static_cast<double>(checked) / static_cast<double>(n);
  t0 = Clock::now();
  checked = 0;
  std::size_t single_disagree = 0;
  do {
    for (std::size_t i = 0; i < n; ++i) {
      const bool v = checker.is_valid(
          ConfigView(qs.data() + i * static_cast<std::size_t>(nq), static_cast<std::size_t>(nq)));
      single_disagree += (v != (valid[i] == 1)) ? 1 : 0;
    }
    checked += n;
  } while (seconds_since(t0) < 0.2);
  const double single_rate = static_cast<double>(checked) / seconds_since(t0);
  std::size_t in_collision = 0;
  for (std::uint8_t v : valid) in_collision += v ? 0 : 1;

  std::optional<std::size_t> fcl_hits, missed, false_pos;
#ifdef AGP_HAVE_FCL
  if (o.compare_fcl) {
    FclChecker fcl(checker);
    fcl_hits = missed = false_pos = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const bool hit = fcl.in_collision(
          ConfigView(qs.data() + i * static_cast<std::size_t>(nq), static_cast<std::size_t>(nq)));
      const bool ours = valid[i] == 0;
      *fcl_hits += hit ? 1 : 0;
      *missed += (hit && !ours) ? 1 : 0;
      *false_pos += (ours && !hit) ? 1 : 0;
    }
  }
#endif
  const double dn = static_cast<double>(n);

  if (o.json) {
    nlohmann::json j;
    j["samples"] = n;
    j["in_collision"] = static_cast<double>(in_collision) / dn;
    j["checks_per_second"] = batch_rate;
    j["fcl_in_collision"] =
        fcl_hits ? nlohmann::json(static_cast<double>(*fcl_hits) / dn) : nlohmann::json(nullptr);
    j["missed"] = missed ? nlohmann::json(*missed) : nlohmann::json(nullptr);
    j["false_positive_rate"] =
        false_pos ? nlohmann::json(static_cast<double>(*false_pos) / dn) : nlohmann::json(nullptr);
    std::cout << j.dump() << "\n";
  } else {
    std::ostringstream os;
    os << std::setprecision(4);
    os << "scenario        " << sc.name << " (" << sc.source << ")\n";
    os << "robot           " << sc.model.name() << ", group " << sc.group.name << " (nq " << nq
       << "), " << checker.moving_links().size() << " moving links\n";
    os << "sphere model    " << checker.num_spheres() << " spheres (" << checker.num_robot_spheres()
       << " on the robot";
    if (sc.attached)
      os << ", " << checker.num_spheres() - checker.num_robot_spheres() << " on '"
         << sc.attached->name << "'";
    os << "), max excess " << sc.collision.max_sphere_excess << " m\n";
    os << "obstacles       " << checker.num_obstacles() << " ("
       << (o.task ? "task " + std::to_string(*o.task) : std::string("nominal poses")) << "), plus "
       << checker.num_static_primitives() << " static link primitives\n";
    os << "self-collision  " << checker.count_pairs(PairRule::kChecked)
       << " pairs checked; disabled: " << checker.count_pairs(PairRule::kAdjacent) << " adjacent, "
       << checker.count_pairs(PairRule::kSrdf) << " SRDF, " << checker.count_pairs(PairRule::kNever)
       << " never and " << checker.count_pairs(PairRule::kAlways) << " always in collision over "
       << sc.collision.self_collision_samples << " samples";
    if (checker.count_pairs(PairRule::kOff) > 0)
      os << ", " << checker.count_pairs(PairRule::kOff) << " off";
    os << "\n";
    for (const std::string& c : checker.static_contacts())
      os << "warning         constant contact " << c << ": every configuration is in collision\n";
    os << "samples         " << n << " uniform in the group's limits (seed " << seed << ")\n";
    os << "in collision    " << static_cast<double>(in_collision) / dn << " (" << in_collision
       << " of " << n << ")\n";
    os << std::setprecision(3);
    os << "checks/second   " << batch_rate << " batched (SIMD lanes), " << single_rate
       << " one at a time\n";
    os << "work/check      " << static_cast<double>(per_pass.link_tests) / (passes * dn)
       << " link tests, " << static_cast<double>(per_pass.sphere_tests) / (passes * dn)
       << " sphere tests\n";
    if (single_disagree > 0)
      os << "warning         the one-at-a-time and batch paths disagree on " << single_disagree
         << " checks\n";
    if (fcl_hits) {
      os << std::setprecision(4);
      const std::size_t free = n - *fcl_hits;
      os << "FCL             in collision " << static_cast<double>(*fcl_hits) / dn << " ("
         << *fcl_hits << ")\n";
      os << "missed          " << *missed
         << (*missed == 0 ? " (the sphere model is conservative)" : " COLLISIONS MISSED") << "\n";
      os << "false positives " << static_cast<double>(*false_pos) / dn << " of samples, "
         << (free > 0 ? static_cast<double>(*false_pos) / static_cast<double>(free) : 0.0)
         << " of the configurations free for FCL (" << *false_pos << ")\n";
    }
    std::cout << os.str();
  }
  return (missed && *missed > 0) ? 1 : 0;
}

}  // namespace

void add_check_command(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<CheckOptions>();
  auto* sub = app.add_subcommand(
      "check", "Check random configurations of a scenario for collision (optionally against FCL)");
  sub->add_option("--scenario", opts->scenario, "Scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--samples", opts->samples, "Number of random configurations")->required();
  sub->add_option("--seed", opts->seed, "Seed of the samples (default: the scenario's seed)")
      ->check(unsigned_whole());
  sub->add_option("--task", opts->task, "Use the obstacles of task I instead of the nominal ones");
  sub->add_flag("--compare-fcl", opts->compare_fcl,
                "Check the same configurations with FCL on the exact primitives");
  sub->add_flag("--json", opts->json, "Print one JSON object");
  sub->callback([&run, opts] { run = [opts]() -> int { return run_check(*opts); }; });
}

}  // namespace agp::cli
