#include "agp/experience/agp_planner.hpp"

#include <cmath>

namespace agp {

void ConcisenessSettings::validate() const {
  AGP_DEMAND(!std::isnan(guided_insert_fraction) && guided_insert_fraction >= 0.0,
             "conciseness: guided_insert_fraction must be >= 0 (may be infinite), got "
                 << guided_insert_fraction);
}

void AgpSettings::validate() const {
  AGP_DEMAND(max_examples >= 1, "AGP settings: max_examples must be >= 1, got " << max_examples);
  comparison.validate();
  extraction.validate();
  planning.validate();
  conciseness.validate();
}

std::string_view to_string(InsertDecision d) {
  switch (d) {
    case InsertDecision::kInsertedScratch:
      return "inserted_scratch";
    case InsertDecision::kInsertedNovel:
      return "inserted_novel";
    case InsertDecision::kInsertedUnguided:
      return "inserted_unguided";
    case InsertDecision::kSkippedUnsolved:
      return "skipped_unsolved";
    case InsertDecision::kSkippedSimilar:
      return "skipped_similar";
    case InsertDecision::kSkippedTrivial:
      return "skipped_trivial";
    case InsertDecision::kSkippedEasy:
      return "skipped_easy";
    case InsertDecision::kSkippedFull:
      return "skipped_full";
    case InsertDecision::kSkippedReadOnly:
      return "skipped_read_only";
    case InsertDecision::kFailed:
      return "failed";
  }
  return "unknown";
}

InsertDecision insertion_decision(bool solved, std::uint64_t search_iterations, bool has_attractors,
                                  const ExampleMatch& example, std::size_t db_size,
                                  bool db_writable, const TaskComparisonSettings& comparison,
                                  const ConcisenessSettings& conciseness) {
  if (!solved) return InsertDecision::kSkippedUnsolved;
  // Guided: stored when the example was far (an infinite threshold makes every guided task
  // "close") or when the search was long all the same.
  const bool far =
      example.distance.total > conciseness.guided_insert_fraction * comparison.max_distance;
  const bool unguided = conciseness.unguided_search_iterations > 0 &&
                        search_iterations >= conciseness.unguided_search_iterations;
  if (example.found() && !far && !unguided) return InsertDecision::kSkippedSimilar;
  if (search_iterations < conciseness.min_search_iterations) return InsertDecision::kSkippedEasy;
  if (!has_attractors) return InsertDecision::kSkippedTrivial;
  if (conciseness.max_entries > 0 && db_size >= conciseness.max_entries)
    return InsertDecision::kSkippedFull;
  if (!db_writable) return InsertDecision::kSkippedReadOnly;
  if (!example.found()) return InsertDecision::kInsertedScratch;
  return far ? InsertDecision::kInsertedNovel : InsertDecision::kInsertedUnguided;
}

AgpPlanner::AgpPlanner(const Model& model, const Group& group, TaskDatabase& database,
                       AgpSettings settings)
    : model_(model),
      group_(group),
      database_(database),
      settings_(std::move(settings)),
      data_(model) {
  settings_.validate();
  const ModelSignature s = model_signature(model, group);
  AGP_DEMAND(s == database.signature(),
             "AGP planner: task database '"
                 << database.path() << "' is for model '" << database.signature().model_name
                 << "', group '" << database.signature().group_name << "' (signature "
                 << database.signature().hash_hex() << "), the planner for model '" << s.model_name
                 << "', group '" << s.group_name << "' (signature " << s.hash_hex() << ")");
}

bool AgpPlanner::query_usable(ConfigView start, ConfigView goal) const {
  const ConfigSpace& cs = space();
  const auto nq = static_cast<std::size_t>(cs.nq());
  return start.size() == nq && goal.size() == nq && cs.is_finite(start) && cs.is_finite(goal);
}

TaskRecord AgpPlanner::make_record(ConfigView start, ConfigView goal, LocalObstacles obstacles,
                                   const Path& raw_path, const AttractorExtraction& extraction,
                                   const ExampleMatch& example) {
  TaskRecord r;
  r.c_init = Eigen::Map<const VecX>(start.data(), static_cast<Eigen::Index>(start.size()));
  r.c_goal = Eigen::Map<const VecX>(goal.data(), static_cast<Eigen::Index>(goal.size()));
  r.attractors = extraction.configurations(raw_path);
  r.obstacles = std::move(obstacles);
  r.scenario = settings_.scenario;
  r.source = example.found() ? TaskSource::kGuided : TaskSource::kScratch;
  r.example_id = example.found() ? example.id : 0;
  r.validation_insertions = extraction.validation_insertions;
  return r;
}

void AgpPlanner::insert(AgpResult& result, TaskRecord record) {
  const auto t0 = Clock::now();
  try {
    result.inserted_id = database_.insert(std::move(record));
  } catch (const Error& e) {
    // The query itself succeeded; the database stays as it was (one transaction per insert).
    result.decision = InsertDecision::kFailed;
    result.db_error = e.what();
  }
  result.insert_time_s = seconds_since(t0);
}

}  // namespace agp
