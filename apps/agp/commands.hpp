#pragma once
// Each subcommand lives in its own file and registers itself on the top-level app.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "agp/core/error.hpp"

#include <unistd.h>

namespace agp::cli {

// A registered subcommand sets `run` in its callback; main() calls it after parsing so that
// errors are reported uniformly (agp::Error -> "agp: error: ..." and exit code 2).
using Runner = std::function<int()>;

// For unsigned options (seeds): CLI11 would read "-3" as 2^64 - 3; this refuses a sign.
inline CLI::Validator unsigned_whole() {
  return CLI::Validator(
      [](std::string& s) {
        return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos
                   ? std::string()
                   : "must be a whole number >= 0, got '" + s + "'";
      },
      "UINT");
}

// The termination and step options of plan and bench, checked before any work so that the
// message names the option (the planners would refuse them too, as invalid settings).
inline void check_planner_options(double time_limit_s, std::uint64_t max_iterations, double range) {
  AGP_DEMAND(!std::isnan(time_limit_s) && time_limit_s >= 0.0,
             "--time-limit must be a number of seconds >= 0, got " << time_limit_s);
  AGP_DEMAND(
      (time_limit_s > 0.0 && std::isfinite(time_limit_s)) || max_iterations > 0,
      "no termination: --time-limit " << time_limit_s << " needs --max-iterations > 0 beside it");
  AGP_DEMAND(range > 0.0 && std::isfinite(range), "--range must be finite and > 0, got " << range);
}

// An output file must be writable before any planning: a planner that stores its task (agp)
// would otherwise change the database and then fail to write the path.
inline void check_writable_file(const std::string& path, const char* option) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(path);
  AGP_DEMAND(!fs::is_directory(p, ec), option << " '" << path << "' is a folder, not a file");
  const fs::path parent = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  AGP_DEMAND(fs::is_directory(parent, ec),
             option << " '" << path << "': '" << parent.string() << "' is not an existing folder");
  const bool exists = fs::exists(p, ec);
  AGP_DEMAND(::access((exists ? p : parent).c_str(), W_OK) == 0,
             option << " '" << path << "' cannot be written (" << std::strerror(errno) << ")");
}

// The OMPL peers stop on time only (their iteration count is not ours to budget).
inline void check_time_limit_for(const std::string& planner, double time_limit_s) {
  AGP_DEMAND(planner.rfind("ompl-", 0) != 0 || (time_limit_s > 0.0 && std::isfinite(time_limit_s)),
             planner << " stops on time only: it needs --time-limit > 0, got " << time_limit_s);
}

// The post-processing options of plan and bench (one definition, so their help agrees).
inline void add_post_processing_options(CLI::App* sub, bool& smooth,
                                        std::uint64_t& partial_shortcuts) {
  sub->add_flag("--smooth", smooth,
                "rrtconnect, agp: smooth the path after shortcutting (the OMPL peers always run "
                "OMPL's PathSimplifier)");
  sub->add_option("--partial-shortcuts", partial_shortcuts,
                  "rrtconnect, agp: partial shortcuts tried after the vertex shortcutting "
                  "(default 0; 100 gives paths about as short as OMPL's PathSimplifier)")
      ->check(unsigned_whole());
}

// --smooth and --partial-shortcuts set our planners' post-processing; the OMPL peers always run
// OMPL's PathSimplifier, so a run whose planners are all OMPL's would ignore them: refused.
inline void check_post_processing_for(const std::vector<std::string>& planners, bool smooth,
                                      std::uint64_t partial_shortcuts) {
  if (!smooth && partial_shortcuts == 0) return;
  const bool ours = std::any_of(planners.begin(), planners.end(),
                                [](const std::string& p) { return p.rfind("ompl-", 0) != 0; });
  AGP_DEMAND(ours, (smooth ? "--smooth" : "--partial-shortcuts")
                       << " applies to rrtconnect and agp; the OMPL planners always run OMPL's "
                          "PathSimplifier");
}

void add_check_command(CLI::App& app, Runner& run);   // check.cpp
void add_model_command(CLI::App& app, Runner& run);   // model.cpp
void add_mocap_command(CLI::App& app, Runner& run);   // mocap.cpp
void add_plan_command(CLI::App& app, Runner& run);    // plan.cpp
void add_report_command(CLI::App& app, Runner& run);  // report.cpp
// `command_line` is recorded in the result files.
void add_bench_command(CLI::App& app, Runner& run, const std::string& command_line);  // bench.cpp

}  // namespace agp::cli
