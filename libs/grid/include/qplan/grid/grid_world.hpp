#pragma once
#include "qplan/grid/grid_map.hpp"
#include "qplan/types.hpp"
#include "qplan/world.hpp"

namespace qplan::grid {

/// WorldQuery over a GridMap: a point is occupied when its cell is.
/// Holds a reference; the map must outlive it.
class GridWorld final : public WorldQuery {
 public:
  explicit GridWorld(const GridMap& map) : map_(&map) {}
  bool occupiedAt(const Eigen::Vector2d& point) const override {
    return map_->occupied(map_->cellAt(point));
  }
  double resolution() const override { return map_->resolution(); }
  void rebind(const GridMap& map) { map_ = &map; }

 private:
  const GridMap* map_;
};

/// World-frame pose of a grid pose: the cell centre and heading*45°.
Pose2D toWorld(const GridMap& map, const GridPose& pose);

}  // namespace qplan::grid
