#pragma once
// Feature augmenters, the plugin kind `feature_augmenter`: observation
// features that are not sensor readings, computed from the lattice pose, the
// goal and the episode so far. grid::ObservationModel appends them after the
// sensor's (and the memory patch's) features at every observation, in
// training (grid_env) and in planning (the OMPL bridge) alike; an environment
// section lists them (`augmenters: [NAME, {plugin: NAME, ...}]`), and
// loadFeatureAugmenters (qplan/grid/observation_model.hpp) loads them by
// name. docs/plugins.md, "Feature augmenters".
//
// Cross-.so contract: the key functions (destructors) of FeatureAugmenter and
// FeatureAugmenterSource are in libqplan_grid.so, as GridEpisodeSource's, so
// the loader's and the runtime's dynamic_casts work across plugins; a plugin
// implementing either links qplan::grid (shared), never a copy.
#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "qplan/environment.hpp"
#include "qplan/grid/grid_map.hpp"
#include "qplan/params.hpp"
#include "qplan/plugin.hpp"
#include "qplan/sensor.hpp"
#include "qplan/types.hpp"

namespace qplan {
class LibraryHandle;
}  // namespace qplan

namespace qplan::grid {

/// The cells visited so far this episode. They are recorded only with a
/// memory patch (`memory_patch_radius` > 0); without one, none is visited.
class VisitedCells {
 public:
  virtual bool visited(int x, int y) const = 0;

 protected:
  ~VisitedCells() = default;
};

/// What an augmenter may read at one observation. Lattice frame as in
/// qplan/grid/motion.hpp; world_pose and goal_point in the world frame.
struct AugmenterInput {
  const GridPose& pose;
  GridCell goal_cell;
  const Pose2D& world_pose;
  const Eigen::Vector2d& goal_point;
  const SensorSpec& sensor_spec;  // describes the first sensor_spec.features.dim() of `features`
  /// The raw features before this augmenter's: the sensor's, the memory
  /// patch's, the earlier augmenters'.
  Eigen::Ref<const Eigen::VectorXd> features;
  const VisitedCells& visited;
};

/// Contract: configure() once, before anything else. Then features() and
/// write() are const, deterministic and safe to call concurrently: one
/// instance may serve several observation models (LoadedPolicy shares it
/// among its planners). write() does not allocate.
class FeatureAugmenter : public PluginBase {
 public:
  static constexpr const char* kKind = "feature_augmenter";
  ~FeatureAugmenter() override;

  /// `params` is its own entry of `augmenters` (`plugin` already read).
  /// Throws ConfigError on a bad parameter.
  virtual void configure(Params& params) = 0;
  /// Raw bounds (finite, low < high) and unique names of its features,
  /// appended to the observation space in this order.
  virtual BoxSpace features() const = 0;
  /// Writes features().dim() finite raw values within those bounds into
  /// `out` (out.size() == features().dim()).
  virtual void write(const AugmenterInput& input, Eigen::Ref<Eigen::VectorXd> out) const = 0;
};

/// A configured augmenter of an observation model.
struct LoadedFeatureAugmenter {
  std::string name;  // as `augmenters` names it
  std::shared_ptr<const FeatureAugmenter> augmenter;
  /// The plugin file it came from (kept loaded while it is), for provenance
  /// (PluginLoader::libraryInfo); null for an augmenter made in process.
  std::shared_ptr<const LibraryHandle> library;
};
using FeatureAugmenters = std::vector<LoadedFeatureAugmenter>;

/// Side interface of an environment that observes through feature
/// augmenters (grid_env): the ones it loaded, for a run's provenance.
class FeatureAugmenterSource {
 public:
  virtual ~FeatureAugmenterSource();
  /// Valid for the environment's lifetime once it is configured.
  virtual const FeatureAugmenters& featureAugmenters() const = 0;
};

/// The feature augmenters `env` observes through, or nullptr when it has none
/// to report (not a FeatureAugmenterSource).
inline const FeatureAugmenters* featureAugmentersOf(const Environment& env) {
  const auto* source = dynamic_cast<const FeatureAugmenterSource*>(&env);
  return source ? &source->featureAugmenters() : nullptr;
}

}  // namespace qplan::grid
