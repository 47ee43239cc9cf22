// Unknown obstacles (issue #11 §2): the true world drawn from the known map,
// the robot's sensed map, and the planners that plan on the known map and
// execute in the true world (blind, re-planning grid A*, hybrid with a grid-A*
// global planner), each checked against the true world's validator.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include "planner_test_support.hpp"
#include "qplan/bridge/grid_astar_planner.hpp"
#include "qplan/bridge/known_map_planners.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/planner_registry.hpp"
#include "qplan/bridge/unknown_obstacles.hpp"
#include "qplan/config.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/rng.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace qplan;
using namespace qplan::bridge;
using namespace qplan_test;

namespace {

ob::SpaceInformationPtr worldOf(const GridMap& map) {
  return makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::R2);
}

/// Every motion of the solution is valid in `si`, which it starts in.
bool solutionValidIn(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef) {
  const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  if (path->getStateCount() == 0 || !si->isValid(path->getState(0))) return false;
  for (std::size_t i = 1; i < path->getStateCount(); ++i)
    if (!si->checkMotion(path->getState(i - 1), path->getState(i))) return false;
  return true;
}

bool contains(const std::vector<GridCell>& cells, GridCell c) {
  return std::find(cells.begin(), cells.end(), c) != cells.end();
}

/// A 21x5 corridor the robot knows as empty; the true world has a wall
/// across rows 1..3 at x = 10, open at row 0 and 4.
struct Corridor {
  GridMap known{21, 5};
  std::shared_ptr<const GridMap> truth;
  Corridor() {
    GridMap t = known;
    for (int y = 1; y <= 3; ++y) t.setOccupied(10, y, true);
    truth = std::make_shared<const GridMap>(t);
  }
};

}  // namespace

TEST(PlaceNewObstacles, OnPathCellsLieOnTheKnownOptimumWithinTheDetourBound) {
  const GridMap room = maps::loadMovingAiMap(kRoom + ".map");
  const auto rows = maps::loadMovingAiScenario(kRoom + "-random-1.scen", room);
  NewObstacleSettings settings;  // 5 on the path, detour <= 4 cells
  int placed = 0;
  for (std::size_t r = 0; r < 40; ++r) {
    settings.seed = r;
    const TrueWorld world = placeNewObstacles(room, rows[r].start, rows[r].goal, settings);
    const auto known = octileAStar(room, rows[r].start, rows[r].goal);
    ASSERT_TRUE(known);
    EXPECT_LE(world.added.size(), 5u);
    placed += static_cast<int>(world.added.size());
    for (const GridCell c : world.added) {
      EXPECT_TRUE(contains(known->cells, c));
      EXPECT_TRUE(world.map.occupied(c));
      EXPECT_GT(std::max(std::abs(c.x - rows[r].start.x), std::abs(c.y - rows[r].start.y)), 1);
      EXPECT_GT(std::max(std::abs(c.x - rows[r].goal.x), std::abs(c.y - rows[r].goal.y)), 1);
    }
    EXPECT_EQ(world.map.occupiedCount(),
              room.occupiedCount() + static_cast<int>(world.added.size()));
    const auto truth = maps::octileShortestPath(world.map, rows[r].start, rows[r].goal);
    ASSERT_TRUE(truth);
    EXPECT_NEAR(*truth, world.optimal_cells, 1e-9);
    EXPECT_LE(world.optimal_cells, known->length + 4.0 + 1e-9);
    // Deterministic by seed.
    const TrueWorld again = placeNewObstacles(room, rows[r].start, rows[r].goal, settings);
    EXPECT_EQ(again.map.toRows(), world.map.toRows());
  }
  EXPECT_GT(placed, 40 * 3);  // most tasks get most of their cells
}

TEST(PlaceNewObstacles, RandomPlacementWithoutADetourBoundKeepsTheGoalReachable) {
  const GridMap room = maps::loadMovingAiMap(kRoom + ".map");
  NewObstacleSettings settings;
  settings.placement = NewObstacleSettings::Placement::Random;
  settings.max_detour_cells.reset();
  settings.count = 200;
  const TrueWorld world = placeNewObstacles(room, {1, 1}, {30, 30}, settings);
  EXPECT_EQ(world.added.size(), 200u);
  EXPECT_TRUE(maps::octileShortestPath(world.map, {1, 1}, {30, 30}).has_value());
  settings.seed = 1;
  EXPECT_NE(placeNewObstacles(room, {1, 1}, {30, 30}, settings).map.toRows(), world.map.toRows());
  EXPECT_THROW(placeNewObstacles(room, {1, 1}, {-1, 30}, settings), std::invalid_argument);
}

