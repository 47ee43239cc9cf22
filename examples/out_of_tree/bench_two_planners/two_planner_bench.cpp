// A bench through the qplan::bench library instead of the `qplan bench`
// command: the bench YAML read and checked by readBenchConfig, its tasks run
// by runBenchTasks into a sink of our own, which tallies each planner's
// solved runs and path lengths against the grid optimum.
//   two_planner_bench BENCH.yaml
// Exit 0 when every run of every planner found an exact path.
#include <cstdio>
#include <map>
#include <string>

#include "qplan/bench/bench_config.hpp"
#include "qplan/bench/bench_runner.hpp"

namespace {

class Tally : public qplan::bench::BenchSink {
 public:
  struct Planner {
    int runs = 0, solved = 0;
    double ratio_sum = 0.0;
  };

  void beginTaskSet(const qplan::bench::TaskSet& set) override {
    std::printf("task set %s: %zu tasks\n", set.name.c_str(), set.tasks.size());
  }
  void addTask(const qplan::bench::TaskSet& set, std::size_t index,
               const ompl::tools::Benchmark::CompleteExperiment&,
               const std::vector<std::shared_ptr<qplan::bridge::BenchPlanner>>& planners) override {
    const double optimal = set.tasks[index].optimal;
    for (const auto& p : planners) {
      Planner& t = planners_[p->getName()];
      ++t.runs;
      if (!p->exact()) continue;
      ++t.solved;
      t.ratio_sum += p->pathLength() / optimal;
    }
  }
  void endTaskSet(const qplan::bench::TaskSet&, const qplan::bridge::MergedBenchmarkLog&) override {
  }

  const std::map<std::string, Planner>& planners() const { return planners_; }

 private:
  std::map<std::string, Planner> planners_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s BENCH.yaml\n", argv[0]);
    return 64;
  }
  try {
    // Seeds OMPL's sampler (with the config's seed + 1) before the planners are made.
    const auto config =
        qplan::bench::readBenchConfig(argv[1], {}, {}, qplan::bench::OmplSeeding::BeforePlanners);
    Tally tally;
    qplan::bench::runBenchTasks(config, tally, /*quiet=*/true);
    bool all = tally.planners().size() == 2;
    for (const auto& [name, t] : tally.planners()) {
      std::printf("%-12s solved %d/%d, mean length ratio %.3f\n", name.c_str(), t.solved, t.runs,
                  t.solved ? t.ratio_sum / t.solved : 0.0);
      all = all && t.runs > 0 && t.solved == t.runs;
    }
    return all ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "two_planner_bench: %s\n", e.what());
    return 1;
  }
}
