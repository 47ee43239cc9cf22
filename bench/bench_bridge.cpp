// Google Benchmark micro-benchmarks of the OMPL bridge's hot paths (issue #4):
// FCL motion checks of lattice steps, grid A*, PolicyPlanner queries, and the
// cost of building a learned planner per task (loading its policy, or sharing
// a LoadedPolicy).
// Figures in docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/util/Console.h>

#include "qplan/bridge/fcl_world.hpp"
#include "qplan/bridge/grid_astar_planner.hpp"
#include "qplan/bridge/hybrid_planner.hpp"
#include "qplan/bridge/loaded_policy.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/rng.hpp"

namespace ob = ompl::base;
using namespace qplan;
using namespace qplan::bridge;

namespace {

const std::string kSrc = QPLAN_SOURCE_DIR;
const std::string kRoom = kSrc + "/tests/data/real_maps/movingai/room-32-32-4";

GridMap denseMap(std::uint64_t seed) {
  GridMap map(21, 21);
  Rng rng(seed);
  for (int y = 0; y < 21; ++y)
    for (int x = 0; x < 21; ++x)
      if (rng.uniform01() < 0.2) map.setOccupied(x, y, true);
  return map;
}

void motionChecks(benchmark::State& state, const RobotShape& robot) {
  const GridMap map = denseMap(3);
  const FclWorld world = FclWorld::fromGrid(map, robot);
  Rng rng(4);
  std::vector<std::pair<Pose2D, Pose2D>> steps;
  for (int i = 0; i < 1024; ++i) {
    const GridPose p{rng.uniformInt(0, 20), rng.uniformInt(0, 20), rng.uniformInt(0, 7)};
    const GridPose q = grid::kinematicStep(p, rng.uniformInt(0, 2));
    steps.push_back({{p.x + 0.5, p.y + 0.5, p.heading * M_PI / 4},
                     {q.x + 0.5, q.y + 0.5, q.heading * M_PI / 4}});
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& s = steps[i++ % steps.size()];
    benchmark::DoNotOptimize(world.isMotionValid(s.first, s.second, 0.1));
  }
}

void BM_FclLatticeStepPoint(benchmark::State& state) {
  motionChecks(state, RobotShape::point());
}
BENCHMARK(BM_FclLatticeStepPoint);

void BM_FclLatticeStepCircle(benchmark::State& state) {
  motionChecks(state, RobotShape::circle(0.25));  // samples + swept-disc capsules
}
BENCHMARK(BM_FclLatticeStepCircle);

void BM_GridAStarRoomRows(benchmark::State& state) {
  const GridMap map = maps::loadMovingAiMap(kRoom + ".map");
  const auto rows = maps::loadMovingAiScenario(kRoom + "-random-1.scen", map);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& r = rows[i++ % rows.size()];
    benchmark::DoNotOptimize(octileAStar(map, r.start, r.goal));
  }
}
BENCHMARK(BM_GridAStarRoomRows);

// One PolicyPlanner query (R2, circle 0.25) with the qplan dense-stage Double
// BP Q weights, on room-32-32-4's rows: plugin loading excluded.
void BM_PolicyPlannerRoomQuery(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const GridMap map = maps::loadMovingAiMap(kRoom + ".map");
  const auto rows = maps::loadMovingAiScenario(kRoom + "-random-1.scen", map);
  auto si = makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::R2);
  const std::string stage = kSrc + "/docs/results/curriculum/qplan/double_bp_q/dense/";
  PolicyPlanner planner(si,
                        policyPlannerConfigFromFile(stage + "config.yaml", stage + "weights.qpw"));
  planner.setup();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& r = rows[i++ % rows.size()];
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
    poseToState(SpaceKind::R2, {r.start.x + 0.5, r.start.y + 0.5, 0.0}, s.get());
    poseToState(SpaceKind::R2, {r.goal.x + 0.5, r.goal.y + 0.5, 0.0}, g.get());
    pdef->setStartAndGoalStates(s, g, 0.49);
    planner.clear();
    planner.setProblemDefinition(pdef);
    benchmark::DoNotOptimize(planner.solve(ob::timedPlannerTerminationCondition(10.0)));
  }
}
BENCHMARK(BM_PolicyPlannerRoomQuery)->Unit(benchmark::kMicrosecond);

// Building one task's learned planners, as `qplan bench` does per task:
// a PolicyPlanner and a HybridPlanner with the dense-stage weights, either
// each loading the plugins and weights (state.range(0) == 0, before) or both
// over one LoadedPolicy loaded once outside the loop (1, after).
void BM_LearnedPlannersPerTask(benchmark::State& state) {
  const GridMap map = maps::loadMovingAiMap(kRoom + ".map");
  auto si = makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::R2);
  const std::string stage = kSrc + "/docs/results/curriculum/qplan/double_bp_q/dense/";
  const PolicyPlannerConfig config =
      policyPlannerConfigFromFile(stage + "config.yaml", stage + "weights.qpw");
  const bool shared = state.range(0) == 1;
  const auto policy = LoadedPolicy::load(config);
  for (auto _ : state) {
    if (shared) {
      auto planner = std::make_shared<PolicyPlanner>(si, policy, config);
      auto hybrid = std::make_shared<HybridPlanner>(si, policy, config);
      benchmark::DoNotOptimize(planner.get());
      benchmark::DoNotOptimize(hybrid.get());
    } else {
      auto planner = std::make_shared<PolicyPlanner>(si, config);
      auto hybrid = std::make_shared<HybridPlanner>(si, config);
      benchmark::DoNotOptimize(planner.get());
      benchmark::DoNotOptimize(hybrid.get());
    }
  }
}
BENCHMARK(BM_LearnedPlannersPerTask)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
