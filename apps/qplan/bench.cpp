#include "bench.hpp"

#include <chrono>
#include <filesystem>

#include "bench_config.hpp"
#include "bench_report.hpp"
#include "bench_runner.hpp"

namespace fs = std::filesystem;

namespace qplan::app {

int runBench(const std::string& config_path, const std::string& out_dir,
             const BenchOptions& options) {
  // Everything (maps, plugins, weights) is validated before the first run.
  const BenchConfig config = readBenchConfig(config_path, options.overrides);
  fs::create_directories(out_dir);
  BenchReport report(config, out_dir);
  const auto t_start = std::chrono::steady_clock::now();
  runBenchTasks(config, report, options.quiet);
  report.finish(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  return report.writeDatabase(options);
}

}  // namespace qplan::app
