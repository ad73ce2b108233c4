// agp: the command-line tool. One file per subcommand; this file only dispatches.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "agp/collision/collision_checker.hpp"
#include "agp/core/error.hpp"
#include "agp/core/version.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"agp: attractor guided motion planning for humanoids and robot arms"};
  app.require_subcommand(1);
  // With the collision kernel this CPU gets: the checks that runs count depend on its width.
  app.set_version_flag("--version", std::string("agp ") + agp::kVersion + ", " +
                                        agp::collision_batch_kernel().description());
  agp::cli::Runner run;
  agp::cli::add_check_command(app, run);
  agp::cli::add_model_command(app, run);
  agp::cli::add_mocap_command(app, run);
  agp::cli::add_plan_command(app, run);
  agp::cli::add_report_command(app, run);
  std::string command_line = "agp";
  for (int i = 1; i < argc; ++i) command_line += std::string(" ") + argv[i];
  agp::cli::add_bench_command(app, run, command_line);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (!run) {
    std::cerr << app.help();
    return 2;
  }
  try {
    return run();
  } catch (const agp::Error& e) {
    std::cerr << "agp: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "agp: unexpected error: " << e.what() << "\n";
    return 3;
  }
}
