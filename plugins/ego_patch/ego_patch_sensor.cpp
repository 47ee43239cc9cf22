#include "ego_patch_sensor.hpp"

#include <cmath>
#include <optional>

#include "qplan/errors.hpp"
#include "qplan/grid/motion.hpp"

namespace qplan::plugins {

void EgoPatchSensor::configure(Params& params) {
  const int range = static_cast<int>(params.getIntIn("range", 1, 16, 3));
  sampler_ = grid::SectorSampler(range);
  radius_ = static_cast<int>(params.getIntIn("patch_radius", 1, 8, 3));
  goal_distance_max_ = params.getDoubleIn("goal_distance_max", 1e-6, 1e9, 30.0);
  occupancy_patch_ = params.getBool("occupancy_patch", true);

  const int cells = (2 * radius_ + 1) * (2 * radius_ + 1) - 1;
  spec_ = SensorSpec{};
  auto& f = spec_.features;
  f.names = {"d_left", "d_front", "d_right", "goal_distance", "goal_bearing", "diagonal_heading"};
  goal_offset_ = 6;
  occupancy_offset_ = goal_offset_ + cells;
  const int dim = occupancy_offset_ + (occupancy_patch_ ? cells : 0);
  for (int i = 0; i < cells; ++i) f.names.push_back("goal_patch_" + std::to_string(i));
  if (occupancy_patch_)
    for (int i = 0; i < cells; ++i) f.names.push_back("occupied_patch_" + std::to_string(i));
  f.low = Eigen::VectorXd::Zero(dim);
  f.high = Eigen::VectorXd::Ones(dim);
  f.low(4) = -M_PI;
  f.high.head(5) << range, range, range, goal_distance_max_, M_PI;
  spec_.roles[feature_role::kObstacleDistance] = {0, 1, 2};
  spec_.obstacle_range = range;
  spec_.roles[feature_role::kBlockedAction] = {0, 1, 2};
  spec_.roles[feature_role::kGoalDistance] = {3};
  spec_.roles[feature_role::kGoalBearing] = {4};
}

int EgoPatchSensor::patchIndex(int u, int v) const {
  if (std::abs(u) > radius_ || std::abs(v) > radius_ || (u == 0 && v == 0)) return -1;
  const int side = 2 * radius_ + 1;
  const int flat = (v + radius_) * side + (u + radius_);
  const int centre = radius_ * side + radius_;
  return flat < centre ? flat : flat - 1;
}

void EgoPatchSensor::measure(const WorldQuery& world, const Pose2D& pose,
                             const Eigen::Vector2d& goal, Eigen::Ref<Eigen::VectorXd> out) const {
  const std::optional<int> lattice = grid::latticeHeading(pose.yaw);
  if (!lattice)
    throw Error("ego_patch: heading " + std::to_string(pose.yaw) +
                " rad is not a multiple of 45 degrees");
  const int heading = *lattice;
  const int quarter_turns = heading / 2;
  const double step = world.resolution();
  const Eigen::Vector2d position(pose.x, pose.y);

  const auto d = sampler_.readings(world, position, pose.yaw, step);
  const Eigen::Vector2d to_goal = goal - position;
  out.setZero();
  out(0) = d[0];
  out(1) = d[1];
  out(2) = d[2];
  out(3) = to_goal.norm() / step;
  out(4) =
      to_goal.squaredNorm() > 0.0 ? grid::relativeBearing(pose.yaw, to_goal.x(), to_goal.y()) : 0.0;
  out(5) = heading % 2;

  int u = 0, v = 0;
  canonicalOffset(static_cast<int>(std::lround(to_goal.x() / step)),
                  static_cast<int>(std::lround(to_goal.y() / step)), quarter_turns, u, v);
  const int g = patchIndex(u, v);
  if (g >= 0) out(goal_offset_ + g) = 1.0;

  if (occupancy_patch_)
    for (int dy = -radius_; dy <= radius_; ++dy)
      for (int dx = -radius_; dx <= radius_; ++dx) {
        canonicalOffset(dx, dy, quarter_turns, u, v);
        const int i = patchIndex(u, v);
        if (i >= 0 && world.occupiedAt(position + step * Eigen::Vector2d(dx, dy)))
          out(occupancy_offset_ + i) = 1.0;
      }
}

}  // namespace qplan::plugins
