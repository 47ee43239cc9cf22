// FclWorld (issue #4 §1) against the grid's own answers on seeded random maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "grid_samples.hpp"
#include "qplan/bridge/fcl_world.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/params.hpp"
#include "qplan/rng.hpp"
#include "sector_sensor.hpp"

namespace qplan::bridge {
namespace {

using bridge_test::freeCells;
using bridge_test::nearCellEdge;
using bridge_test::randomMap;

// Random map: size, density, resolution and origin all drawn from the seed, so
// the tests cover non-unit resolutions and non-zero origins too.

Eigen::Vector2d randomPoint(Rng& rng, const GridMap& map, double margin_cells) {
  const double res = map.resolution();
  const double x =
      map.origin().x() + (rng.uniform01() * (map.width() + 2 * margin_cells) - margin_cells) * res;
  const double y =
      map.origin().y() + (rng.uniform01() * (map.height() + 2 * margin_cells) - margin_cells) * res;
  return {x, y};
}

// Each occupied in-bounds cell covered exactly once, nothing else covered.
void expectExactCover(const GridMap& map, const std::vector<CellRect>& rects) {
  std::vector<int> cover(static_cast<std::size_t>(map.width()) * map.height(), 0);
  for (const CellRect& r : rects) {
    ASSERT_TRUE(r.x0 >= 0 && r.y0 >= 0 && r.x1 <= map.width() && r.y1 <= map.height() &&
                r.x0 < r.x1 && r.y0 < r.y1);
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) ++cover[static_cast<std::size_t>(y) * map.width() + x];
  }
  int mismatches = 0;
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x)
      mismatches +=
          cover[static_cast<std::size_t>(y) * map.width() + x] != (map.occupied(x, y) ? 1 : 0);
  EXPECT_EQ(mismatches, 0);
}

// --------------------------------------------------------------- merging --

TEST(MergeOccupiedCells, CoversExactlyTheOccupiedCellsOnRandomMaps) {
  Rng rng(101);
  for (int trial = 0; trial < 300; ++trial) {
    const GridMap map = randomMap(rng, 40);
    const auto rects = mergeOccupiedCells(map);
    expectExactCover(map, rects);
    EXPECT_LE(static_cast<int>(rects.size()), map.occupiedCount());
  }
}

TEST(MergeOccupiedCells, MergesBlocks) {
  GridMap map(512, 512);
  for (int y = 0; y < 512; ++y)
    for (int x = 0; x < 512; ++x) map.setOccupied(x, y, true);
  EXPECT_EQ(mergeOccupiedCells(map).size(), 1u);  // not 262144 boxes
  const GridMap rows = GridMap::fromRows({"@@..@", "@@..@", "@@@.."});
  const auto rects = mergeOccupiedCells(rows);
  expectExactCover(rows, rects);
  EXPECT_EQ(rects.size(), 3u);  // [0,2)x[0,2), [4,5)x[0,2), [0,3)x[2,3)
}

TEST(MergeOccupiedCells, RealRosMapIsMuchSmallerThanItsCells) {
  const std::string path = std::string(QPLAN_SHARED_DATA_DIR) + "/ros/turtlebot3/map.yaml";
  const GridMap map = maps::loadRosMap(path);
  const auto rects = mergeOccupiedCells(map);
  expectExactCover(map, rects);
  const FclWorld world = FclWorld::fromGrid(map);
  EXPECT_EQ(world.rectangleCount(), rects.size());
  std::cout << "[ turtlebot3 ] " << map.width() << "x" << map.height() << " map, "
            << map.occupiedCount() << " occupied cells -> " << rects.size() << " rectangles\n";
  RecordProperty("turtlebot3_rectangles", static_cast<int>(rects.size()));
  RecordProperty("turtlebot3_occupied_cells", map.occupiedCount());
  EXPECT_LT(rects.size() * 10, static_cast<std::size_t>(map.occupiedCount()));
  const GridMap known = maps::loadRosMap(path, /*unknown_is_occupied=*/false);
  const auto known_rects = mergeOccupiedCells(known);
  expectExactCover(known, known_rects);
  std::cout << "[ turtlebot3 ] unknown as free: " << known.occupiedCount() << " occupied cells -> "
            << known_rects.size() << " rectangles\n";

  // Point queries on the real map agree with its grid (off cell edges).
  Rng rng(7);
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector2d p = randomPoint(rng, map, 2.0);
    if (nearCellEdge(map, p)) continue;
    ++checked;
    ASSERT_EQ(world.pointOccupied(p), map.occupied(map.cellAt(p))) << p.transpose();
  }
  EXPECT_GT(checked, 19000);
}

