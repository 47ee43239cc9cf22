#include "grid_env.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/local_features.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "qplan/memory_budget.hpp"

namespace qplan::plugins {

namespace {

/// What a map costs per cell: the map itself twice while a task is generated,
/// the generator's cell order (4) and solvability bits (1), the deadlock bits
/// (1) and the memory patch's visited cells (1).
constexpr double kBytesPerCell = 9.0;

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

void readRoomsConfig(Params params, RoomsConfig& rooms) {
  rooms.room_size = readRange(params, "room_size", rooms.room_size, 1, 256);
  rooms.door_width = readRange(params, "door_width", rooms.door_width, 1, 256);
  rooms.extra_door_probability =
      params.getDoubleIn("extra_door_probability", 0.0, 1.0, rooms.extra_door_probability);
}

void readMazeConfig(Params params, MazeConfig& maze) {
  maze.corridor_width = readRange(params, "corridor_width", maze.corridor_width, 1, 64);
  maze.loop_probability = params.getDoubleIn("loop_probability", 0.0, 1.0, maze.loop_probability);
}

void readCorridorsConfig(Params params, CorridorsConfig& corridors) {
  corridors.corridor_width = readRange(params, "corridor_width", corridors.corridor_width, 1, 64);
  corridors.corridor_count = readRange(params, "corridor_count", corridors.corridor_count, 1, 1000);
  corridors.corridor_length =
      readRange(params, "corridor_length", corridors.corridor_length, 1, 100000);
}

/// Whether `kind` is generated: the generator itself, or one of mixed's kinds.
bool generates(const TaskGeneratorConfig& tasks, const std::string& kind) {
  return tasks.kind == kind ||
         (tasks.kind == "mixed" && std::find(tasks.mixed_kinds.begin(), tasks.mixed_kinds.end(),
                                             kind) != tasks.mixed_kinds.end());
}

}  // namespace

void GridEnv::configure(Params& params, PluginPtr<Sensor> sensor) {
  optimum_of_seed_.clear();  // tasks and optima belong to the previous configuration
  task_of_seed_.clear();
  task_cache_cells_ = 0;
  if (!sensor) throw ConfigError(params.location() + ": grid_env needs a sensor");

  TaskGeneratorConfig tasks;
  tasks.kind = params.getChoice("generator", mapKinds(), "empty");
  // Turning in place is part of the motion model the tasks are checked with.
  tasks.actions = grid::readActionSet(params);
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
    tasks.obstacle_density = params.getDoubleIn("obstacle_density", 0.0, kMaxObstacleDensity,
                                                defaultObstacleDensity(tasks.kind));
  if (tasks.kind == "mixed") {
    Params mixed = params.child("mixed", true);
    tasks.mixed_kinds = mixed.getStringList("kinds", tasks.mixed_kinds);
    for (const auto& kind : tasks.mixed_kinds)
      if (kind == "mixed" ||
          std::find(mapKinds().begin(), mapKinds().end(), kind) == mapKinds().end())
        mixed.fail("kinds", "unknown map kind '" + kind +
                                "' (expected empty, sparse, dense, special, rooms, maze or "
                                "corridors)");
    if (tasks.mixed_kinds.empty()) mixed.fail("kinds", "expected at least one map kind");
  }
  if (generates(tasks, "special")) readSpecialConfig(params.child("special", true), tasks.special);
  if (generates(tasks, "rooms")) readRoomsConfig(params.child("rooms", true), tasks.rooms);
  if (generates(tasks, "maze")) readMazeConfig(params.child("maze", true), tasks.maze);
  if (generates(tasks, "corridors"))
    readCorridorsConfig(params.child("corridors", true), tasks.corridors);
  try {
    generator_ = TaskGenerator(tasks);
  } catch (const ConfigError& e) {
    params.fail("min_start_goal_distance", e.what());
  }
  requireMemory(params, "width", kBytesPerCell * tasks.width * tasks.height,
                "a " + std::to_string(tasks.width) + "x" + std::to_string(tasks.height) + " map");
  // A config the generator cannot satisfy (obstacles that wall start and goal
  // apart, a special shape that covers them, a distance no free pair has)
  // fails here, naming the key, before anything is written; not at the first
  // reset. The generator is a pure function of the seed, so this probe
  // changes no later task.
  try {
    generator_.generate(0);
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    const std::string key = tasks.kind == "special"                           ? "special"
                            : tasks.kind == "sparse" || tasks.kind == "dense" ? "obstacle_density"
                            : tasks.kind == "empty" ? "min_start_goal_distance"
                                                    : "generator";
    params.fail(key, std::string(e.what()) + "; this generator cannot satisfy the config (lower " +
                         "obstacle_density or min_start_goal_distance, or use a bigger map)");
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

  // What the policy observes — sensor, memory patch, normalisation, masks —
  // is the shared grid::ObservationModel, configured from this same section
  // (the OMPL bridge builds its own from a training config's section).
  observation_.configure(params, std::move(sensor));
  actions_ = observation_.actionSet();
  // Read only with turning in place, so a three-action config as used is unchanged.
  if (actions_ == ActionSet::Paper3PlusSpin) {
    reward_.spin_cost = reward.getDoubleIn("spin_cost", 0.0, 1e9, reward_.spin_cost);
    reward_.revisit_cost = reward.getDoubleIn("revisit_cost", 0.0, 1e9, reward_.revisit_cost);
  }
  // The reward reads the goal distance (both shapings) and the obstacle
  // distance (eq. 8) through the roles the sensor declares, never by position.
  const SensorSpec& spec = observation_.sensorSpec();
  try {
    goal_distance_feature_ =
        requireFeatureRole(spec, feature_role::kGoalDistance, 1, "grid_env's reward")[0];
    if (reward_.shaping == ShapingForm::Eq8)
      obstacle_features_ =
          requireFeatureRole(spec, feature_role::kObstacleDistance, -1, "grid_env's eq. 8 reward");
  } catch (const ConfigError& e) {
    throw ConfigError(params.location() + ": " + e.what());
  }
  obstacle_range_ = spec.obstacle_range;
}

double GridEnv::obstacleDistance() const {
  const Eigen::VectorXd& raw = observation_.raw();
  double d = obstacle_range_ + 1.0;
  for (int i : obstacle_features_)
    if (raw(i) > 0.0) d = std::min(d, raw(i));
  return d;
}

void GridEnv::throwNonFiniteReward(double reward, double goal_before) const {
  const SensorSpec& spec = observation_.sensorSpec();
  const Eigen::VectorXd& raw = observation_.raw();
  const auto feature = [&](int k) {
    std::ostringstream s;
    s << "feature " << k;
    if (static_cast<std::size_t>(k) < spec.features.names.size())
      s << " '" << spec.features.names[static_cast<std::size_t>(k)] << "'";
    return s.str();
  };
  std::ostringstream s;
  s << "grid_env's reward (" << (reward_.shaping == ShapingForm::Eq8 ? "eq. 8" : "potential")
    << " shaping) is " << reward << "; it read the sensor's goal_distance, "
    << feature(goal_distance_feature_) << " = " << goal_before << " before the step and "
    << raw(goal_distance_feature_) << " after";
  for (int k : obstacle_features_) s << ", obstacle_distance " << feature(k) << " = " << raw(k);
  s << " (raw readings). A goal distance of 0 away from the goal divides by zero: check that "
       "each of these features holds what its role says";
  throw NonFiniteError(s.str());
}

void GridEnv::sense() {
  observation_.observe(world_, pose_, grid::toWorld(episode_.map, pose_),
                       episode_.map.cellCentre(episode_.goal), episode_.goal,
                       [this](const GridPose& p, int action) {
                         return !grid::stepCollides(episode_.map, p, action, corner_cutting_);
                       });
}

const GridTask& GridEnv::taskFor(std::uint64_t seed) {
  const auto cached = task_of_seed_.find(seed);
  if (cached != task_of_seed_.end()) return cached->second;
  GridTask task = generator_.generate(seed);
  const std::size_t cells =
      static_cast<std::size_t>(task.map.width()) * static_cast<std::size_t>(task.map.height());
  if (cells > kTaskCacheCells / 8) {  // a big map: kept once, not per seed
    uncached_task_ = std::move(task);
    return uncached_task_;
  }
  if (task_cache_cells_ + cells > kTaskCacheCells) {
    task_of_seed_.clear();
    task_cache_cells_ = 0;
  }
  task_cache_cells_ += cells;
  return task_of_seed_.emplace(seed, std::move(task)).first->second;
}

ResetResult GridEnv::reset(std::uint64_t seed, const ResetOptions& options) {
  const GridTask& task = taskFor(seed);
  episode_seed_ = seed;
  episode_.map = task.map;
  world_.rebind(episode_.map);
  episode_.corner_cutting = corner_cutting_;
  episode_.action_set = actions_;
  episode_.start = task.start;
  episode_.goal = task.goal;
  episode_.actions.clear();
  episode_.poses.assign(1, task.start);
  episode_.outcome = Outcome::Running;
  pose_ = task.start;
  steps_ = 0;
  running_ = true;
  detect_deadlock_ = options.detect_deadlock;
  observation_.resetEpisode(episode_.map.width(), episode_.map.height());
  observation_.markVisited(pose_.cell());
  if (detect_deadlock_) {
    loops_.clear();
    loops_.repeats(pose_, observation_.visitedCellCount());
  }
  sense();
  return {observation_.observation(), observation_.mask()};
}

StepResult GridEnv::step(int action) {
  if (!running_) throw std::logic_error("grid_env: step() called without a running episode");
  const int action_count = grid::actionCount(actions_);
  if (action < 0 || action >= action_count)
    throw std::out_of_range("grid_env: action " + std::to_string(action) + " is not in 0.." +
                            std::to_string(action_count - 1));
  StepResult result;
  const GridPose next = grid::kinematicStep(pose_, action);
  episode_.actions.push_back(action);
  episode_.poses.push_back(next);
  ++steps_;

  const double goal_before = observation_.raw()(goal_distance_feature_);
  bool revisit = false;
  if (grid::stepCollides(episode_.map, pose_, action, corner_cutting_)) {
    result.reward = reward_.r_obstacle;
    result.terminated = true;
    result.outcome = Outcome::Collision;
  } else {
    const double obstacle_before = obstacleDistance();
    // Before sense() marks it: was the cell entered visited already?
    revisit =
        reward_.revisit_cost > 0.0 && !grid::isSpin(action) && observation_.visited(next.x, next.y);
    pose_ = next;
    sense();  // marks the new cell visited (memory patch)
    if (pose_.cell() == episode_.goal) {
      result.reward = reward_.r_target;
      result.terminated = true;
      result.outcome = Outcome::Success;
    } else if (observation_.mask().none()) {
      result.reward = reward_.r_dead_end;
      result.terminated = true;
      result.outcome = Outcome::Deadlock;
    } else {
      result.reward =
          reward_.shaping == ShapingForm::Eq8
              ? shapingReward(reward_, goal_before, observation_.raw()(goal_distance_feature_),
                              obstacle_before, obstacleDistance())
              : potentialShaping(reward_, goal_before, observation_.raw()(goal_distance_feature_));
      if (detect_deadlock_ && loops_.repeats(pose_, observation_.visitedCellCount())) {
        result.truncated = true;
        result.outcome = Outcome::Deadlock;
      }
      if (result.outcome == Outcome::Running && steps_ >= max_steps_) {
        result.truncated = true;
        result.outcome = Outcome::Truncated;
      }
    }
  }
  if (result.outcome != Outcome::Collision) {
    if (grid::isSpin(action))
      result.reward -= reward_.spin_cost;
    else
      result.reward -= reward_.length_cost * grid::stepLength(next.heading);
    if (revisit) result.reward -= reward_.revisit_cost;
  }
  if (reward_.shaping == ShapingForm::Potential && result.terminated)
    result.reward += potentialShaping(reward_, goal_before, -1.0);
  if (!std::isfinite(result.reward)) throwNonFiniteReward(result.reward, goal_before);
  result.observation = observation_.observation();
  result.mask = observation_.mask();
  if (result.terminated || result.truncated) {
    running_ = false;
    episode_.outcome = result.outcome;
  }
  return result;
}

EpisodeMetrics GridEnv::episodeMetrics(bool with_optimum) const {
  EpisodeMetrics m;
  m.path_length = grid::pathLength(episode_.poses);
  if (!with_optimum) return m;
  const auto cached = optimum_of_seed_.find(episode_seed_);
  if (cached != optimum_of_seed_.end()) {
    m.optimal_length = cached->second.length;
    m.optimal_steps = cached->second.steps;
    return m;
  }
  if (const auto optimal = search_.optimalLength(episode_.map, episode_.start, episode_.goal,
                                                 episode_.corner_cutting, actions_))
    m.optimal_length = *optimal;
  if (const auto fewest = search_.minSteps(episode_.map, episode_.start, episode_.goal,
                                           episode_.corner_cutting, actions_))
    m.optimal_steps = static_cast<double>(*fewest);
  if (optimum_of_seed_.size() >= kOptimumCacheSize) optimum_of_seed_.clear();
  optimum_of_seed_.emplace(episode_seed_, Optimum{m.optimal_length, m.optimal_steps});
  return m;
}

}  // namespace qplan::plugins
