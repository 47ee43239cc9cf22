#include "qplan/grid/grid_map.hpp"

#include <cmath>

#include "qplan/errors.hpp"

namespace qplan::grid {

const char* toString(CornerCutting corner_cutting) {
  return corner_cutting == CornerCutting::Allow ? "allow" : "forbid";
}

const char* toString(ActionSet actions) {
  return actions == ActionSet::Paper3 ? "paper3" : "paper3_plus_spin";
}

GridMap::GridMap(int width, int height, double resolution, Eigen::Vector2d origin)
    : width_(width), height_(height), resolution_(resolution), origin_(std::move(origin)) {
  if (width <= 0 || height <= 0)
    throw Error("GridMap: size must be positive, got " + std::to_string(width) + "x" +
                std::to_string(height));
  if (!(resolution > 0.0)) throw Error("GridMap: resolution must be positive");
  cells_.assign(static_cast<std::size_t>(width) * height, 0);
}

void GridMap::setOccupied(int x, int y, bool occupied) {
  if (!inBounds(x, y))
    throw Error("GridMap::setOccupied: cell (" + std::to_string(x) + ", " + std::to_string(y) +
                ") is outside the " + std::to_string(width_) + "x" + std::to_string(height_) +
                " map");
  cells_[static_cast<std::size_t>(y) * width_ + x] = occupied ? 1 : 0;
}

int GridMap::occupiedCount() const {
  int count = 0;
  for (auto c : cells_) count += c != 0;
  return count;
}

GridCell GridMap::cellAt(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d local = (p - origin_) / resolution_;
  return {static_cast<int>(std::floor(local.x())), static_cast<int>(std::floor(local.y()))};
}

std::vector<std::string> GridMap::toRows() const {
  std::vector<std::string> rows(height_, std::string(width_, '.'));
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x)
      if (occupied(x, y)) rows[y][x] = '@';
  return rows;
}

GridMap GridMap::fromRows(const std::vector<std::string>& rows) {
  if (rows.empty() || rows.front().empty()) throw FileFormatError("grid rows: map is empty");
  GridMap map(static_cast<int>(rows.front().size()), static_cast<int>(rows.size()));
  for (int y = 0; y < map.height(); ++y) {
    if (static_cast<int>(rows[y].size()) != map.width())
      throw FileFormatError("grid rows: row " + std::to_string(y) + " has " +
                            std::to_string(rows[y].size()) + " cells, expected " +
                            std::to_string(map.width()));
    for (int x = 0; x < map.width(); ++x) {
      const char c = rows[y][x];
      if (c != '.' && c != '@')
        throw FileFormatError("grid rows: row " + std::to_string(y) + " column " +
                              std::to_string(x) + ": expected '.' or '@', got '" + c + "'");
      map.setOccupied(x, y, c == '@');
    }
  }
  return map;
}

}  // namespace qplan::grid