// ------------------------------------------------------------- validity --

TEST(FclWorldValidity, PointRobotAgreesWithTheGridOnRandomPoints) {
  Rng rng(202);
  long checked = 0, occupied = 0, skipped = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const GridMap map = randomMap(rng, 40);
    const FclWorld world = FclWorld::fromGrid(map);
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector2d p = randomPoint(rng, map, 3.0);  // also outside the map
      if (nearCellEdge(map, p)) {
        ++skipped;
        continue;
      }
      const bool grid_free = !map.occupied(map.cellAt(p));
      ASSERT_EQ(world.isValid({p.x(), p.y(), rng.uniform01() * 6.0}), grid_free)
          << "trial " << trial << " point " << p.transpose();
      ASSERT_EQ(world.pointOccupied(p), !grid_free);
      ++checked;
      occupied += !grid_free;
    }
  }
  std::cout << "[ point isValid ] " << checked << " agreed (" << occupied << " occupied), "
            << skipped << " skipped near cell edges\n";
}

TEST(FclWorldValidity, FarOutsideTheMapIsInvalid) {
  const GridMap map(4, 3);
  const FclWorld world = FclWorld::fromGrid(map, RobotShape::circle(0.3));
  EXPECT_TRUE(world.isValid({2.0, 1.5, 0.0}));
  EXPECT_FALSE(world.isValid({0.2, 1.5, 0.0}));  // the disc crosses the left edge
  EXPECT_FALSE(world.isValid({-1000.0, 1.5, 0.0}));
  EXPECT_TRUE(world.pointOccupied({1e6, 1e6}));
  EXPECT_EQ(world.rectangleCount(), 0u);
}

TEST(FclWorldValidity, CircleRobotAgreesWithDiscCellOverlap) {
  // A disc of radius r at p collides iff some occupied (or outside) cell's
  // square is within distance r of p; skip poses within 1e-6 of touching.
  Rng rng(303);
  long checked = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const GridMap map = randomMap(rng, 40);
    const double r = (0.05 + rng.uniform01()) * map.resolution();
    const FclWorld world = FclWorld::fromGrid(map, RobotShape::circle(r));
    for (int i = 0; i < 100; ++i) {
      const Eigen::Vector2d p = randomPoint(rng, map, 0.0);
      const double res = map.resolution();
      double nearest = std::numeric_limits<double>::infinity();
      for (int y = -1; y <= map.height(); ++y)
        for (int x = -1; x <= map.width(); ++x) {
          if (!map.occupied(x, y)) continue;
          const Eigen::Vector2d lo = map.origin() + res * Eigen::Vector2d(x, y);
          const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - lo.x() - res});
          const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - lo.y() - res});
          nearest = std::min(nearest, std::hypot(dx, dy));
        }
      if (std::fabs(nearest - r) < 1e-6 * res) continue;
      ASSERT_EQ(world.isValid({p.x(), p.y(), 0.0}), nearest > r) << p.transpose();
      ++checked;
    }
  }
  EXPECT_GT(checked, 9000);
}

