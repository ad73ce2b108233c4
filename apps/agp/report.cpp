// agp report: tables from `agp bench` result folders (their summary.json), never typed by hand.
//   --thesis   the layout of the thesis's Table 2.1 (Jiang 2007, 2.4: accumulated time of AGP and
//              RRT over 200 consecutive tasks, database entries) with the thesis's figures beside
//              ours, for the runs of scenarios thesis_a..thesis_d;
//   (default)  one table per run with every planner it ran, for docs/benchmarks.md.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "agp/core/error.hpp"
#include "commands.hpp"

namespace agp::cli {
namespace {

using nlohmann::json;

struct ReportOptions {
  std::vector<std::string> dirs;
  bool thesis = false;
  std::string out;  // empty: stdout
};

// Table 2.1 of the thesis (seconds for 200 tasks, 5 s limit; 2007 hardware).
struct ThesisColumn {
  const char* scenario;
  const char* label;
  double agp_s, rrt_s;
  int db_entries;
};
constexpr ThesisColumn kTable21[] = {
    {"thesis_a", "3(a)", 274.058, 518.133, 11},
    {"thesis_b", "3(b)", 341.754, 671.404, 11},
    {"thesis_c", "3(c)", 226.879, 302.501, 13},
    {"thesis_d", "3(d)", 153.342, 221.329, 13},
};
// Figure 2.5's text gives one success rate per planner over all its experiments, not one per
// scenario: AGP 98.5 %, RRT 94 %.
constexpr double kThesisAgpSuccess = 0.985;
constexpr double kThesisRrtSuccess = 0.94;

json load_summary(const std::string& dir) {
  const std::string file = dir + "/summary.json";
  std::ifstream in(file);
  AGP_DEMAND(in.good(), "report: cannot open '" << file << "' (not an `agp bench` output folder?)");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    AGP_THROW("report: '" << file << "' is not valid JSON: " << e.what());
  }
  for (const char* key : {"scenario", "planners", "tasks", "seed", "time_limit_s"}) {
    AGP_DEMAND(j.contains(key), "report: '" << file << "' has no '" << key << "' key");
  }
  AGP_DEMAND(j["planners"].is_array(), "report: '" << file << "': 'planners' is not an array");
  return j;
}

// A string member or `fallback` (json::value() trips GCC 12's -Wnull-dereference when inlined).
std::string text_of(const json& j, const char* key, const char* fallback) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_string()) return fallback;
  return it->get_ref<const std::string&>();
}

const json* planner_of(const json& run, const std::string& name) {
  for (const json& p : run["planners"]) {
    if (text_of(p, "planner", "") == name) return &p;
  }
  return nullptr;
}

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string provenance(const std::vector<json>& runs) {
  std::ostringstream os;
  std::map<std::string, int> machines, shas;
  for (const json& r : runs) {
    ++machines[text_of(r, "machine", "unknown")];
    ++shas[text_of(r, "git_sha", "unknown")];
  }
  os << "Machine:";
  for (const auto& [m, n] : machines)
    os << " " << m << (machines.size() > 1 ? " (" + std::to_string(n) + " runs)" : "");
  os << "; git";
  for (const auto& [s, n] : shas) os << " " << s;
  os << ".\n\n";
  for (const json& r : runs) {
    if (r.contains("command")) os << "    " << r["command"].get<std::string>() << "\n";
  }
  return os.str();
}

