#include "agp/io/bench_results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "agp/core/error.hpp"

namespace agp {

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, values.size() - 1);
  const double f = pos - static_cast<double>(lo);
  return values[lo] * (1.0 - f) + values[hi] * f;
}

namespace {

std::vector<const BenchRecord*> records_of(const BenchRun& run, const std::string& planner) {
  std::vector<const BenchRecord*> out;
  for (const auto& r : run.records)
    if (r.planner == planner) out.push_back(&r);
  std::sort(out.begin(), out.end(),
            [](const BenchRecord* a, const BenchRecord* b) { return a->task < b->task; });
  return out;
}

std::ofstream open_out(const std::filesystem::path& p) {
  std::ofstream f(p);
  AGP_DEMAND(f.good(), "cannot write '" << p.string() << "'");
  return f;
}

void close_out(std::ofstream& f, const std::filesystem::path& p) {
  f.flush();
  AGP_DEMAND(f.good(), "error while writing '" << p.string() << "'");
}

// Escapes text for XML.
std::string xml(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

// A total time for the legend with three significant digits in s or ms: short runs total
// well under 10 ms, which two decimals of seconds would show as 0.00 s.
std::string seconds_label(double s) {
  char buf[32];
  if (s >= 1.0 || s == 0.0 || !std::isfinite(s))
    std::snprintf(buf, sizeof buf, "%.2f s", s);
  else if (s >= 1e-3)
    std::snprintf(buf, sizeof buf, "%.3g ms", s * 1e3);
  else
    std::snprintf(buf, sizeof buf, "%.3g us", s * 1e6);
  return buf;
}

void write_svg(const BenchRun& run, const std::vector<PlannerSummary>& sums,
               const std::filesystem::path& p) {
  // Figure 2.5 of the thesis: per-task time of each planner (log scale, since times span
  // microseconds to the time limit) and the size of the task database (right axis).
  const double W = 900, H = 420, L = 70, R = 70, T = 40, B = 50;
  const double pw = W - L - R, ph = H - T - B;
  double tmin = 1e-6, tmax = std::max(run.time_limit_s, 1e-3);
  double min_seen = 1e30;
  std::uint64_t dbmax = 1;
  for (const auto& r : run.records) {
    if (r.time_s > 0) min_seen = std::min(min_seen, r.time_s);
    dbmax = std::max(dbmax, r.db_entries);
  }
  if (min_seen < 1e30) tmin = std::pow(10.0, std::floor(std::log10(std::max(min_seen, 1e-7))));
  const double lmin = std::log10(tmin), lmax = std::log10(tmax);
  const int n = std::max(run.tasks, 1);
  auto x_of = [&](double task) { return L + pw * (task + 0.5) / n; };
  auto y_of = [&](double t) {
    const double lt = std::log10(std::clamp(t, tmin, tmax));
    return T + ph * (1.0 - (lt - lmin) / (lmax - lmin));
  };
  auto y_db = [&](double e) { return T + ph * (1.0 - e / static_cast<double>(dbmax)); };
  static const char* colors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd",
                                 "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f"};
  auto f = open_out(p);
  f << std::fixed << std::setprecision(2);
  f << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  f << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  f << "<text x=\"" << L << "\" y=\"20\" font-size=\"14\">" << xml(run.scenario)
    << ": time per task (log scale) and task database size</text>\n";
  // Axes and decade grid lines.
  f << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (int d = static_cast<int>(std::ceil(lmin)); d <= static_cast<int>(std::floor(lmax)); ++d) {
    const double y = y_of(std::pow(10.0, d));
    f << "<line x1=\"" << L << "\" x2=\"" << L + pw << "\" y1=\"" << y << "\" y2=\"" << y
      << "\" stroke=\"#ddd\"/>\n";
    std::ostringstream lab;
    const double v = std::pow(10.0, d);
    if (v >= 1)
      lab << v << " s";
    else if (v >= 1e-3)
      lab << v * 1e3 << " ms";
    else
      lab << v * 1e6 << " us";
    f << "<text x=\"" << L - 5 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << lab.str()
      << "</text>\n";
  }
  f << "<text x=\"" << L + pw / 2 << "\" y=\"" << H - 10
    << "\" text-anchor=\"middle\">task</text>\n";
  for (int k = 0; k <= 4; ++k) {
    const double task = (n - 1) * k / 4.0;
    f << "<text x=\"" << x_of(task) << "\" y=\"" << T + ph + 16 << "\" text-anchor=\"middle\">"
      << static_cast<int>(std::lround(task)) << "</text>\n";
    const double e = static_cast<double>(dbmax) * k / 4.0;
    f << "<text x=\"" << L + pw + 5 << "\" y=\"" << y_db(e) + 4 << "\">"
      << static_cast<long long>(std::lround(e)) << "</text>\n";
  }
  f << "<text x=\"" << W - 12 << "\" y=\"" << T + ph / 2 << "\" transform=\"rotate(90 " << W - 12
    << " " << T + ph / 2 << ")\" text-anchor=\"middle\">database entries</text>\n";
  bool any_db = false;
  for (std::size_t i = 0; i < run.planners.size(); ++i) {
    const auto recs = records_of(run, run.planners[i]);
    const char* c = colors[i % 8];
    f << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"1.2\" points=\"";
    for (const auto* r : recs) f << x_of(r->task) << "," << y_of(r->time_s) << " ";
    f << "\"/>\n";
    std::uint64_t last = 0;
    for (const auto* r : recs) last = std::max(last, r->db_entries);
    if (last > 0) {
      any_db = true;
      f << "<polyline fill=\"none\" stroke=\"" << c
        << "\" stroke-dasharray=\"5,3\" stroke-width=\"1.5\" points=\"";
      for (const auto* r : recs)
        f << x_of(r->task) << "," << y_db(static_cast<double>(r->db_entries)) << " ";
      f << "\"/>\n";
    }
    const auto& s = sums[i];
    f << "<rect x=\"" << L + 10 << "\" y=\"" << T + 8 + 16 * i
      << "\" width=\"12\" height=\"3\" fill=\"" << c << "\"/><text x=\"" << L + 28 << "\" y=\""
      << T + 13 + 16 * i << "\">" << xml(s.planner) << ": total " << seconds_label(s.total_time_s)
      << ", " << s.solved << "/" << s.tasks << " solved</text>\n";
  }
  if (any_db)
    f << "<text x=\"" << L + pw - 10 << "\" y=\"" << T + 14
      << "\" text-anchor=\"end\">dashed: database entries</text>\n";
  f << "</svg>\n";
  close_out(f, p);
}

}  // namespace

