#include "qplan/runtime/merge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "merge_table.hpp"
#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/runtime/episode_dump.hpp"
#include "qplan/runtime/output_names.hpp"
#include "qplan/runtime/process.hpp"
#include "qplan/runtime/run_folder.hpp"
#include "qplan/runtime/stats.hpp"
#include "qplan/runtime/sweep_commands.hpp"
#include "qplan/runtime/sweep_file.hpp"

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace qplan::runtime {

namespace {

Json readJson(const fs::path& path, const char* what) {
  return readJsonFile(path.string(), what);
}

/// A name read back from a job's file (`where`: the file and key) that
/// merge joins to a path or writes to a table follows the one name rule.
void requireNameRead(const std::string& where, const std::string& name, const char* writer) {
  const std::string problem = outputNameProblem(name);
  if (!problem.empty())
    throw FileFormatError(where + ": " + problem + "; expected " + outputNameRule() + " (" +
                          writer + " writes no other; merge joins it to paths)");
}

/// A value of a summary that may be null (no success: no path ratio).
double numberOrNaN(const Json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) throw FileFormatError(where + ": no \"" + std::string(key) + "\"");
  const Json& v = j[key];
  if (v.is_null()) return std::nan("");
  if (!v.is_number())
    throw FileFormatError(where + ": \"" + std::string(key) + "\" is not a number");
  return v.get<double>();
}

/// The curriculum jobs' rows: every (algorithm, stage) run of its curriculum.json.
/// A stage's test_episodes.jsonl.gz that is missing (a complete stage always
/// has one) is added to `lost`, relative to the sweep folder.
void addCurriculumJob(const SweepJob& job, const fs::path& root, Table& table, Json& paper,
                      std::vector<std::string>& lost) {
  const fs::path dir = root / "jobs" / job.id;
  const Json record = readJson(dir / "curriculum.json", "curriculum record");
  const std::string where = (dir / "curriculum.json").string();
  if (paper.is_null() && record.contains("paper")) paper = record["paper"];
  try {
    std::size_t index = 0;
    for (const Json& run : record.at("runs")) {
      // The algorithm and stage name the row's episode file, and the stage
      // folder is theirs: each follows the one name rule, as when the
      // curriculum was read.
      const std::string at = where + ": runs[" + std::to_string(index++) + "].";
      const std::string algorithm = run.at("algorithm").get<std::string>();
      const std::string stage = run.at("stage").get<std::string>();
      requireNameRead(at + "algorithm", algorithm, "a curriculum");
      requireNameRead(at + "stage", stage, "a curriculum");
      const std::string run_dir = run.at("dir").get<std::string>();
      if (run_dir != algorithm + "/" + stage)
        throw FileFormatError(at + "dir: '" + run_dir.substr(0, 200) + "', expected '" + algorithm +
                              "/" + stage + "' (its algorithm/stage)");
      const fs::path summary_path = dir / run_dir / "summary.json";
      const Json summary = readJson(summary_path, "stage summary");
      const Json& test = summary.at("test");
      Row& row = table.row(job.config_label, job.variant, algorithm, stage);
      const fs::path dump = dir / run_dir / "test_episodes.jsonl.gz";
      std::error_code ec;
      const bool has_dump = fs::is_regular_file(dump, ec);
      if (!has_dump)
        lost.push_back((fs::path("jobs") / job.id / run_dir / "test_episodes.jsonl.gz").string());
      row.seeds.push_back({job.seed, job.id, (fs::path("jobs") / job.id / run_dir).string(),
                           numberOrNaN(test, "success_rate", summary_path.string()),
                           numberOrNaN(test, "path_ratio_mean", summary_path.string()),
                           has_dump ? dump.string() : std::string()});
    }
  } catch (const Json::exception& e) {
    throw FileFormatError(where + ": " + e.what());
  }
}

void addTrainJob(const SweepJob& job, const fs::path& root, Table& table) {
  const fs::path dir = root / "jobs" / job.id;
  const fs::path path = dir / "summary.json";
  const Json summary = readJson(path, "training summary");
  std::string policy = "policy";
  try {
    for (const Json& p : summary.at("plugins"))
      if (p.at("role") == "policy") policy = p.at("name").get<std::string>();
    const Json& test = summary.at("test");
    Row& row =
        table.row(job.config_label, job.variant, policy, fs::path(job.config).stem().string());
    row.seeds.push_back({job.seed, job.id, (fs::path("jobs") / job.id).string(),
                         numberOrNaN(test, "success_rate", path.string()),
                         numberOrNaN(test, "path_ratio_mean", path.string()), ""});
  } catch (const Json::exception& e) {
    throw FileFormatError(path.string() + ": " + e.what());
  }
}

/// A bench grid point's summary.json: each task set x planner becomes a row.
void addBenchSummary(const Json& summary, const std::string& where, const SweepJob& job,
                     const std::string& id, Table& table) {
  try {
    for (const auto& [set, js] : summary.at("task_sets").items()) {
      requireNameRead(where + ": task_sets." + set.substr(0, 100), set, "a bench");
      for (const auto& [planner, jp] : js.at("planners").items()) {
        requireNameRead(where + ": task_sets." + set + ".planners." + planner.substr(0, 100),
                        planner, "a bench");
        Row& row = table.row(job.config_label, job.variant, planner, set);
        row.seeds.push_back({job.seed, id, "", jp.at("success_rate").get<double>(),
                             numberOrNaN(jp, "mean_length_ratio", where), ""});
      }
    }
  } catch (const Json::exception& e) {
    throw FileFormatError(where + ": " + e.what());
  }
}

/// The bench jobs: the shards of each grid point are merged (or the one
/// unsharded job is read as it is).
void addBenchJobs(const Sweep& sweep, const std::map<std::string, bool>& complete,
                  const fs::path& root, const fs::path& staging, Table& table,
                  std::vector<std::string>& skipped_groups) {
  std::map<std::string, std::vector<const SweepJob*>> groups;
  std::vector<std::string> order;
  for (const auto& j : sweep.jobs) {
    const std::string group = j.gridPoint();
    if (!groups.count(group)) order.push_back(group);
    // Names joined with '-' could collide ("a-b" + "c" and "a" + "b-c").
    if (!groups[group].empty()) {
      const SweepJob& f = *groups[group].front();
      if (f.config_label != j.config_label || f.variant != j.variant || f.seed != j.seed ||
          f.task_set != j.task_set || f.planner != j.planner)
        throw ConfigError(sweep.path + ": two grid points share the merged folder name " + group +
                          "; rename a config label, variant, task set or planner");
    }
    groups[group].push_back(&j);
  }
  for (const auto& group : order) {
    const auto& shards = groups[group];
    bool all = true;
    for (const SweepJob* j : shards) all = all && complete.at(j->id);
    if (!all) {
      skipped_groups.push_back(group);
      continue;
    }
    if (shards.size() == 1) {
      const fs::path path = root / "jobs" / shards[0]->id / "summary.json";
      addBenchSummary(readJson(path, "bench summary"), path.string(), *shards[0], shards[0]->id,
                      table);
      continue;
    }
    std::vector<std::string> dirs;
    for (const SweepJob* j : shards) dirs.push_back((root / "jobs" / j->id).string());
    const fs::path out = staging / "bench" / group;
    std::printf("merge: bench %s: %zu shards\n", group.c_str(), shards.size());
    // The bench registered its merge (sweep_commands.hpp).
    const Json merged = sweepCommand("bench").merge_shards(dirs, out.string());
    addBenchSummary(merged, (out / "summary.json").string(), *shards[0], shards[0]->id, table);
  }
}

}  // namespace