std::string thesis_table(const std::vector<json>& runs) {
  std::vector<const ThesisColumn*> cols;
  std::vector<const json*> ours;
  for (const ThesisColumn& c : kTable21) {
    for (const json& r : runs) {
      if (r["scenario"].get<std::string>() == c.scenario) {
        cols.push_back(&c);
        ours.push_back(&r);
        break;
      }
    }
  }
  AGP_DEMAND(!cols.empty(),
             "report --thesis: none of the folders is a run of thesis_a, thesis_b, thesis_c or "
             "thesis_d (their summary.json 'scenario')");
  std::ostringstream os;
  os << "| Table 2.1 | ";
  for (const auto* c : cols) os << c->label << " | ";
  os << "\n|---|";
  for (std::size_t i = 0; i < cols.size(); ++i) os << "---:|";
  os << "\n";
  auto row = [&](const std::string& name, auto cell) {
    os << "| " << name << " | ";
    for (std::size_t i = 0; i < cols.size(); ++i) os << cell(*cols[i], *ours[i]) << " | ";
    os << "\n";
  };
  auto total = [](const json& run, const char* planner) -> std::optional<double> {
    const json* p = planner_of(run, planner);
    if (p == nullptr) return std::nullopt;
    return (*p)["total_time_s"].get<double>();
  };
  row("AGP, thesis (s)", [](const ThesisColumn& c, const json&) { return fmt(c.agp_s, 3); });
  row("RRT, thesis (s)", [](const ThesisColumn& c, const json&) { return fmt(c.rrt_s, 3); });
  row("DB entries, thesis",
      [](const ThesisColumn& c, const json&) { return std::to_string(c.db_entries); });
  row("AGP / RRT, thesis",
      [](const ThesisColumn& c, const json&) { return fmt(c.agp_s / c.rrt_s, 2); });
  row("AGP, ours (s)", [&](const ThesisColumn&, const json& r) {
    const auto t = total(r, "agp");
    return t ? fmt(*t, 3) : std::string("-");
  });
  row("RRT-Connect, ours (s)", [&](const ThesisColumn&, const json& r) {
    const auto t = total(r, "rrtconnect");
    return t ? fmt(*t, 3) : std::string("-");
  });
  row("DB entries, ours", [](const ThesisColumn&, const json& r) {
    const json* p = planner_of(r, "agp");
    return p ? std::to_string((*p)["db_entries"].get<std::uint64_t>()) : std::string("-");
  });
  row("AGP / RRT, ours (target <= 0.5)", [&](const ThesisColumn&, const json& r) {
    const auto a = total(r, "agp"), b = total(r, "rrtconnect");
    return a && b && *b > 0 ? fmt(*a / *b, 2) : std::string("-");
  });
  row("AGP success, ours", [](const ThesisColumn&, const json& r) {
    const json* p = planner_of(r, "agp");
    return p ? fmt(100 * (*p)["success_rate"].get<double>(), 1) + " %" : std::string("-");
  });
  row("RRT-Connect success, ours", [](const ThesisColumn&, const json& r) {
    const json* p = planner_of(r, "rrtconnect");
    return p ? fmt(100 * (*p)["success_rate"].get<double>(), 1) + " %" : std::string("-");
  });
  row("AGP median / p99 per task (ms)", [](const ThesisColumn&, const json& r) {
    const json* p = planner_of(r, "agp");
    return p ? fmt((*p)["median_ms"].get<double>(), 2) + " / " +
                   fmt((*p)["p99_ms"].get<double>(), 2)
             : std::string("-");
  });
  row("checks per task, AGP / RRT-Connect", [](const ThesisColumn&, const json& r) {
    const json* a = planner_of(r, "agp");
    const json* b = planner_of(r, "rrtconnect");
    return (a ? fmt((*a)["mean_collision_checks"].get<double>(), 0) : std::string("-")) + " / " +
           (b ? fmt((*b)["mean_collision_checks"].get<double>(), 0) : std::string("-"));
  });
  os << "\nTasks per run: ";
  for (std::size_t i = 0; i < cols.size(); ++i) {
    os << (i ? ", " : "") << cols[i]->label << " " << (*ours[i])["tasks"].get<int>() << " (seed "
       << (*ours[i])["seed"].get<std::uint64_t>() << ", limit "
       << fmt((*ours[i])["time_limit_s"].get<double>(), 1) << " s)";
  }
  os << ". The thesis ran 200 tasks per scenario with a 5 s limit on 2007 hardware and gives "
        "one success rate per planner over all four scenarios (the text of its figure 2.5): AGP "
     << fmt(100 * kThesisAgpSuccess, 1) << " %, RRT " << fmt(100 * kThesisRrtSuccess, 0) << " %.\n";
  return os.str();
}

