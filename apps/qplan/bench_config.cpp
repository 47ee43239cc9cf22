#include "bench_config.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "qplan/bridge/unknown_obstacles.hpp"
#include "qplan/config.hpp"
#include "qplan/grid/grid_episode.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/runtime/components.hpp"
#include "qplan/task_seeds.hpp"

namespace fs = std::filesystem;

namespace qplan::app {

namespace {

bool threeActionDrivable(const GridMap& map, GridCell start, GridCell goal) {
  const GridPose pose{start.x, start.y, grid::headingToward(start, goal)};
  return grid::motionModelMinSteps(map, pose, goal, CornerCutting::Forbid).has_value();
}

/// `environment: <training config>` + `tasks`: the curriculum's test tasks in
/// order, skipping the few that need corner cutting (the generator checks
/// reachability under its own rule), until `tasks` are kept.
void readGeneratedTasks(Params& s, std::uint32_t seed, TaskSet& set) {
  const std::string env_config = resolveConfigPath(s, s.getString("environment"));
  const auto count = s.getIntIn("tasks", 1, 1000000, 200);
  Params env_root = loadConfigFile(env_config);
  PluginLoader loader;
  auto env = makeEnvironment(loader, env_root.child("environment"));
  if (!gridEpisodeSource(*env))
    s.fail("environment", "the environment of " + env_config + " is not grid based");
  for (std::uint32_t i = 0; static_cast<std::int64_t>(set.tasks.size()) < count; ++i) {
    if (i >= 10 * count) s.fail("tasks", "too few tasks are feasible without corner cutting");
    env->reset(taskSeed(TaskStream::Test, seed, i));
    const GridEpisode& e = gridEpisodeSource(*env)->gridEpisode();
    BenchTask t;
    t.map = std::make_shared<const GridMap>(e.map);
    t.map_name = set.name + "#" + std::to_string(i);
    t.start = e.start.cell();
    t.goal = e.goal;
    const auto optimal = maps::octileShortestPath(e.map, t.start, t.goal);
    if (!optimal) continue;  // reachable under the motion model, not without corner cutting
    t.optimal = *optimal * e.map.resolution();
    t.drivable = threeActionDrivable(e.map, t.start, t.goal);
    set.tasks.push_back(std::move(t));
  }
}

/// `map` + `scenario` (+ `rows`, 0 = all): MovingAI scenario rows, each
/// checked against the map. `scenario_check: error` (default) stops at a row
/// whose optimal length is wrong; `warn` prints one line per such row (the
/// first kMaxScenarioWarnings, then a count) and leaves the rows out.
void readScenarioTasks(Params& s, TaskSet& set) {
  const std::string map_path = resolveConfigPath(s, s.getString("map"));
  auto map = std::make_shared<const GridMap>(maps::loadMovingAiMap(map_path));
  if (!s.has("scenario")) s.fail("scenario", "a map task set needs a MovingAI .scen file");
  const std::string scenario_path = resolveConfigPath(s, s.getString("scenario"));
  const auto check = s.getChoice("scenario_check", {"error", "warn"}, "error") == "warn"
                         ? maps::ScenarioCheck::Warn
                         : maps::ScenarioCheck::Error;
  std::vector<std::string> warnings;
  const auto rows = maps::loadMovingAiScenario(scenario_path, *map, check, &warnings);
  constexpr std::size_t kMaxScenarioWarnings = 20;
  for (std::size_t i = 0; i < warnings.size() && i < kMaxScenarioWarnings; ++i)
    std::fprintf(stderr, "qplan bench: warning: %s (row skipped)\n", warnings[i].c_str());
  if (warnings.size() > kMaxScenarioWarnings)
    std::fprintf(stderr, "qplan bench: warning: %s: %zu more rows skipped for the same reasons\n",
                 scenario_path.c_str(), warnings.size() - kMaxScenarioWarnings);
  const auto limit = s.getIntIn("rows", 0, 1000000, 0);
  for (const auto& row : rows) {
    if (limit > 0 && static_cast<std::int64_t>(set.tasks.size()) >= limit) break;
    BenchTask t;
    t.map = map;
    t.map_name = fs::path(map_path).filename().string();
    t.start = row.start;
    t.goal = row.goal;
    t.optimal = row.optimal_length * map->resolution();
    t.drivable = threeActionDrivable(*map, t.start, t.goal);
    set.tasks.push_back(std::move(t));
  }
}

/// `new_obstacles: {count, placement, max_detour, seed}`: each task's true
/// world (bridge::placeNewObstacles), seeded by `seed` and the task's index.
/// Tasks where fewer than `count` cells could be placed keep the ones placed
/// (summary.json counts them).
void addNewObstacles(Params& s, TaskSet& set) {
  Params n = s.child("new_obstacles");
  bridge::NewObstacleSettings settings;
  settings.count = static_cast<int>(n.getIntIn("count", 1, 10000, settings.count));
  settings.placement = n.getChoice("placement", {"on_path", "random"}, "on_path") == "random"
                           ? bridge::NewObstacleSettings::Placement::Random
                           : bridge::NewObstacleSettings::Placement::OnPath;
  if (n.has("max_detour") && n.getString("max_detour") == "none")
    settings.max_detour_cells.reset();
  else
    settings.max_detour_cells = n.getDoubleIn("max_detour", 0.0, 1e6, *settings.max_detour_cells);
  const auto seed = static_cast<std::uint64_t>(n.getIntIn("seed", 0, 0xFFFFFFFF, 0));
  n.rejectUnusedKeys("new_obstacles of task set '" + set.name + "'");
  for (std::size_t i = 0; i < set.tasks.size(); ++i) {
    BenchTask& t = set.tasks[i];
    settings.seed = (seed << 32) | i;
    bridge::TrueWorld world = bridge::placeNewObstacles(*t.map, t.start, t.goal, settings);
    t.new_obstacles = std::move(world.added);
    t.optimal = world.optimal_cells * t.map->resolution();
    t.drivable = threeActionDrivable(world.map, t.start, t.goal);
    t.true_map = std::make_shared<const GridMap>(std::move(world.map));
  }
}

/// `planners: [names]`: the planners of this set, by name, in file order.
std::vector<std::size_t> readSetPlanners(Params& s, const std::vector<bridge::PlannerEntry>& all) {
  std::vector<std::size_t> out;
  if (!s.has("planners")) {
    for (std::size_t i = 0; i < all.size(); ++i) out.push_back(i);
    return out;
  }
  const auto names = s.getStringList("planners", {});
  if (names.empty()) s.fail("planners", "expected at least one planner name");
  for (std::size_t i = 0; i < all.size(); ++i)
    if (std::find(names.begin(), names.end(), all[i].name) != names.end()) out.push_back(i);
  for (const auto& name : names) {
    const bool known = std::any_of(all.begin(), all.end(),
                                   [&](const bridge::PlannerEntry& e) { return e.name == name; });
    if (!known) s.fail("planners", "no planner named '" + name + "' in `planners`");
  }
  if (out.size() != names.size()) s.fail("planners", "a planner is named twice");
  return out;
}

std::vector<TaskSet> readTaskSets(Params root, std::uint32_t seed,
                                  const std::vector<bridge::PlannerEntry>& planners) {
  Params sets = root.child("task_sets");
  if (sets.keys().empty()) sets.fail("task_sets", "expected at least one task set");
  std::vector<TaskSet> out;
  for (const std::string& name : sets.keys()) {
    Params s = sets.child(name);
    TaskSet set;
    set.name = name;
    if (s.has("environment"))
      readGeneratedTasks(s, seed, set);
    else if (s.has("map"))
      readScenarioTasks(s, set);
    else
      s.fail("environment",
             "a task set needs `environment` (a training config) or `map` + `scenario`");
    if (set.tasks.empty()) s.fail("tasks", "no tasks");
    if (s.has("new_obstacles")) addNewObstacles(s, set);
    set.planners = readSetPlanners(s, planners);
    s.rejectUnusedKeys("task set '" + name + "'");
    out.push_back(std::move(set));
  }
  return out;
}

std::vector<bridge::PlannerEntry> readPlanners(Params root, double default_time,
                                               double default_simplify) {
  Params planners = root.child("planners");
  if (planners.keys().empty()) planners.fail("planners", "expected at least one planner");
  const bridge::PlannerRegistry registry;
  std::vector<bridge::PlannerEntry> out;
  for (const std::string& name : planners.keys())
    out.push_back(registry.read(name, planners.child(name), default_time, default_simplify));
  return out;
}

}  // namespace

BenchConfig readBenchConfig(const std::string& config_path,
                            const std::vector<std::string>& overrides) {
  Params root = loadConfigFile(config_path);
  for (const auto& o : overrides) root.applyOverride(o);
  BenchConfig c;
  c.path = config_path;
  c.seed = static_cast<std::uint32_t>(root.getIntIn("seed", 0, 0xFFFFFF, 0));
  c.robot_radius = root.getDoubleIn("robot_radius", 0.0, 0.49, 0.25);
  const double default_time = root.getDoubleIn("time_limit", 1e-3, 3600.0, 1.0);
  c.max_memory_mb = root.getDoubleIn("max_memory_mb", 64.0, 1e6, 4096.0);
  c.simplify_time = root.getDoubleIn("simplify_time", 0.0, 60.0, 0.0);
  c.progress_every = root.getDoubleIn("progress_every", 0.1, 86400.0, 10.0);
  c.planners = readPlanners(root, default_time, c.simplify_time);
  c.task_sets = readTaskSets(root, c.seed, c.planners);
  root.rejectUnusedKeys("bench config");
  for (const auto& p : c.planners) c.max_time_limit = std::max(c.max_time_limit, p.time_limit);
  return c;
}

}  // namespace qplan::app
