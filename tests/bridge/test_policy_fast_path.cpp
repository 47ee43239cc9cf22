// The learned planners' grid fast path (issue #12 §4): on a world built from
// a grid, FclWorld answers point queries from the grid and PolicyStepCore
// decides lattice steps with grid::stepCollides instead of the motion
// validator. These tests check that every answer is the one FCL and the
// motion validator give, that the planners' rollouts are identical with and
// without the fast path, and that a warmed-up step allocates nothing.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>

#include "alloc_counter.hpp"
#include "grid_samples.hpp"
#include "planner_test_support.hpp"
#include "qplan/bridge/fcl_world.hpp"
#include "qplan/bridge/local_policy_stepper.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/rng.hpp"

namespace ob = ompl::base;
using namespace qplan;
using namespace qplan::bridge;
using qplan::bridge_test::randomMap;
using qplan_test::kRoom;
using qplan_test::kStage;
using qplan_test::problem;

namespace {

const std::string kMaze = qplan_test::kSrc + "/tests/data/real_maps/movingai/maze-32-32-2";
const std::string kRoomsStage =
    qplan_test::kSrc + "/docs/results/curriculum/rooms/double_bp_q/mixed/";

/// The same world through FCL alone: fromBoxes of the rectangles fromGrid
/// builds, with the map's bounds (no grid behind it, so no fast path).
FclWorld fclOnly(const GridMap& map, const RobotShape& robot) {
  const double res = map.resolution();
  const Eigen::Vector2d& o = map.origin();
  std::vector<Rect> boxes;
  for (const CellRect& c : mergeOccupiedCells(map))
    boxes.push_back(
        {o.x() + c.x0 * res, o.y() + c.y0 * res, o.x() + c.x1 * res, o.y() + c.y1 * res});
  return FclWorld::fromBoxes(
      boxes, robot, Rect{o.x(), o.y(), o.x() + map.width() * res, o.y() + map.height() * res});
}

/// A motion validator that forwards to another one: the planners cannot see
/// the FclWorld behind it, so they take the motion-validator path.
class ForwardingValidator : public ob::MotionValidator {
 public:
  ForwardingValidator(const ob::SpaceInformationPtr& si, ob::MotionValidatorPtr inner)
      : ob::MotionValidator(si), inner_(std::move(inner)) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    return inner_->checkMotion(s1, s2);
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    return inner_->checkMotion(s1, s2, last_valid);
  }

 private:
  ob::MotionValidatorPtr inner_;
};

/// The SpaceInformation of makeSpaceInformation(map, robot, kind) with its
/// motion validator hidden behind a ForwardingValidator.
ob::SpaceInformationPtr withoutFastPath(const GridMap& map, const RobotShape& robot,
                                        SpaceKind kind) {
  auto si = makeSpaceInformation(map, robot, kind);
  si->setMotionValidator(std::make_shared<ForwardingValidator>(si, si->getMotionValidator()));
  si->setup();
  return si;
}

TEST(FclWorldGrid, PointQueriesAnswerLikeFclEverywhere) {
  Rng rng(20240612);
  int points = 0, on_edges = 0;
  for (int m = 0; m < 60; ++m) {
    const GridMap map = randomMap(rng, 24);
    const FclWorld fast = FclWorld::fromGrid(map);
    const FclWorld slow = fclOnly(map, RobotShape::point());
    const double res = map.resolution();
    const Eigen::Vector2d& o = map.origin();
    for (int i = 0; i < 400; ++i) {
      // Cell edges and corners (as fromGrid computes them), and anywhere,
      // including outside the map.
      const int kx = rng.uniformInt(-2, map.width() + 2), ky = rng.uniformInt(-2, map.height() + 2);
      Eigen::Vector2d p;
      switch (i % 4) {
        case 0:
          p = {o.x() + kx * res, o.y() + ky * res};
          break;
        case 1:
          p = {o.x() + kx * res, o.y() + (ky + rng.uniform01()) * res};
          break;
        case 2:
          p = {o.x() + (kx + rng.uniform01()) * res, o.y() + ky * res};
          break;
        default:
          p = {o.x() + (kx + rng.uniform01()) * res, o.y() + (ky + rng.uniform01()) * res};
      }
      on_edges += i % 4 != 3 ? 1 : 0;
      ++points;
      ASSERT_EQ(fast.pointOccupied(p), slow.pointOccupied(p))
          << "map " << m << " point (" << p.x() << ", " << p.y() << ")";
    }
  }
  EXPECT_EQ(points, 24000);
  EXPECT_EQ(on_edges, 18000);
}

