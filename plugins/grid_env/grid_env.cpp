#include "grid_env.hpp"

#include <algorithm>
#include <stdexcept>

#include "qplan/config.hpp"
#include "qplan/data_files.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/local_features.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/normalize.hpp"

namespace qplan::plugins {

namespace {

/// The default rules_file: Table 1 in qplan's data folder (configs/rules/table1.csv).
constexpr const char* kRulesDataFile = "rules/table1.csv";

IntRange readRange(Params& params, const std::string& key, IntRange fallback, int lo, int hi) {
  const auto values = params.getIntList(key, {fallback.min, fallback.max});
  if (values.size() != 2 || values[0] > values[1] || values[0] < lo || values[1] > hi)
    params.fail(key, "expected [min, max] with " + std::to_string(lo) +
                         " <= min <= max <= " + std::to_string(hi));
  return {static_cast<int>(values[0]), static_cast<int>(values[1])};
}

void readSpecialConfig(Params params, SpecialMapConfig& special) {
  special.shapes.clear();
  for (const auto& name : params.getStringList("shapes", {"u_trap", "wall", "mixed"})) {
    if (name == "u_trap") {
      special.shapes.push_back(SpecialShape::UTrap);
    } else if (name == "wall") {
      special.shapes.push_back(SpecialShape::Wall);
    } else if (name == "mixed") {
      special.shapes.push_back(SpecialShape::Mixed);
    } else {
      params.fail("shapes", "unknown shape '" + name + "' (expected u_trap, wall or mixed)");
    }
  }
  if (special.shapes.empty()) params.fail("shapes", "expected at least one shape");
  special.trap_width = readRange(params, "trap_width", special.trap_width, 1, 64);
  special.trap_depth = readRange(params, "trap_depth", special.trap_depth, 1, 64);
  special.wall_length = readRange(params, "wall_length", special.wall_length, 1, 256);
}

}  // namespace

void GridEnv::configure(Params& params, PluginPtr<Sensor> sensor) {
  if (!sensor) throw ConfigError(params.location() + ": grid_env needs a sensor");
  sensor_ = std::move(sensor);
  spec_ = sensor_->spec();

  TaskGeneratorConfig tasks;
  tasks.kind = params.getChoice("generator", {"empty", "sparse", "dense", "special"}, "empty");
  tasks.width = static_cast<int>(params.getIntIn("width", 2, 4096, 21));
  tasks.height = static_cast<int>(params.getIntIn("height", 2, 4096, 21));
  tasks.min_start_goal_distance = params.getDoubleIn("min_start_goal_distance", 1.0, 1e6, 5.0);
  corner_cutting_ = params.getChoice("corner_cutting", {"allow", "forbid"}, "allow") == "allow"
                        ? CornerCutting::Allow
                        : CornerCutting::Forbid;
  tasks.corner_cutting = corner_cutting_;
  tasks.random_start_heading =
      params.getChoice("start_heading", {"toward_goal", "random"}, "toward_goal") == "random";
  if (tasks.kind == "sparse" || tasks.kind == "dense")
    tasks.obstacle_density =
        params.getDoubleIn("obstacle_density", 0.0, 0.9, defaultObstacleDensity(tasks.kind));
  if (tasks.kind == "special") readSpecialConfig(params.child("special", true), tasks.special);
  try {
    generator_ = TaskGenerator(tasks);
  } catch (const ConfigError& e) {
    params.fail("min_start_goal_distance", e.what());
  }
  max_steps_ = static_cast<int>(
      params.getIntIn("max_steps", 1, 100000000, 4 * (tasks.width + tasks.height)));

  Params reward = params.child("reward", true);
  reward_.r_target = reward.getDouble("r_target", reward_.r_target);
  reward_.r_obstacle = reward.getDouble("r_obstacle", reward_.r_obstacle);
  reward_.r_dead_end = reward.getDouble("r_dead_end", reward_.r_obstacle);
  reward_.mu = reward.getDoubleIn("mu", 1e-9, 1e9, reward_.mu);
  reward_.eta = reward.getDoubleIn("eta", 1e-9, 1e9, reward_.eta);
  reward_.length_cost = reward.getDoubleIn("length_cost", 0.0, 1e9, reward_.length_cost);
  reward_.shaping = reward.getChoice("shaping", {"eq8", "potential"}, "eq8") == "eq8"
                        ? ShapingForm::Eq8
                        : ShapingForm::Potential;
  if (reward_.shaping == ShapingForm::Potential) {
    reward_.potential_scale = reward.getDoubleIn("potential_scale", 0.0, 1e9, 1.0);
    reward_.potential_gamma = reward.getDoubleIn("potential_gamma", 0.0, 1.0, 0.95);
  }

  try {
    masks_ = MaskModes::parse(params.getStringList("mask", {"none"}));
  } catch (const std::invalid_argument& e) {
    params.fail("mask", e.what());
  }
  if (masks_.needsReading() && spec_.action_features.size() != 3)
    params.fail("mask",
                "table1 and sensor_rule need a sensor that maps a sector to each action; "
                "this sensor declares none");
  if (masks_.dead_end)
    dead_end_depth_ = static_cast<int>(params.getIntIn("dead_end_lookahead", 1, 8, 3));
  // Default: Table 1 as installed with qplan (qplan/data_files.hpp), recorded
  // in the config as used.
  const bool rules_file_given = params.has("rules_file");
  const std::string rules_file = params.getString("rules_file", tryFindDataFile(kRulesDataFile));
  if (masks_.table1) {
    if (rules_file.empty()) {
      std::string why = "mask table1 needs a rules_file";
      if (!rules_file_given) {
        try {
          findDataFile(kRulesDataFile);
        } catch (const Error& e) {
          why += "; the default is missing: " + std::string(e.what());
        }
      }
      params.fail("rules_file", why);
    }
    try {
      rules_ = RulesTable::load(resolveConfigPath(params, rules_file));
    } catch (const FileFormatError& e) {
      params.fail("rules_file", e.what());
    }
  }
  if (spec_.obstacle_features.empty())
    throw ConfigError(params.location() +
                      ": grid_env's reward needs a sensor with obstacle-distance features");
  sensor_dim_ = spec_.features.dim();
  memory_radius_ = static_cast<int>(params.getIntIn("memory_patch_radius", 0, 8, 0));
  if (memory_radius_ > 0) grid::appendVisitedPatchFeatures(spec_.features, memory_radius_);
  raw_.resize(spec_.features.dim());
  obs_.resize(spec_.features.dim());
}

void GridEnv::markVisited(GridCell cell) {
  if (memory_radius_ == 0) return;
  auto& seen = visited_cells_[static_cast<std::size_t>(cell.y * episode_.map.width() + cell.x)];
  if (!seen) ++visited_cell_count_;
  seen = 1;
}

double GridEnv::obstacleDistance() const {
  double d = spec_.obstacle_range + 1.0;
  for (int i : spec_.obstacle_features)
    if (raw_(i) > 0.0) d = std::min(d, raw_(i));
  return d;
}

std::array<int, 3> GridEnv::actionReadings() const {
  return {static_cast<int>(raw_(spec_.action_features[0])),
          static_cast<int>(raw_(spec_.action_features[1])),
          static_cast<int>(raw_(spec_.action_features[2]))};
}

void GridEnv::sense() {
  sensor_->measure(world_, grid::toWorld(episode_.map, pose_),
                   episode_.map.cellCentre(episode_.goal), raw_.head(sensor_dim_));
  if (memory_radius_ > 0) {
    const auto visited = [this](int x, int y) {
      return episode_.map.inBounds(x, y) &&
             visited_cells_[static_cast<std::size_t>(y * episode_.map.width() + x)] != 0;
    };
    grid::writeVisitedPatch(pose_, memory_radius_, visited, raw_.tail(raw_.size() - sensor_dim_));
  }
  normalizeInto(raw_, spec_.features, obs_);
  mask_ = ActionMask::all(3);
  if (masks_.needsReading()) {
    const auto reading = actionReadings();
    if (masks_.table1) mask_ = mask_ & rules_->allowed(reading);
    if (masks_.sensor_rule) mask_ = mask_ & sensorRuleMask(reading);
  }
  if (masks_.motion_valid) mask_ = mask_ & motionValidMask(episode_.map, pose_, corner_cutting_);
  if (masks_.dead_end)
    mask_ = mask_ &
            deadEndFreeMask(episode_.map, pose_, episode_.goal, corner_cutting_, dead_end_depth_);
}

ResetResult GridEnv::reset(std::uint64_t seed, const ResetOptions& options) {
  GridTask task = generator_.generate(seed);
  episode_.map = std::move(task.map);
  world_.rebind(episode_.map);
  episode_.corner_cutting = corner_cutting_;
  episode_.start = task.start;
  episode_.goal = task.goal;
  episode_.actions.clear();
  episode_.poses.assign(1, task.start);
  episode_.outcome = Outcome::Running;
  pose_ = task.start;
  steps_ = 0;
  running_ = true;
  detect_deadlock_ = options.detect_deadlock;
  const auto cells = static_cast<std::size_t>(episode_.map.width()) * episode_.map.height();
  if (memory_radius_ > 0) {
    visited_cells_.assign(cells, 0);
    visited_cell_count_ = 0;
    markVisited(pose_.cell());
  }
  if (detect_deadlock_) {
    visited_.assign(cells * 8, 0);
    visited_[(pose_.y * episode_.map.width() + pose_.x) * 8 + pose_.heading] = 1;
    if (memory_radius_ > 0) {
      cells_seen_at_pose_.assign(cells * 8, -1);
      cells_seen_at_pose_[(pose_.y * episode_.map.width() + pose_.x) * 8 + pose_.heading] =
          visited_cell_count_;
    }
  }
  sense();
  return {obs_, mask_};
}

StepResult GridEnv::step(int action) {
  if (!running_) throw std::logic_error("grid_env: step() called without a running episode");
  if (action < 0 || action >= 3)
    throw std::out_of_range("grid_env: action " + std::to_string(action) + " is not in {0, 1, 2}");
  StepResult result;
  const GridPose next = grid::kinematicStep(pose_, action);
  episode_.actions.push_back(action);
  episode_.poses.push_back(next);
  ++steps_;

  const double goal_before = raw_(3);
  if (grid::stepCollides(episode_.map, pose_, action, corner_cutting_)) {
    result.reward = reward_.r_obstacle;
    result.terminated = true;
    result.outcome = Outcome::Collision;
  } else {
    const double obstacle_before = obstacleDistance();
    pose_ = next;
    markVisited(pose_.cell());
    sense();
    if (pose_.cell() == episode_.goal) {
      result.reward = reward_.r_target;
      result.terminated = true;
      result.outcome = Outcome::Success;
    } else if (mask_.none()) {
      result.reward = reward_.r_dead_end;
      result.terminated = true;
      result.outcome = Outcome::Deadlock;
    } else {
      result.reward =
          reward_.shaping == ShapingForm::Eq8
              ? shapingReward(reward_, goal_before, raw_(3), obstacle_before, obstacleDistance())
              : potentialShaping(reward_, goal_before, raw_(3));
      if (detect_deadlock_) {
        const auto index = static_cast<std::size_t>((pose_.y * episode_.map.width() + pose_.x) * 8 +
                                                    pose_.heading);
        // A deterministic policy of the pose alone loops forever once a pose
        // repeats. With the memory patch its state is the pose plus the visited
        // cells, which repeat only if no new cell was visited since.
        const bool loop = memory_radius_ > 0 ? cells_seen_at_pose_[index] == visited_cell_count_
                                             : visited_[index] != 0;
        if (loop) {
          result.truncated = true;
          result.outcome = Outcome::Deadlock;
        }
        visited_[index] = 1;
        if (memory_radius_ > 0) cells_seen_at_pose_[index] = visited_cell_count_;
      }
      if (result.outcome == Outcome::Running && steps_ >= max_steps_) {
        result.truncated = true;
        result.outcome = Outcome::Truncated;
      }
    }
  }
  if (result.outcome != Outcome::Collision)
    result.reward -= reward_.length_cost * grid::stepLength(next.heading);
  if (reward_.shaping == ShapingForm::Potential && result.terminated)
    result.reward += potentialShaping(reward_, goal_before, -1.0);
  result.observation = obs_;
  result.mask = mask_;
  if (result.terminated || result.truncated) {
    running_ = false;
    episode_.outcome = result.outcome;
  }
  return result;
}

}  // namespace qplan::plugins
