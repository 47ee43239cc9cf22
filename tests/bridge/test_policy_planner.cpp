// PolicyPlanner (issue #4 §3): rolls out committed qplan weights on empty
// 21x21 grids through OMPL.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>

#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/rng.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace qplan;
using namespace qplan::bridge;

namespace {

const std::string kSrc = QPLAN_SOURCE_DIR;
// The curriculum run's paper-config stage (sector3, mask none, no memory patch).
const std::string kCurriculumConfig =
    kSrc + "/docs/results/curriculum/paper/double_bp_q/empty/config.yaml";
const std::string kCurriculumWeights =
    kSrc + "/docs/results/curriculum/paper/double_bp_q/empty/weights.qpw";
// docs/results/empty.md's paper-config headline run (configs/paper/empty.yaml).
const std::string kPaperConfig = kSrc + "/configs/paper/empty.yaml";
const std::string kPaperWeights = kSrc + "/docs/results/weights/paper-empty-seed1.qpw";

// Issue #2's recommended weights and the config they were trained with
// (ego_patch radius 2, sensor_rule mask, no memory patch).
const std::string kQplanConfig = kSrc + "/docs/results/weights/qplan-empty-seed1.yaml";
const std::string kQplanWeights = kSrc + "/docs/results/weights/qplan-empty-seed1.qpw";

// A goal cell: within 0.5 map units of the goal cell's centre, any heading
// (SE2's own distance would weigh the yaw too).
class PositionGoal : public ob::GoalState {
 public:
  PositionGoal(const ob::SpaceInformationPtr& si, SpaceKind kind)
      : ob::GoalState(si), kind_(kind) {}
  double distanceGoal(const ob::State* st) const override {
    const Pose2D a = stateToPose(kind_, st), b = stateToPose(kind_, getState());
    return std::hypot(a.x - b.x, a.y - b.y);
  }

 private:
  SpaceKind kind_;
};

struct Problem {
  GridCell start, goal;
};

Problem makeProblem(Rng& rng) {
  for (;;) {
    Problem p{{rng.uniformInt(0, 20), rng.uniformInt(0, 20)},
              {rng.uniformInt(0, 20), rng.uniformInt(0, 20)}};
    if (std::hypot(p.start.x - p.goal.x, p.start.y - p.goal.y) >= 5.0) return p;
  }
}

ob::ProblemDefinitionPtr makePdef(const ob::SpaceInformationPtr& si, const GridMap& map,
                                  const Problem& p, SpaceKind kind) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
  const Eigen::Vector2d s = map.cellCentre(p.start), g = map.cellCentre(p.goal);
  const int h = grid::headingToward(p.start, p.goal);
  poseToState(kind, {s.x(), s.y(), h * M_PI / 4.0}, start.get());
  poseToState(kind, {g.x(), g.y(), 0.0}, goal.get());
  pdef->addStartState(start);
  auto goal_state = std::make_shared<PositionGoal>(si, kind);
  goal_state->setState(goal);
  goal_state->setThreshold(0.5);
  pdef->setGoal(goal_state);
  return pdef;
}

// Checks the status/path contract; returns true on an exact solution.
bool checkResult(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef,
                 ob::PlannerStatus status) {
  EXPECT_TRUE(pdef->hasSolution());
  if (!pdef->hasSolution()) return false;
  auto path = pdef->getSolutionPath()->as<og::PathGeometric>();
  EXPECT_GE(path->getStateCount(), 1u);
  for (std::size_t i = 1; i < path->getStateCount(); ++i)
    EXPECT_TRUE(si->checkMotion(path->getState(i - 1), path->getState(i))) << "segment " << i;
  const bool at_goal = pdef->getGoal()->isSatisfied(path->getStates().back());
  if (status == ob::PlannerStatus::EXACT_SOLUTION) {
    EXPECT_TRUE(at_goal);
    EXPECT_FALSE(pdef->hasApproximateSolution());
    return true;
  }
  EXPECT_EQ(status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
  EXPECT_FALSE(at_goal);
  EXPECT_TRUE(pdef->hasApproximateSolution());
  return false;
}

double solveRate(const std::string& config, const std::string& weights, SpaceKind kind,
                 int problems) {
  GridMap map(21, 21);
  auto si = makeSpaceInformation(map, RobotShape::point(), kind);
  PolicyPlanner planner(si, policyPlannerConfigFromFile(config, weights));
  planner.setup();
  Rng rng(12345);
  int solved = 0;
  for (int i = 0; i < problems; ++i) {
    const Problem p = makeProblem(rng);
    auto pdef = makePdef(si, map, p, kind);
    planner.clear();
    planner.setProblemDefinition(pdef);
    const auto status = planner.solve(ob::timedPlannerTerminationCondition(10.0));
    if (checkResult(si, pdef, status)) ++solved;
  }
  return static_cast<double>(solved) / problems;
}

}  // namespace

TEST(PolicyPlanner, CurriculumPaperWeightsSolveEmptyGrids) {
  const double rate = solveRate(kCurriculumConfig, kCurriculumWeights, SpaceKind::SE2, 200);
  std::printf("curriculum paper-config weights, SE2: %.3f of 200 solved\n", rate);
  // The paper-config 5-value state tops out at ~75-80% (docs/results/empty.md);
  // measured here (deterministic): 0.730 of these 200 problems, and 0.770 for
  // paper-empty-seed1. The thresholds guard against regressions.
  EXPECT_GE(rate, 0.70);
}