std::string full_table(const json& run) {
  std::ostringstream os;
  os << "**" << run["scenario"].get<std::string>() << "**: " << run["tasks"].get<int>()
     << " tasks, seed " << run["seed"].get<std::uint64_t>() << ", time limit "
     << fmt(run["time_limit_s"].get<double>(), 1) << " s per task.\n\n";
  os << "| planner | solved | total s | x rrtconnect | median ms | p95 ms | p99 ms | max ms | "
        "checks/task | nodes/task | path (joint) | path (EE, m) | DB entries |\n";
  os << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  const json* ref = planner_of(run, "rrtconnect");
  const double ref_total = ref ? (*ref)["total_time_s"].get<double>() : std::nan("");
  for (const json& p : run["planners"]) {
    const double total = p["total_time_s"].get<double>();
    os << "| " << p["planner"].get<std::string>() << " | " << p["solved"].get<int>() << "/"
       << p["tasks"].get<int>() << " | " << fmt(total, 3) << " | "
       << (ref_total > 0 ? fmt(total / ref_total, 2) : std::string("-")) << " | "
       << fmt(p["median_ms"].get<double>(), 2) << " | " << fmt(p["p95_ms"].get<double>(), 2)
       << " | " << fmt(p["p99_ms"].get<double>(), 2) << " | " << fmt(p["max_ms"].get<double>(), 1)
       << " | " << fmt(p["mean_collision_checks"].get<double>(), 0) << " | "
       << fmt(p["mean_nodes"].get<double>(), 0) << " | "
       << fmt(p["mean_path_length_joint"].get<double>(), 2) << " | "
       << fmt(p["mean_path_length_ee_m"].get<double>(), 2) << " | "
       << p["db_entries"].get<std::uint64_t>() << " |\n";
  }
  return os.str();
}

int run_report(const ReportOptions& o) {
  AGP_DEMAND(!o.dirs.empty(), "report: give at least one `agp bench` output folder");
  std::vector<json> runs;
  for (const std::string& d : o.dirs) runs.push_back(load_summary(d));
  std::ostringstream os;
  try {
    if (o.thesis) {
      os << thesis_table(runs) << "\n";
    } else {
      for (const json& r : runs) os << full_table(r) << "\n";
    }
  } catch (const json::exception& e) {
    // A summary.json with a missing or mistyped planner field (not written by this agp).
    std::ostringstream dirs;
    for (const std::string& d : o.dirs) dirs << " " << d;
    AGP_THROW("report: a summary.json in" << dirs.str() << " lacks a field or has one of the "
                                          << "wrong type: " << e.what());
  }
  os << provenance(runs);
  if (o.out.empty()) {
    std::cout << os.str();
  } else {
    std::ofstream f(o.out);
    AGP_DEMAND(f.good(), "report: cannot write '" << o.out << "'");
    f << os.str();
    AGP_DEMAND(f.good(), "report: writing '" << o.out << "' failed");
  }
  return 0;
}

}  // namespace

void add_report_command(CLI::App& app, Runner& run) {
  auto o = std::make_shared<ReportOptions>();
  auto* sub = app.add_subcommand(
      "report",
      "Markdown tables from `agp bench` output folders (--thesis: the layout of the "
      "thesis's Table 2.1 with its figures beside ours)");
  sub->add_option("dirs", o->dirs, "Output folders of `agp bench`")->required();
  sub->add_flag("--thesis", o->thesis, "Table 2.1 layout for the thesis_a..d runs");
  sub->add_option("--out", o->out, "Write to this file instead of stdout");
  sub->callback([&run, o] { run = [o] { return run_report(*o); }; });
}

}  // namespace agp::cli
