#pragma once
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "qplan/params.hpp"
#include "qplan/plugin.hpp"
#include "qplan/sensor.hpp"
#include "qplan/types.hpp"

namespace qplan {

struct ResetOptions {
  /// End the episode with Outcome::Deadlock when a pose repeats. Only meaningful
  /// for a deterministic (greedy) policy, which would then loop for ever.
  bool detect_deadlock = false;
};

struct ResetResult {
  Eigen::VectorXd observation;  // normalised
  ActionMask mask;              // legal actions in the first state
};

/// Gymnasium-shaped step result. `terminated` is a true end of the MDP
/// (success, collision, dead end): no bootstrapping. `truncated` is a time
/// limit or evaluation cut: the state still has a value.
struct StepResult {
  Eigen::VectorXd observation;
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  Outcome outcome = Outcome::Running;
  ActionMask mask;  // legal actions in the new state
};

/// Recorded episode on a grid, for dumps, optimal-path yardsticks and pictures.
struct GridEpisode {
  GridMap map;
  CornerCutting corner_cutting = CornerCutting::Allow;
  GridPose start;
  GridCell goal;
  std::vector<int> actions;
  std::vector<GridPose> poses;  // start included; poses.size() == actions.size() + 1
  Outcome outcome = Outcome::Running;
};

struct EnvironmentCapabilities {
  bool grid_based = false;  // gridEpisode() returns non-null
  bool supports_deadlock = false;
};

/// A task world for one robot. Not thread safe: one instance per thread.
class Environment : public PluginBase {
 public:
  static constexpr const char* kKind = "environment";
  ~Environment() override;

  /// The environment takes ownership of the sensor that produces its
  /// observations. Throws ConfigError on a bad parameter.
  virtual void configure(Params& params, PluginPtr<Sensor> sensor) = 0;
  virtual BoxSpace observationSpace() const = 0;
  virtual DiscreteSpace actionSpace() const = 0;
  /// Starts a new episode whose task is a pure function of `seed`.
  virtual ResetResult reset(std::uint64_t seed, const ResetOptions& options = {}) = 0;
  /// Precondition: an episode is running and `action` is in the action space.
  /// An action outside the current mask is still executed (and may collide).
  virtual StepResult step(int action) = 0;

  virtual EnvironmentCapabilities capabilities() const { return {}; }
  /// The current episode on a grid, or nullptr for non-grid environments.
  virtual const GridEpisode* gridEpisode() const { return nullptr; }
};

}  // namespace qplan
