#include "qplan/grid/observation_model.hpp"

#include <filesystem>
#include <stdexcept>
#include <utility>

#include "qplan/config.hpp"
#include "qplan/data_files.hpp"
#include "qplan/errors.hpp"
#include "qplan/normalize.hpp"

namespace qplan::grid {

namespace {
/// The default rules_file: Table 1 in qplan's data folder (configs/rules/table1.csv).
constexpr const char* kRulesDataFile = "rules/table1.csv";

/// `augmenters` must list exactly `augmenters`, in order.
void requireListedAugmenters(Params& environment, const FeatureAugmenters& augmenters) {
  std::string listed, given;
  bool same = true;
  const std::vector<Params> entries = environment.getMapList("augmenters", "plugin");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    Params entry = entries[i];
    const std::string name = pluginNameOf(entry);
    listed += (listed.empty() ? "" : ", ") + name;
    same = same && i < augmenters.size() && augmenters[i].name == name;
  }
  for (const auto& a : augmenters) given += (given.empty() ? "" : ", ") + a.name;
  if (!same || entries.size() != augmenters.size())
    environment.fail("augmenters",
                     "lists [" + listed + "] but the observation model was given [" + given + "]");
}

/// Appends one augmenter's features to `space`; a declaration whose sizes
/// disagree is a ConfigError naming it.
void appendAugmenterFeatures(const Params& environment, const LoadedFeatureAugmenter& loaded,
                             BoxSpace& space) {
  const BoxSpace features = loaded.augmenter->features();
  if (features.high.size() != features.dim() ||
      static_cast<int>(features.names.size()) != features.dim())
    environment.fail("augmenters", "feature augmenter '" + loaded.name + "' declares " +
                                       std::to_string(features.dim()) + " lower bounds, " +
                                       std::to_string(features.high.size()) + " upper bounds and " +
                                       std::to_string(features.names.size()) + " names");
  const Eigen::Index n = space.dim();
  space.low.conservativeResize(n + features.dim());
  space.high.conservativeResize(n + features.dim());
  space.low.tail(features.dim()) = features.low;
  space.high.tail(features.dim()) = features.high;
  space.names.insert(space.names.end(), features.names.begin(), features.names.end());
}
}  // namespace

const std::vector<std::string>& actionNames() {
  static const std::vector<std::string> names{"turn_left", "forward", "turn_right"};
  return names;
}

const std::vector<std::string>& actionNames(ActionSet set) {
  static const std::vector<std::string> with_spin{"turn_left", "forward", "turn_right", "spin_left",
                                                  "spin_right"};
  return set == ActionSet::Paper3 ? actionNames() : with_spin;
}

ActionSet readActionSet(Params& environment) {
  if (!environment.has("actions")) return ActionSet::Paper3;
  return environment.getChoice("actions", {"paper3", "paper3_plus_spin"}, "paper3") == "paper3"
             ? ActionSet::Paper3
             : ActionSet::Paper3PlusSpin;
}

void ObservationModel::configure(Params& environment, PluginPtr<Sensor> sensor) {
  configure(environment, std::move(sensor), nullptr);
}

void ObservationModel::configure(Params& environment, PluginPtr<Sensor> sensor,
                                 const FeatureAugmenters& augmenters) {
  configure(environment, std::move(sensor), &augmenters);
}