namespace {

/// The placement as first written, the reference of the one that skips
/// searches: every drawn cell costs an octile search, candidates are drawn by
/// erasing from a vector.
TrueWorld placeBySearchingEveryDraw(const GridMap& known, GridCell start, GridCell goal,
                                    const NewObstacleSettings& settings) {
  const auto optimal = octileAStar(known, start, goal);
  TrueWorld world{known, {}, optimal->length};
  std::vector<GridCell> candidates;
  if (settings.placement == NewObstacleSettings::Placement::OnPath) {
    candidates = optimal->cells;
  } else {
    for (int y = 0; y < known.height(); ++y)
      for (int x = 0; x < known.width(); ++x)
        if (!known.occupied(x, y)) candidates.push_back({x, y});
  }
  const auto near_end = [&](GridCell c) {
    return std::max(std::abs(c.x - start.x), std::abs(c.y - start.y)) <= settings.end_clearance ||
           std::max(std::abs(c.x - goal.x), std::abs(c.y - goal.y)) <= settings.end_clearance;
  };
  candidates.erase(std::remove_if(candidates.begin(), candidates.end(), near_end),
                   candidates.end());
  Rng rng(settings.seed);
  while (static_cast<int>(world.added.size()) < settings.count && !candidates.empty()) {
    const auto i =
        static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(candidates.size()) - 1));
    const GridCell c = candidates[i];
    candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(i));
    world.map.setOccupied(c.x, c.y, true);
    const auto detour = maps::octileShortestPath(world.map, start, goal);
    if (!detour ||
        (settings.max_detour_cells && *detour > optimal->length + *settings.max_detour_cells)) {
      world.map.setOccupied(c.x, c.y, false);
      continue;
    }
    world.added.push_back(c);
    world.optimal_cells = *detour;
  }
  return world;
}

}  // namespace

TEST(PlaceNewObstacles, KeepsExactlyTheCellsASearchPerDrawKeeps) {
  // A cell the current optimum does not need (one of its cells, or a side
  // cell of a diagonal step) is kept without a search: the result must be
  // the one searching every draw gives, cell for cell.
  const GridMap room = maps::loadMovingAiMap(kRoom + ".map");
  const auto rows = maps::loadMovingAiScenario(kRoom + "-random-1.scen", room);
  std::vector<NewObstacleSettings> variants(4);
  variants[1].placement = NewObstacleSettings::Placement::Random;
  variants[1].count = 300;
  variants[1].max_detour_cells = 10.0;
  variants[2].placement = NewObstacleSettings::Placement::Random;
  variants[2].count = 400;
  variants[2].max_detour_cells.reset();
  variants[3].count = 60;
  variants[3].max_detour_cells.reset();
  int skipped_searches = 0;
  for (const NewObstacleSettings& base : variants)
    for (std::size_t r = 0; r < 30; ++r) {
      NewObstacleSettings settings = base;
      settings.seed = r;
      const TrueWorld fast = placeNewObstacles(room, rows[r].start, rows[r].goal, settings);
      const TrueWorld slow = placeBySearchingEveryDraw(room, rows[r].start, rows[r].goal, settings);
      ASSERT_EQ(fast.added, slow.added) << "row " << r << ", count " << settings.count;
      EXPECT_EQ(fast.map.toRows(), slow.map.toRows());
      EXPECT_EQ(fast.optimal_cells, slow.optimal_cells);
      EXPECT_FALSE(fast.search_limit_reached);
      skipped_searches += static_cast<int>(fast.added.size()) - fast.searches;
    }
  EXPECT_GT(skipped_searches, 1000);  // random placement mostly needs no search
}

TEST(PlaceNewObstacles, SearchesAreBoundedAndReachingTheBoundIsReported) {
  const GridMap room = maps::loadMovingAiMap(kRoom + ".map");  // 1024 cells
  NewObstacleSettings settings;
  settings.count = 20;
  settings.max_detour_cells.reset();
  EXPECT_EQ(placeNewObstacles(room, {1, 1}, {30, 30}, settings).max_searches,
            static_cast<int>(kPlacementSearchCells / 1024));
  settings.max_searched_cells = 3 * 1024;  // 3 searches
  const TrueWorld world = placeNewObstacles(room, {1, 1}, {30, 30}, settings);
  EXPECT_EQ(world.max_searches, 3);
  EXPECT_EQ(world.searches, 3);
  EXPECT_TRUE(world.search_limit_reached);
  EXPECT_LT(world.added.size(), 20u);
  EXPECT_TRUE(maps::octileShortestPath(world.map, {1, 1}, {30, 30}).has_value());
  settings.max_searched_cells = 0;  // at least one search
  EXPECT_EQ(placeNewObstacles(room, {1, 1}, {30, 30}, settings).max_searches, 1);
  settings.count = kMaxNewObstacles + 1;
  EXPECT_THROW(placeNewObstacles(room, {1, 1}, {30, 30}, settings), std::invalid_argument);
}

