#pragma once
// A continuous 2D collision world backed by FCL.
//
// Obstacles are CLOSED axis-aligned rectangles (a point on an edge is inside),
// up to floating-point rounding of the edges. A grid cell's own rule is
// half-open ([x, x+1)), so the FCL world and the grid may disagree on points
// lying exactly on a cell edge; nowhere else.
//
// Outside of a bounded world (fromGrid, or fromBoxes with bounds) counts as
// occupied, however far outside the bounds the robot is.
//
// This header does not include FCL (its types are behind a pimpl), so its
// users need no FCL headers. All queries are const, thread-compatible (several
// threads may query one world concurrently; each query builds its own FCL
// query object) and never log.
//
// How the 2D world is represented in FCL (the z = 0 slab, the broadphase, the
// boundary boxes): docs/ompl-bridge.md, "Collision checking".
#include <Eigen/Core>

#include <memory>
#include <optional>
#include <vector>

#include "qplan/grid/grid_map.hpp"
#include "qplan/types.hpp"
#include "qplan/world.hpp"

namespace qplan::bridge {

/// Thickness (map units) of the z-slab every 2D shape is extruded to.
inline constexpr double kSlabThickness = 1.0;

/// A closed axis-aligned rectangle [x0, x1] x [y0, y1] in world (map) units.
struct Rect {
  double x0 = 0.0;
  double y0 = 0.0;
  double x1 = 0.0;
  double y1 = 0.0;
};

/// A rectangle of grid cells: cells x0 <= x < x1, y0 <= y < y1 (cell indices).
struct CellRect {
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;
  int cellCount() const { return (x1 - x0) * (y1 - y0); }
};

/// Covers the map's occupied in-bounds cells by disjoint rectangles: maximal
/// runs of occupied cells in each row, and a run is merged with the run of
/// the row below when both have exactly the same x range (greedy, not
/// minimal). The union of the rectangles is exactly the set of occupied cells.
std::vector<CellRect> mergeOccupiedCells(const GridMap& map);

/// The robot's footprint. The reference point is the pose (x, y).
struct RobotShape {
  enum class Kind { Point, Circle, Box };
  Kind kind = Kind::Point;
  double radius = 0.0;  // Circle
  double length = 0.0;  // Box: side along the robot's heading (x at yaw 0)
  double width = 0.0;   // Box: side across the heading

  /// A point robot: exact point-in-rectangle queries (the FCL broadphase with
  /// a zero-size query object, then an exact closed-rectangle test), no epsilon.
  static RobotShape point() { return {}; }
  /// A disc of radius r > 0 (an fcl::Sphere centred in the slab).
  static RobotShape circle(double r) { return {Kind::Circle, r, 0.0, 0.0}; }
  /// A length x width rectangle centred on the pose, rotated by the pose's yaw.
  static RobotShape box(double length, double width) { return {Kind::Box, 0.0, length, width}; }
};

class FclWorld {
 public:
  /// Obstacles from the map's occupied cells (mergeOccupiedCells, scaled by the
  /// resolution and shifted by the origin); the map extent is the bounds.
  static FclWorld fromGrid(const GridMap& map, const RobotShape& robot = RobotShape::point());
  /// Obstacles from a list of rectangles (x0 <= x1, y0 <= y1 each; degenerate
  /// ones are allowed). With `bounds`, everything outside it is occupied;
  /// without, the world is unbounded. Throws std::invalid_argument on a
  /// malformed rectangle, ConfigError on a robot shape without finite
  /// dimensions > 0 (fromGrid too).
  static FclWorld fromBoxes(const std::vector<Rect>& boxes,
                            const RobotShape& robot = RobotShape::point(),
                            const std::optional<Rect>& bounds = std::nullopt);

  FclWorld(FclWorld&&) noexcept;
  FclWorld& operator=(FclWorld&&) noexcept;
  ~FclWorld();

  /// The grid a fromGrid world was built from (a copy it owns), null for
  /// fromBoxes.
  const GridMap* sourceGrid() const;
  /// The grid rule that lattice steps obey exactly in this world, when there
  /// is one: for every pose in a free cell of sourceGrid() and every action
  /// (spins included), isMotionValid(cell centre, next cell centre,
  /// `resolution`) == !grid::stepCollides(*sourceGrid(), pose, action, rule),
  /// at any heading. Forbid for a circle of radius 0.05..0.45 cells; Allow
  /// for a point robot when a diagonal step has an odd number of segments at
  /// `resolution` (the default 0.1 cells: 15); otherwise (box robots, other
  /// radii, fromBoxes worlds) std::nullopt. Lets the learned planners decide
  /// lattice steps on the grid (tests/bridge/test_policy_fast_path.cpp).
  std::optional<CornerCutting> latticeStepRule(double resolution) const;

