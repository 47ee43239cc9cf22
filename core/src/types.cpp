#include "qplan/types.hpp"

#include <cmath>

#include "qplan/errors.hpp"

namespace qplan {

const char* toString(Outcome outcome) {
  switch (outcome) {
    case Outcome::Running:
      return "running";
    case Outcome::Success:
      return "success";
    case Outcome::Collision:
      return "collision";
    case Outcome::Truncated:
      return "truncated";
    case Outcome::Deadlock:
      return "deadlock";
  }
  return "unknown";
}

const char* toString(CornerCutting corner_cutting) {
  return corner_cutting == CornerCutting::Allow ? "allow" : "forbid";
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

void Batch::resize(int obs_dim, int batch_size) {
  if (observations.rows() == obs_dim && size() == batch_size) return;
  observations.resize(obs_dim, batch_size);
  actions.resize(batch_size);
  rewards.resize(batch_size);
  next_observations.resize(obs_dim, batch_size);
  terminated.resize(batch_size);
  next_masks.resize(batch_size);
  weights.setOnes(batch_size);
  indices.resize(batch_size);
}

}  // namespace qplan
