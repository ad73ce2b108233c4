#pragma once
// AGP settings by name: the KEY=VALUE texts of `agp bench --agp` and of a scenario file's
// `agp:` map (docs/scenarios.md), applied to AgpSettings and TaskDatabaseOptions. One table,
// so the command line, the scenario loader's users and the tests agree on the keys.

#include <string>
#include <utility>
#include <vector>

#include "agp/experience/agp_planner.hpp"
#include "agp/experience/task_database.hpp"

namespace agp {

// Applies one "KEY=VALUE" (VALUE a number). Throws agp::Error naming the text and, for an
// unknown key, listing the known ones.
void apply_agp_setting(const std::string& key_value, AgpSettings& settings,
                       TaskDatabaseOptions& database);

// The keys with a line of help each, in the order of `agp bench --help`.
std::vector<std::pair<std::string, std::string>> agp_setting_keys();

}  // namespace agp
