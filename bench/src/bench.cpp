#include "qplan/bench/bench.hpp"

#include <chrono>
#include <filesystem>

#include "qplan/bench/bench_config.hpp"
#include "qplan/bench/bench_report.hpp"
#include "qplan/bench/bench_runner.hpp"
#include "qplan/errors.hpp"
#include "qplan/runtime/run_folder.hpp"
#include "qplan/runtime/sweep.hpp"

namespace fs = std::filesystem;

namespace qplan::bench {

int runBench(const std::string& config_path, const std::string& out_dir,
             const BenchOptions& options) {
  BenchSelection selection;
  selection.task_sets = options.task_sets;
  selection.planners = options.planners;
  if (!options.shard.empty())
    runtime::parseShard(options.shard, "--shard", selection.shard, selection.shards);
  // Everything (maps, plugins, weights) is validated before the first run.
  const BenchConfig config =
      readBenchConfig(config_path, options.overrides, selection, OmplSeeding::BeforePlanners);
  // Never over another kind of run's folder (its manifest would be lost).
  const nlohmann::json previous = runtime::readManifest(out_dir);
  if (!previous.is_null() && previous.value("kind", "") != "bench")
    throw ConfigError("--out " + out_dir + ": the folder holds a qplan " +
                      previous.value("kind", std::string("?")) +
                      " run (run.json); give a bench its own folder");
  fs::create_directories(out_dir);
  nlohmann::json fields;
  fields["kind"] = "bench";
  fields["command"] = options.command_line;
  fields["config_hash"] = config.config_hash;
  fields["plugins"] = nlohmann::json::array();  // summary.json lists each learned planner's
  fields["shard"] = {{"index", selection.shard}, {"count", selection.shards}};
  runtime::RunManifest manifest(out_dir, fields);
  manifest.running();
  try {
    BenchReport report(config, out_dir);
    const auto t_start = std::chrono::steady_clock::now();
    runBenchTasks(config, report, options.quiet);
    report.finish(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
    const int rc = report.writeDatabase(options);
    if (rc != 0) throw Error(out_dir + "/bench.db: the run count differs from the runs made");
    manifest.complete();
    return rc;
  } catch (const std::exception& e) {
    manifest.failed(e);
    throw;
  }
}

}  // namespace qplan::bench
