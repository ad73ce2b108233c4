// Placeholder until the mocap subcommand is written; registers the name so --help lists it.
#include "commands.hpp"
#include "agp/core/error.hpp"
namespace agp::cli {
void add_mocap_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand("mocap", "(not yet available)");
  sub->callback([&run] { run = [] () -> int { AGP_THROW("'agp mocap' is not implemented yet"); }; });
}
}  // namespace agp::cli
