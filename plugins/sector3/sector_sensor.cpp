#include "sector_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>

#include "qplan/grid/motion.hpp"

namespace qplan::plugins {

int sectorOfBearing(double bearing_deg) {
  if (bearing_deg >= 110.0 && bearing_deg <= 160.0) return 0;
  if (bearing_deg >= 70.0 && bearing_deg < 110.0) return 1;
  if (bearing_deg >= 20.0 && bearing_deg < 70.0) return 2;
  return -1;
}

double relativeBearing(double yaw, double dx, double dy) {
  double a = std::atan2(dy, dx) - yaw;
  a = std::remainder(a, 2.0 * M_PI);  // [-π, π]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

std::vector<SectorSample> sectorSamples(double yaw, int range) {
  std::vector<SectorSample> samples;
  for (int dy = -range; dy <= range; ++dy)
    for (int dx = -range; dx <= range; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const double bearing = 90.0 + relativeBearing(yaw, dx, dy) * 180.0 / M_PI;
      const int sector = sectorOfBearing(bearing);
      if (sector >= 0) samples.push_back({dx, dy, std::max(std::abs(dx), std::abs(dy)), sector});
    }
  std::stable_sort(samples.begin(), samples.end(),
                   [](const SectorSample& a, const SectorSample& b) { return a.steps < b.steps; });
  return samples;
}

namespace {
std::array<int, 3> readingsFrom(const std::vector<SectorSample>& samples, const WorldQuery& world,
                                const Eigen::Vector2d& position, double step) {
  std::array<int, 3> d{0, 0, 0};
  for (const auto& s : samples) {
    if (d[s.sector] != 0) continue;  // samples are sorted: first hit is nearest
    if (world.occupiedAt(position + step * Eigen::Vector2d(s.dx, s.dy))) d[s.sector] = s.steps;
  }
  return d;
}
}  // namespace

SectorSampler::SectorSampler(int range) : range_(range) {
  for (int h = 0; h < 8; ++h) by_heading_[h] = sectorSamples(grid::headingYaw(h), range_);
}

std::array<int, 3> SectorSampler::readings(const WorldQuery& world, const Eigen::Vector2d& position,
                                           double yaw, double step) const {
  if (const std::optional<int> h = grid::latticeHeading(yaw))
    return readingsFrom(by_heading_[*h], world, position, step);
  return readingsFrom(sectorSamples(yaw, range_), world, position, step);
}

void SectorSensor::configure(Params& params) {
  const int range = static_cast<int>(params.getIntIn("range", 1, 16, 3));
  sampler_ = SectorSampler(range);
  goal_distance_max_ = params.getDoubleIn("goal_distance_max", 1e-6, 1e9, 30.0);
  step_ = params.getDoubleIn("step", 0.0, 1e9, 0.0);

  spec_ = SensorSpec{};
  spec_.features.names = {"d_left", "d_front", "d_right", "goal_distance", "goal_bearing"};
  spec_.features.low = Eigen::VectorXd::Zero(5);
  spec_.features.low(4) = -M_PI;
  spec_.features.high.resize(5);
  spec_.features.high << range, range, range, goal_distance_max_, M_PI;
  spec_.roles[feature_role::kObstacleDistance] = {0, 1, 2};
  spec_.obstacle_range = range;
  spec_.roles[feature_role::kBlockedAction] = {0, 1, 2};
  spec_.roles[feature_role::kGoalDistance] = {3};
  spec_.roles[feature_role::kGoalBearing] = {4};  // a1 <-> left, a2 <-> front, a3 <-> right
}

void SectorSensor::measure(const WorldQuery& world, const Pose2D& pose, const Eigen::Vector2d& goal,
                           Eigen::Ref<Eigen::VectorXd> out) const {
  const double step = step_ > 0.0 ? step_ : world.resolution();
  const Eigen::Vector2d position(pose.x, pose.y);
  const auto d = sampler_.readings(world, position, pose.yaw, step);
  const Eigen::Vector2d to_goal = goal - position;
  out(0) = d[0];
  out(1) = d[1];
  out(2) = d[2];
  out(3) = to_goal.norm() / step;
  out(4) = to_goal.squaredNorm() > 0.0 ? relativeBearing(pose.yaw, to_goal.x(), to_goal.y()) : 0.0;
}

}  // namespace qplan::plugins
