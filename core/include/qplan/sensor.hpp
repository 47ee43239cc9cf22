#pragma once
#include <Eigen/Core>

#include <string>
#include <vector>

#include "qplan/params.hpp"
#include "qplan/plugin.hpp"
#include "qplan/types.hpp"
#include "qplan/world.hpp"

namespace qplan {

/// What a sensor returns and how its features may be used.
struct SensorSpec {
  /// Raw feature bounds, for normalisation (paper eq. 4).
  BoxSpace features;
  /// Indices of obstacle-distance features, in steps, where 0 means "nothing
  /// within range" (notes §2). Used by the reward's d term.
  std::vector<int> obstacle_features;
  /// Range of those features in steps; "nothing" counts as range + 1 in the reward.
  double obstacle_range = 0.0;
  /// For action a, the feature whose reading 1 means a's target is blocked
  /// (Table 1's columns). Empty when the sensor cannot say; masks that need it
  /// then refuse to configure.
  std::vector<int> action_features;
};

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
