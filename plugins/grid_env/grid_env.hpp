#pragma once
#include <array>
#include <optional>
#include <vector>

#include "action_masks.hpp"
#include "qplan/environment.hpp"
#include "qplan/grid/grid_episode.hpp"
#include "qplan/grid/grid_world.hpp"
#include "reward.hpp"
#include "task_generator.hpp"

namespace qplan::plugins {

/// The paper's grid world (notes §1-3). Its episodes are on a grid, so it is
/// also a GridEpisodeSource (found by gridEpisodeOf()).
class GridEnv final : public Environment, public GridEpisodeSource {
 public:
  GridEnv() = default;
  void configure(Params& params, PluginPtr<Sensor> sensor) override;
  BoxSpace observationSpace() const override { return spec_.features; }
  DiscreteSpace actionSpace() const override { return {3, {"a1_left", "a2_forward", "a3_right"}}; }
  ResetResult reset(std::uint64_t seed, const ResetOptions& options) override;
  StepResult step(int action) override;
  EnvironmentCapabilities capabilities() const override { return {true}; }
  /// path_length: grid::pathLength of the poses so far; the optimum is the
  /// motion-model optimum (grid::motionModelOptimalLength / MinSteps), in cells.
  EpisodeMetrics episodeMetrics(bool with_optimum) const override;
  const GridEpisode& gridEpisode() const override { return episode_; }

 private:
  void sense();  // raw_, obs_, mask_ for the current pose
  void markVisited(GridCell cell);
  double obstacleDistance() const;
  std::array<int, 3> actionReadings() const;

  PluginPtr<Sensor> sensor_;
  SensorSpec spec_;
  int goal_distance_feature_ = -1;      // feature_role::kGoalDistance
  std::vector<int> obstacle_features_;  // feature_role::kObstacleDistance (eq. 8 only)
  std::vector<int> action_features_;    // feature_role::kBlockedAction (masks that read them)
  TaskGenerator generator_;
  RewardConfig reward_;
  MaskModes masks_;
  std::optional<RulesTable> rules_;
  int max_steps_ = 0;
  int dead_end_depth_ = 3;
  CornerCutting corner_cutting_ = CornerCutting::Allow;

  GridEpisode episode_;
  grid::GridWorld world_{episode_.map};
  GridPose pose_;
  int steps_ = 0;
  bool running_ = false;
  bool detect_deadlock_ = false;
  std::vector<std::uint8_t> visited_;
  // Memory feature (not in the paper): an egocentric patch of the cells this
  // episode has visited, appended to the sensor's features.
  int memory_radius_ = 0;
  int sensor_dim_ = 0;
  std::vector<std::uint8_t> visited_cells_;
  int visited_cell_count_ = 0;
  std::vector<int> cells_seen_at_pose_;  // visited_cell_count_ at the last visit of a pose
  Eigen::VectorXd raw_;
  Eigen::VectorXd obs_;
  ActionMask mask_;
};

}  // namespace qplan::plugins
