#include "qplan/bench/bench_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "qplan/errors.hpp"
#include "qplan/runtime/output_names.hpp"
#include "qplan/runtime/stats.hpp"

namespace qplan::bench {

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

constexpr const char* kColumns[] = {"task_set",
                                    "task",
                                    "map",
                                    "start_x",
                                    "start_y",
                                    "goal_x",
                                    "goal_y",
                                    "three_action_drivable",
                                    "planner",
                                    "status",
                                    "success",
                                    "time_s",
                                    "path_length",
                                    "optimal_length",
                                    "length_ratio",
                                    "simplified_length",
                                    "collision_checks",
                                    "new_obstacles",
                                    "global_plans",
                                    "replans",
                                    "global_planning_time_s",
                                    "execution_time_s"};
constexpr std::size_t kColumnCount = sizeof kColumns / sizeof kColumns[0];

}  // namespace

const char* resultsCsvHeader() {
  static const std::string header = [] {
    std::string h;
    for (const char* c : kColumns) h += (h.empty() ? "" : ",") + std::string(c);
    return h;
  }();
  return header.c_str();
}

BenchRow parseResultsRow(const std::string& line, const std::string& where) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (cells.size() != kColumnCount)
    throw FileFormatError(where + ": " + std::to_string(cells.size()) + " columns, expected " +
                          std::to_string(kColumnCount) + " (" + resultsCsvHeader() + ")");
  const auto number = [&](std::size_t column) {
    const std::string& text = cells[column];
    std::size_t used = 0;
    double v = std::nan("");
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (text.empty() || used != text.size() || std::isnan(v))
      throw FileFormatError(where + ": column " + kColumns[column] + " is '" + text +
                            "', expected a number");
    return v;
  };
  const auto flag = [&](std::size_t column) {
    if (cells[column] != "0" && cells[column] != "1")
      throw FileFormatError(where + ": column " + kColumns[column] + " is '" + cells[column] +
                            "', expected 0 or 1");
    return cells[column] == "1";
  };
  BenchRow r;
  r.task_set = cells[0];
  const double task = number(1);
  if (task < 0 || task != std::floor(task))
    throw FileFormatError(where + ": column task is '" + cells[1] + "', expected an index");
  r.task = static_cast<std::size_t>(task);
  r.drivable = flag(7);
  r.planner = cells[8];
  if (r.task_set.empty() || r.planner.empty())
    throw FileFormatError(where + ": an empty task_set or planner");
  r.success = flag(10);
  r.time_s = number(11);
  r.path_length = number(12);
  r.optimal_length = number(13);
  r.simplified_length = cells[15].empty() ? std::nan("") : number(15);
  r.collision_checks = number(16);
  r.new_obstacles = static_cast<long>(number(17));
  r.has_execution_stats = !cells[19].empty();
  if (r.has_execution_stats) {
    r.replans = number(19);
    r.global_planning_time_s = number(20);
  }
  return r;
}

nlohmann::json toJson(const SummaryTaskSet& set, std::size_t tasks) {
  nlohmann::json planners = nlohmann::json::array();
  for (const auto& p : set.planners)
    planners.push_back({{"name", p.name}, {"type", p.type}, {"time_limit_s", p.time_limit}});
  return {{"name", set.name},
          {"planners", std::move(planners)},
          {"has_new_obstacles", set.has_new_obstacles},
          {"tasks", tasks}};
}

SummaryTaskSet summaryTaskSetFromJson(const nlohmann::json& j, const std::string& where,
                                      std::size_t& tasks) {
  SummaryTaskSet s;
  try {
    s.name = j.at("name").get<std::string>();
    for (const auto& p : j.at("planners"))
      s.planners.push_back({p.at("name").get<std::string>(), p.at("type").get<std::string>(),
                            p.at("time_limit_s").get<double>()});
    s.has_new_obstacles = j.at("has_new_obstacles").get<bool>();
    tasks = j.at("tasks").get<std::size_t>();
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(where + ": task_set_plan: " + e.what());
  }
  if (s.name.empty() || s.planners.empty() || tasks == 0)
    throw FileFormatError(where + ": task_set_plan: a set without a name, planners or tasks");
  // The set's name names the merged <set>.log and the shards'
  // <set>.experiments.jsonl.gz; planner names are rows: the one name rule,
  // as when the bench config was read.
  const auto require = [&where](const std::string& key, const std::string& name) {
    const std::string problem = runtime::outputNameProblem(name);
    if (!problem.empty())
      throw FileFormatError(where + ": task_set_plan: " + key + ": " + problem + "; expected " +
                            runtime::outputNameRule() +
                            " (a bench writes no other; merge joins it to paths)");
  };
  require("name", s.name);
  for (const auto& p : s.planners) require(s.name + ".planners.name", p.name);
  return s;
}