TEST(FclWorldValidity, BoxRobotRotates) {
  // A 3 x 0.5 box in a vertical corridor 1 unit wide: valid pointing up the
  // corridor, invalid across it.
  const std::vector<Rect> walls = {{-5.0, -5.0, 0.0, 5.0}, {1.0, -5.0, 6.0, 5.0}};
  const FclWorld world = FclWorld::fromBoxes(walls, RobotShape::box(3.0, 0.5));
  EXPECT_TRUE(world.isValid({0.5, 0.0, M_PI / 2}));
  EXPECT_FALSE(world.isValid({0.5, 0.0, 0.0}));
  EXPECT_FALSE(world.isValid({0.5, 0.0, M_PI / 4}));
  EXPECT_TRUE(world.isValid({0.5, 100.0, 0.0}));  // unbounded world, no walls there
  EXPECT_NEAR(world.clearance({0.5, 0.0, M_PI / 2}), 0.25, 1e-6);
  // A robot shape is configuration (ConfigError); a malformed rectangle is data.
  EXPECT_THROW(FclWorld::fromBoxes(walls, RobotShape::box(0.0, 1.0)), qplan::ConfigError);
  EXPECT_THROW(FclWorld::fromGrid(GridMap(3, 3), RobotShape::circle(-1.0)), qplan::ConfigError);
  EXPECT_THROW(FclWorld::fromBoxes({{1.0, 0.0, 0.0, 1.0}}), std::invalid_argument);
}

// ------------------------------------------------- WorldQuery + sensor --

TEST(FclWorldQuery, SectorSensorReadsTheSameAsOnTheGrid) {
  plugins::SectorSensor sensor;
  Params params("test");
  sensor.configure(params);
  Rng rng(404);
  long grid_poses = 0, continuous_poses = 0, nonzero = 0;
  Eigen::VectorXd on_grid(5), on_fcl(5);
  for (int trial = 0; trial < 200; ++trial) {
    const GridMap map = randomMap(rng, 40);
    const grid::GridWorld grid_world(map);
    const FclWorld world = FclWorld::fromGrid(map);
    const FclWorldQuery query(world, map.resolution());
    ASSERT_EQ(query.resolution(), grid_world.resolution());
    const Eigen::Vector2d goal = randomPoint(rng, map, 0.0);
    for (int i = 0; i < 100; ++i) {
      Pose2D pose;
      if (i % 2 == 0) {  // a grid pose: cell centre, one of the 8 headings
        const GridPose gp{rng.uniformInt(-2, map.width() + 1), rng.uniformInt(-2, map.height() + 1),
                          rng.uniformInt(0, 7)};
        pose = grid::toWorld(map, gp);
        ++grid_poses;
      } else {  // a continuous pose: the samples sit at pose + k * resolution
        const Eigen::Vector2d p = randomPoint(rng, map, 2.0);
        if (nearCellEdge(map, p)) continue;
        pose = {p.x(), p.y(), rng.uniform01() * 2.0 * M_PI};
        ++continuous_poses;
      }
      sensor.measure(grid_world, pose, goal, on_grid);
      sensor.measure(query, pose, goal, on_fcl);
      ASSERT_EQ(on_grid, on_fcl) << "trial " << trial << " pose " << pose.x << " " << pose.y << " "
                                 << pose.yaw;
      nonzero += (on_grid(0) != 0) + (on_grid(1) != 0) + (on_grid(2) != 0);
    }
  }
  std::cout << "[ sector sensor ] " << grid_poses << " grid poses and " << continuous_poses
            << " continuous poses agree; " << nonzero << " non-zero sector readings\n";
  EXPECT_GT(nonzero, 1000);
}

// ------------------------------------------------------ motion validity --

struct StepCase {
  Pose2D from;
  Pose2D to;
  bool grid_allow_collides;
  bool grid_forbid_collides;
  bool diagonal;
};

template <typename F>
void forRandomSteps(std::uint64_t seed, int maps, bool unit_frame, F&& f) {
  Rng rng(seed);
  for (int trial = 0; trial < maps; ++trial) {
    const GridMap map = randomMap(rng, 40, unit_frame);
    const auto free = freeCells(map);
    if (free.empty()) continue;
    for (int i = 0; i < 60; ++i) {
      const GridCell c = free[rng.uniformIndex(free.size())];
      const GridPose pose{c.x, c.y, rng.uniformInt(0, 7)};
      for (int action = 0; action < grid::kActions; ++action) {
        const GridPose next = grid::kinematicStep(pose, action);
        f(map, StepCase{grid::toWorld(map, pose), grid::toWorld(map, next),
                        grid::stepCollides(map, pose, action, CornerCutting::Allow),
                        grid::stepCollides(map, pose, action, CornerCutting::Forbid),
                        grid::isDiagonal(next.heading)});
      }
    }
  }
}

