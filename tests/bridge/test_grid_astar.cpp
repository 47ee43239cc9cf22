// GridAStarPlanner: the octile A* yardstick as an OMPL planner. Its lengths
// against maps::octileShortestPath on the real MovingAI scenarios and on
// seeded random maps, its paths under the FCL SpaceInformation, and its
// failure statuses.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "grid_samples.hpp"
#include "qplan/bridge/fcl_world.hpp"
#include "qplan/bridge/grid_astar_planner.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/rng.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace qplan;
using namespace qplan::bridge;

namespace {

const std::string kMovingAi = std::string(QPLAN_SHARED_DATA_DIR) + "/movingai/";

// Quiet OMPL, and seed its RNG before any sampler exists (the planner draws
// nothing, but the SpaceInformation's samplers would).
const bool kOmplQuiet = [] {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(20240611);
  return true;
}();

ob::ProblemDefinitionPtr makePdef(const ob::SpaceInformationPtr& si, SpaceKind kind,
                                  const Pose2D& start, const Pose2D& goal) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
  poseToState(kind, start, s.get());
  poseToState(kind, goal, g.get());
  pdef->addStartState(s);
  auto goal_state = std::make_shared<ob::GoalState>(si);
  goal_state->setState(g);
  goal_state->setThreshold(1e-6);
  pdef->setGoal(goal_state);
  return pdef;
}

ob::ProblemDefinitionPtr cellPdef(const ob::SpaceInformationPtr& si, SpaceKind kind,
                                  const GridMap& map, GridCell start, GridCell goal) {
  const Eigen::Vector2d s = map.cellCentre(start), g = map.cellCentre(goal);
  return makePdef(si, kind, {s.x(), s.y(), 0.0}, {g.x(), g.y(), 0.0});
}

// Within the threshold of the goal state's (x, y), any heading.
class PositionGoal : public ob::GoalState {
 public:
  explicit PositionGoal(const ob::SpaceInformationPtr& si) : ob::GoalState(si) {}
  double distanceGoal(const ob::State* st) const override {
    const Pose2D a = stateToPose(SpaceKind::SE2, st), b = stateToPose(SpaceKind::SE2, getState());
    return std::hypot(a.x - b.x, a.y - b.y);
  }
};

struct Solved {
  ob::PlannerStatus status;
  std::shared_ptr<og::PathGeometric> path;  // null when none
  std::uint64_t expansions = 0;
};

Solved solve(
    const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef,
    std::shared_ptr<const GridMap> map, CornerCutting rule,
    const ob::PlannerTerminationCondition& ptc = ob::timedPlannerTerminationCondition(10.0)) {
  GridAStarPlanner planner(si, std::move(map), rule);
  planner.setProblemDefinition(pdef);
  planner.setup();
  Solved out{planner.solve(ptc), nullptr, planner.expansions()};
  if (pdef->hasSolution())
    out.path = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
  return out;
}

}  // namespace

