#pragma once
// A sensor that sees more than the paper's (not in the paper). It keeps the
// five sector3 values and adds, in the robot's own frame, one-hot patches of
// the goal cell and (optionally) of occupied cells within `patch_radius`,
// plus a heading-parity bit. Rationale and evidence: docs/beyond-the-paper.md.
//
// Features: d_left, d_front, d_right, goal_distance, goal_bearing (sector3's,
// from grid::SectorSampler), diagonal_heading, then goal_patch_i and (with
// occupancy_patch) occupied_patch_i for the (2r+1)²−1 cells of the patch, in
// the same order: row-major over v = −r..r, u = −r..r, the robot's cell left
// out. Cells are read with WorldQuery::occupiedAt (GridWorld: off the map is
// occupied).
//
// Frame: the world-aligned lattice offset (dx, dy) is rotated by -90°·(h div 2),
// an exact integer rotation, so forward is +u for axis headings and the (+u, +v)
// diagonal for diagonal ones; the parity bit tells the two cases apart.
// Headings must be multiples of 45° (grid worlds); others are rejected (Error).
#include <vector>

#include "qplan/grid/motion.hpp"
#include "qplan/grid/sector_sampler.hpp"
#include "qplan/sensor.hpp"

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

  grid::SectorSampler sampler_;
  int radius_ = 3;
  double goal_distance_max_ = 30.0;
  bool occupancy_patch_ = true;
  int goal_offset_ = 0;       // first goal-patch feature
  int occupancy_offset_ = 0;  // first occupancy-patch feature
  SensorSpec spec_;
};

}  // namespace qplan::plugins