TEST(FclWorldMotion, PointRobotAgreesWithAllowWhenTheCornerIsNotSampled) {
  // Centre to centre, an axis step stays in the start and target cells; a
  // diagonal one passes exactly through the shared corner. Sampling
  // resolution sqrt(2)/2.5 cells gives n = 3 segments on a diagonal (the
  // corner, t = 1/2, is not a sample), so only the target cell matters: the
  // `allow` rule.
  long axis = 0, diagonal = 0, collisions = 0;
  forRandomSteps(505, 150, false, [&](const GridMap& map, const StepCase& s) {
    const FclWorld world = FclWorld::fromGrid(map);
    const double resolution = std::sqrt(2.0) / 2.5 * map.resolution();
    ASSERT_EQ(world.isMotionValid(s.from, s.to, resolution), !s.grid_allow_collides);
    // A fine resolution on an axis step too (no corner is crossed).
    if (!s.diagonal) {
      ASSERT_EQ(world.isMotionValid(s.from, s.to, 0.01 * map.resolution()), !s.grid_allow_collides);
    }
    (s.diagonal ? diagonal : axis) += 1;
    collisions += s.grid_allow_collides;
  });
  std::cout << "[ point motion, allow ] " << axis << " axis and " << diagonal
            << " diagonal steps agree (" << collisions << " collide)\n";
}

TEST(FclWorldMotion, PointRobotAtTheExactCornerSeesAllFourCells) {
  // When the corner itself is sampled (n = 2 on a diagonal, unit map at the
  // origin so that the midpoint is exactly the corner), FCL's boxes are
  // closed, so the point touches both side cells: the answer is `forbid`'s.
  long checked = 0, differ = 0;
  forRandomSteps(606, 150, true, [&](const GridMap& map, const StepCase& s) {
    if (!s.diagonal) return;
    const FclWorld world = FclWorld::fromGrid(map);
    const double resolution = std::sqrt(2.0) / 1.5;
    ASSERT_EQ(world.isMotionValid(s.from, s.to, resolution), !s.grid_forbid_collides);
    ++checked;
    differ += s.grid_allow_collides != s.grid_forbid_collides;
  });
  std::cout << "[ point motion, corner sampled ] " << checked << " diagonal steps agree with "
            << "forbid (" << differ << " of them differ from allow)\n";
}

TEST(FclWorldMotion, CircleRobotAgreesWithForbid) {
  // A disc of radius r swept centre to centre: an axis step sweeps only the
  // start and target cells iff r < 0.5 (the side rows are 0.5 away); a
  // diagonal step touches both side cells for any r > 0 (the path crosses
  // their shared corner) and no further cell iff r < 0.5 (the nearest other
  // cells are 0.5 away, at the target's and start's sides). Sampling every s
  // cells finds the side cells iff a sample comes within r of the corner:
  // s / (2·sqrt(2)) < r. With s = 0.1, r in (0.036, 0.5) works; test several.
  for (const double r_cells : {0.05, 0.25, 0.45}) {
    long checked = 0, differ = 0;
    forRandomSteps(707, 100, false, [&](const GridMap& map, const StepCase& s) {
      const FclWorld world =
          FclWorld::fromGrid(map, RobotShape::circle(r_cells * map.resolution()));
      ASSERT_EQ(world.isMotionValid(s.from, s.to, 0.1 * map.resolution()), !s.grid_forbid_collides)
          << "r = " << r_cells;
      ++checked;
      differ += s.grid_allow_collides != s.grid_forbid_collides;
    });
    std::cout << "[ circle motion, forbid ] r = " << r_cells << " cells: " << checked
              << " steps agree (" << differ << " where allow differs)\n";
  }
}

