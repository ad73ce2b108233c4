// Placeholder until the check subcommand is written; registers the name so --help lists it.
#include "commands.hpp"
#include "agp/core/error.hpp"
namespace agp::cli {
void add_check_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand("check", "(not yet available)");
  sub->callback([&run] { run = [] () -> int { AGP_THROW("'agp check' is not implemented yet"); }; });
}
}  // namespace agp::cli