TEST(FclWorldGrid, LatticeStepRuleOnlyWhereItIsExact) {
  const GridMap map(8, 8);
  const double res = defaultMotionResolution(map);
  EXPECT_EQ(FclWorld::fromGrid(map, RobotShape::circle(0.25)).latticeStepRule(res),
            CornerCutting::Forbid);
  EXPECT_EQ(FclWorld::fromGrid(map, RobotShape::point()).latticeStepRule(res),
            CornerCutting::Allow);
  // 0.125 cells: a diagonal step has 12 segments, so a sample lands on the
  // corner shared with the side cells.
  EXPECT_FALSE(FclWorld::fromGrid(map, RobotShape::point()).latticeStepRule(0.125));
  EXPECT_FALSE(FclWorld::fromGrid(map, RobotShape::box(0.5, 0.3)).latticeStepRule(res));
  EXPECT_FALSE(FclWorld::fromGrid(map, RobotShape::circle(0.5)).latticeStepRule(res));
  EXPECT_FALSE(FclWorld::fromGrid(map, RobotShape::circle(0.01)).latticeStepRule(res));
  EXPECT_FALSE(fclOnly(map, RobotShape::circle(0.25)).latticeStepRule(res));
  EXPECT_EQ(FclWorld::fromGrid(map).sourceGrid()->width(), 8);
  EXPECT_EQ(fclOnly(map, RobotShape::point()).sourceGrid(), nullptr);
}

TEST(FclWorldGrid, LatticeStepRuleAgreesWithTheMotionCheckOnEveryStep) {
  Rng rng(612);
  int steps = 0;
  for (int m = 0; m < 40; ++m) {
    const GridMap map = randomMap(rng, 14);
    const double cell = map.resolution();
    for (const RobotShape& robot :
         {RobotShape::point(), RobotShape::circle(0.25 * cell), RobotShape::circle(0.45 * cell)}) {
      const FclWorld world = FclWorld::fromGrid(map, robot);
      const double res = defaultMotionResolution(map);
      const auto rule = world.latticeStepRule(res);
      ASSERT_TRUE(rule);
      for (const GridCell c : qplan::bridge_test::freeCells(map))
        for (int h = 0; h < 8; ++h)
          for (int a = 0; a < grid::kMaxGridActions; ++a) {
            const GridPose p{c.x, c.y, h};
            const GridPose q = grid::kinematicStep(p, a);
            const Eigen::Vector2d pc = map.cellCentre(p.cell()), qc = map.cellCentre(q.cell());
            const bool valid = world.isMotionValid({pc.x(), pc.y(), h * M_PI / 4.0},
                                                   {qc.x(), qc.y(), q.heading * M_PI / 4.0}, res);
            ++steps;
            ASSERT_EQ(valid, !grid::stepCollides(map, p, a, *rule))
                << "map " << m << " pose (" << c.x << ", " << c.y << ", " << h << ") action " << a;
          }
    }
  }
  EXPECT_GT(steps, 50000);
}

struct Rollout {
  RolloutEnd end;
  std::vector<GridPose> poses;
  bool operator==(const Rollout& o) const {
    if (end != o.end || poses.size() != o.poses.size()) return false;
    for (std::size_t i = 0; i < poses.size(); ++i)
      if (!(poses[i] == o.poses[i])) return false;
    return true;
  }
};

Rollout solveRow(PolicyPlanner& planner, const ob::SpaceInformationPtr& si, GridCell start,
                 GridCell goal) {
  planner.clear();
  planner.setProblemDefinition(problem(si, start, goal));
  planner.solve(ob::timedPlannerTerminationCondition(30.0));
  return {planner.lastRolloutEnd(), planner.lastRollout()};
}