std::vector<PlannerSummary> summarize(const BenchRun& run) {
  std::vector<PlannerSummary> out;
  for (const auto& name : run.planners) {
    PlannerSummary s;
    s.planner = name;
    if (const auto it = run.background_write_s.find(name); it != run.background_write_s.end())
      s.background_write_s = it->second;
    std::vector<double> ms;
    double checks = 0, nodes = 0, lj = 0, le = 0;
    for (const auto* r : records_of(run, name)) {
      ++s.tasks;
      s.pick_time_s += r->experience.pick_time_s;
      s.extract_time_s += r->experience.extract_time_s;
      s.insert_time_s += r->experience.insert_time_s;
      ms.push_back(r->time_s * 1e3);
      s.total_time_s += r->time_s;
      checks += static_cast<double>(r->collision_checks);
      nodes += static_cast<double>(r->nodes);
      s.db_entries = r->db_entries;
      if (r->status == PlanStatus::kSolved) {
        ++s.solved;
        lj += r->path_length_joint;
        le += r->path_length_ee_m;
      }
    }
    if (s.tasks > 0) {
      s.success_rate = static_cast<double>(s.solved) / s.tasks;
      s.median_ms = percentile(ms, 0.5);
      s.p95_ms = percentile(ms, 0.95);
      s.p99_ms = percentile(ms, 0.99);
      s.max_ms = *std::max_element(ms.begin(), ms.end());
      s.mean_collision_checks = checks / s.tasks;
      s.mean_nodes = nodes / s.tasks;
    }
    if (s.solved > 0) {
      s.mean_path_length_joint = lj / s.solved;
      s.mean_path_length_ee_m = le / s.solved;
    }
    out.push_back(s);
  }
  return out;
}

