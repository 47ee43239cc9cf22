// Google Benchmark micro-benchmarks of the OMPL bridge's hot paths
// (docs/benchmarks.md, "The OMPL bridge"):
// FCL motion checks of lattice steps, grid A*, PolicyPlanner queries (alone,
// per policy step on a 32x32 and a 512x512 map, and under
// ompl::tools::Benchmark beside Benchmark's own per-run floor), and the cost of
// building a learned planner per task (loading its policy, or sharing a
// LoadedPolicy).
// Figures in docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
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
    steps.push_back({{p.x + 0.5, p.y + 0.5, grid::headingYaw(p.heading)},
                     {q.x + 0.5, q.y + 0.5, grid::headingYaw(q.heading)}});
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

const std::string kDenseStage = kSrc + "/docs/results/curriculum/qplan/double_bp_q/dense/";

/// room-32-32-4 copied `tiles` x `tiles` times (tile (0, 0) at the origin).
GridMap tiledRoom(int tiles) {
  const GridMap room = maps::loadMovingAiMap(kRoom + ".map");
  GridMap map(room.width() * tiles, room.height() * tiles);
  for (int ty = 0; ty < tiles; ++ty)
    for (int tx = 0; tx < tiles; ++tx)
      for (int y = 0; y < room.height(); ++y)
        for (int x = 0; x < room.width(); ++x)
          if (room.occupied(x, y))
            map.setOccupied(tx * room.width() + x, ty * room.height() + y, true);
  return map;
}

/// A query from cell `start` to cell `goal` on `si` (R2, goal region
/// kGoalToleranceCells on 1-cell resolution).
ob::ProblemDefinitionPtr roomQuery(const ob::SpaceInformationPtr& si, GridCell start,
                                   GridCell goal) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
  poseToState(SpaceKind::R2, {start.x + 0.5, start.y + 0.5, 0.0}, s.get());
  poseToState(SpaceKind::R2, {goal.x + 0.5, goal.y + 0.5, 0.0}, g.get());
  pdef->setStartAndGoalStates(s, g, kGoalToleranceCells);
  return pdef;
}

// One PolicyPlanner query (R2, circle 0.25) with the qplan dense-stage Double
// BP Q weights, on room-32-32-4's rows: plugin loading excluded.
void BM_PolicyPlannerRoomQuery(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const GridMap map = maps::loadMovingAiMap(kRoom + ".map");
  const auto rows = maps::loadMovingAiScenario(kRoom + "-random-1.scen", map);
  auto si = makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::R2);
  PolicyPlanner planner(
      si, policyPlannerConfigFromFile(kDenseStage + "config.yaml", kDenseStage + "weights.qpw"));
  planner.setup();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& r = rows[i++ % rows.size()];
    planner.clear();
    planner.setProblemDefinition(roomQuery(si, r.start, r.goal));
    benchmark::DoNotOptimize(planner.solve(ob::timedPlannerTerminationCondition(10.0)));
  }
}
BENCHMARK(BM_PolicyPlannerRoomQuery)->Unit(benchmark::kMicrosecond);

// Time per policy step: the room-32-32-4 rows on the room map itself
// (state.range(0) == 1) or on the room tiled 16 x 16 into a 512x512 map (16),
// the rows shifted into the middle tile, so that the local structure is the
// same. per_step is the time of all queries over all their policy steps.
void BM_PolicyPlannerStep(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const int tiles = static_cast<int>(state.range(0));
  const GridMap room = maps::loadMovingAiMap(kRoom + ".map");
  const auto rows = maps::loadMovingAiScenario(kRoom + "-random-1.scen", room);
  const GridMap map = tiledRoom(tiles);
  const int shift = (tiles / 2) * room.width();
  auto si = makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::R2);
  PolicyPlanner planner(
      si, policyPlannerConfigFromFile(kDenseStage + "config.yaml", kDenseStage + "weights.qpw"));
  planner.setup();
  std::size_t i = 0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    const auto& r = rows[i++ % rows.size()];
    planner.clear();
    planner.setProblemDefinition(roomQuery(si, {r.start.x + shift, r.start.y + shift},
                                           {r.goal.x + shift, r.goal.y + shift}));
    benchmark::DoNotOptimize(planner.solve(ob::timedPlannerTerminationCondition(10.0)));
    steps += static_cast<std::int64_t>(planner.lastRollout().size()) - 1;
  }
  state.counters["per_step"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["steps_per_query"] =
      static_cast<double>(steps) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PolicyPlannerStep)->Arg(1)->Arg(16)->Unit(benchmark::kMicrosecond);

