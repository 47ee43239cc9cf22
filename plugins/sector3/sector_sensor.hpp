#pragma once
// The paper's three-sector sensor (paper §2, docs/paper-mapping.md §2): the
// sector readings of grid::SectorSampler (qplan/grid/sector_sampler.hpp) plus
// the goal's distance in steps and relative bearing.
#include "qplan/grid/sector_sampler.hpp"
#include "qplan/sensor.hpp"

namespace qplan::plugins {

class SectorSensor final : public Sensor {
 public:
  void configure(Params& params) override;
  SensorSpec spec() const override { return spec_; }
  void measure(const WorldQuery& world, const Pose2D& pose, const Eigen::Vector2d& goal,
               Eigen::Ref<Eigen::VectorXd> out) const override;

 private:
  grid::SectorSampler sampler_;
  double goal_distance_max_ = 30.0;
  double step_ = 0.0;  // 0: the world's resolution
  SensorSpec spec_;
};

}  // namespace qplan::plugins