  /// The obstacle rectangles (merged cells for grids), boundary boxes excluded.
  const std::vector<Rect>& obstacles() const;
  /// Number of obstacle rectangles, boundary boxes excluded.
  std::size_t rectangleCount() const { return obstacles().size(); }
  const std::optional<Rect>& bounds() const;
  const RobotShape& robot() const;

  /// True when the robot at `pose` touches no obstacle and (bounded worlds)
  /// lies inside the bounds.
  bool isValid(const Pose2D& pose) const;
  /// True when the point is inside a (closed) obstacle or outside the bounds.
  /// Independent of the robot shape. For a fromGrid world a point strictly
  /// inside a cell is answered by the grid (the same answer, in O(1) and
  /// without allocating); only points on cell edges go to FCL.
  bool pointOccupied(const Eigen::Vector2d& point) const;

  /// Discrete motion check: poses interpolated linearly from a to b (yaw along
  /// the shorter arc) at n + 1 evenly spaced points, n = max(1, ceil(|b - a| /
  /// resolution)), both ends included, so consecutive samples are at most
  /// `resolution` map units apart; valid when every sample is. A pure rotation
  /// (a and b at the same point) samples the yaw every `resolution` radians.
  /// The spacing bounds the reference point's travel only (a rotating box's
  /// corners move further). A circle robot is also checked between samples:
  /// the disc swept from each sample to the next (a capsule) must be free, so
  /// its answer is exact, not sampled (first_invalid is then the first sample
  /// whose pose or incoming sweep collides). Throws ConfigError unless
  /// resolution > 0. On grid steps, centre to centre, a circle of radius
  /// 0 < r < 0.5 cells gives CornerCutting::Forbid's answers and a point
  /// robot Allow's (why, and the point robot's diagonal exception:
  /// docs/ompl-bridge.md, "Collision checking").
  bool isMotionValid(const Pose2D& a, const Pose2D& b, double resolution) const;

  /// isMotionValid's sampling, with what a caller needs to count checks and
  /// report the last valid state: `segments` = n, `first_invalid` = index of
  /// the first invalid sample (0 = a, n = b) or -1, `checks` = poses tested.
  struct MotionSamples {
    int segments = 1;
    int first_invalid = -1;
    int checks = 0;
  };
  MotionSamples sampleMotion(const Pose2D& a, const Pose2D& b, double resolution) const;
  /// Sample i of n on the motion a -> b (yaw along the shorter arc).
  static Pose2D motionSample(const Pose2D& a, const Pose2D& b, int i, int n);

  /// Distance (map units) from the robot's footprint to the nearest obstacle
  /// or boundary box; 0 when the robot is in collision or outside the bounds
  /// (no penetration depth). +infinity for an unbounded world without
  /// obstacles. Point and circle robots are exact (FCL's sphere-box distance);
  /// box robots use FCL's GJK distance (approximate, ~1e-6).
  double clearance(const Pose2D& pose) const;

  /// Distance along the ray from `origin` in direction `angle` (radians, CCW
  /// from +x) to the first obstacle or boundary, capped at max_range (also
  /// returned when nothing is hit). 0 when the origin is occupied. The
  /// broadphase selects the rectangles whose AABB meets the ray's bounding
  /// box; an exact slab test gives the distance. Independent of the robot.
  double rayDistance(const Eigen::Vector2d& origin, double angle, double max_range) const;

 private:
  struct Impl;
  explicit FclWorld(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// WorldQuery over an FclWorld's point queries, so that sensors written for
/// the grid (e.g. the sector sensor) run in the continuous world. Holds a
/// reference: the world must outlive the adapter.
class FclWorldQuery final : public WorldQuery {
 public:
  /// `resolution` is the sample spacing reported to sensors (the map's cell
  /// size for a world built from a grid).
  FclWorldQuery(const FclWorld& world, double resolution)
      : world_(&world), resolution_(resolution) {}
  bool occupiedAt(const Eigen::Vector2d& point) const override {
    return world_->pointOccupied(point);
  }
  double resolution() const override { return resolution_; }

 private:
  const FclWorld* world_;
  double resolution_;
};

}  // namespace qplan::bridge
