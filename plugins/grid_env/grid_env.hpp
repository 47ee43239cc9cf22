#pragma once
#include <array>
#include <optional>
#include <unordered_map>
#include <vector>

#include "qplan/environment.hpp"
#include "qplan/grid/feature_augmenter.hpp"
#include "qplan/grid/grid_episode.hpp"
#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/local_features.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/observation_model.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "reward.hpp"
#include "task_generator.hpp"

namespace qplan::plugins {

/// The paper's grid world (docs/paper-mapping.md §1-3). Its episodes are on a grid, so it is
/// also a GridEpisodeSource (found by gridEpisodeOf()), and it reports the feature
/// augmenters it observes through (grid::featureAugmentersOf()).
class GridEnv final : public Environment,
                      public GridEpisodeSource,
                      public grid::FeatureAugmenterSource {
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
  const grid::FeatureAugmenters& featureAugmenters() const override {
    return observation_.augmenters();
  }

 private:
  void sense();  // observation_ at the current pose
  double obstacleDistance() const;
  /// The NonFiniteError of a non-finite `reward`: the role features it read.
  [[noreturn]] void throwNonFiniteReward(double reward, double goal_before) const;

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
  // Deadlock detection: grid::LoopDetector, stamped with the visited-cell
  // count (0 without the memory patch).
  grid::LoopDetector loops_;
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
