#include "qplan/bench/bench_merge.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>

#include "qplan/bench/bench_experiments.hpp"
#include "qplan/bench/bench_report.hpp"
#include "qplan/bench/bench_runner.hpp"
#include "qplan/bench/bench_summary.hpp"
#include "qplan/bridge/benchmark_log.hpp"
#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/runtime/episode_dump.hpp"
#include "qplan/runtime/run_folder.hpp"

namespace fs = std::filesystem;

namespace qplan::bench {

namespace {

/// A shard's rows of one kind (results.csv or paths.jsonl.gz), read in order.
class ShardLines {
 public:
  ShardLines(const std::string& path, bool skip_header) : reader_(path) {
    std::string header;
    if (skip_header && !reader_.next(header))
      throw FileFormatError(path + ": empty (no header line)");
  }
  /// The next line, which must belong to (set, task); FileFormatError otherwise.
  std::string next(const std::string& set, std::size_t task, bool csv) {
    std::string line;
    if (!reader_.next(line))
      throw FileFormatError(reader_.path() + ": ends before task " + std::to_string(task) +
                            " of task set " + set + " (an incomplete shard)");
    const std::string where = reader_.path() + ":" + std::to_string(reader_.lineNumber());
    std::string got_set;
    std::size_t got_task = 0;
    if (csv) {
      const BenchRow row = parseResultsRow(line, where);
      got_set = row.task_set;
      got_task = row.task;
    } else {
      try {
        const auto j = nlohmann::json::parse(line);
        got_set = j.at("task_set").get<std::string>();
        got_task = j.at("task").get<std::size_t>();
      } catch (const nlohmann::json::exception& e) {
        throw FileFormatError(where + ": not a bench path record: " + e.what());
      }
    }
    if (got_set != set || got_task != task)
      throw FileFormatError(where + ": task " + std::to_string(got_task) + " of " + got_set +
                            ", expected task " + std::to_string(task) + " of " + set +
                            " (a shard of another split?)");
    return line;
  }
  void requireEnd() {
    std::string line;
    if (reader_.next(line))
      throw FileFormatError(reader_.path() + ":" + std::to_string(reader_.lineNumber()) +
                            ": a row after the last task of the split");
  }

 private:
  runtime::DumpLineReader reader_;
};

}  // namespace

nlohmann::json mergeBenchShards(const std::vector<std::string>& shard_dirs,
                                const std::string& out_dir, const BenchOptions& options) {
  const std::size_t n = shard_dirs.size();
  if (n == 0) throw Error("mergeBenchShards: no shard");
  // Every shard must be of the same bench and split, shard i at position i.
  std::vector<nlohmann::json> summaries;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string path = shard_dirs[i] + "/summary.json";
    summaries.push_back(runtime::readJsonFile(path, "bench summary"));
    const auto& s = summaries.back();
    const nlohmann::json expected_shard = {{"index", i}, {"count", n}};
    if (n > 1 && s.value("shard", nlohmann::json()) != expected_shard)
      throw FileFormatError(path + ": records shard " + s.value("shard", nlohmann::json()).dump() +
                            ", expected " + expected_shard.dump());
    for (const char* key : {"config", "seed", "robot_radius_cells", "inputs_hash", "task_set_plan"})
      if (s.value(key, nlohmann::json()) != summaries[0].value(key, nlohmann::json()))
        throw FileFormatError(path + ": `" + key + "` differs from shard 0's (" + shard_dirs[0] +
                              "/summary.json): shards of different benches");
  }
  const nlohmann::json& first = summaries[0];
  if (!first.contains("task_set_plan"))
    throw FileFormatError(shard_dirs[0] + "/summary.json: no task_set_plan (not a --shard run)");
  std::vector<SummaryTaskSet> plan;
  std::vector<std::size_t> plan_tasks;
  for (const auto& j : first["task_set_plan"]) {
    std::size_t tasks = 0;
    plan.push_back(summaryTaskSetFromJson(j, shard_dirs[0] + "/summary.json", tasks));
    plan_tasks.push_back(tasks);
  }
  const double radius = first.at("robot_radius_cells").get<double>();

