#pragma once
// The one observation model of qplan's grid policies: what a policy sees and
// may do at a lattice pose. grid_env calls it in training and the OMPL bridge
// (PolicyPlanner, LocalPolicyStepper) calls it in planning, both configured
// from the same `environment` section of a training config, so a feature or
// mask added here is seen by both (tests/bridge/test_dump_replay.cpp replays
// training episodes through the bridge).
//
// One observation, in order: the sensor measures; the memory patch and the
// feature augmenter plugins (in `augmenters` order) append features;
// normalizeInto (paper eq. 4) clips, counting the readings outside their
// bounds (clippedReadings()); the action mask is the intersection of the
// `mask` modes, over a "step is free" callable the caller provides (grid_env:
// its GridMap; the bridge: OMPL's motion validator). Each step in full:
// docs/architecture.md, "One training step" (step 2).
//
// Frames and units: lattice cells and the 8 headings of qplan/grid/motion.hpp;
// the sensor measures at the cell centre, heading·45°, in the world frame.
// Not thread safe: one instance per environment or planner.
#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "qplan/action_mask.hpp"
#include "qplan/clipped_readings.hpp"
#include "qplan/grid/action_masks.hpp"
#include "qplan/grid/feature_augmenter.hpp"
#include "qplan/grid/grid_map.hpp"
#include "qplan/grid/local_features.hpp"
#include "qplan/grid/pose_table.hpp"
#include "qplan/params.hpp"
#include "qplan/plugin.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/sensor.hpp"
#include "qplan/world.hpp"

namespace qplan::grid {

/// The action names of the three-action motion model, in action order:
/// turn_left, forward, turn_right. The paper calls them a1, a2 and a3
/// (docs/paper-mapping.md). Defined in libqplan_grid (not inline: an inline
/// function-local static would be one per plugin).
const std::vector<std::string>& actionNames();
/// The action names of a set: actionNames(), then for Paper3PlusSpin
/// spin_left and spin_right (qplan/grid/motion.hpp).
const std::vector<std::string>& actionNames(ActionSet set);

/// The `actions` key of an environment section (paper3 | paper3_plus_spin,
/// default paper3), read only when present, so that a config as used without
/// it stays as it was. Throws ConfigError naming the key on another value.
ActionSet readActionSet(Params& environment);

/// Loads and configures, in order, the feature augmenters an environment
/// section lists in `augmenters`: each entry a plugin section
/// {plugin: NAME, ...its parameters}, or a bare NAME for {plugin: NAME};
/// default none. Each entry's unread keys are a ConfigError naming them; a
/// load failure keeps its PluginError type (not found, wrong kind, ABI), its
/// message located at the entry.
FeatureAugmenters loadFeatureAugmenters(Params& environment, const PluginLoader& loader);

class ObservationModel final : public VisitedCells {
 public:
  ObservationModel() = default;
  ObservationModel(const ObservationModel&) = delete;
  ObservationModel& operator=(const ObservationModel&) = delete;
  ObservationModel(ObservationModel&&) = default;
  ObservationModel& operator=(ObservationModel&&) = default;

  /// Reads the observation keys of an environment section — `actions`
  /// (paper3 or paper3_plus_spin, default paper3; read only when given, so
  /// the config as used of a three-action run does not change), `mask` (none,
  /// table1, sensor_rule, motion_valid, dead_end or a list: their
  /// intersection), `dead_end_lookahead` (steps, 1..8, default 3, with
  /// dead_end), `rules_file` (with table1; default the shipped Table 1),
  /// `memory_patch_radius` (cells, 0..8, default 0 = off), `augmenters`
  /// (feature augmenter plugins, loaded by loadFeatureAugmenters from the
  /// default plugin search path) — and takes the configured sensor. Other
  /// keys of the section are left unread.
  /// Throws ConfigError naming the key, e.g. when a mask needs a feature role
  /// the sensor does not declare, or `dead_end` with paper3_plus_spin (a
  /// robot that turns in place has no dead ends; the lookahead models the
  /// three forward-moving actions).
  /// Masks with spins: table1 and sensor_rule narrow the three moving actions
  /// only (a spin enters no new cell); motion_valid asks "step is free" for
  /// every action, spins included.
  void configure(Params& environment, PluginPtr<Sensor> sensor);
  /// The same with the augmenters already loaded (shared by several models,
  /// or made in process); `augmenters` must name them, in order.
  void configure(Params& environment, PluginPtr<Sensor> sensor,
                 const FeatureAugmenters& augmenters);