/// Every row of `map_file`'s scenario, through the fast path and through the
/// motion validator: the same rollouts. Returns the number of rows.
int compareRows(const std::string& map_file, const std::string& stage, const RobotShape& robot,
                int* goals) {
  const GridMap map = maps::loadMovingAiMap(map_file + ".map");
  const auto rows = maps::loadMovingAiScenario(map_file + "-random-1.scen", map);
  const auto config = policyPlannerConfigFromFile(stage + "config.yaml", stage + "weights.qpw");
  auto fast_si = makeSpaceInformation(map, robot, SpaceKind::R2);
  auto slow_si = withoutFastPath(map, robot, SpaceKind::R2);
  PolicyPlanner fast(fast_si, config), slow(slow_si, config);
  fast.setup();
  slow.setup();
  for (const auto& r : rows) {
    const Rollout a = solveRow(fast, fast_si, r.start, r.goal);
    const Rollout b = solveRow(slow, slow_si, r.start, r.goal);
    EXPECT_TRUE(a == b) << map_file << " row " << r.start.x << "," << r.start.y << " -> "
                        << r.goal.x << "," << r.goal.y << ": fast " << toString(a.end) << " in "
                        << a.poses.size() << " poses, motion validator " << toString(b.end)
                        << " in " << b.poses.size();
    *goals += a.end == RolloutEnd::Goal ? 1 : 0;
  }
  return static_cast<int>(rows.size());
}

TEST(PolicyPlannerFastPath, SameRolloutsAsTheMotionValidatorOnRoomAndMazeRows) {
  int goals = 0;
  EXPECT_EQ(compareRows(kRoom, kStage, RobotShape::circle(0.25), &goals), 341);
  EXPECT_EQ(compareRows(kMaze, kStage, RobotShape::circle(0.25), &goals), 333);
  EXPECT_EQ(compareRows(kRoom, kStage, RobotShape::point(), &goals), 341);
  // Turning in place, trained (actions: paper3_plus_spin, motion_valid mask).
  EXPECT_EQ(compareRows(kRoom, kRoomsStage, RobotShape::circle(0.25), &goals), 341);
  EXPECT_GT(goals, 100);  // the rollouts compared are not all trivial failures
}

/// Steps the stepper from `start` toward `goal` until it reaches, blocks or
/// deadlocks (or 300 steps); returns the outcomes.
std::vector<StepOutcome> drive(LocalPolicyStepper& stepper, const ob::SpaceInformationPtr& si,
                               GridCell start, GridCell goal) {
  stepper.reset();
  ob::ScopedState<> current(si->getStateSpace()), next(si->getStateSpace());
  poseToState(SpaceKind::R2, {start.x + 0.5, start.y + 0.5, 0.0}, current.get());
  std::vector<StepOutcome> out;
  for (int i = 0; i < 300; ++i) {
    out.push_back(stepper.step(current.get(), {goal.x + 0.5, goal.y + 0.5}, next.get()));
    si->copyState(current.get(), next.get());
    const StepStatus s = out.back().status;
    if (s == StepStatus::ReachedSubgoal || s == StepStatus::Blocked || s == StepStatus::Deadlock)
      break;
  }
  return out;
}

TEST(LocalPolicyStepperFastPath, SameStepsAsTheMotionValidatorWithAndWithoutTurning) {
  const GridMap map = maps::loadMovingAiMap(kRoom + ".map");
  const auto rows = maps::loadMovingAiScenario(kRoom + "-random-1.scen", map);
  const auto config = policyPlannerConfigFromFile(kStage + "config.yaml", kStage + "weights.qpw");
  auto fast_si = makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::R2);
  auto slow_si = withoutFastPath(map, RobotShape::circle(0.25), SpaceKind::R2);
  for (const bool turning : {false, true}) {
    LocalPolicyStepper fast(fast_si, config), slow(slow_si, config);
    fast.setTurnInPlace(turning);
    slow.setTurnInPlace(turning);
    int steps = 0;
    for (std::size_t i = 0; i < rows.size(); i += 3) {
      const auto a = drive(fast, fast_si, rows[i].start, rows[i].goal);
      const auto b = drive(slow, slow_si, rows[i].start, rows[i].goal);
      ASSERT_EQ(a.size(), b.size()) << "row " << i << (turning ? " turning" : "");
      for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].status, b[k].status) << "row " << i << " step " << k;
        EXPECT_TRUE(a[k].pose == b[k].pose) << "row " << i << " step " << k;
        EXPECT_EQ(a[k].action, b[k].action) << "row " << i << " step " << k;
      }
      steps += static_cast<int>(a.size());
    }
    EXPECT_GT(steps, 1000);
  }
}