  fs::create_directories(out_dir);
  std::vector<std::unique_ptr<ShardLines>> csv, paths;
  for (const auto& dir : shard_dirs) {
    csv.push_back(std::make_unique<ShardLines>(dir + "/results.csv", true));
    paths.push_back(std::make_unique<ShardLines>(dir + "/paths.jsonl.gz", false));
  }
  AtomicOutputFile csv_out(out_dir + "/results.csv");
  csv_out.stream() << resultsCsvHeader() << '\n';
  runtime::EpisodeDumpFile paths_out(out_dir + "/paths.jsonl.gz");
  nlohmann::json header;
  for (const char* key : {"config", "seed", "robot_radius_cells", "inputs_hash", "plugins"})
    if (first.contains(key)) header[key] = first[key];
  // The build the shards ran: one, or each shard's when they differ.
  nlohmann::json builds = nlohmann::json::array();
  for (const auto& s : summaries) builds.push_back(s.value("build", nlohmann::json()));
  if (std::all_of(builds.begin(), builds.end(), [&](const auto& b) { return b == builds[0]; })) {
    if (!builds[0].is_null()) header["build"] = builds[0];
  } else {
    header["build"] = {{"shards", builds}};
  }
  BenchSummary summary(header);
  std::vector<std::string> logs;
  std::size_t runs = 0, k = 0;  // k: the split's task counter, as in applySelection
  for (std::size_t si = 0; si < plan.size(); ++si) {
    const SummaryTaskSet& set = plan[si];
    // The shards' experiments of this set, read whole (a log's worth).
    std::vector<std::vector<TaskExperiment>> experiments(n);
    std::vector<std::size_t> used(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::string path = shard_dirs[i] + "/" + experimentsFileName(set.name);
      if (fs::exists(path)) experiments[i] = readExperimentsFile(path);
    }
    bridge::MergedBenchmarkLog log(set.name);
    addBenchExperimentParameters(radius, log);
    for (std::size_t task = 0; task < plan_tasks[si]; ++task, ++k) {
      const std::size_t shard = k % n;
      for (std::size_t p = 0; p < set.planners.size(); ++p) {
        const std::string row = csv[shard]->next(set.name, task, true);
        summary.add(parseResultsRow(row, out_dir + "/results.csv"));
        csv_out.stream() << row << '\n';
        paths_out.stream() << paths[shard]->next(set.name, task, false) << '\n';
        ++runs;
      }
      const std::string where = shard_dirs[shard] + "/" + experimentsFileName(set.name);
      if (used[shard] >= experiments[shard].size() || experiments[shard][used[shard]].task != task)
        throw FileFormatError(where + ": no experiment of task " + std::to_string(task) +
                              " in its place (an incomplete shard?)");
      try {
        log.append(experiments[shard][used[shard]++].experiment);
      } catch (const std::invalid_argument& e) {
        throw FileFormatError(where + ": task " + std::to_string(task) + ": " + e.what());
      }
    }
    for (std::size_t i = 0; i < n; ++i)
      if (used[i] != experiments[i].size())
        throw FileFormatError(shard_dirs[i] + "/" + experimentsFileName(set.name) +
                              ": more experiments than the split gives this shard");
    const std::string log_path = out_dir + "/" + set.name + ".log";
    if (!log.saveResultsToFile(log_path)) throw Error("cannot write " + log_path);
    logs.push_back(log_path);
    summary.endTaskSet(set);
  }
  for (std::size_t i = 0; i < n; ++i) {
    csv[i]->requireEnd();
    paths[i]->requireEnd();
  }
  csv_out.commit();
  paths_out.commit();
  double wall = 0.0;
  nlohmann::json walls = nlohmann::json::array();
  for (const auto& s : summaries) {
    wall += s.value("wall_time_s", 0.0);
    walls.push_back(s.value("wall_time_s", 0.0));
  }
  const nlohmann::json merged =
      summary.json({{"wall_time_s", wall}, {"shard_wall_time_s", walls}, {"shards", n}});
  writeFileAtomically(out_dir + "/summary.md", summary.markdown());
  writeFileAtomically(out_dir + "/summary.json", merged.dump(2) + "\n");
  if (writeBenchDatabase(out_dir, logs, runs, options) != 0)
    throw Error(out_dir + "/bench.db: the run count differs from the merged runs");
  return merged;
}

}  // namespace qplan::bench