BenchSummary::BenchSummary(nlohmann::json header) : summary_(std::move(header)) {
  table_ << "| task set | planner | tasks | success | path ratio | simplified ratio | "
            "median time (ms) | p95 time (ms) | median collision checks | mean re-plans | "
            "global planning share |\n"
         << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  // The learned planners' motion-model ceiling.
  ceilings_ << "\nTasks the paper's three-action motion model can drive at all (no corner "
               "cutting, from the heading toward the goal; the ceiling of the policy planners "
               "trained with the three actions; weights trained with turning in place, "
               "actions: paper3_plus_spin, can drive every task grid A* solves):\n\n";
}

void BenchSummary::add(const BenchRow& row) {
  tasks_[row.task] = {row.drivable, row.new_obstacles};
  Tally& t = tally_[row.planner];
  ++t.runs;
  t.times.push_back(row.time_s);
  t.checks.push_back(row.collision_checks);
  if (row.has_execution_stats) {
    t.replans.push_back(row.replans);
    t.global_times.push_back(row.global_planning_time_s);
  }
  if (row.success) {
    ++t.successes;
    t.ratios.push_back(row.path_length / row.optimal_length);
    if (std::isfinite(row.simplified_length))
      t.simplified_ratios.push_back(row.simplified_length / row.optimal_length);
  }
}

void BenchSummary::endTaskSet(const SummaryTaskSet& set) {
  if (tasks_.empty()) {
    tally_.clear();
    return;
  }
  nlohmann::json& js = summary_["task_sets"][set.name];
  const auto task_count = static_cast<long>(tasks_.size());
  js["tasks"] = task_count;
  long drivable = 0;
  double added = 0.0;
  for (const auto& [index, task] : tasks_) {
    drivable += task.first ? 1 : 0;
    added += static_cast<double>(task.second);
  }
  js["three_action_drivable"] = drivable;
  ceilings_ << "- " << set.name << ": " << drivable << " of " << task_count << " ("
            << fmt(100.0 * static_cast<double>(drivable) / static_cast<double>(task_count), 1)
            << "%)\n";
  if (set.has_new_obstacles) js["mean_new_obstacles"] = added / static_cast<double>(task_count);
  for (const SummaryPlanner& entry : set.planners) {
    const Tally& t = tally_[entry.name];
    const double success = static_cast<double>(t.successes) / t.runs;
    const auto [lo, hi] = runtime::wilsonInterval95(t.successes, t.runs);
    const double ratio = mean(t.ratios), sratio = mean(t.simplified_ratios);
    const double median_ms = 1e3 * quantile(t.times, 0.5), p95_ms = 1e3 * quantile(t.times, 0.95);
    const double checks = quantile(t.checks, 0.5);
    nlohmann::json& jp = js["planners"][entry.name];
    jp["type"] = entry.type;
    jp["time_limit_s"] = entry.time_limit;
    jp["runs"] = t.runs;
    jp["successes"] = t.successes;
    jp["success_rate"] = success;
    jp["success_wilson95"] = {lo, hi};
    jp["mean_length_ratio"] = finiteOrNull(ratio);
    jp["mean_simplified_length_ratio"] = finiteOrNull(sratio);
    jp["median_time_ms"] = median_ms;
    jp["p95_time_ms"] = p95_ms;
    jp["median_collision_checks"] = checks;
    double global_total = 0.0, time_total = 0.0;
    for (double g : t.global_times) global_total += g;
    for (double x : t.times) time_total += x;
    const double replans = mean(t.replans);
    const double global_share = t.global_times.empty() ? std::nan("") : global_total / time_total;
    jp["mean_replans"] = finiteOrNull(replans);
    jp["global_planning_time_share"] = finiteOrNull(global_share);
    table_ << "| " << set.name << " | " << entry.name << " | " << t.runs << " | "
           << fmt(100.0 * success, 1) << "% | " << fmt(ratio, 3) << " | " << fmt(sratio, 3) << " | "
           << fmt(median_ms, 2) << " | " << fmt(p95_ms, 2) << " | " << fmt(checks, 0) << " | "
           << fmt(replans, 2) << " | " << fmt(global_share, 2) << " |\n";
  }
  tally_.clear();
  tasks_.clear();
}

std::string BenchSummary::markdown() const {
  return table_.str() + ceilings_.str();
}

nlohmann::json BenchSummary::json(const nlohmann::json& extra) const {
  nlohmann::json out = summary_;
  for (const auto& [key, value] : extra.items()) out[key] = value;
  return out;
}

}  // namespace qplan::bench