TEST(FclWorldMotion, TheRadiusBoundIsTightAndTheSweepIsExact) {
  // r = 0.55 also reaches the cells beside an axis step, so the swept-circle
  // check and `forbid` part. Below 0.5 every radius matches, however small:
  // the sweep between samples is exact (a sampled check with r = 0.02 and
  // spacing 0.1 would skip past the corner of a diagonal step).
  for (const double r_cells : {0.02, 0.25, 0.45, 0.55}) {
    long differ = 0;
    forRandomSteps(708, 40, false, [&](const GridMap& map, const StepCase& s) {
      const FclWorld world =
          FclWorld::fromGrid(map, RobotShape::circle(r_cells * map.resolution()));
      differ += world.isMotionValid(s.from, s.to, 0.1 * map.resolution()) == s.grid_forbid_collides;
    });
    if (r_cells < 0.5)
      EXPECT_EQ(differ, 0) << "r = " << r_cells;
    else
      EXPECT_GT(differ, 0) << "r = " << r_cells;
  }
}

TEST(FclWorldMotion, CircleSweepCatchesAGrazeBetweenSamples) {
  // r = 0.25 moving along y = 2.8 passes 0.2 below the obstacle [3, 4] x [3, 4];
  // with a spacing of 10 only the two ends are sampled, and both are clear.
  GridMap map(6, 6);
  map.setOccupied(3, 3, true);
  const FclWorld world = FclWorld::fromGrid(map, RobotShape::circle(0.25));
  const Pose2D a{0.5, 2.8, 0.0}, b{5.5, 2.8, 0.0};
  EXPECT_TRUE(world.isValid(a));
  EXPECT_TRUE(world.isValid(b));
  const FclWorld::MotionSamples m = world.sampleMotion(a, b, 10.0);
  EXPECT_EQ(m.segments, 1);
  EXPECT_EQ(m.first_invalid, 1);
  EXPECT_FALSE(world.isMotionValid(a, b, 10.0));
  // 0.3 below it is clear.
  EXPECT_TRUE(world.isMotionValid({0.5, 2.7, 0.0}, {5.5, 2.7, 0.0}, 10.0));
}

TEST(FclWorldMotion, ValidatesItsResolution) {
  const FclWorld world = FclWorld::fromGrid(GridMap(3, 3));
  EXPECT_THROW(world.isMotionValid({0.5, 0.5, 0.0}, {1.5, 0.5, 0.0}, 0.0), qplan::ConfigError);
  EXPECT_TRUE(world.isMotionValid({0.5, 0.5, 0.0}, {0.5, 0.5, 3.0}, 0.1));
  EXPECT_FALSE(world.isMotionValid({0.5, 0.5, 0.0}, {3.5, 0.5, 0.0}, 0.1));
}

// ------------------------------------------------------------ clearance --

double bruteForceDistance(const GridMap& map, const Eigen::Vector2d& p) {
  const double res = map.resolution();
  const Eigen::Vector2d lo = map.origin();
  const Eigen::Vector2d hi = lo + res * Eigen::Vector2d(map.width(), map.height());
  // Inside the map, the outside is at the nearest map edge.
  double best = std::min({p.x() - lo.x(), hi.x() - p.x(), p.y() - lo.y(), hi.y() - p.y()});
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x) {
      if (!map.occupied(x, y)) continue;
      const Eigen::Vector2d c0 = lo + res * Eigen::Vector2d(x, y);
      const double dx = std::max({c0.x() - p.x(), 0.0, p.x() - c0.x() - res});
      const double dy = std::max({c0.y() - p.y(), 0.0, p.y() - c0.y() - res});
      best = std::min(best, std::hypot(dx, dy));
    }
  return best;
}

TEST(FclWorldClearance, AgreesWithBruteForce) {
  Rng rng(808);
  double worst = 0.0;
  long checked = 0, zero = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const GridMap map = randomMap(rng, 40);
    const double r = rng.bernoulli(0.5) ? 0.0 : rng.uniform01() * map.resolution();
    const FclWorld world =
        FclWorld::fromGrid(map, r > 0.0 ? RobotShape::circle(r) : RobotShape::point());
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector2d p = randomPoint(rng, map, 0.0);
      if (nearCellEdge(map, p)) continue;
      const double expected = std::max(bruteForceDistance(map, p) - r, 0.0);
      const double got = world.clearance({p.x(), p.y(), 0.0});
      const bool free = !map.occupied(map.cellAt(p));
      if (!free) {
        EXPECT_EQ(got, 0.0);
      }
      ASSERT_NEAR(got, free ? expected : 0.0, 1e-9 * (1.0 + map.resolution())) << p.transpose();
      worst = std::max(worst, std::fabs(got - (free ? expected : 0.0)));
      ++checked;
      zero += got == 0.0;
    }
  }
  std::cout << "[ clearance ] " << checked << " queries (" << zero << " in collision), worst error "
            << worst << "\n";
}

