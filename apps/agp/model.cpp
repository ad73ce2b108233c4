// Placeholder until the model subcommand is written; registers the name so --help lists it.
#include "commands.hpp"
#include "agp/core/error.hpp"
namespace agp::cli {
void add_model_command(CLI::App& app, Runner& run) {
  auto* sub = app.add_subcommand("model", "(not yet available)");
  sub->callback([&run] { run = [] () -> int { AGP_THROW("'agp model' is not implemented yet"); }; });
}
}  // namespace agp::cli
