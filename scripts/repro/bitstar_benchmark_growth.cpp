// Reproduces the BIT* memory growth under ompl::tools::Benchmark with OMPL
// alone (docs/ompl-bridge.md, "BenchPlanner: what a fair comparison adds").
// Build and run:
//   g++ -O1 -std=c++17 scripts/repro/bitstar_benchmark_growth.cpp \
//     -I/usr/include/ompl-1.5 -I/usr/include/eigen3 -lompl -o /tmp/bitstar_growth
//   /tmp/bitstar_growth benchmark   # heap in use grows ~1 MB per run
//   /tmp/bitstar_growth solve       # the same queries, solve() only: flat
//   /tmp/bitstar_growth data        # solve() + getPlannerData(): grows
// The cause: BITstar::ImplicitGraph::getGraphAsPlannerData (OMPL 1.5.2) puts
// every listed sample into a function-local static std::set, "so that the
// state lives as long as the program", and Benchmark lists the planner data
// after every run.
#include <malloc.h>

#include <cstdio>
#include <cstring>
#include <memory>

#include <ompl/base/PlannerData.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/tools/benchmark/Benchmark.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

int main(int argc, char** argv) {
  const char* mode = argc > 1 ? argv[1] : "benchmark";
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  for (int run = 0; run < 20; ++run) {
    {
      auto space = std::make_shared<ob::RealVectorStateSpace>(2);
      space->setBounds(0.0, 32.0);
      og::SimpleSetup setup(space);
      setup.setStateValidityChecker([](const ob::State* s) {
        const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
        return !(v[0] > 10.0 && v[0] < 12.0 && v[1] < 25.0);
      });
      ob::ScopedState<> start(space), goal(space);
      start[0] = 1.0;
      start[1] = 1.0;
      goal[0] = 30.0;
      goal[1] = 2.0;
      setup.setStartAndGoalStates(start, goal, 0.49);
      auto planner = std::make_shared<og::BITstar>(setup.getSpaceInformation());
      if (std::strcmp(mode, "benchmark") == 0) {
        ompl::tools::Benchmark benchmark(setup, "growth");
        benchmark.addPlanner(planner);
        benchmark.benchmark(
            ompl::tools::Benchmark::Request(0.1, 4096, 1, 0.05, false, false, false));
      } else {
        setup.setPlanner(planner);
        setup.solve(0.1);
        if (std::strcmp(mode, "data") == 0) {
          ob::PlannerData data(setup.getSpaceInformation());
          planner->getPlannerData(data);
        }
      }
    }
    std::printf("run %2d: heap in use %zu bytes\n", run, mallinfo2().uordblks);
  }
}
