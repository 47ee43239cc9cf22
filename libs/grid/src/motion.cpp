#include "qplan/grid/motion.hpp"

#include <cmath>

#include "qplan/grid/grid_world.hpp"

namespace qplan::grid {

bool stepCollides(const GridMap& map, const GridPose& pose, int action, CornerCutting rule) {
  if (isSpin(action)) return map.occupied(pose.x, pose.y);
  const GridPose next = kinematicStep(pose, action);
  if (map.occupied(next.x, next.y)) return true;
  if (rule == CornerCutting::Forbid && isDiagonal(next.heading)) {
    const int dx = kHeadingDx[next.heading];
    const int dy = kHeadingDy[next.heading];
    if (map.occupied(pose.x + dx, pose.y) || map.occupied(pose.x, pose.y + dy)) return true;
  }
  return false;
}

double headingYaw(int heading) {
  return heading * M_PI / 4.0;
}

int nearestHeading(double yaw) {
  return wrapHeading(static_cast<int>(std::lround(yaw / (M_PI / 4.0))));
}

std::optional<int> latticeHeading(double yaw) {
  const double k = yaw / (M_PI / 4.0);
  const double nearest = std::round(k);
  if (std::fabs(k - nearest) > kLatticeHeadingTolerance) return std::nullopt;
  return wrapHeading(static_cast<int>(nearest));
}

int headingToward(GridCell from, GridCell to) {
  return nearestHeading(std::atan2(to.y - from.y, to.x - from.x));
}

double pathLength(const std::vector<GridPose>& poses) {
  double length = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i)
    length += std::hypot(poses[i].x - poses[i - 1].x, poses[i].y - poses[i - 1].y);
  return length;
}

Pose2D toWorld(const GridMap& map, const GridPose& pose) {
  const Eigen::Vector2d c = map.cellCentre(pose.cell());
  return {c.x(), c.y(), headingYaw(pose.heading)};
}

}  // namespace qplan::grid