TEST(SensedMap, LearnsTrueObstaclesWithinRangeOnly) {
  Corridor c;
  SensedMap sensed(c.known, c.truth, 3.0);
  EXPECT_EQ(sensed.sense({6.5, 2.5}), 0);  // the wall's centres are 4 cells away
  EXPECT_EQ(sensed.belief().occupiedCount(), 0);
  EXPECT_EQ(sensed.sense({7.5, 2.5}), 3);  // 3 cells: in range
  EXPECT_EQ(sensed.sense({8.5, 2.5}), 0);  // nothing new
  EXPECT_EQ(sensed.belief().occupiedCount(), 3);
  EXPECT_THROW(SensedMap(GridMap(20, 5), c.truth, 3.0), std::invalid_argument);
  EXPECT_THROW(SensedMap(c.known, c.truth, -1.0), std::invalid_argument);
}

TEST(BlindExecution, StopsAtTheFirstMotionTheTrueWorldForbids) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  Corridor c;
  auto known = std::make_shared<const GridMap>(c.known);
  auto true_si = worldOf(*c.truth), known_si = worldOf(c.known);
  BlindExecution blind(true_si, known_si,
                       std::make_shared<GridAStarPlanner>(known_si, known, CornerCutting::Forbid));
  auto pdef = problem(true_si, {2, 2}, {18, 2});
  blind.setProblemDefinition(pdef);
  blind.setup();
  EXPECT_EQ(blind.solve(5.0), ob::PlannerStatus::APPROXIMATE_SOLUTION);
  ASSERT_TRUE(pdef->hasSolution());
  EXPECT_TRUE(pdef->hasApproximateSolution());
  EXPECT_TRUE(solutionValidIn(true_si, pdef));
  const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  const Pose2D end = stateToPose(SpaceKind::R2, path->getState(path->getStateCount() - 1));
  EXPECT_LT(end.x, 10.0);  // stopped at the wall
  EXPECT_EQ(blind.executionStats().global_plans, 1);

  // Where the known map is right, the plan is the inner planner's.
  auto open_pdef = problem(true_si, {2, 0}, {18, 0});
  blind.setProblemDefinition(open_pdef);
  EXPECT_EQ(blind.solve(5.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_FALSE(open_pdef->hasApproximateSolution());
  EXPECT_NEAR(open_pdef->getSolutionPath()->length(), 16.0, 1e-9);
}

TEST(ReplanningGridAStar, SensesTheWallAndReplansAroundIt) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  Corridor c;
  auto known = std::make_shared<const GridMap>(c.known);
  auto true_si = worldOf(*c.truth);
  ReplanningGridAStar planner(true_si, known, c.truth, 3.0);
  auto pdef = problem(true_si, {2, 2}, {18, 2});
  planner.setProblemDefinition(pdef);
  planner.setup();
  EXPECT_EQ(planner.solve(5.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_TRUE(solutionValidIn(true_si, pdef));
  EXPECT_FALSE(pdef->hasApproximateSolution());
  EXPECT_GE(planner.executionStats().global_plans, 2);
  // Longer than the known optimum (16), no shorter than the true one.
  const double length = pdef->getSolutionPath()->length();
  EXPECT_GE(length, *maps::octileShortestPath(*c.truth, {2, 2}, {18, 2}) - 1e-9);
  EXPECT_GT(length, 16.0);

  // A known map that is right: one plan, the optimum.
  ReplanningGridAStar exact(worldOf(c.known), known, known, 3.0);
  auto exact_pdef = problem(worldOf(c.known), {2, 2}, {18, 2});
  exact.setProblemDefinition(exact_pdef);
  exact.setup();
  EXPECT_EQ(exact.solve(5.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(exact.executionStats().global_plans, 1);
  EXPECT_NEAR(exact_pdef->getSolutionPath()->length(), 16.0, 1e-9);

  // A belief with no way through ends with ABORT and the driven path.
  GridMap closed = *c.truth;
  closed.setOccupied(10, 0, true);
  closed.setOccupied(10, 4, true);
  auto closed_map = std::make_shared<const GridMap>(closed);
  auto closed_si = worldOf(closed);
  ReplanningGridAStar stuck(closed_si, known, closed_map, 3.0);
  auto stuck_pdef = problem(closed_si, {2, 2}, {18, 2});
  stuck.setProblemDefinition(stuck_pdef);
  stuck.setup();
  EXPECT_EQ(stuck.solve(5.0), ob::PlannerStatus::ABORT);
  EXPECT_TRUE(stuck_pdef->hasApproximateSolution());
}

TEST(UnknownObstacleRegistry, EveryTypeExecutesInTheTrueWorld) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const PlannerRegistry registry;
  const auto read = [&](const std::string& name, const std::string& yaml) {
    // Limits far above what the solves need: sanitizer builds under load are
    // many times slower than Release.
    return registry.read(name, parseConfig(yaml, kSrc + "/bench.yaml"), 60.0);
  };
  const std::string policy =
      "config: " + kStage + "config.yaml\nweights: " + kStage + "weights.qpw\n";
  const std::vector<PlannerEntry> entries = {
      read("GridAStar", "type: grid_astar\n"),
      read("RRTConnect", "type: ompl\nparams: {range: 3.0}\n"),
      read("AStarReplanning", "type: grid_astar_replanning\nsensor_range: 3\n"),
      read("Hybrid-astar", "type: hybrid\nglobal_planner: grid_astar\n" + policy),
  };
  auto room = std::make_shared<const GridMap>(maps::loadMovingAiMap(kRoom + ".map"));
  const auto rows = maps::loadMovingAiScenario(kRoom + "-random-1.scen", *room);
  int exact[4] = {0, 0, 0, 0}, blind_collisions = 0;
  const int tasks = 20;
  for (int r = 0; r < tasks; ++r) {
    NewObstacleSettings settings;
    settings.seed = static_cast<std::uint64_t>(r);
    TrueWorld world = placeNewObstacles(*room, rows[r].start, rows[r].goal, settings);
    auto truth = std::make_shared<const GridMap>(world.map);
    auto si = worldOf(*truth);
    for (std::size_t e = 0; e < entries.size(); ++e) {
      auto planner = entries[e].make(si, {room, truth, worldOf});
      auto pdef = problem(si, rows[r].start, rows[r].goal);
      planner->setProblemDefinition(pdef);
      planner->setup();
      planner->solve(ob::timedPlannerTerminationCondition(120.0));
      if (pdef->hasSolution()) {
        EXPECT_TRUE(solutionValidIn(si, pdef)) << entries[e].name;
      }
      if (planner->exact()) ++exact[e];
      if (e == 0 && !world.added.empty()) {
        EXPECT_FALSE(planner->exact());  // on the known optimum: it hits a new cell
        ++blind_collisions;
      }
      if (e >= 2) {
        ASSERT_TRUE(planner->executionStats());
        EXPECT_GE(planner->executionStats()->global_plans, 1);
      }
    }
  }
  EXPECT_GT(blind_collisions, tasks / 2);
  EXPECT_EQ(exact[2], tasks);           // re-planning A* with a 3-cell sensor
  EXPECT_GE(exact[3], tasks * 9 / 10);  // the hybrid, grid-A* global
}

TEST(UnknownObstacleRegistry, OmplParametersAndGlobalPlannersAreCheckedByName) {
  const PlannerRegistry registry;
  const auto error = [&](const std::string& yaml) {
    return errorOf([&] { registry.read("P", parseConfig(yaml, kSrc + "/bench.yaml"), 1.0); });
  };
  EXPECT_NE(error("type: ompl\nplanner: RRTConnect\nparams: {rnage: 2}\n").find("rnage"),
            std::string::npos);
  EXPECT_NE(error("type: ompl\nplanner: RRTConnect\nparams: {range: 2}\n"
                  "simplify_time: -1\n")
                .find("simplify_time"),
            std::string::npos);
  const std::string policy =
      "config: " + kStage + "config.yaml\nweights: " + kStage + "weights.qpw\n";
  EXPECT_NE(error("type: hybrid\nglobal_planner: Dijkstra\n" + policy).find("global_planner"),
            std::string::npos);
  EXPECT_NE(error("type: hybrid\nglobal_planner: grid_astar\nglobal_params: {range: 1}\n" + policy)
                .find("global_params"),
            std::string::npos);
  EXPECT_NE(error("type: grid_astar_replanning\nsensor_range: -2\n").find("sensor_range"),
            std::string::npos);
}