TEST(PolicyPlanner, PaperWeightsSolveEmptyGrids) {
  const double rate = solveRate(kPaperConfig, kPaperWeights, SpaceKind::SE2, 200);
  std::printf("paper-empty-seed1 weights, SE2: %.3f of 200 solved\n", rate);
  EXPECT_GE(rate, 0.74);
}

TEST(PolicyPlanner, QplanWeightsSolveNinetyFivePercentOfEmptyGrids) {
  const double rate = solveRate(kQplanConfig, kQplanWeights, SpaceKind::SE2, 200);
  std::printf("qplan-empty-seed1 weights, SE2: %.3f of 200 solved\n", rate);
  EXPECT_GE(rate, 0.95);
}

TEST(PolicyPlanner, R2StartsTowardTheGoal) {
  const double se2 = solveRate(kPaperConfig, kPaperWeights, SpaceKind::SE2, 100);
  const double r2 = solveRate(kPaperConfig, kPaperWeights, SpaceKind::R2, 100);
  std::printf("paper-empty-seed1 weights: SE2 %.3f, R2 %.3f of 100 solved\n", se2, r2);
  // The same problems: R2 starts with the heading toward the goal, as the SE2
  // starts here do, and the goal ignores the yaw: the same rollouts.
  EXPECT_NEAR(r2, se2, 1e-12);
}

TEST(PolicyPlanner, DeclaresParamsAndSpecs) {
  GridMap map(21, 21);
  auto si = makeSpaceInformation(map, RobotShape::point(), SpaceKind::SE2);
  PolicyPlanner planner(si, policyPlannerConfigFromFile(kPaperConfig, kPaperWeights));
  EXPECT_TRUE(planner.getSpecs().approximateSolutions);
  for (const char* name : {"policy_config", "weights", "max_steps", "step_size"})
    EXPECT_TRUE(planner.params().hasParam(name)) << name;
  EXPECT_EQ(planner.params().getParam("max_steps")->getValue(), "168");
  EXPECT_TRUE(planner.params().setParam("max_steps", "3"));
  EXPECT_EQ(planner.maxSteps(), 3);
  // With 3 steps a goal >= 5 cells away cannot be reached: approximate.
  Rng rng(7);
  auto pdef = makePdef(si, map, makeProblem(rng), SpaceKind::SE2);
  planner.setProblemDefinition(pdef);
  const auto status = planner.solve(ob::timedPlannerTerminationCondition(10.0));
  EXPECT_EQ(status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
  EXPECT_EQ(planner.lastRolloutEnd(), RolloutEnd::MaxSteps);
  checkResult(si, pdef, status);
}

TEST(PolicyPlanner, WallGivesApproximateWithValidSegments) {
  GridMap map(21, 21);
  for (int y = 0; y < 21; ++y) map.setOccupied(10, y, true);  // impassable wall
  auto si = makeSpaceInformation(map, RobotShape::point(), SpaceKind::SE2);
  PolicyPlanner planner(si, policyPlannerConfigFromFile(kPaperConfig, kPaperWeights));
  auto pdef = makePdef(si, map, {{3, 10}, {17, 10}}, SpaceKind::SE2);
  planner.setProblemDefinition(pdef);
  const auto status = planner.solve(ob::timedPlannerTerminationCondition(10.0));
  EXPECT_EQ(status, ob::PlannerStatus::APPROXIMATE_SOLUTION);
  EXPECT_NE(planner.lastRolloutEnd(), RolloutEnd::Goal);
  checkResult(si, pdef, status);
}

TEST(PolicyPlanner, TerminationConditionGivesTimeout) {
  GridMap map(21, 21);
  auto si = makeSpaceInformation(map, RobotShape::point(), SpaceKind::SE2);
  PolicyPlanner planner(si, policyPlannerConfigFromFile(kPaperConfig, kPaperWeights));
  auto pdef = makePdef(si, map, {{2, 2}, {18, 18}}, SpaceKind::SE2);
  planner.setProblemDefinition(pdef);
  const auto status = planner.solve(ob::plannerAlwaysTerminatingCondition());
  EXPECT_EQ(status, ob::PlannerStatus::TIMEOUT);
  EXPECT_EQ(planner.lastRolloutEnd(), RolloutEnd::Terminated);
}

TEST(PolicyPlanner, RunsUnderBenchmark) {
  GridMap map(21, 21);
  auto si = makeSpaceInformation(map, RobotShape::point(), SpaceKind::SE2);
  og::SimpleSetup ss(si);
  ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
  poseToState(SpaceKind::SE2, {2.5, 2.5, M_PI / 4.0}, start.get());
  poseToState(SpaceKind::SE2, {18.5, 18.5, 0.0}, goal.get());
  ss.setStartAndGoalStates(start, goal, 0.5);
  ss.setPlanner(std::make_shared<PolicyPlanner>(
      si, policyPlannerConfigFromFile(kPaperConfig, kPaperWeights)));
  ompl::tools::Benchmark bench(ss, "policy_planner");
  bench.addPlanner(std::make_shared<PolicyPlanner>(
      si, policyPlannerConfigFromFile(kPaperConfig, kPaperWeights)));
  ompl::tools::Benchmark::Request req;
  req.maxTime = 1.0;
  req.runCount = 2;
  req.displayProgress = false;
  req.simplify = false;
  req.saveConsoleOutput = false;  // no .console files in the working directory
  bench.benchmark(req);
  const auto& exp = bench.getRecordedExperimentData();
  ASSERT_EQ(exp.planners.size(), 1u);
  EXPECT_EQ(exp.planners[0].runs.size(), 2u);
  EXPECT_EQ(exp.planners[0].name, "geometric_PolicyPlanner");
}
