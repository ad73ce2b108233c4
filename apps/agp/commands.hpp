#pragma once
// Each subcommand lives in its own file and registers itself on the top-level app.

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>

namespace agp::cli {

// A registered subcommand sets `run` in its callback; main() calls it after parsing so that
// errors are reported uniformly (agp::Error -> "agp: error: ..." and exit code 2).
using Runner = std::function<int()>;

void add_check_command(CLI::App& app, Runner& run);  // check.cpp
void add_model_command(CLI::App& app, Runner& run);  // model.cpp
void add_mocap_command(CLI::App& app, Runner& run);  // mocap.cpp

}  // namespace agp::cli
