#include "qplan/bench/bench_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "qplan/bench/bench_experiments.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/errors.hpp"
#include "qplan/runtime/build_info.hpp"
#include "qplan/runtime/components.hpp"
#include "qplan/runtime/process.hpp"
#include "qplan/runtime/sha256.hpp"

namespace fs = std::filesystem;

namespace qplan::bench {

namespace {

/// The sensor and policy plugin files of a learned planner, in `qplan
/// train`'s summary.json format.
nlohmann::json pluginsOf(const bridge::LoadedPolicy& policy) {
  runtime::LoadedPlugins loaded;
  for (const auto& p : policy.plugins())
    loaded.push_back({p.role, p.info, runtime::sha256OfFile(p.info.path)});
  return nlohmann::json::parse(toJson(loaded, true));
}

nlohmann::json summaryHeader(const BenchConfig& config) {
  nlohmann::json h;
  h["config"] = config.path;
  h["seed"] = config.seed;
  h["robot_radius_cells"] = config.robot_radius;
  h["build"] = nlohmann::json::parse(runtime::buildInfoJson());
  for (const auto& p : config.planners)
    if (p.policy) {
      h["plugins"][p.name] = pluginsOf(*p.policy);
      h["build"]["kernel_instruction_set"][p.name] = p.policy->specs().kernel_instruction_set;
    }
  h["inputs_hash"] = config.inputs_hash;
  if (config.selection.shards > 1) {
    h["shard"] = {{"index", config.selection.shard}, {"count", config.selection.shards}};
    for (const auto& planned : config.plan)
      h["task_set_plan"].push_back(toJson(planned.set, planned.tasks));
  }
  return h;
}

}  // namespace

BenchReport::BenchReport(const BenchConfig& config, const std::string& out_dir)
    : config_(config),
      out_dir_(out_dir),
      csv_file_(out_dir + "/results.csv"),
      csv_(csv_file_.stream()),
      dump_(out_dir + "/paths.jsonl.gz"),
      summary_(summaryHeader(config)) {
  csv_ << resultsCsvHeader() << '\n';
}

void BenchReport::addTask(const TaskSet& set, std::size_t index,
                          const ompl::tools::Benchmark::CompleteExperiment& experiment,
                          const std::vector<std::shared_ptr<bridge::BenchPlanner>>& planners) {
  const BenchTask& task = set.tasks[index];
  const std::string where = out_dir_ + "/results.csv";
  for (const auto& pe : experiment.planners) {
    const std::string name = pe.name.substr(pe.name.find('_') + 1);
    const auto& run = pe.runs.at(0);
    const auto get = [&](const std::string& key) -> std::string {
      const auto it = run.find(key);
      return it == run.end() ? std::string() : it->second;
    };
    const bool success = get("exact INTEGER") == "1";
    std::ostringstream row;
    row << set.name << ',' << task.index << ',' << task.map_name << ',' << task.start.x << ','
        << task.start.y << ',' << task.goal.x << ',' << task.goal.y << ','
        << (task.drivable ? 1 : 0) << ',' << name << ',' << get("status ENUM") << ','
        << (success ? 1 : 0) << ',' << get("time REAL") << ',' << get("path length REAL") << ','
        << get("optimal length REAL") << ',' << get("length ratio REAL") << ','
        << get("simplified length REAL") << ',' << get("solve collision checks INTEGER") << ','
        << task.new_obstacles.size() << ',' << get("global plans INTEGER") << ','
        << get("replans INTEGER") << ',' << get("global planning time REAL") << ','
        << get("execution time REAL");
    // The summary reads the row as written: a merge of shards recomputes it
    // from the same text (bench_summary.hpp).
    summary_.add(parseResultsRow(row.str(), where));
    csv_ << row.str() << '\n';
  }
  if (experiments_)
    experiments_->stream() << toJson(TaskExperiment{task.index, experiment}).dump() << '\n';
  // The dump: enough to replay every claimed success without qplan, in the
  // world the planners moved in (the true one when obstacles were added).
  const GridMap& map = task.true_map ? *task.true_map : *task.map;
  const double res = map.resolution();
  const Eigen::Vector2d sc = map.cellCentre(task.start), gc = map.cellCentre(task.goal);
  for (std::size_t pi = 0; pi < planners.size(); ++pi) {
    const bridge::BenchPlanner& p = *planners[pi];
    nlohmann::json j;
    j["task_set"] = set.name;
    j["task"] = task.index;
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
    j["goal_tolerance"] = bridge::kGoalToleranceCells * res;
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
  if (experiments_) {
    experiments_->commit();
    experiments_.reset();
  }
  for (const auto& planned : config_.plan)
    if (planned.set.name == set.name) summary_.endTaskSet(planned.set);
}

void BenchReport::beginTaskSet(const TaskSet& set) {
  if (config_.selection.shards > 1)
    experiments_ =
        std::make_unique<runtime::EpisodeDumpFile>(out_dir_ + "/" + experimentsFileName(set.name));
}

void BenchReport::finish(double wall_time_s) {
  csv_file_.commit();
  dump_.commit();
  const std::string markdown = summary_.markdown();
  writeFileAtomically(out_dir_ + "/summary.md", markdown);
  writeFileAtomically(out_dir_ + "/summary.json",
                      summary_.json({{"wall_time_s", wall_time_s}}).dump(2) + "\n");
  std::printf("%s", markdown.c_str());
}

int BenchReport::writeDatabase(const BenchOptions& options) const {
  std::size_t expected = 0;
  for (const auto& s : config_.task_sets) expected += s.tasks.size() * s.planners.size();
  return writeBenchDatabase(out_dir_, logs_, expected, options);
}

int writeBenchDatabase(const std::string& out_dir, const std::vector<std::string>& logs,
                       std::size_t expected, const BenchOptions& options) {
  if (options.statistics_script.empty() || !fs::exists(options.statistics_script)) {
    std::printf(
        "(ompl_benchmark_statistics.py not found: no bench.db; run scripts/install-deps.sh)\n");
    return 0;
  }
  if (logs.empty()) {
    std::printf("(no task of this shard: no bench.db)\n");
    return 0;
  }
  // The script writes the database in place: it is built under a partial
  // name and moved into place complete, or removed.
  const std::string db = out_dir + "/bench.db";
  const std::string partial = db + ".partial";
  fs::remove(db);
  fs::remove(partial);
  // Created here, exclusively: the script then opens a new empty file of
  // ours, never a link planted under the partial name.
  ::close(createPartialFile(partial, db));
  struct RemoveOnExit {
    std::string path;
    ~RemoveOnExit() {
      std::error_code ignored;
      fs::remove(path, ignored);
    }
  } remove_partial{partial};
  std::vector<std::string> args{options.python, options.statistics_script};
  args.insert(args.end(), logs.begin(), logs.end());
  args.push_back("-d");
  args.push_back(partial);
  const std::string log_out = out_dir + "/ompl_benchmark_statistics.txt";
  if (runtime::runProcess(args, log_out) != 0)
    throw Error("ompl_benchmark_statistics failed; see " + log_out);
  const std::string count_out = out_dir + "/bench.db.runs";
  const int rc = runtime::runProcess({options.python, "-c",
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

}  // namespace qplan::bench
