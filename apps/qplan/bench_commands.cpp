#include "bench_commands.hpp"

#include <cstdlib>
#include <stdexcept>

#include "qplan/runtime/exit_codes.hpp"

#ifdef QPLAN_HAVE_BENCH
#include "plan_cli.hpp"
#include "qplan/bench/bench.hpp"
#include "qplan/bench/bench_config.hpp"
#include "qplan/bench/sweep_command.hpp"
#include "qplan/data_files.hpp"
#endif

namespace qplan::app {

#ifdef QPLAN_HAVE_BENCH

struct BenchCommands::Impl {
  CLI::App* bench = nullptr;
  bench::BenchOptions options;
  std::string config_path;
  std::string out = "runs/bench";
  std::unique_ptr<PlanCommand> plan;
};

BenchCommands::BenchCommands(CLI::App& cli, const CLI::Validator& path_check)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.bench = cli.add_subcommand(
      "bench", "Learned planners, hybrid mode, OMPL planners and grid A* on the same tasks");
  // OMPL's script, fetched by scripts/fetch-ompl-tools.sh and copied into the
  // data folder by the build; without it the bench skips bench.db.
  if (const char* env = std::getenv("QPLAN_OMPL_BENCHMARK_STATISTICS"))
    m.options.statistics_script = env;
  else
    m.options.statistics_script = tryFindDataFile("tools/ompl_benchmark_statistics.py");
  m.bench->add_option("config", m.config_path, "Bench YAML (e.g. configs/bench/bench.yaml)")
      ->required();
  m.bench->add_option("--out", m.out, "Output folder (default runs/bench)")->check(path_check);
  m.bench->add_option("--set", m.options.overrides,
                      "Override a config value: key.path=value (repeatable)");
  m.bench->add_flag("--quiet", m.options.quiet, "No progress on stderr");
  m.bench->add_option("--task-set", m.options.task_sets,
                      "Only this task set (repeatable; default: all)");
  m.bench->add_option("--planner", m.options.planners,
                      "Only this planner (repeatable; default: all)");
  m.bench->add_option("--shard", m.options.shard,
                      "Run shard i of N (i/N, 0 <= i < N): the tasks k with k mod N == i, "
                      "counted across the task sets; `qplan merge` joins the shards of a sweep");
  m.plan = std::make_unique<PlanCommand>(cli, path_check);
}

bool BenchCommands::selected() const {
  return *impl_->bench || impl_->plan->selected();
}

std::string BenchCommands::finishParsing() {
  if (!impl_->plan->selected()) return "";
  // Checks across options, reported like the parser's usage errors.
  const std::string usage = impl_->plan->finishParsing();
  return usage.empty() ? usage : "plan: " + usage;
}

int BenchCommands::run(const std::string& command_line) {
  Impl& m = *impl_;
  if (m.plan->selected()) return m.plan->run(command_line);
  m.options.command_line = command_line;
  return bench::runBench(m.config_path, m.out, m.options);
}

void BenchCommands::registerSweepCommand(const std::string& python) {
  bench::BenchOptions options = impl_->options;
  options.python = python;
  bench::registerBenchSweepCommand(options);
}

std::vector<std::string> BenchCommands::plannerTypes() {
  return bridge::PlannerRegistry().types();
}

ParamsListing BenchCommands::plannerParams(const std::string& type,
                                           const std::vector<std::string>& overrides) {
  const bridge::PlannerRegistry registry;
  Params section("qplan plugins --params " + type);
  section.set("type", type);
  if (type == "ompl") section.set("planner", bridge::omplGeometricPlannerNames().front());
  for (const auto& o : overrides) section.applyOverride(o);
  ParamsListing listing = listReads(section,
                                    [&](Params& s) {
                                      registry.read(type, s, bench::kDefaultPlannerTimeLimit,
                                                    bench::kDefaultPlannerSimplifyTime);
                                    },
                                    {"type"});
  for (auto& k : listing.keys)
    if (k.fallback == type) k.fallback = "(the entry's name)";
  listing.name = type;
  listing.kind = "bench planner type";
  return listing;
}

#else  // built with -DQPLAN_WITH_OMPL=OFF

struct BenchCommands::Impl {
  CLI::App* bench = nullptr;
  CLI::App* plan = nullptr;
};

BenchCommands::BenchCommands(CLI::App& cli, const CLI::Validator&)
    : impl_(std::make_unique<Impl>()) {
  impl_->bench = cli.add_subcommand(
      "bench", "Absent: this qplan was built with -DQPLAN_WITH_OMPL=OFF (bench needs OMPL)");
  impl_->plan = cli.add_subcommand(
      "plan", "Absent: this qplan was built with -DQPLAN_WITH_OMPL=OFF (plan needs OMPL)");
  // Whatever follows is accepted, so that the one message is the one above.
  impl_->bench->allow_extras();
  impl_->plan->allow_extras();
}

bool BenchCommands::selected() const {
  return *impl_->bench || *impl_->plan;
}

std::string BenchCommands::finishParsing() {
  if (!selected()) return "";
  const std::string name = *impl_->bench ? "bench" : "plan";
  return name + ": this qplan was built without OMPL (-DQPLAN_WITH_OMPL=OFF), so it has no " +
         "qplan " + name + "; rebuild with -DQPLAN_WITH_OMPL=ON (OMPL, Boost and FCL installed)";
}

int BenchCommands::run(const std::string&) {
  return runtime::kExitUsage;
}  // finishParsing refused it

void BenchCommands::registerSweepCommand(const std::string&) {}

std::vector<std::string> BenchCommands::plannerTypes() {
  return {};
}

ParamsListing BenchCommands::plannerParams(const std::string& type,
                                           const std::vector<std::string>&) {
  throw std::logic_error("no bench planner type '" + type + "': qplan was built without OMPL");
}

#endif

BenchCommands::~BenchCommands() = default;

}  // namespace qplan::app
