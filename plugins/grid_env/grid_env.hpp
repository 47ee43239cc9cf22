#pragma once
#include <array>
#include <optional>
#include <vector>

#include "qplan/environment.hpp"
#include "qplan/grid/grid_episode.hpp"
#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/observation_model.hpp"
#include "reward.hpp"
#include "task_generator.hpp"

namespace qplan::plugins {

/// The paper's grid world (docs/paper-mapping.md §1-3). Its episodes are on a grid, so it is
/// also a GridEpisodeSource (found by gridEpisodeOf()).
class GridEnv final : public Environment, public GridEpisodeSource {
 public:
  GridEnv() = default;
  void configure(Params& params, PluginPtr<Sensor> sensor) override;
  BoxSpace observationSpace() const override { return observation_.observationSpace(); }
  DiscreteSpace actionSpace() const override { return {grid::kActions, grid::actionNames()}; }
  ResetResult reset(std::uint64_t seed, const ResetOptions& options) override;
  StepResult step(int action) override;
  EnvironmentCapabilities capabilities() const override { return {true}; }
  /// path_length: grid::pathLength of the poses so far; the optimum is the
  /// motion-model optimum (grid::motionModelOptimalLength / MinSteps), in cells.
  EpisodeMetrics episodeMetrics(bool with_optimum) const override;
  const GridEpisode& gridEpisode() const override { return episode_; }

 private:
  void sense();  // observation_ at the current pose
  double obstacleDistance() const;

  grid::ObservationModel observation_;  // sensor, memory patch, normalisation, masks
  int goal_distance_feature_ = -1;      // feature_role::kGoalDistance
  std::vector<int> obstacle_features_;  // feature_role::kObstacleDistance (eq. 8 only)
  double obstacle_range_ = 0.0;
  TaskGenerator generator_;
  RewardConfig reward_;
  int max_steps_ = 0;
  CornerCutting corner_cutting_ = CornerCutting::Allow;

  GridEpisode episode_;
  grid::GridWorld world_{episode_.map};
  GridPose pose_;
  int steps_ = 0;
  bool running_ = false;
  bool detect_deadlock_ = false;
  std::vector<std::uint8_t> visited_;             // poses seen, deadlock detection
  std::vector<std::int64_t> cells_seen_at_pose_;  // visited-cell count at a pose's last visit
};

}  // namespace qplan::plugins
