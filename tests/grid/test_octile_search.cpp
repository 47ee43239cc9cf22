// qplan/grid/octile_search.hpp: the 8-connected octile search behind
// maps::octileShortestPath (Dijkstra) and the bridge's grid A*.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>

#include "qplan/grid/octile_search.hpp"
#include "qplan/rng.hpp"

using namespace qplan;
using namespace qplan::grid;

namespace {

const double kSqrt2 = std::sqrt(2.0);

OctileSearchOptions dijkstra() {
  OctileSearchOptions o;
  o.heuristic = false;
  return o;
}

// Every step of `cells` is one legal octile step; returns the summed length.
double checkedLength(const GridMap& map, const std::vector<GridCell>& cells, CornerCutting rule) {
  double length = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const int dx = cells[i].x - cells[i - 1].x, dy = cells[i].y - cells[i - 1].y;
    EXPECT_TRUE(std::abs(dx) <= 1 && std::abs(dy) <= 1 && (dx != 0 || dy != 0)) << i;
    EXPECT_FALSE(map.occupied(cells[i])) << i;
    if (dx != 0 && dy != 0 && rule == CornerCutting::Forbid) {
      EXPECT_FALSE(map.occupied(cells[i - 1].x + dx, cells[i - 1].y)) << i;
      EXPECT_FALSE(map.occupied(cells[i - 1].x, cells[i - 1].y + dy)) << i;
    }
    length += dx != 0 && dy != 0 ? kSqrt2 : 1.0;
  }
  return length;
}

}  // namespace

TEST(OctileSearch, OpenMapLengthAndPath) {
  const GridMap map(6, 4);
  for (const OctileSearchOptions& options : {OctileSearchOptions{}, dijkstra()}) {
    const auto r = octileSearch(map, {{0, 0}}, {{4, 2}}, CornerCutting::Forbid, options);
    ASSERT_EQ(r.end, OctileSearchEnd::Found);
    EXPECT_DOUBLE_EQ(r.length, 2.0 * kSqrt2 + 2.0);
    ASSERT_FALSE(r.cells.empty());
    EXPECT_EQ(r.cells.front(), (GridCell{0, 0}));
    EXPECT_EQ(r.cells.back(), (GridCell{4, 2}));
    EXPECT_NEAR(checkedLength(map, r.cells, CornerCutting::Forbid), r.length, 1e-12);
  }
}

TEST(OctileSearch, StartOnAGoalIsFoundWithOneCell) {
  const auto r = octileSearch(GridMap(3, 3), {{1, 1}}, {{1, 1}}, CornerCutting::Forbid);
  EXPECT_EQ(r.end, OctileSearchEnd::Found);
  EXPECT_EQ(r.length, 0.0);
  EXPECT_EQ(r.cells, (std::vector<GridCell>{{1, 1}}));
  EXPECT_EQ(r.expansions, 0u);
}

TEST(OctileSearch, CornerRuleWallsAndEmptyEnds) {
  // A diagonal squeeze between two occupied cells.
  GridMap squeeze(2, 2);
  squeeze.setOccupied(1, 0, true);
  squeeze.setOccupied(0, 1, true);
  EXPECT_EQ(octileSearch(squeeze, {{0, 0}}, {{1, 1}}, CornerCutting::Forbid).end,
            OctileSearchEnd::Exhausted);
  const auto allowed = octileSearch(squeeze, {{0, 0}}, {{1, 1}}, CornerCutting::Allow);
  ASSERT_EQ(allowed.end, OctileSearchEnd::Found);
  EXPECT_DOUBLE_EQ(allowed.length, kSqrt2);
  EXPECT_EQ(octileSearch(squeeze, {}, {{1, 1}}, CornerCutting::Allow).end,
            OctileSearchEnd::Exhausted);
  EXPECT_EQ(octileSearch(squeeze, {{0, 0}}, {}, CornerCutting::Allow).end,
            OctileSearchEnd::Exhausted);
}

TEST(OctileSearch, SeveralStartsAndGoalsReachTheNearestPair) {
  const GridMap map(20, 1);
  const auto r = octileSearch(map, {{0, 0}, {12, 0}}, {{19, 0}, {3, 0}}, CornerCutting::Forbid);
  ASSERT_EQ(r.end, OctileSearchEnd::Found);
  EXPECT_EQ(r.length, 3.0);  // 0 -> 3 (12 -> 19 is 7)
  EXPECT_EQ(r.cells.front(), (GridCell{0, 0}));
  EXPECT_EQ(r.cells.back(), (GridCell{3, 0}));
}

TEST(OctileSearch, AStarAndDijkstraAgreeOnRandomMaps) {
  Rng rng(2024);
  int found = 0;
  for (int trial = 0; trial < 200; ++trial) {
    GridMap map(24, 17);
    for (int y = 0; y < map.height(); ++y)
      for (int x = 0; x < map.width(); ++x) map.setOccupied(x, y, rng.bernoulli(0.3));
    const GridCell a{rng.uniformInt(0, 23), rng.uniformInt(0, 16)};
    const GridCell b{rng.uniformInt(0, 23), rng.uniformInt(0, 16)};
    map.setOccupied(a.x, a.y, false);
    map.setOccupied(b.x, b.y, false);
    const CornerCutting rule = trial % 2 == 0 ? CornerCutting::Forbid : CornerCutting::Allow;
    const auto astar = octileSearch(map, {a}, {b}, rule);
    auto length_only = dijkstra();
    length_only.path = false;
    const auto plain = octileSearch(map, {a}, {b}, rule, length_only);
    ASSERT_EQ(astar.end, plain.end) << trial;
    EXPECT_TRUE(plain.cells.empty());
    if (astar.end != OctileSearchEnd::Found) continue;
    ++found;
    EXPECT_NEAR(astar.length, plain.length, 1e-9) << trial;
    EXPECT_NEAR(checkedLength(map, astar.cells, rule), astar.length, 1e-9) << trial;
    // The heuristic only saves work.
    EXPECT_LE(astar.expansions, plain.expansions) << trial;
  }
  EXPECT_GT(found, 50);
}

TEST(OctileSearch, StopIsPolledEveryPeriodAndCountsAreReported) {
  const GridMap map(64, 64);
  std::atomic<std::uint64_t> counter{0};
  int polls = 0;
  OctileSearchOptions options = dijkstra();
  options.stop_check_period = 10;
  options.expansions = &counter;
  options.stop = [&] { return ++polls == 3; };
  const auto r = octileSearch(map, {{0, 0}}, {{63, 63}}, CornerCutting::Forbid, options);
  EXPECT_EQ(r.end, OctileSearchEnd::Stopped);
  EXPECT_EQ(polls, 3);
  EXPECT_EQ(r.expansions, 30u);
  EXPECT_EQ(counter.load(), 30u);
  EXPECT_TRUE(r.cells.empty());
}