/// A planner that returns the straight line from start to goal unchecked:
/// what remains of a run under ompl::tools::Benchmark is Benchmark's own cost.
class StraightLinePlanner : public ob::Planner {
 public:
  explicit StraightLinePlanner(const ob::SpaceInformationPtr& si)
      : ob::Planner(si, "StraightLine") {}
  ob::PlannerStatus solve(const ob::PlannerTerminationCondition&) override {
    auto* goal = pdef_->getGoal()->as<ob::GoalState>();
    auto path = std::make_shared<ompl::geometric::PathGeometric>(si_, pdef_->getStartState(0),
                                                                 goal->getState());
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
};

// Runs under ompl::tools::Benchmark as `qplan bench` makes them (a Benchmark
// per task, no simplification, progress sampling every 0.05 s), of a trivial
// planner (state.range(0) == 0: Benchmark's own floor) or of the PolicyPlanner
// of BM_PolicyPlannerRoomQuery (1), on room-32-32-4's rows; state.range(1)
// runs per Benchmark::benchmark call (the bench makes 1). Wall time: OMPL
// runs the planner in a thread of its own. per_run is the time per run.
void BM_OmplBenchmarkRun(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const GridMap map = maps::loadMovingAiMap(kRoom + ".map");
  const auto rows = maps::loadMovingAiScenario(kRoom + "-random-1.scen", map);
  auto si = makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::R2);
  ob::PlannerPtr planner;
  if (state.range(0) == 0)
    planner = std::make_shared<StraightLinePlanner>(si);
  else
    planner = std::make_shared<PolicyPlanner>(
        si, policyPlannerConfigFromFile(kDenseStage + "config.yaml", kDenseStage + "weights.qpw"));
  const auto runs = static_cast<unsigned>(state.range(1));
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& r = rows[i++ % rows.size()];
    ompl::geometric::SimpleSetup ss(si);
    ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
    poseToState(SpaceKind::R2, {r.start.x + 0.5, r.start.y + 0.5, 0.0}, s.get());
    poseToState(SpaceKind::R2, {r.goal.x + 0.5, r.goal.y + 0.5, 0.0}, g.get());
    ss.setStartAndGoalStates(s, g, kGoalToleranceCells);
    ompl::tools::Benchmark bench(ss, "room-32-32-4");
    bench.addPlanner(planner);
    bench.benchmark(ompl::tools::Benchmark::Request(10.0, 4096.0, runs, 0.05, false, false, false));
    benchmark::DoNotOptimize(bench.getRecordedExperimentData().planners.size());
  }
  state.counters["per_run"] =
      benchmark::Counter(static_cast<double>(state.iterations() * runs),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_OmplBenchmarkRun)
    ->Args({0, 1})
    ->Args({0, 20})
    ->Args({1, 1})
    ->Args({1, 20})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// Building one task's learned planners, as `qplan bench` does per task:
// a PolicyPlanner and a HybridPlanner with the dense-stage weights, either
// each loading the plugins and weights (state.range(0) == 0, before) or both
// over one LoadedPolicy loaded once outside the loop (1, after).
void BM_LearnedPlannersPerTask(benchmark::State& state) {
  const GridMap map = maps::loadMovingAiMap(kRoom + ".map");
  auto si = makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::R2);
  const PolicyPlannerConfig config =
      policyPlannerConfigFromFile(kDenseStage + "config.yaml", kDenseStage + "weights.qpw");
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
