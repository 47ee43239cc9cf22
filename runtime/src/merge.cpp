#include "qplan/runtime/merge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/runtime/episode_dump.hpp"
#include "qplan/runtime/process.hpp"
#include "qplan/runtime/run_folder.hpp"
#include "qplan/runtime/sweep_commands.hpp"
#include "qplan/runtime/sweep_file.hpp"
#include "qplan/stats.hpp"

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace qplan::app {

namespace {

Json readJson(const fs::path& path, const char* what) {
  return readJsonFile(path.string(), what);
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

/// One row of the table: a config, variant, algorithm and stage over seeds.
struct Row {
  std::string config, variant, algorithm, stage;
  struct Seed {
    long seed;
    std::string job, dir;  // dir: relative to the sweep folder ("" for bench)
    double success, path_ratio;
    std::string episodes;  // the seed's test episode dump, if any
  };
  std::vector<Seed> seeds;
};

class Table {
 public:
  Row& row(const std::string& config, const std::string& variant, const std::string& algorithm,
           const std::string& stage) {
    const std::string key = config + '\n' + variant + '\n' + algorithm + '\n' + stage;
    const auto it = index_.find(key);
    if (it != index_.end()) return rows_[it->second];
    index_[key] = rows_.size();
    rows_.push_back({config, variant, algorithm, stage, {}});
    return rows_.back();
  }
  std::vector<Row>& rows() { return rows_; }

 private:
  std::vector<Row> rows_;
  std::map<std::string, std::size_t> index_;
};

/// Mean, sd and 95% t interval over the finite values (a seed without a
/// success has no path ratio); a rate's interval is clipped to [0, 1].
MeanInterval overSeeds(const std::vector<double>& with_nan, bool rate) {
  std::vector<double> values;
  for (double v : with_nan)
    if (std::isfinite(v)) values.push_back(v);
  MeanInterval m = meanInterval95(values);
  if (rate && std::isfinite(m.low)) {
    m.low = std::max(0.0, m.low);
    m.high = std::min(1.0, m.high);
  }
  return m;
}

Json statsJson(const std::vector<double>& with_nan, bool rate) {
  Json all = Json::array();
  for (double v : with_nan) all.push_back(std::isfinite(v) ? Json(v) : Json());
  const MeanInterval m = overSeeds(with_nan, rate);
  const auto num = [](double v) { return std::isfinite(v) ? Json(v) : Json(); };
  return {{"values", all},
          {"mean", num(m.mean)},
          {"sd", num(m.sd)},
          {"ci95", std::isfinite(m.low) ? Json::array({m.low, m.high}) : Json()}};
}

std::string fixed(double v, const char* format) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string percent(double v) {
  return std::isfinite(v) ? fixed(100.0 * v, "%.1f") : "-";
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
    for (const Json& run : record.at("runs")) {
      const std::string run_dir = run.at("dir").get<std::string>();
      const fs::path summary_path = dir / run_dir / "summary.json";
      const Json summary = readJson(summary_path, "stage summary");
      const Json& test = summary.at("test");
      Row& row = table.row(job.config_label, job.variant, run.at("algorithm").get<std::string>(),
                           run.at("stage").get<std::string>());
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
    for (const auto& [set, js] : summary.at("task_sets").items())
      for (const auto& [planner, jp] : js.at("planners").items()) {
        Row& row = table.row(job.config_label, job.variant, planner, set);
        row.seeds.push_back({job.seed, id, "", jp.at("success_rate").get<double>(),
                             numberOrNaN(jp, "mean_length_ratio", where), ""});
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

std::string rowName(const Row& r) {
  std::string name = r.config;
  if (!r.variant.empty()) name += "-" + r.variant;
  return name + "-" + r.algorithm + "-" + r.stage;
}

void writeTable(Table& table, const Sweep& sweep, const Json& paper,
                const std::vector<std::string>& missing, const std::vector<std::string>& failed,
                const std::vector<std::string>& lost, const fs::path& staging) {
  std::ostringstream csv, md;
  csv << "config,variant,algorithm,stage,n,seeds,success_mean,success_sd,success_ci95_low,"
         "success_ci95_high,success_values,path_ratio_mean,path_ratio_sd\n";
  md << "| config | variant | " << (sweep.command == "bench" ? "planner" : "algorithm") << " | "
     << (sweep.command == "bench" ? "task set" : "stage")
     << " | seeds | success mean ± sd | 95% interval | per seed | path ratio |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  Json rows = Json::array();
  for (Row& r : table.rows()) {
    std::sort(r.seeds.begin(), r.seeds.end(),
              [](const Row::Seed& a, const Row::Seed& b) { return a.seed < b.seed; });
    std::vector<double> success, ratio;
    Json seeds = Json::array(), jobs = Json::array(), dirs = Json::array();
    std::string seed_list, values;
    for (const auto& s : r.seeds) {
      success.push_back(s.success);
      ratio.push_back(s.path_ratio);
      seeds.push_back(s.seed >= 0 ? Json(s.seed) : Json());
      jobs.push_back(s.job);
      if (!s.dir.empty()) dirs.push_back(s.dir);
      seed_list += (seed_list.empty() ? "" : ";") + std::to_string(s.seed);
      values += (values.empty() ? "" : ";") + fixed(s.success, "%.6f");
    }
    const MeanInterval ms = overSeeds(success, true), mr = overSeeds(ratio, false);
    csv << r.config << ',' << r.variant << ',' << r.algorithm << ',' << r.stage << ','
        << r.seeds.size() << ',' << seed_list << ',' << fixed(ms.mean, "%.6f") << ','
        << fixed(ms.sd, "%.6f") << ',' << fixed(ms.low, "%.6f") << ',' << fixed(ms.high, "%.6f")
        << ',' << values << ',' << fixed(mr.mean, "%.6f") << ',' << fixed(mr.sd, "%.6f") << '\n';
    std::string per_seed;
    for (const auto& s : r.seeds) per_seed += (per_seed.empty() ? "" : ", ") + percent(s.success);
    md << "| " << r.config << " | " << (r.variant.empty() ? "-" : r.variant) << " | " << r.algorithm
       << " | " << r.stage << " | " << r.seeds.size() << " | " << percent(ms.mean) << "%"
       << (std::isfinite(ms.sd) ? " ± " + percent(ms.sd) : "") << " | "
       << (std::isfinite(ms.low) ? "[" + percent(ms.low) + ", " + percent(ms.high) + "]" : "-")
       << " | " << per_seed << " | " << fixed(mr.mean, "%.3f") << " |\n";
    Json row = {{"config", r.config},
                {"variant", r.variant},
                {"algorithm", r.algorithm},
                {"stage", r.stage},
                {"n", r.seeds.size()},
                {"seeds", seeds},
                {"jobs", jobs},
                {"success", statsJson(success, true)},
                {"path_ratio", statsJson(ratio, false)}};
    if (!dirs.empty()) row["dirs"] = dirs;
    rows.push_back(std::move(row));
  }
  if (!missing.empty() || !failed.empty())
    md << "\nA partial merge: " << missing.size() << " missing and " << failed.size()
       << " unfinished jobs are left out (see table.json).\n";
  if (!lost.empty())
    md << "\nThe merged episodes are partial: " << lost.size()
       << " test episode files of complete jobs are missing and left out (table.json, "
          "\"missing_files\").\n";
  Json out = {{"name", sweep.name}, {"command", sweep.command}, {"jobs", sweep.jobs.size()},
              {"rows", rows},       {"missing", missing},       {"failed", failed}};
  if (!lost.empty()) out["missing_files"] = lost;
  if (!paper.is_null()) out["paper"] = paper;
  writeFileAtomically((staging / "table.csv").string(), csv.str());
  writeFileAtomically((staging / "table.md").string(), md.str());
  writeFileAtomically((staging / "table.json").string(), out.dump(2) + "\n");
}

/// Each row's seeds' test episodes, concatenated in seed order.
void writeEpisodes(Table& table, const fs::path& staging) {
  std::map<std::string, const Row*> names;
  for (const Row& r : table.rows()) {
    const auto [it, fresh] = names.emplace(rowName(r), &r);
    if (!fresh)
      throw ConfigError(staging.parent_path().string() +
                        ": two table rows share the episode file name " + rowName(r) +
                        "; rename a config label, variant, algorithm or stage");
  }
  for (const Row& r : table.rows()) {
    bool any = false;
    for (const auto& s : r.seeds) any = any || !s.episodes.empty();
    if (!any) continue;
    fs::create_directories(staging / "episodes");
    EpisodeDumpFile out((staging / "episodes" / (rowName(r) + ".jsonl.gz")).string());
    for (const auto& s : r.seeds) {
      if (s.episodes.empty()) continue;
      DumpLineReader in(s.episodes);
      std::string line;
      while (in.next(line)) out.stream() << line << '\n';
    }
    out.commit();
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
  const Sweep sweep = sweepFromRecord(readSweepRecord(record_path.string()), record_path.string());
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
                 "merge: %zu test episode files are missing; nothing merged (run the jobs "
                 "again: remove their folders and run qplan sweep %s --out %s; or give "
                 "--allow-partial)\n",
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

}  // namespace qplan::app