TEST(GridAStar, MatchesOctileShortestPathOnRealScenarios) {
  const auto start_time = std::chrono::steady_clock::now();
  struct Case {
    const char* map;
    const char* scen;
  };
  const Case cases[] = {{"room-32-32-4.map", "room-32-32-4-random-1.scen"},
                        {"maze-32-32-2.map", "maze-32-32-2-random-1.scen"},
                        {"arena.map", "arena.map.scen"},
                        {"empty-16-16.map", "empty-16-16-random-1.scen"},
                        {"empty-32-32.map", "empty-32-32-random-1.scen"},
                        {"random-32-32-10.map", "random-32-32-10-random-1.scen"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.map);
    auto map = std::make_shared<const GridMap>(maps::loadMovingAiMap(kMovingAi + c.map));
    const auto rows = maps::loadMovingAiScenario(kMovingAi + c.scen, *map);
    ASSERT_GE(rows.size(), 128u);
    // A circle robot of radius 0.25 cells answers CornerCutting::Forbid.
    const auto si = makeSpaceInformation(*map, RobotShape::circle(0.25), SpaceKind::R2);
    for (const auto& row : rows) {
      SCOPED_TRACE("scen line " + std::to_string(row.line));
      const auto expected = maps::octileShortestPath(*map, row.start, row.goal);
      ASSERT_TRUE(expected.has_value());
      resetCollisionChecks(*si);
      const Solved r = solve(si, cellPdef(si, SpaceKind::R2, *map, row.start, row.goal), map,
                             CornerCutting::Forbid);
      ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
      ASSERT_TRUE(r.path);
      EXPECT_EQ(collisionChecks(*si), 0u) << "A* must read the grid, not the validity checker";
      EXPECT_NEAR(r.path->length(), *expected, 1e-9);
      // MovingAI's own optimal lengths (printed with 8 decimals).
      EXPECT_NEAR(r.path->length(), row.optimal_length, 1e-6);
      EXPECT_TRUE(r.path->check()) << "path invalid under the circle-0.25 SpaceInformation";
      EXPECT_GT(r.expansions, 0u);
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  std::printf("real scenarios: %.2f s\n", seconds);
}

TEST(GridAStar, OctileAStarMatchesOctileShortestPathOnRandomMaps) {
  Rng rng(7);
  int reachable = 0, unreachable = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const GridMap map = bridge_test::randomMap(rng, 24);
    const auto free = bridge_test::freeCells(map);
    if (free.empty()) continue;
    const GridCell a = free[rng.uniformIndex(free.size())];
    const GridCell b = free[rng.uniformIndex(free.size())];
    for (CornerCutting rule : {CornerCutting::Forbid, CornerCutting::Allow}) {
      const auto expected = maps::octileShortestPath(map, a, b, rule);
      const auto got = octileAStar(map, a, b, rule);
      ASSERT_EQ(expected.has_value(), got.has_value()) << trial;
      if (!got) {
        ++unreachable;
        continue;
      }
      ++reachable;
      EXPECT_NEAR(got->length, *expected, 1e-9) << trial;
      ASSERT_FALSE(got->cells.empty());
      EXPECT_EQ(got->cells.front(), a);
      EXPECT_EQ(got->cells.back(), b);
      // The cells form a legal 8-connected path of that length.
      double length = 0.0;
      for (std::size_t i = 1; i < got->cells.size(); ++i) {
        const GridCell p = got->cells[i - 1], q = got->cells[i];
        const int dx = q.x - p.x, dy = q.y - p.y;
        ASSERT_TRUE(std::abs(dx) <= 1 && std::abs(dy) <= 1 && (dx != 0 || dy != 0));
        ASSERT_FALSE(map.occupied(q));
        if (dx != 0 && dy != 0 && rule == CornerCutting::Forbid) {
          ASSERT_FALSE(map.occupied(p.x + dx, p.y));
          ASSERT_FALSE(map.occupied(p.x, p.y + dy));
        }
        length += (dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0;
      }
      EXPECT_NEAR(length, got->length, 1e-9);
    }
  }
  EXPECT_GT(reachable, 300);
  EXPECT_GT(unreachable, 10);
}

TEST(GridAStar, MapsStatesThroughResolutionAndOriginAndSetsSe2Headings) {
  // 0.5 map units a cell, origin (-3, 2); a wall with one gap.
  auto map = std::make_shared<GridMap>(12, 8, 0.5, Eigen::Vector2d(-3.0, 2.0));
  for (int y = 0; y < 8; ++y)
    if (y != 6) map->setOccupied(5, y, true);
  const GridCell start{1, 1}, goal{10, 1};
  const auto si = makeSpaceInformation(*map, RobotShape::circle(0.125), SpaceKind::SE2);
  // Start and goal off their cells' centres (inside the cells), any yaw.
  const Eigen::Vector2d s = map->cellCentre(start) + Eigen::Vector2d(0.2, -0.1);
  const Eigen::Vector2d g = map->cellCentre(goal);
  auto pdef = makePdef(si, SpaceKind::SE2, {s.x(), s.y(), 1.0}, {g.x(), g.y(), 0.0});
  // The goal region: the goal cell's centre, any heading (GoalState's own
  // SE2 distance weighs the yaw too).
  auto goal_region = std::make_shared<PositionGoal>(si);
  ob::ScopedState<> goal_state(si->getStateSpace());
  poseToState(SpaceKind::SE2, {g.x(), g.y(), 0.0}, goal_state.get());
  goal_region->setState(goal_state);
  goal_region->setThreshold(1e-6);
  pdef->setGoal(goal_region);
  const Solved r = solve(si, pdef, map, CornerCutting::Forbid);
  ASSERT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
  ASSERT_TRUE(r.path);
  const auto expected = maps::octileShortestPath(*map, start, goal);
  ASSERT_TRUE(expected);
  const std::size_t n = r.path->getStateCount();
  ASSERT_GE(n, 2u);
  double xy_length = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Pose2D p = stateToPose(SpaceKind::SE2, r.path->getState(i));
    const GridCell cell = map->cellAt(Eigen::Vector2d(p.x, p.y));
    EXPECT_LT((map->cellCentre(cell) - Eigen::Vector2d(p.x, p.y)).norm(), 1e-12) << i;
    if (i + 1 < n) {
      const Pose2D q = stateToPose(SpaceKind::SE2, r.path->getState(i + 1));
      const double travel = std::atan2(q.y - p.y, q.x - p.x);
      EXPECT_NEAR(std::remainder(p.yaw - travel, 2 * M_PI), 0.0, 1e-12) << i;
      xy_length += std::hypot(q.x - p.x, q.y - p.y);
    } else {
      const Pose2D o = stateToPose(SpaceKind::SE2, r.path->getState(i - 1));
      EXPECT_NEAR(std::remainder(p.yaw - std::atan2(p.y - o.y, p.x - o.x), 2 * M_PI), 0.0, 1e-12);
    }
  }
  EXPECT_EQ(map->cellAt(Eigen::Vector2d(stateToPose(SpaceKind::SE2, r.path->getState(0)).x,
                                        stateToPose(SpaceKind::SE2, r.path->getState(0)).y)),
            start);
  EXPECT_NEAR(xy_length, *expected * 0.5, 1e-9);
  EXPECT_TRUE(r.path->check());
}

TEST(GridAStar, SameCellGivesOneStatePath) {
  auto map = std::make_shared<const GridMap>(5, 5);
  const auto si = makeSpaceInformation(*map, RobotShape::circle(0.25), SpaceKind::R2);
  const Solved r =
      solve(si, cellPdef(si, SpaceKind::R2, *map, {2, 2}, {2, 2}), map, CornerCutting::Forbid);
  EXPECT_EQ(r.status, ob::PlannerStatus::EXACT_SOLUTION);
  ASSERT_TRUE(r.path);
  EXPECT_EQ(r.path->getStateCount(), 1u);
  EXPECT_EQ(r.path->length(), 0.0);
}

TEST(GridAStar, StartInObstacleIsInvalidStart) {
  auto map = std::make_shared<GridMap>(8, 8);
  map->setOccupied(1, 1, true);
  const auto si = makeSpaceInformation(*map, RobotShape::circle(0.25), SpaceKind::R2);
  const auto pdef = cellPdef(si, SpaceKind::R2, *map, {1, 1}, {6, 6});
  const Solved r = solve(si, pdef, map, CornerCutting::Forbid);
  EXPECT_EQ(r.status, ob::PlannerStatus::INVALID_START);
  EXPECT_FALSE(pdef->hasSolution());
  // Off the map is no better.
  const auto off = makePdef(si, SpaceKind::R2, {-0.5, 3.5, 0.0}, {6.5, 6.5, 0.0});
  EXPECT_EQ(solve(si, off, map, CornerCutting::Forbid).status, ob::PlannerStatus::INVALID_START);
}

TEST(GridAStar, GoalInObstacleIsInvalidGoal) {
  auto map = std::make_shared<GridMap>(8, 8);
  map->setOccupied(6, 6, true);
  const auto si = makeSpaceInformation(*map, RobotShape::circle(0.25), SpaceKind::R2);
  const auto pdef = cellPdef(si, SpaceKind::R2, *map, {1, 1}, {6, 6});
  EXPECT_EQ(solve(si, pdef, map, CornerCutting::Forbid).status, ob::PlannerStatus::INVALID_GOAL);
  EXPECT_FALSE(pdef->hasSolution());
}

TEST(GridAStar, UnreachableGoalIsNotSolved) {
  // The goal cell (6, 6) walled in by its 8 neighbours... except two diagonal
  // gaps that only corner cutting could use.
  auto map = std::make_shared<GridMap>(10, 10);
  for (int y = 5; y <= 7; ++y)
    for (int x = 5; x <= 7; ++x)
      if (!(x == 6 && y == 6) && !(x == 5 && y == 5)) map->setOccupied(x, y, true);
  // (5, 5) is free and reachable; (6, 6) touches it only diagonally, and that
  // diagonal passes the occupied (6, 5) and (5, 6).
  const auto si = makeSpaceInformation(*map, RobotShape::circle(0.25), SpaceKind::R2);
  const auto pdef = cellPdef(si, SpaceKind::R2, *map, {1, 1}, {6, 6});
  const Solved r = solve(si, pdef, map, CornerCutting::Forbid);
  EXPECT_EQ(r.status, ob::PlannerStatus::ABORT);
  EXPECT_FALSE(pdef->hasSolution());
  EXPECT_FALSE(maps::octileShortestPath(*map, {1, 1}, {6, 6}).has_value());
  // Every free cell outside the block is expanded: 100 - 9 + 1 (5, 5).
  EXPECT_EQ(r.expansions, 92u);
  // With corner cutting the diagonal is allowed.
  const auto pdef2 = cellPdef(si, SpaceKind::R2, *map, {1, 1}, {6, 6});
  const Solved allow = solve(si, pdef2, map, CornerCutting::Allow);
  EXPECT_EQ(allow.status, ob::PlannerStatus::EXACT_SOLUTION);
  ASSERT_TRUE(allow.path);
  EXPECT_NEAR(allow.path->length(),
              *maps::octileShortestPath(*map, {1, 1}, {6, 6}, CornerCutting::Allow), 1e-12);
}

TEST(GridAStar, TerminationConditionGivesTimeout) {
  auto map = std::make_shared<GridMap>(300, 300);
  for (int y = 0; y < 299; ++y) map->setOccupied(150, y, true);  // a long detour
  const auto si = makeSpaceInformation(*map, RobotShape::point(), SpaceKind::R2);
  const auto pdef = cellPdef(si, SpaceKind::R2, *map, {0, 0}, {299, 0});
  const Solved r = solve(si, pdef, map, CornerCutting::Forbid,
                         ob::PlannerTerminationCondition([] { return true; }));
  EXPECT_EQ(r.status, ob::PlannerStatus::TIMEOUT);
  EXPECT_FALSE(pdef->hasSolution());
  EXPECT_EQ(r.expansions, GridAStarPlanner::kTerminationCheckPeriod);
}

TEST(GridAStar, SpecsAndProgressProperty) {
  auto map = std::make_shared<const GridMap>(6, 6);
  const auto si = makeSpaceInformation(*map, RobotShape::circle(0.25), SpaceKind::R2);
  GridAStarPlanner planner(si, map, CornerCutting::Forbid);
  EXPECT_EQ(planner.getName(), "GridAStar");
  EXPECT_TRUE(planner.getSpecs().optimizingPaths);
  EXPECT_FALSE(planner.getSpecs().multithreaded);
  EXPECT_EQ(planner.getSpecs().recognizedGoal, ob::GOAL_SAMPLEABLE_REGION);
  const auto& props = planner.getPlannerProgressProperties();
  ASSERT_EQ(props.count("expansions INTEGER"), 1u);
  planner.setProblemDefinition(cellPdef(si, SpaceKind::R2, *map, {0, 0}, {5, 5}));
  planner.setup();
  EXPECT_EQ(planner.solve(1.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_GT(planner.expansions(), 0u);
  EXPECT_EQ(props.at("expansions INTEGER")(), std::to_string(planner.expansions()));
  EXPECT_EQ(planner.lastPathCells().size(), 6u);
  EXPECT_NEAR(planner.lastPathLength(), 5 * std::sqrt(2.0), 1e-12);
  planner.clear();
  EXPECT_EQ(planner.expansions(), 0u);
  EXPECT_THROW(GridAStarPlanner(si, nullptr, CornerCutting::Forbid), std::invalid_argument);
}