int runMerge(const std::string& dir, const MergeOptions& options) {
  const fs::path root(dir);
  const fs::path record_path = root / "sweep.json";
  if (!fs::exists(record_path))
    throw ConfigError(dir +
                      ": no sweep.json (not a `qplan sweep` output folder; a sweep writes "
                      "it when its first job starts)");
  const Sweep sweep = readSweepFromRecord(record_path.string());
  std::vector<std::string> missing, failed;
  std::map<std::string, bool> complete;
  for (const auto& j : sweep.jobs) {
    const Json manifest = readManifest((root / "jobs" / j.id).string());
    const bool ok = !manifest.is_null() && manifest["state"] == "complete";
    complete[j.id] = ok;
    if (manifest.is_null()) {
      missing.push_back(j.id);
      std::fprintf(stderr, "merge: job %s is missing (no %s/jobs/%s/run.json)\n", j.id.c_str(),
                   dir.c_str(), j.id.c_str());
    } else if (!ok) {
      failed.push_back(j.id);
      std::fprintf(stderr, "merge: job %s is %s%s%s\n", j.id.c_str(),
                   manifest["state"].get<std::string>().c_str(),
                   manifest.contains("error") ? ": " : "",
                   manifest.contains("error") ? manifest["error"].dump().c_str() : "");
    }
  }
  const bool partial = !missing.empty() || !failed.empty();
  if (partial && !options.allow_partial) {
    std::fprintf(stderr,
                 "merge: %zu of %zu jobs are not complete; nothing merged (run them, e.g. "
                 "qplan sweep %s --out %s, or give --allow-partial)\n",
                 missing.size() + failed.size(), sweep.jobs.size(), sweep.path.c_str(),
                 dir.c_str());
    return 1;
  }
  const fs::path staging = root / "merged.partial";
  fs::remove_all(staging);
  fs::create_directories(staging);
  // Removed unless renamed into place: a failed merge leaves nothing behind.
  struct RemoveStaging {
    fs::path path;
    ~RemoveStaging() {
      std::error_code ignored;
      fs::remove_all(path, ignored);
    }
  } remove_staging{staging};
  Table table;
  Json paper;
  std::vector<std::string> skipped_groups, lost;
  if (sweep.command == "bench") {
    addBenchJobs(sweep, complete, root, staging, table, skipped_groups);
  } else {
    for (const auto& j : sweep.jobs) {
      if (!complete[j.id]) continue;
      if (sweep.command == "curriculum")
        addCurriculumJob(j, root, table, paper, lost);
      else
        addTrainJob(j, root, table);
    }
  }
  for (const auto& g : skipped_groups)
    std::fprintf(stderr, "merge: bench %s left out: not all of its shards are complete\n",
                 g.c_str());
  for (const auto& f : lost)
    std::fprintf(stderr,
                 "merge: %s/%s is missing (the job is complete, and a complete stage "
                 "has its test episodes)%s\n",
                 dir.c_str(), f.c_str(),
                 options.allow_partial ? ": left out of the merged episodes" : "");
  if (!lost.empty() && !options.allow_partial) {
    std::fprintf(stderr,
                 "merge: %zu test episode files are missing; nothing merged (run qplan sweep "
                 "%s --out %s: it runs such jobs again; or give --allow-partial)\n",
                 lost.size(), sweep.path.c_str(), dir.c_str());
    return 1;
  }
  if (table.rows().empty()) throw Error(dir + ": no complete job to merge");
  writeTable(table, sweep, paper, missing, failed, lost, staging);
  writeEpisodes(table, staging);
  const fs::path merged = root / "merged";
  fs::remove_all(merged);
  fs::rename(staging, merged);
  std::printf("merge: %zu rows from %zu of %zu jobs into %s\n", table.rows().size(),
              sweep.jobs.size() - missing.size() - failed.size(), sweep.jobs.size(),
              merged.string().c_str());
  if (!options.report_script.empty()) {
    // The report is a step of its own: whatever way it fails is exit 1.
    if (runReportStep("merge", options.python, options.report_script, {dir},
                      "the table is merged, the report is not (QPLAN_SWEEP_REPORT_SCRIPT, or "
                      "report/sweep_report.py in the data folder)") != 0)
      return 1;
    std::printf("report: %s/report.md\n", merged.string().c_str());
  }
  return partial && !options.allow_partial ? 1 : 0;
}

}  // namespace qplan::runtime
