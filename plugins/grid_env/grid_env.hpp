#pragma once
#include <array>
#include <optional>
#include <unordered_map>
#include <vector>

#include "qplan/environment.hpp"
#include "qplan/grid/grid_episode.hpp"
#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/observation_model.hpp"
#include "qplan/grid/shortest_path.hpp"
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
  DiscreteSpace actionSpace() const override {
    return {grid::actionCount(actions_), grid::actionNames(actions_)};
  }
  ResetResult reset(std::uint64_t seed, const ResetOptions& options) override;
  StepResult step(int action) override;
  EnvironmentCapabilities capabilities() const override {
    EnvironmentCapabilities c;
    c.supports_deadlock = true;
    return c;
  }
  /// path_length: grid::pathLength of the poses so far; the optimum is the
  /// motion-model optimum (grid::motionModelOptimalLength / MinSteps), in cells.
  EpisodeMetrics episodeMetrics(bool with_optimum) const override;
  const GridEpisode& gridEpisode() const override { return episode_; }
  const ClippedReadings* clippedReadings() const override {
    return &observation_.clippedReadings();
  }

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
  ActionSet actions_ = ActionSet::Paper3;  // environment key `actions`

  GridEpisode episode_;
  grid::GridWorld world_{episode_.map};
  GridPose pose_;
  int steps_ = 0;
  bool running_ = false;
  bool detect_deadlock_ = false;
  // Deadlock detection: the poses a deterministic policy would repeat. One
  // bit per pose (1 byte per cell), cleared through the list of set poses,
  // so a reset costs the previous episode's length, not the map's size.
  // Without the memory patch: every pose of the episode. With it: the poses
  // visited since the visited-cell count last grew (to seen_count_).
  void rememberPose(const GridPose& pose);
  bool poseRemembered(const GridPose& pose) const;
  void forgetPoses();
  std::size_t poseIndex(const GridPose& pose) const;
  std::vector<std::uint64_t> pose_bits_;
  std::vector<std::size_t> poses_set_;
  std::int64_t seen_count_ = 0;
  mutable grid::MotionModelSearch search_;  // the optimum of episodeMetrics()
  // Tasks and optima per task seed: a task is a pure function of its seed
  // and of the configuration, and evaluation replays the same fixed task set
  // after every round. The task cache holds at most kTaskCacheCells map cells
  // (about that many bytes; a map of more than an eighth of that is not
  // cached) and the optimum cache kOptimumCacheSize entries; each is cleared
  // when full.
  const GridTask& taskFor(std::uint64_t seed);
  static constexpr std::size_t kTaskCacheCells = std::size_t{1} << 23;
  std::unordered_map<std::uint64_t, GridTask> task_of_seed_;
  std::size_t task_cache_cells_ = 0;
  GridTask uncached_task_;
  struct Optimum {
    double length;
    double steps;
  };
  static constexpr std::size_t kOptimumCacheSize = 4096;
  mutable std::unordered_map<std::uint64_t, Optimum> optimum_of_seed_;
  std::uint64_t episode_seed_ = 0;
};

}  // namespace qplan::plugins
