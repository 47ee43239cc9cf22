#pragma once
// A sensor that sees more than the paper's (not in the paper). It keeps the
// five sector3 values and adds, in the robot's own frame, one-hot patches of
// the goal cell and (optionally) of occupied cells within `patch_radius`,
// plus a heading-parity bit. Rationale and evidence: docs/beyond-the-paper.md.
//
// Frame: the world-aligned lattice offset (dx, dy) is rotated by -90°·(h div 2),
// an exact integer rotation, so forward is +u for axis headings and the (+u, +v)
// diagonal for diagonal ones; the parity bit tells the two cases apart.
// Headings must be multiples of 45° (grid worlds); others are rejected.
#include <vector>

#include "qplan/grid/motion.hpp"
#include "qplan/sensor.hpp"
#include "sector_sensor.hpp"

namespace qplan::plugins {

using grid::canonicalOffset;

class EgoPatchSensor final : public Sensor {
 public:
  void configure(Params& params) override;
  SensorSpec spec() const override { return spec_; }
  void measure(const WorldQuery& world, const Pose2D& pose, const Eigen::Vector2d& goal,
               Eigen::Ref<Eigen::VectorXd> out) const override;

 private:
  int patchIndex(int u, int v) const;  // -1 for the centre or outside

  SectorSampler sampler_;
  int radius_ = 3;
  double goal_distance_max_ = 30.0;
  bool occupancy_patch_ = true;
  int goal_offset_ = 0;       // first goal-patch feature
  int occupancy_offset_ = 0;  // first occupancy-patch feature
  SensorSpec spec_;
};

}  // namespace qplan::plugins