void write_bench_outputs(const BenchRun& run, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  AGP_DEMAND(!ec, "cannot create output folder '" << dir << "': " << ec.message());
  const auto sums = summarize(run);

  nlohmann::json j;
  j["scenario"] = run.scenario;
  j["seed"] = run.seed;
  j["tasks"] = run.tasks;
  j["time_limit_s"] = run.time_limit_s;
  j["machine"] = run.machine;
  j["git_sha"] = run.git_sha;
  j["command"] = run.command;
  j["planners"] = nlohmann::json::array();
  for (const auto& s : sums) {
    j["planners"].push_back({{"planner", s.planner},
                             {"tasks", s.tasks},
                             {"solved", s.solved},
                             {"success_rate", s.success_rate},
                             {"total_time_s", s.total_time_s},
                             {"median_ms", s.median_ms},
                             {"p95_ms", s.p95_ms},
                             {"p99_ms", s.p99_ms},
                             {"max_ms", s.max_ms},
                             {"mean_collision_checks", s.mean_collision_checks},
                             {"mean_nodes", s.mean_nodes},
                             {"mean_path_length_joint", s.mean_path_length_joint},
                             {"mean_path_length_ee_m", s.mean_path_length_ee_m},
                             {"db_entries", s.db_entries},
                             {"background_write_s", s.background_write_s},
                             {"pick_time_s", s.pick_time_s},
                             {"extract_time_s", s.extract_time_s},
                             {"insert_time_s", s.insert_time_s}});
  }
  {
    const fs::path p = fs::path(dir) / "summary.json";
    auto f = open_out(p);
    f << j.dump(2) << "\n";
    close_out(f, p);
  }
  {
    const fs::path p = fs::path(dir) / "tasks.csv";
    auto f = open_out(p);
    f << "planner,task,status,time_s,collision_checks,nodes,iterations,path_length_joint,"
         "path_length_ee_m,db_entries,used_example,search_collision_checks,examples,"
         "example_distance,attractor_switches,attractor_skips,insert_decision,pick_time_s,"
         "extract_time_s,insert_time_s,validation_collision_checks,search_time_s,simplify_time_s\n";
    f << std::setprecision(9);
    for (const auto& name : run.planners)
      for (const auto* r : records_of(run, name)) {
        const ExperienceRecord& x = r->experience;
        f << r->planner << "," << r->task << "," << to_string(r->status) << "," << r->time_s << ","
          << r->collision_checks << "," << r->nodes << "," << r->iterations << ","
          << r->path_length_joint << "," << r->path_length_ee_m << "," << r->db_entries << ","
          << (r->used_example ? 1 : 0) << "," << r->search_collision_checks << "," << x.examples
          << "," << x.example_distance << "," << x.attractor_switches << "," << x.attractor_skips
          << "," << x.insert_decision << "," << x.pick_time_s << "," << x.extract_time_s << ","
          << x.insert_time_s << "," << r->validation_collision_checks << "," << r->search_time_s
          << "," << r->simplify_time_s << "\n";
      }
    close_out(f, p);
  }
  {
    const fs::path p = fs::path(dir) / "report.md";
    auto f = open_out(p);
    f << "# agp bench: " << run.scenario << "\n\n"
      << "- tasks: " << run.tasks << ", seed: " << run.seed << ", time limit: " << run.time_limit_s
      << " s\n- machine: " << run.machine << "\n- git: " << run.git_sha << "\n- command: `"
      << run.command << "`\n\n";
    f << "| planner | solved | total time (s) | median (ms) | p95 (ms) | p99 (ms) | max (ms) | "
         "collision checks / task | tree nodes / task | path length (joint) | EE path (m) | "
         "db entries |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    f << std::fixed;
    for (const auto& s : sums) {
      f << "| " << s.planner << " | " << s.solved << "/" << s.tasks << " | " << std::setprecision(3)
        << s.total_time_s << " | " << s.median_ms << " | " << s.p95_ms << " | " << s.p99_ms << " | "
        << s.max_ms << " | " << std::setprecision(0) << s.mean_collision_checks << " | "
        << s.mean_nodes << " | " << std::setprecision(3) << s.mean_path_length_joint << " | "
        << s.mean_path_length_ee_m << " | " << s.db_entries << " |\n";
    }
    if (sums.size() > 1) {
      f << "\nRatios of total time, measured in this run:\n\n";
      for (std::size_t a = 0; a < sums.size(); ++a)
        for (std::size_t b = 0; b < sums.size(); ++b)
          if (a != b && sums[b].total_time_s > 0)
            f << "- " << sums[a].planner << " / " << sums[b].planner << ": " << std::setprecision(3)
              << sums[a].total_time_s / sums[b].total_time_s << "\n";
    }
    f << "\n![time per task](time_per_task.svg)\n";
    close_out(f, p);
  }
  write_svg(run, sums, fs::path(dir) / "time_per_task.svg");
}

}  // namespace agp