// Once a query has run, the same query again steps without a single heap
// allocation: observation, masks, lookahead, policy, loop detection and the
// executed step's check. (The motion-validator path allocated FCL query
// objects, scratch states and hash nodes at every step.)
TEST(LocalPolicyStepperFastPath, WarmedUpStepsAllocateNothing) {
  if (!qplan::test::kCanCountAllocations)
    GTEST_SKIP() << "malloc is not interposable under sanitizers";
  const GridMap map = maps::loadMovingAiMap(kRoom + ".map");
  const auto rows = maps::loadMovingAiScenario(kRoom + "-random-1.scen", map);
  const auto config = policyPlannerConfigFromFile(kStage + "config.yaml", kStage + "weights.qpw");
  // The motion-validator path (FCL query objects at every check) is the
  // control: the counter must see its allocations, or zero proves nothing.
  // SE2 too: its yaw is kept in [-pi, pi), the lattice's headings in [0, 2 pi).
  for (const SpaceKind kind : {SpaceKind::R2, SpaceKind::SE2})
    for (const bool fast_path : {true, false}) {
      auto si = fast_path ? makeSpaceInformation(map, RobotShape::circle(0.25), kind)
                          : withoutFastPath(map, RobotShape::circle(0.25), kind);
      for (const bool turning : {false, true}) {
        SCOPED_TRACE(::testing::Message() << (kind == SpaceKind::SE2 ? "SE2, " : "R2, ")
                                          << (fast_path ? "grid fast path" : "motion validator")
                                          << (turning ? ", turning in place" : ""));
        LocalPolicyStepper stepper(si, config);
        stepper.setTurnInPlace(turning);
        ob::ScopedState<> current(si->getStateSpace()), next(si->getStateSpace());
        std::size_t steps = 0, allocations = 0;
        for (std::size_t i = 0; i < rows.size(); i += 7) {
          const GridCell start = rows[i].start;
          const Eigen::Vector2d goal(rows[i].goal.x + 0.5, rows[i].goal.y + 0.5);
          for (const bool counted : {false, true}) {  // warm-up, then the same query counted
            stepper.reset();
            poseToState(kind, {start.x + 0.5, start.y + 0.5, 0.0}, current.get());
            for (int k = 0; k < 200; ++k) {
              StepOutcome out;
              {
                qplan::test::AllocationScope scope;
                out = stepper.step(current.get(), goal, next.get());
                if (counted) allocations += scope.count();
              }
              steps += counted ? 1 : 0;
              si->copyState(current.get(), next.get());
              if (out.status == StepStatus::ReachedSubgoal || out.status == StepStatus::Blocked ||
                  out.status == StepStatus::Deadlock)
                break;
            }
          }
        }
        EXPECT_GT(steps, 300u);
        if (fast_path)
          EXPECT_EQ(allocations, 0u) << "in " << steps << " warmed-up steps";
        else
          EXPECT_GT(allocations, steps) << "in " << steps << " warmed-up steps";
      }
    }
}

// PolicyPlanner's rollout allocates nothing per step either: a warmed-up
// query's allocations are those of its result (the path's states, the
// solution records), at most a fixed number plus two per path state.
TEST(PolicyPlannerFastPath, WarmedUpQueryAllocatesOnlyItsResult) {
  if (!qplan::test::kCanCountAllocations)
    GTEST_SKIP() << "malloc is not interposable under sanitizers";
  const GridMap map = maps::loadMovingAiMap(kRoom + ".map");
  const auto rows = maps::loadMovingAiScenario(kRoom + "-random-1.scen", map);
  auto si = makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::R2);
  PolicyPlanner planner(
      si, policyPlannerConfigFromFile(kStage + "config.yaml", kStage + "weights.qpw"));
  planner.setup();
  std::size_t total_steps = 0;
  for (std::size_t i = 0; i < rows.size(); i += 5) {
    solveRow(planner, si, rows[i].start, rows[i].goal);  // warm-up
    planner.clear();
    auto pdef = problem(si, rows[i].start, rows[i].goal);
    planner.setProblemDefinition(pdef);
    std::size_t allocations = 0;
    {
      const ob::PlannerTerminationCondition ptc = ob::plannerNonTerminatingCondition();
      qplan::test::AllocationScope scope;
      planner.solve(ptc);
      allocations = scope.count();
    }
    const std::size_t poses = planner.lastRollout().size();
    total_steps += poses - 1;
    EXPECT_LE(allocations, 16 + 2 * poses) << "row " << i << ": " << poses << " poses";
  }
  EXPECT_GT(total_steps, 500u);
}

}  // namespace
