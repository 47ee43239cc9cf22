#include "bench_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "qplan/errors.hpp"
#include "qplan/runtime/components.hpp"
#include "qplan/runtime/process.hpp"
#include "qplan/stats.hpp"

namespace fs = std::filesystem;

namespace qplan::app {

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

/// The sensor and policy plugin files of a learned planner, in `qplan
/// train`'s summary.json format.
nlohmann::json pluginsOf(const bridge::LoadedPolicy& policy) {
  LoadedPlugins loaded;
  for (const auto& p : policy.plugins()) loaded.push_back({p.role, p.info});
  return nlohmann::json::parse(toJson(loaded));
}

}  // namespace

BenchReport::BenchReport(const BenchConfig& config, const std::string& out_dir)
    : config_(config),
      out_dir_(out_dir),
      csv_file_(out_dir + "/results.csv"),
      csv_(csv_file_.stream()),
      dump_(out_dir + "/paths.jsonl.gz") {
  csv_ << "task_set,task,map,start_x,start_y,goal_x,goal_y,three_action_drivable,planner,status,"
          "success,time_s,path_length,optimal_length,length_ratio,simplified_length,"
          "collision_checks,new_obstacles,global_plans,replans,global_planning_time_s,"
          "execution_time_s\n";
  summary_["config"] = config.path;
  summary_["seed"] = config.seed;
  summary_["robot_radius_cells"] = config.robot_radius;
  for (const auto& p : config.planners)
    if (p.policy) summary_["plugins"][p.name] = pluginsOf(*p.policy);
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

void BenchReport::addTask(const TaskSet& set, std::size_t index,
                          const ompl::tools::Benchmark::CompleteExperiment& experiment,
                          const std::vector<std::shared_ptr<bridge::BenchPlanner>>& planners) {
  const BenchTask& task = set.tasks[index];
  for (const auto& pe : experiment.planners) {
    const std::string name = pe.name.substr(pe.name.find('_') + 1);
    const auto& run = pe.runs.at(0);
    const auto get = [&](const std::string& key) -> std::string {
      const auto it = run.find(key);
      return it == run.end() ? std::string() : it->second;
    };
    const bool success = get("exact INTEGER") == "1";
    const double time = std::stod(get("time REAL"));
    const double length = std::stod(get("path length REAL"));
    const std::string simplified = get("simplified length REAL");
    Tally& t = tally_[name];
    ++t.runs;
    t.times.push_back(time);
    t.checks.push_back(std::stod(get("solve collision checks INTEGER")));
    if (const std::string replans = get("replans INTEGER"); !replans.empty()) {
      t.replans.push_back(std::stod(replans));
      t.global_times.push_back(std::stod(get("global planning time REAL")));
    }
    if (success) {
      ++t.successes;
      t.ratios.push_back(length / task.optimal);
      if (!simplified.empty()) t.simplified_ratios.push_back(std::stod(simplified) / task.optimal);
    }
    csv_ << set.name << ',' << index << ',' << task.map_name << ',' << task.start.x << ','
         << task.start.y << ',' << task.goal.x << ',' << task.goal.y << ','
         << (task.drivable ? 1 : 0) << ',' << name << ',' << get("status ENUM") << ','
         << (success ? 1 : 0) << ',' << get("time REAL") << ',' << get("path length REAL") << ','
         << get("optimal length REAL") << ',' << get("length ratio REAL") << ',' << simplified
         << ',' << get("solve collision checks INTEGER") << ',' << task.new_obstacles.size() << ','
         << get("global plans INTEGER") << ',' << get("replans INTEGER") << ','
         << get("global planning time REAL") << ',' << get("execution time REAL") << '\n';
  }
  // The dump: enough to replay every claimed success without qplan, in the
  // world the planners moved in (the true one when obstacles were added).
  const GridMap& map = task.true_map ? *task.true_map : *task.map;
  const double res = map.resolution();
  const Eigen::Vector2d sc = map.cellCentre(task.start), gc = map.cellCentre(task.goal);
  for (std::size_t pi = 0; pi < planners.size(); ++pi) {
    const bridge::BenchPlanner& p = *planners[pi];
    nlohmann::json j;
    j["task_set"] = set.name;
    j["task"] = index;
    j["planner"] = config_.planners[set.planners[pi]].name;
    j["map"] = map.toRows();
    if (task.true_map) {
      nlohmann::json added = nlohmann::json::array();
      for (const GridCell& c : task.new_obstacles) added.push_back({c.x, c.y});
      j["new_obstacles"] = std::move(added);  // cells of `map` the planners did not know
    }
    j["resolution"] = res;
    j["origin"] = {map.origin().x(), map.origin().y()};
    j["robot_radius"] = config_.robot_radius * res;
    j["start"] = {sc.x(), sc.y()};
    j["goal"] = {gc.x(), gc.y()};
    j["goal_tolerance"] = 0.49 * res;
    j["optimal_length"] = task.optimal;
    j["success"] = p.exact();
    nlohmann::json path = nlohmann::json::array();
    for (const auto& q : p.path()) path.push_back({q.x(), q.y()});
    j["path"] = std::move(path);
    dump_.stream() << j.dump() << '\n';
  }
}

void BenchReport::endTaskSet(const TaskSet& set, const bridge::MergedBenchmarkLog& log) {
  const std::string log_path = out_dir_ + "/" + set.name + ".log";
  if (!log.saveResultsToFile(log_path)) throw Error("cannot write " + log_path);
  logs_.push_back(log_path);

  nlohmann::json& js = summary_["task_sets"][set.name];
  js["tasks"] = set.tasks.size();
  long drivable = 0;
  for (const auto& t : set.tasks) drivable += t.drivable ? 1 : 0;
  js["three_action_drivable"] = drivable;
  ceilings_ << "- " << set.name << ": " << drivable << " of " << set.tasks.size() << " ("
            << fmt(100.0 * static_cast<double>(drivable) / static_cast<double>(set.tasks.size()), 1)
            << "%)\n";
  if (!set.tasks.empty() && set.tasks.front().true_map) {
    double added = 0.0;
    for (const auto& t : set.tasks) added += static_cast<double>(t.new_obstacles.size());
    js["mean_new_obstacles"] = added / static_cast<double>(set.tasks.size());
  }
  for (const std::size_t pi : set.planners) {
    const bridge::PlannerEntry& entry = config_.planners[pi];
    const Tally& t = tally_[entry.name];
    const double success = static_cast<double>(t.successes) / t.runs;
    const auto [lo, hi] = wilsonInterval95(t.successes, t.runs);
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
}

void BenchReport::finish(double wall_time_s) {
  summary_["wall_time_s"] = wall_time_s;
  csv_file_.commit();
  dump_.commit();
  writeFileAtomically(out_dir_ + "/summary.md", table_.str() + ceilings_.str());
  writeFileAtomically(out_dir_ + "/summary.json", summary_.dump(2) + "\n");
  std::printf("%s%s", table_.str().c_str(), ceilings_.str().c_str());
}

int BenchReport::writeDatabase(const BenchOptions& options) const {
  if (options.statistics_script.empty() || !fs::exists(options.statistics_script)) {
    std::printf(
        "(ompl_benchmark_statistics.py not found: no bench.db; run scripts/install-deps.sh)\n");
    return 0;
  }
  // The script writes the database in place: it is built under a partial
  // name and moved into place complete, or removed.
  const std::string db = out_dir_ + "/bench.db";
  const std::string partial = db + ".partial";
  fs::remove(db);
  fs::remove(partial);
  struct RemoveOnExit {
    std::string path;
    ~RemoveOnExit() {
      std::error_code ignored;
      fs::remove(path, ignored);
    }
  } remove_partial{partial};
  std::vector<std::string> args{options.python, options.statistics_script};
  args.insert(args.end(), logs_.begin(), logs_.end());
  args.push_back("-d");
  args.push_back(partial);
  const std::string log_out = out_dir_ + "/ompl_benchmark_statistics.txt";
  if (runProcess(args, log_out) != 0)
    throw Error("ompl_benchmark_statistics failed; see " + log_out);
  std::size_t expected = 0;
  for (const auto& s : config_.task_sets) expected += s.tasks.size() * s.planners.size();
  const std::string count_out = out_dir_ + "/bench.db.runs";
  const int rc = runProcess({options.python, "-c",
                             "import sqlite3, sys\n"
                             "print(sqlite3.connect(sys.argv[1]).execute("
                             "'SELECT COUNT(*) FROM runs').fetchone()[0])",
                             partial},
                            count_out);
  long rows = -1;
  if (rc == 0) std::ifstream(count_out) >> rows;
  fs::remove(count_out);
  if (rc != 0) throw Error(db + ": cannot count the runs of the new database");
  commitPartialFile(partial, db);
  std::printf("Planner Arena database %s: %ld run rows (expected %zu)\n", db.c_str(), rows,
              expected);
  return rows == static_cast<long>(expected) ? 0 : 1;
}

}  // namespace qplan::app
