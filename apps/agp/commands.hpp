#pragma once
// Each subcommand lives in its own file and registers itself on the top-level app.

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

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

void add_check_command(CLI::App& app, Runner& run);   // check.cpp
void add_model_command(CLI::App& app, Runner& run);   // model.cpp
void add_mocap_command(CLI::App& app, Runner& run);   // mocap.cpp
void add_plan_command(CLI::App& app, Runner& run);    // plan.cpp
void add_report_command(CLI::App& app, Runner& run);  // report.cpp
// `command_line` is recorded in the result files.
void add_bench_command(CLI::App& app, Runner& run, const std::string& command_line);  // bench.cpp

}  // namespace agp::cli
