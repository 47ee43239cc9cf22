#pragma once
#include <Eigen/Core>

namespace qplan {

/// What a sensor may ask of the world: geometric point queries in the world
/// frame, so that one sensor runs on a grid or on a continuous (FCL) world.
/// Implementations must be safe to call concurrently from several threads and
/// must not log: this is a predicate on the hot path.
class WorldQuery {
 public:
  virtual ~WorldQuery();
  /// True when the point lies inside an obstacle or outside the world's bounds.
  virtual bool occupiedAt(const Eigen::Vector2d& point) const = 0;
  /// Natural spacing of the world's samples (cell size for grids), in map units.
  virtual double resolution() const = 0;
};

}  // namespace qplan
