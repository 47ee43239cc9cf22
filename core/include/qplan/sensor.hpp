#pragma once
#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

#include "qplan/params.hpp"
#include "qplan/plugin.hpp"
#include "qplan/types.hpp"
#include "qplan/world.hpp"

namespace qplan {

/// Standard feature roles. A sensor declares which of its features carry
/// these quantities (SensorSpec::roles); an environment that needs one looks it
/// up by name and refuses, at configure time, a sensor that lacks it. No
/// environment may assume a quantity sits at a fixed position.
namespace feature_role {
/// Exactly one feature: distance from the sensor to the goal, in sensor steps
/// (map units / the sensor's step size). Used by rewards that shape toward the goal.
inline constexpr const char* kGoalDistance = "goal_distance";
/// Exactly one feature: bearing of the goal relative to the heading, radians,
/// CCW positive, in [-pi, pi].
inline constexpr const char* kGoalBearing = "goal_bearing";
/// Any number of features: distance to the nearest obstacle in a direction or
/// sector, in steps in [0, SensorSpec::obstacle_range], where 0 means "nothing
/// within range" (docs/paper-mapping.md §2).
inline constexpr const char* kObstacleDistance = "obstacle_distance";
/// One feature per action of the environment, in action order: reading 1 means
/// that action's target is blocked (the paper's Table 1 columns).
inline constexpr const char* kBlockedAction = "blocked_action";
}  // namespace feature_role

/// What a sensor returns and how its features may be used.
struct SensorSpec {
  /// Raw feature bounds and names, for normalisation (paper eq. 4).
  BoxSpace features;
  /// Role name -> indices into `features` (see feature_role). A role may be
  /// absent; a role a consumer needs and does not find is a ConfigError.
  std::map<std::string, std::vector<int>> roles;
  /// Range of the obstacle_distance features in steps; "nothing" counts as
  /// range + 1 in the paper's reward.
  double obstacle_range = 0.0;

  /// The indices of `role`, or an empty list when the sensor does not declare
  /// it. Defined in libqplan_core: an inline function-local static would be a
  /// separate object in every plugin, destroyed when that plugin unloads.
  const std::vector<int>& featuresWithRole(const std::string& role) const;
  bool hasRole(const std::string& role) const { return !featuresWithRole(role).empty(); }
};

/// The indices of `role`, which `consumer` needs with exactly `count` features
/// (count < 0: at least one). Throws ConfigError naming the sensor, the role
/// and what the sensor declares.
const std::vector<int>& requireFeatureRole(const SensorSpec& spec, const std::string& role,
                                           int count, const std::string& consumer);

/// A sensor turns (world, pose, goal) into raw features.
/// Contract: measure() is const and deterministic; safe to call concurrently.
class Sensor : public PluginBase {
 public:
  static constexpr const char* kKind = "sensor";
  ~Sensor() override;

  /// Throws ConfigError on a bad parameter. Called once, before anything else.
  virtual void configure(Params& params) = 0;
  virtual SensorSpec spec() const = 0;
  /// Writes spec().features.dim() raw values into `out`.
  /// `pose` and `goal` are in the world frame; precondition: out.size() == dim.
  virtual void measure(const WorldQuery& world, const Pose2D& pose, const Eigen::Vector2d& goal,
                       Eigen::Ref<Eigen::VectorXd> out) const = 0;
};

}  // namespace qplan