TEST(FclWorldClearance, UnboundedWorld) {
  const FclWorld empty = FclWorld::fromBoxes({});
  EXPECT_TRUE(std::isinf(empty.clearance({0.0, 0.0, 0.0})));
  EXPECT_EQ(empty.rayDistance({0.0, 0.0}, 1.0, 7.0), 7.0);
  const FclWorld one = FclWorld::fromBoxes({{2.0, -1.0, 3.0, 1.0}}, RobotShape::circle(0.5));
  EXPECT_NEAR(one.clearance({0.0, 0.0, 0.0}), 1.5, 1e-9);
  EXPECT_NEAR(one.rayDistance({0.0, 0.0}, 0.0, 10.0), 2.0, 1e-12);
  EXPECT_EQ(one.rayDistance({0.0, 0.0}, M_PI, 10.0), 10.0);
  EXPECT_NEAR(one.rayDistance({0.0, 0.0}, 0.0, std::numeric_limits<double>::infinity()), 2.0,
              1e-12);
}

TEST(FclWorldThreads, ConcurrentQueriesMatchSerialOnes) {
  Rng rng(1001);
  GridMap map(64, 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) map.setOccupied(x, y, rng.bernoulli(0.25));
  const FclWorld world = FclWorld::fromGrid(map, RobotShape::circle(0.3));
  std::vector<Pose2D> poses(4000);
  for (Pose2D& p : poses) p = {rng.uniform01() * 64.0, rng.uniform01() * 64.0, 0.0};
  std::vector<double> serial(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i)
    serial[i] = world.clearance(poses[i]) + world.rayDistance({poses[i].x, poses[i].y}, 1.0, 9.0);
  std::vector<double> a(poses.size()), b(poses.size());
  auto run = [&](std::vector<double>& out) {
    for (std::size_t i = 0; i < poses.size(); ++i)
      out[i] = world.clearance(poses[i]) + world.rayDistance({poses[i].x, poses[i].y}, 1.0, 9.0);
  };
  std::thread ta(run, std::ref(a));
  std::thread tb(run, std::ref(b));
  ta.join();
  tb.join();
  EXPECT_EQ(a, serial);
  EXPECT_EQ(b, serial);
}

// ------------------------------------------------------------------ rays --

TEST(FclWorldRay, AgreesWithAFineRayMarch) {
  Rng rng(909);
  double worst = 0.0;
  long checked = 0, hits = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const GridMap map = randomMap(rng, 40);
    const FclWorld world = FclWorld::fromGrid(map);
    const double res = map.resolution();
    const double step = 1e-3 * res;
    const double max_range = 8.0 * res;
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector2d o = randomPoint(rng, map, 0.0);
      if (nearCellEdge(map, o) || map.occupied(map.cellAt(o))) continue;
      const double angle = rng.uniform01() * 2.0 * M_PI;
      const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
      double marched = max_range;
      for (double t = step; t <= max_range; t += step)
        if (map.occupied(map.cellAt(o + t * dir))) {
          marched = t;
          break;
        }
      const double got = world.rayDistance(o, angle, max_range);
      if (marched == max_range) {
        // Nothing within the range (up to the march's resolution).
        ASSERT_GE(got, max_range - step) << o.transpose() << " " << angle;
      } else {
        // The first occupied sample is at most one step past the entry.
        ASSERT_LE(got, marched + 1e-9 * res) << o.transpose() << " " << angle;
        ASSERT_GE(got, marched - step - 1e-9 * res) << o.transpose() << " " << angle;
        worst = std::max(worst, (marched - got) / res);
        ++hits;
      }
      ++checked;
    }
  }
  std::cout << "[ rays ] " << checked << " rays (" << hits << " hits), worst gap to the march "
            << worst << " cells (march step 1e-3)\n";
}

}  // namespace
}  // namespace qplan::bridge