  /// Sensor features followed by the augmenters' features (raw bounds).
  const BoxSpace& observationSpace() const { return space_; }
  /// The sensor's own spec (roles index the first sensorDim() features).
  const SensorSpec& sensorSpec() const { return sensor_spec_; }
  int sensorDim() const { return sensor_spec_.features.dim(); }
  const MaskModes& maskModes() const { return masks_; }
  /// The action set (`actions`) and its size: the policy's action count.
  ActionSet actionSet() const { return actions_; }
  int actionCount() const { return grid::actionCount(actions_); }
  int memoryPatchRadius() const { return memory_radius_; }
  int deadEndLookahead() const { return masks_.dead_end ? dead_end_depth_ : 0; }

  /// Starts an episode: forgets the visited cells. With width, height > 0
  /// the cells are those of a width x height grid (a flat table); otherwise
  /// any lattice cell (a PoseTable: O(1) to reset, no allocation once it has
  /// held an episode's cells), for worlds without grid bounds and for
  /// planners whose episodes see a small part of a large map.
  void resetEpisode(int width = 0, int height = 0);
  /// Marks a cell visited (no-op without a memory patch). observe() marks the
  /// pose it senses from.
  void markVisited(GridCell cell);
  /// Distinct cells visited since resetEpisode() (0 without a memory patch).
  std::int64_t visitedCellCount() const { return visited_count_; }
  /// Whether lattice cell (x, y) was visited this episode (always false
  /// without a memory patch).
  bool visited(int x, int y) const override;
  /// The configured feature augmenters, in order.
  const FeatureAugmenters& augmenters() const { return augmenters_; }

  /// Observes at `pose` (world-frame `world_pose`) toward `goal_point` (world
  /// frame), whose cell is `goal_cell`; `step_free(const GridPose&, int
  /// action) -> bool` says whether one lattice step is collision free. Marks
  /// the pose's cell visited first. Results: raw(), observation(), mask().
  /// `dead_end = false` leaves the dead-end lookahead out (the bridge's
  /// turning-in-place mode, which can leave a pocket by turning). With a
  /// `lookahead` memo (for this goal and world) the lookahead reuses earlier
  /// steps' answers; the mask is the same.
  template <class StepFree>
  void observe(const WorldQuery& world, const GridPose& pose, const Pose2D& world_pose,
               const Eigen::Vector2d& goal_point, GridCell goal_cell, StepFree&& step_free,
               bool dead_end = true, LookaheadMemo* lookahead = nullptr) {
    senseAndNormalize(world, pose, world_pose, goal_point, goal_cell);
    if (masks_.motion_valid) maskBlockedSteps(mask_, pose, actionCount(), step_free);
    if (dead_end && masks_.dead_end && !mask_.none())
      mask_ = mask_ & (lookahead != nullptr
                           ? lookahead->deadEndFreeMask(pose, goal_cell, dead_end_depth_, step_free)
                           : deadEndFreeMask(pose, goal_cell, dead_end_depth_, step_free));
  }

  /// Raw values of the last observation (sensor features, then augmenters').
  const Eigen::VectorXd& raw() const { return raw_; }
  /// The last observation, normalised to [0, 1].
  const Eigen::VectorXd& observation() const { return obs_; }
  /// Legal actions at the last observed pose.
  const ActionMask& mask() const { return mask_; }
  /// The raw values outside observationSpace()'s bounds (which normalisation
  /// clipped) of every observation since configure().
  const ClippedReadings& clippedReadings() const { return clipped_; }

 private:
  /// `given`: the augmenters to use, or null to load those `augmenters` lists.
  void configure(Params& environment, PluginPtr<Sensor> sensor, const FeatureAugmenters* given);
  /// Steps 1-3 and the reading masks (table1, sensor_rule) of step 4.
  void senseAndNormalize(const WorldQuery& world, const GridPose& pose, const Pose2D& world_pose,
                         const Eigen::Vector2d& goal_point, GridCell goal_cell);

  PluginPtr<Sensor> sensor_;
  SensorSpec sensor_spec_;
  BoxSpace space_;
  MaskModes masks_;
  ActionSet actions_ = ActionSet::Paper3;
  std::optional<RulesTable> rules_;
  std::vector<int> action_features_;  // feature_role::kBlockedAction, for table1/sensor_rule
  int dead_end_depth_ = 3;
  int memory_radius_ = 0;
  FeatureAugmenters augmenters_;
  std::vector<int> augmenter_dims_;  // features().dim() of each, read once

  int width_ = 0, height_ = 0;               // > 0: visited_table_ is in use
  std::vector<std::uint8_t> visited_table_;  // bounded grids
  PoseTable visited_set_;                    // unbounded worlds
  std::int64_t visited_count_ = 0;

  Eigen::VectorXd raw_, obs_;
  ActionMask mask_;
  ClippedReadings clipped_;
};

}  // namespace qplan::grid
