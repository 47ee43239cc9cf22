// maps::drawReachableTasks and maps::robotFreeCells (issue #11 §3): random
// start/goal tasks on any map, each checked reachable, deterministic by seed,
// with a bounded number of draws.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>

#include "qplan/errors.hpp"
#include "qplan/maps/drawn_tasks.hpp"
#include "qplan/maps/map_files.hpp"

namespace qplan::maps {
namespace {

const std::string kData = QPLAN_SHARED_DATA_DIR;

TEST(DrawnTasks, AreFreeReachableFarEnoughAndDistinct) {
  const GridMap map = loadMapFile(kData + "/movingai/room-32-32-4.map");
  const TaskDraw draw = drawReachableTasks(map, {60, 7, 12.0, 0.25});
  ASSERT_EQ(draw.tasks.size(), 60u);
  EXPECT_GE(draw.draws, 60);
  EXPECT_LE(draw.draws, draw.max_draws);
  EXPECT_EQ(draw.max_draws, std::max(kMinTaskDraws, 60 * kTaskDrawsPerTask));
  EXPECT_EQ(static_cast<int>(draw.free_cells), 32 * 32 - map.occupiedCount());
  std::set<std::tuple<int, int, int, int>> pairs;
  for (const DrawnTask& t : draw.tasks) {
    EXPECT_FALSE(map.occupied(t.start));
    EXPECT_FALSE(map.occupied(t.goal));
    EXPECT_GE(std::hypot(t.goal.x - t.start.x, t.goal.y - t.start.y), 12.0);
    const auto optimal = octileShortestPath(map, t.start, t.goal, CornerCutting::Forbid);
    ASSERT_TRUE(optimal.has_value());
    EXPECT_EQ(t.optimal_cells, *optimal);
    pairs.insert({t.start.x, t.start.y, t.goal.x, t.goal.y});
  }
  EXPECT_EQ(pairs.size(), draw.tasks.size());
}

TEST(DrawnTasks, SameSeedSameTasksOtherSeedOtherTasks) {
  const GridMap map = loadMapFile(kData + "/ros/turtlebot3/map.yaml");
  const auto key = [](const TaskDraw& d) {
    std::string s;
    for (const auto& t : d.tasks)
      s += std::to_string(t.start.x) + "," + std::to_string(t.start.y) + ">" +
           std::to_string(t.goal.x) + "," + std::to_string(t.goal.y) + ";";
    return s;
  };
  const TaskDraw a = drawReachableTasks(map, {20, 3, 20.0, 0.25});
  const TaskDraw b = drawReachableTasks(map, {20, 3, 20.0, 0.25});
  const TaskDraw c = drawReachableTasks(map, {20, 4, 20.0, 0.25});
  ASSERT_EQ(a.tasks.size(), 20u);
  EXPECT_EQ(key(a), key(b));
  EXPECT_EQ(a.draws, b.draws);
  EXPECT_NE(key(a), key(c));
  // A prefix of a longer draw: the n-th task does not depend on the count.
  const TaskDraw longer = drawReachableTasks(map, {25, 3, 20.0, 0.25});
  EXPECT_EQ(key(longer).substr(0, key(a).size()), key(a));
}

TEST(DrawnTasks, DrawsAreBoundedWhenNoTwoFreeCellsConnect) {
  // Free cells on a lattice of walls: every free cell is its own island.
  GridMap islands(9, 9);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 9; ++x)
      if (x % 2 == 0 || y % 2 == 0) islands.setOccupied(x, y, true);
  const TaskDraw draw = drawReachableTasks(islands, {5, 1, 0.0, 0.25});
  EXPECT_TRUE(draw.tasks.empty());
  EXPECT_EQ(draw.free_cells, 16u);
  EXPECT_EQ(draw.draws, draw.max_draws);

  // One free cell: nothing to draw, no draws.
  GridMap single(3, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) single.setOccupied(x, y, x != 1 || y != 1);
  const TaskDraw none = drawReachableTasks(single, {5, 1, 0.0, 0.25});
  EXPECT_TRUE(none.tasks.empty());
  EXPECT_EQ(none.draws, 0);
  EXPECT_EQ(none.free_cells, 1u);

  // A min_distance no pair reaches.
  const TaskDraw far = drawReachableTasks(GridMap(10, 10), {3, 1, 50.0, 0.25});
  EXPECT_TRUE(far.tasks.empty());
  EXPECT_EQ(far.draws, far.max_draws);
}

TEST(DrawnTasks, RobotFreeCellsFollowTheDiscRule) {
  GridMap map(9, 9);
  map.setOccupied(4, 4, true);
  // Below half a cell the disc fits every free cell.
  EXPECT_EQ(robotFreeCells(map, 0.0).toRows(), map.toRows());
  EXPECT_EQ(robotFreeCells(map, 0.49).toRows(), map.toRows());
  // Radius 1: the 8 neighbours of the obstacle (0.5 and 0.71 cells from it)
  // and the border ring (0.5 cells from the outside) are blocked; cells 1.5
  // cells away are free.
  const GridMap disc = robotFreeCells(map, 1.0);
  EXPECT_EQ(81 - disc.occupiedCount(), 7 * 7 - 9);
  EXPECT_TRUE(disc.occupied(3, 3));
  EXPECT_TRUE(disc.occupied(0, 5));
  EXPECT_FALSE(disc.occupied(2, 4));
  EXPECT_FALSE(disc.occupied(2, 5));
  // Drawn tasks respect the robot-free cells.
  for (const DrawnTask& t : drawReachableTasks(map, {10, 2, 0.0, 1.0}).tasks) {
    EXPECT_FALSE(disc.occupied(t.start));
    EXPECT_FALSE(disc.occupied(t.goal));
  }
}

TEST(DrawnTasks, RejectsBadSpecs) {
  const GridMap map(4, 4);
  EXPECT_THROW(drawReachableTasks(map, {0, 1, 0.0, 0.25}), std::invalid_argument);
  EXPECT_THROW(drawReachableTasks(map, {1, 1, -1.0, 0.25}), std::invalid_argument);
  EXPECT_THROW(drawReachableTasks(map, {1, 1, NAN, 0.25}), std::invalid_argument);
  EXPECT_THROW(drawReachableTasks(map, {1, 1, 0.0, -0.1}), std::invalid_argument);
  EXPECT_THROW(robotFreeCells(map, INFINITY), std::invalid_argument);
}

TEST(MapFormat, IsTheExtensionLoadMapFileDispatchesOn) {
  EXPECT_EQ(mapFormatOf("a/b.map"), MapFormat::MovingAi);
  EXPECT_EQ(mapFormatOf("x.YAML"), MapFormat::RosMapServer);
  EXPECT_EQ(mapFormatOf("x.yml"), MapFormat::RosMapServer);
  EXPECT_EQ(mapFormatOf("thin.ppm"), MapFormat::OmplPpm);
  EXPECT_EQ(mapFormatOf("env2.txt"), MapFormat::OmplTextGrid);
  EXPECT_STREQ(toString(MapFormat::RosMapServer), "ROS map_server YAML");
  EXPECT_THROW(mapFormatOf("map.pgm"), FileFormatError);
  EXPECT_FALSE(mapFormatByExtension("in.fifo").has_value());
  EXPECT_EQ(mapFormatByExtension("a.Map"), MapFormat::MovingAi);
}

}  // namespace
}  // namespace qplan::maps
