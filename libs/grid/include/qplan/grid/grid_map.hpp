#pragma once
// The grid's value types: cells, lattice poses, the corner-cutting rule and
// the occupancy grid. Part of libqplan_grid, not of the plugin ABI core.
// Frames as in qplan/types.hpp: x right, y up, lengths in map units.
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace qplan::grid {

/// A grid cell index; (0, 0) is the cell at the world origin, y grows upward.
struct GridCell {
  int x = 0;
  int y = 0;
  bool operator==(const GridCell& o) const { return x == o.x && y == o.y; }
  bool operator!=(const GridCell& o) const { return !(*this == o); }
};

/// A pose on the grid: a cell plus one of 8 headings, heading h meaning h*45°
/// counter-clockwise from +x.
struct GridPose {
  int x = 0;
  int y = 0;
  int heading = 0;
  GridCell cell() const { return {x, y}; }
  bool operator==(const GridPose& o) const { return x == o.x && y == o.y && heading == o.heading; }
  bool operator!=(const GridPose& o) const { return !(*this == o); }
};

enum class CornerCutting { Allow, Forbid };
const char* toString(CornerCutting corner_cutting);

/// The actions of a grid robot (qplan/grid/motion.hpp): `Paper3`, the paper's
/// three forward-moving actions (turn left and step, step, turn right and
/// step); `Paper3PlusSpin`, those plus turning 90° in place to either side
/// (not in the paper; docs/beyond-the-paper.md, "A purely local policy for
/// rooms and mazes").
enum class ActionSet { Paper3, Paper3PlusSpin };
/// "paper3" or "paper3_plus_spin", the config spelling (environment key `actions`).
const char* toString(ActionSet actions);

/// Occupancy grid. Cell (x, y) covers [x, x+1) x [y, y+1) in cell units; its
/// world-frame extent is that scaled by `resolution` and shifted by `origin`.
/// Everything outside the map counts as occupied.
class GridMap {
 public:
  GridMap() = default;
  GridMap(int width, int height, double resolution = 1.0, Eigen::Vector2d origin = {0.0, 0.0});

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  const Eigen::Vector2d& origin() const { return origin_; }

  bool inBounds(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  /// True for occupied cells and for every cell outside the map.
  bool occupied(int x, int y) const {
    return !inBounds(x, y) || cells_[static_cast<std::size_t>(y) * width_ + x] != 0;
  }
  bool occupied(GridCell c) const { return occupied(c.x, c.y); }
  void setOccupied(int x, int y, bool occupied);
  int occupiedCount() const;

  /// World-frame centre of a cell.
  Eigen::Vector2d cellCentre(GridCell c) const {
    return origin_ + resolution_ * Eigen::Vector2d(c.x + 0.5, c.y + 0.5);
  }
  /// The cell containing a world-frame point (may be out of bounds).
  GridCell cellAt(const Eigen::Vector2d& p) const;

  /// Rows of '.' (free) and '@' (occupied); element 0 is the row y = 0.
  std::vector<std::string> toRows() const;
  /// Inverse of toRows(); throws FileFormatError on ragged rows or other chars.
  static GridMap fromRows(const std::vector<std::string>& rows);

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  Eigen::Vector2d origin_{0.0, 0.0};
  std::vector<std::uint8_t> cells_;
};

}  // namespace qplan::grid

namespace qplan {
// The names these had in namespace qplan before plugin ABI 4, kept for one
// release (docs/plugins.md, "Contract": namespaces follow libraries).
using grid::ActionSet;
using grid::CornerCutting;
using grid::GridCell;
using grid::GridMap;
using grid::GridPose;
using grid::toString;
}  // namespace qplan