void ObservationModel::configure(Params& environment, PluginPtr<Sensor> sensor,
                                 const FeatureAugmenters* given) {
  if (!sensor) throw ConfigError(environment.location() + ": the observation model needs a sensor");
  SensorSpec spec = sensor->spec();
  MaskModes masks;
  try {
    masks = MaskModes::parse(environment.getStringList("mask", {"none"}));
  } catch (const std::invalid_argument& e) {
    environment.fail("mask", e.what());
  }
  const ActionSet actions = readActionSet(environment);
  if (actions != ActionSet::Paper3 && masks.dead_end)
    environment.fail("mask",
                     "dead_end models the three forward-moving actions; with actions: "
                     "paper3_plus_spin no pose is a dead end (use motion_valid instead)");
  std::vector<int> action_features;
  if (masks.needsReading()) {
    try {
      action_features = requireFeatureRole(spec, feature_role::kBlockedAction, kActions,
                                           "mask table1 or sensor_rule");
    } catch (const ConfigError& e) {
      environment.fail("mask", e.what());
    }
  }
  int dead_end_depth = 3;
  if (masks.dead_end)
    dead_end_depth = static_cast<int>(environment.getIntIn("dead_end_lookahead", 1, 8, 3));
  // Default: Table 1 as installed with qplan (qplan/data_files.hpp), recorded
  // in the config as used.
  // Read (and so recorded in the config as used) only when given or when
  // table1 needs it: an unused default would pin the config to this prefix.
  const bool rules_file_given = environment.has("rules_file");
  const std::string rules_file =
      masks.table1 || rules_file_given
          ? environment.getString("rules_file", tryFindDataFile(kRulesDataFile))
          : std::string();
  std::optional<RulesTable> rules;
  if (masks.table1) {
    if (rules_file.empty()) {
      std::string why = "mask table1 needs a rules_file";
      if (!rules_file_given) {
        try {
          findDataFile(kRulesDataFile);
        } catch (const Error& e) {
          why += "; the default is missing: " + std::string(e.what());
        }
      }
      environment.fail("rules_file", why);
    }
    const std::string rules_path = resolveConfigPath(environment, rules_file);
    // A path to nothing is a config error (exit 2); a table that is there but
    // defective, or not a regular file, is a data-file error (exit 4).
    std::error_code ec;
    if (!std::filesystem::exists(rules_path, ec))
      environment.fail("rules_file", rules_path + ": no such file");
    try {
      rules = RulesTable::load(rules_path);
    } catch (const FileFormatError& e) {
      // Reported at the key that chose the file.
      try {
        environment.fail("rules_file", e.what());
      } catch (const ConfigError& located) {
        throw FileFormatError(located.what());
      }
    }
  }
  const int memory_radius = static_cast<int>(environment.getIntIn("memory_patch_radius", 0, 8, 0));
  // Read after memory_patch_radius, as ever: the config as used keeps its key order.
  if (given) requireListedAugmenters(environment, *given);
  FeatureAugmenters augmenters =
      given ? *given : loadFeatureAugmenters(environment, PluginLoader());

  // Everything read: commit.
  space_ = spec.features;
  if (memory_radius > 0) appendVisitedPatchFeatures(space_, memory_radius);
  std::vector<int> augmenter_dims;
  for (const auto& augmenter : augmenters) {
    const int before = space_.dim();
    appendAugmenterFeatures(environment, augmenter, space_);
    augmenter_dims.push_back(space_.dim() - before);
  }
  sensor_ = std::move(sensor);
  sensor_spec_ = std::move(spec);
  masks_ = masks;
  actions_ = actions;
  rules_ = std::move(rules);
  action_features_ = std::move(action_features);
  dead_end_depth_ = dead_end_depth;
  memory_radius_ = memory_radius;
  augmenters_ = std::move(augmenters);
  augmenter_dims_ = std::move(augmenter_dims);
  raw_.resize(space_.dim());
  obs_.resize(space_.dim());
  clipped_.reset(space_.dim());
  resetEpisode();
}

void ObservationModel::resetEpisode(int width, int height) {
  visited_count_ = 0;
  visited_set_.clear();
  if (memory_radius_ > 0 && width > 0 && height > 0) {
    width_ = width;
    height_ = height;
    visited_table_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  } else {
    width_ = height_ = 0;
    visited_table_.clear();
  }
}

void ObservationModel::markVisited(GridCell cell) {
  if (memory_radius_ == 0) return;
  if (width_ > 0) {
    if (cell.x < 0 || cell.y < 0 || cell.x >= width_ || cell.y >= height_) return;
    auto& seen = visited_table_[static_cast<std::size_t>(cell.y) * width_ + cell.x];
    if (!seen) ++visited_count_;
    seen = 1;
  } else if (visited_set_.tryEmplace(poseKey({cell.x, cell.y, 0}), 1).second) {
    ++visited_count_;
  }
}

bool ObservationModel::visited(int x, int y) const {
  if (width_ > 0)
    return x >= 0 && y >= 0 && x < width_ && y < height_ &&
           visited_table_[static_cast<std::size_t>(y) * width_ + x] != 0;
  return visited_set_.find(poseKey({x, y, 0})) != nullptr;
}

void ObservationModel::senseAndNormalize(const WorldQuery& world, const GridPose& pose,
                                         const Pose2D& world_pose,
                                         const Eigen::Vector2d& goal_point, GridCell goal_cell) {
  const int sensor_dim = sensorDim();
  sensor_->measure(world, world_pose, goal_point, raw_.head(sensor_dim));
  if (memory_radius_ > 0) {
    markVisited(pose.cell());
    writeVisitedPatch(
        pose, memory_radius_, [this](int x, int y) { return visited(x, y); },
        raw_.segment(sensor_dim, visitedPatchSize(memory_radius_)));
  }
  Eigen::Index offset = sensor_dim + (memory_radius_ > 0 ? visitedPatchSize(memory_radius_) : 0);
  for (std::size_t i = 0; i < augmenters_.size(); ++i) {
    const AugmenterInput input{pose,         goal_cell,         world_pose, goal_point,
                               sensor_spec_, raw_.head(offset), *this};
    augmenters_[i].augmenter->write(input, raw_.segment(offset, augmenter_dims_[i]));
    offset += augmenter_dims_[i];
  }
  clipped_.record(raw_, space_, world_pose);
  normalizeInto(raw_, space_, obs_);
  mask_ = ActionMask::all(actionCount());
  if (masks_.needsReading()) {
    const std::array<int, 3> reading{static_cast<int>(raw_(action_features_[0])),
                                     static_cast<int>(raw_(action_features_[1])),
                                     static_cast<int>(raw_(action_features_[2]))};
    // The readings are of the three moving actions' target cells; spins stay allowed.
    ActionMask moves = ActionMask::all(kActions);
    if (masks_.table1) moves = moves & rules_->allowed(reading);
    if (masks_.sensor_rule) moves = moves & sensorRuleMask(reading);
    for (int a = 0; a < kActions; ++a)
      if (!moves.allowed(a)) mask_.set(a, false);
  }
}

}  // namespace qplan::grid
