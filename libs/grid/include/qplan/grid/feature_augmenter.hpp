#pragma once
// Feature augmenters: observation features that are not sensor readings,
// computed by grid::ObservationModel after the sensor (and the memory patch)
// at every observation, in training (grid_env) and in planning (the OMPL
// bridge) alike. An augmenter is registered once, by name, in the process;
// an environment section then lists it (`augmenters: [name, ...]`) and both
// grid_env and every PolicyPlanner built from that config see its features.
//
// Threading: registration is thread safe; register before configuring the
// environments or planners that use it. An augmenter's write() must be
// deterministic and must not allocate; one instance serves one model.
//
// Lifetime: the registry keeps the factory, and every model keeps the
// augmenters it made, so the code that registers (the application or a
// library it links) must outlive them. A dlopen'ed plugin must not register
// augmenters: its code would be unloaded while the registry still points
// into it. unregisterFeatureAugmenter() removes a name.
#include <Eigen/Core>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "qplan/grid/grid_map.hpp"
#include "qplan/params.hpp"
#include "qplan/types.hpp"

namespace qplan::grid {

class ObservationModel;

/// What an augmenter may read at one observation. Lattice frame as in
/// qplan/grid/motion.hpp; world_pose and goal_point in the world frame.
struct AugmenterInput {
  const GridPose& pose;
  GridCell goal_cell;
  const Pose2D& world_pose;
  const Eigen::Vector2d& goal_point;
  const ObservationModel& model;  // visited cells (with a memory patch), sensor spec
};

class FeatureAugmenter {
 public:
  virtual ~FeatureAugmenter();
  /// Number of features, their raw bounds and unique names (appended to the
  /// model's observation space in this order).
  virtual int dim() const = 0;
  virtual void appendFeatures(BoxSpace& space) const = 0;
  /// Writes dim() raw values, within the declared bounds, into `out`.
  virtual void write(const AugmenterInput& input, Eigen::Ref<Eigen::VectorXd> out) const = 0;
};

/// Builds an augmenter from the environment section; may read its own keys
/// (which count as used) and throw ConfigError naming them.
using FeatureAugmenterFactory = std::function<std::unique_ptr<FeatureAugmenter>(Params&)>;

/// Registers `factory` under `name` for `augmenters: [...]`. Throws
/// std::invalid_argument when the name is taken or empty.
void registerFeatureAugmenter(const std::string& name, FeatureAugmenterFactory factory);
/// Removes `name` from the registry (models already built keep their
/// augmenters). Returns whether it was registered.
bool unregisterFeatureAugmenter(const std::string& name);
/// The registered names, sorted.
std::vector<std::string> featureAugmenterNames();
/// Builds the augmenter `name`; throws ConfigError (naming `environment`'s
/// `augmenters` key and the registered names) when it is unknown.
std::unique_ptr<FeatureAugmenter> makeFeatureAugmenter(const std::string& name,
                                                       Params& environment);

}  // namespace qplan::grid
