#include "qplan/bench/bench_config.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include <ompl/util/RandomNumbers.h>

#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/unknown_obstacles.hpp"
#include "qplan/config.hpp"
#include "qplan/file_io.hpp"
#include "qplan/grid/grid_episode.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "qplan/maps/drawn_tasks.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/runtime/components.hpp"
#include "qplan/runtime/output_names.hpp"
#include "qplan/runtime/run_folder.hpp"
#include "qplan/runtime/task_seeds.hpp"

namespace fs = std::filesystem;

namespace qplan::bench {

namespace {

bool threeActionDrivable(const GridMap& map, GridCell start, GridCell goal) {
  const GridPose pose{start.x, start.y, grid::headingToward(start, goal)};
  return grid::motionModelMinSteps(map, pose, goal, CornerCutting::Forbid).has_value();
}

/// A task of a map task set (scenario rows and drawn tasks alike); the
/// optimal length is given in cells and stored in map units.
BenchTask mapTask(const std::shared_ptr<const GridMap>& map, const std::string& map_path,
                  GridCell start, GridCell goal, double optimal_cells) {
  BenchTask t;
  t.map = map;
  t.map_name = fs::path(map_path).filename().string();
  t.start = start;
  t.goal = goal;
  t.optimal = optimal_cells * map->resolution();
  t.drivable = threeActionDrivable(*map, t.start, t.goal);
  return t;
}

std::string shortNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// `environment: <training config>` + `tasks`: the curriculum's test tasks in
/// order, skipping the few that need corner cutting (the generator checks
/// reachability under its own rule), until `tasks` are kept.
void readGeneratedTasks(Params& s, std::uint32_t seed, TaskSet& set) {
  const std::string env_config = resolveConfigPath(s, s.getString("environment"));
  const auto count = s.getIntIn("tasks", 1, 1000000, 200);
  Params env_root = loadConfigFile(env_config);
  PluginLoader loader;
  auto env = runtime::makeEnvironment(loader, env_root.child("environment"));
  if (!gridEpisodeSource(*env))
    s.fail("environment", "the environment of " + env_config + " is not grid based");
  for (std::uint32_t i = 0; static_cast<std::int64_t>(set.tasks.size()) < count; ++i) {
    if (i >= 10 * count) s.fail("tasks", "too few tasks are feasible without corner cutting");
    env->reset(runtime::taskSeed(runtime::TaskStream::Test, seed, i));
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
/// first kMaxScenarioWarnings, then a count) and leaves the rows out. A .scen
/// pairs with a MovingAI .map only.
void readScenarioTasks(Params& s, const std::string& map_path, TaskSet& set) {
  // A map of another known format is refused by name; any other file is
  // read as a MovingAI map, whose loader says what it expected.
  const auto format = maps::mapFormatByExtension(map_path);
  if (format && *format != maps::MapFormat::MovingAi)
    s.fail("scenario", "a MovingAI .scen is read only with a MovingAI .map; " + map_path +
                           " is a " + maps::toString(*format) +
                           " (only MovingAI maps are read with `scenario`); draw tasks on it "
                           "with `tasks: {count: N, seed: S, min_distance: D}` instead");
  auto map = std::make_shared<const GridMap>(maps::loadMovingAiMap(map_path));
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
    set.tasks.push_back(mapTask(map, map_path, row.start, row.goal, row.optimal_length));
  }
}

/// `map` (any format loadMapFile reads) + `tasks: {count, seed, min_distance}`:
/// maps::drawReachableTasks for the bench's robot radius (drawn_tasks.hpp:
/// uniform start and goal among the cells free for the robot, min_distance in
/// cells between the centres, each pair joined by grid A* without corner
/// cutting). ROS maps' unknown cells count as occupied. Fails naming the file
/// and key when the map yields fewer tasks than asked for within the bounded
/// number of draws.
void readDrawnTasks(Params& s, const std::string& map_path, double robot_radius, TaskSet& set) {
  Params spec_params = s.child("tasks");
  maps::TaskDrawSpec spec;
  if (!spec_params.has("count")) spec_params.fail("count", "expected the number of tasks to draw");
  spec.count = spec_params.getIntIn("count", 1, 100000, 1);
  spec.seed = static_cast<std::uint64_t>(spec_params.getIntIn("seed", 0, 0x7FFFFFFF, 0));
  spec.min_distance = spec_params.getDoubleIn("min_distance", 0.0, 1e6, 0.0);
  spec.robot_radius = robot_radius;
  spec_params.rejectUnusedKeys("task set '" + set.name + "' tasks");
  auto map = std::make_shared<const GridMap>(maps::loadMapFile(map_path));
  const maps::TaskDraw draw = maps::drawReachableTasks(*map, spec);
  if (static_cast<std::int64_t>(draw.tasks.size()) < spec.count)
    s.fail("tasks", map_path + ": drew " + std::to_string(draw.tasks.size()) + " of " +
                        std::to_string(spec.count) + " tasks in " + std::to_string(draw.draws) +
                        " candidate pairs (the limit is " + std::to_string(draw.max_draws) + "; " +
                        std::to_string(draw.free_cells) + " cells are free for robot_radius " +
                        shortNumber(robot_radius) +
                        "): too few pairs of connected free cells at least min_distance " +
                        shortNumber(spec.min_distance) +
                        " cells apart; lower count or min_distance");
  for (const maps::DrawnTask& d : draw.tasks) {
    set.tasks.push_back(mapTask(map, map_path, d.start, d.goal, d.optimal_cells));
  }
}

/// `new_obstacles: {count, placement, max_detour, seed}`: each task's true
/// world (bridge::placeNewObstacles), seeded by `seed` and the task's index.
/// Tasks where fewer than `count` cells could be placed keep the ones placed
/// (summary.json counts them). A task whose placement reaches its bound of
/// searches (unknown_obstacles.hpp, "Cost") is a ConfigError at `count`.
void addNewObstacles(Params& s, TaskSet& set) {
  Params n = s.child("new_obstacles");
  bridge::NewObstacleSettings settings;
  settings.count =
      static_cast<int>(n.getIntIn("count", 1, bridge::kMaxNewObstacles, settings.count));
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
    if (world.search_limit_reached)
      n.fail("count",
             "task " + std::to_string(i) + " (" + t.map_name + "): placed " +
                 std::to_string(world.added.size()) + " of " + std::to_string(settings.count) +
                 " cells before the bound of " + std::to_string(world.max_searches) +
                 " shortest-path searches for a map of its size (a drawn cell the current "
                 "optimal path needs costs one; the bound is " +
                 std::to_string(bridge::kPlacementSearchCells) + " / map cells); lower count" +
                 (settings.placement == bridge::NewObstacleSettings::Placement::OnPath
                      ? ", or use placement: random"
                      : ""));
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

std::vector<TaskSet> readTaskSets(Params root, std::uint32_t seed, double robot_radius,
                                  const std::vector<bridge::PlannerEntry>& planners) {
  Params sets = root.child("task_sets");
  if (sets.keys().empty()) sets.fail("task_sets", "expected at least one task set");
  // Names first: they become file names (<set>.log, CSV fields, sweep job ids).
  for (const std::string& name : sets.keys())
    runtime::requireOutputName(sets, name, name, "a task set name");
  std::vector<TaskSet> out;
  for (const std::string& name : sets.keys()) {
    Params s = sets.child(name);
    TaskSet set;
    set.name = name;
    if (s.has("environment")) {
      readGeneratedTasks(s, seed, set);
    } else if (s.has("map")) {
      const std::string map_path = resolveConfigPath(s, s.getString("map"));
      if (s.has("scenario"))
        readScenarioTasks(s, map_path, set);
      else if (s.has("tasks"))
        readDrawnTasks(s, map_path, robot_radius, set);
      else
        s.fail("map",
               "a map task set needs `scenario` (a MovingAI .scen for a MovingAI .map) or "
               "`tasks: {count: N, seed: S, min_distance: D}` (tasks drawn on any map)");
    } else {
      s.fail("environment",
             "a task set needs `environment` (a training config), `map` + `scenario` or `map` + "
             "`tasks: {count, seed, min_distance}`");
    }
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
    runtime::requireOutputName(planners, name, name, "a planner name (a CSV field and a job id)");
  for (const std::string& name : planners.keys())
    out.push_back(registry.read(name, planners.child(name), default_time, default_simplify));
  return out;
}

}  // namespace

namespace {

std::string namesOf(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// --task-set / --planner / --shard on a fully read config.
void applySelection(BenchConfig& c, const BenchSelection& sel) {
  const auto require_known = [](const std::vector<std::string>& wanted,
                                const std::vector<std::string>& known, const char* option,
                                const char* what) {
    for (const auto& w : wanted)
      if (std::find(known.begin(), known.end(), w) == known.end())
        throw ConfigError(std::string(option) + " " + w + ": no " + what + " of that name; the " +
                          what + "s are: " + namesOf(known));
  };
  std::vector<std::string> set_names, planner_names;
  for (const auto& s : c.task_sets) set_names.push_back(s.name);
  for (const auto& p : c.planners) planner_names.push_back(p.name);
  require_known(sel.task_sets, set_names, "--task-set", "task set");
  require_known(sel.planners, planner_names, "--planner", "planner");
  const auto chosen = [](const std::vector<std::string>& wanted, const std::string& name) {
    return wanted.empty() || std::find(wanted.begin(), wanted.end(), name) != wanted.end();
  };
  // Planners: the unselected ones go, and the indices are renumbered.
  std::vector<long> new_index(c.planners.size(), -1);
  std::vector<bridge::PlannerEntry> planners;
  for (std::size_t i = 0; i < c.planners.size(); ++i)
    if (chosen(sel.planners, c.planners[i].name)) {
      new_index[i] = static_cast<long>(planners.size());
      planners.push_back(std::move(c.planners[i]));
    }
  c.planners = std::move(planners);
  std::vector<TaskSet> sets;
  std::size_t k = 0;  // the task counter of the shard split
  for (TaskSet& set : c.task_sets) {
    if (!chosen(sel.task_sets, set.name)) continue;
    std::vector<std::size_t> kept;
    for (const std::size_t pi : set.planners)
      if (new_index[pi] >= 0) kept.push_back(static_cast<std::size_t>(new_index[pi]));
    if (kept.empty()) continue;  // none of its planners is selected
    set.planners = std::move(kept);
    BenchConfig::PlannedTaskSet planned;
    planned.set.name = set.name;
    for (const std::size_t pi : set.planners)
      planned.set.planners.push_back(
          {c.planners[pi].name, c.planners[pi].type, c.planners[pi].time_limit});
    planned.set.has_new_obstacles = set.tasks.front().true_map != nullptr;
    planned.tasks = set.tasks.size();
    c.plan.push_back(std::move(planned));
    std::vector<BenchTask> tasks;
    for (BenchTask& t : set.tasks)
      if (k++ % static_cast<std::size_t>(sel.shards) == static_cast<std::size_t>(sel.shard))
        tasks.push_back(std::move(t));
    set.tasks = std::move(tasks);
    if (!set.tasks.empty()) sets.push_back(std::move(set));
  }
  if (k == 0)
    throw ConfigError(c.path + ": --task-set and --planner select no run (no selected task set " +
                      "runs a selected planner)");
  c.task_sets = std::move(sets);
  c.selection = sel;
}

/// The tasks and the learned planners' files, before any selection.
std::string inputsHash(const BenchConfig& c) {
  std::string text;
  std::map<const GridMap*, std::string> map_hashes;
  const auto map_hash = [&](const GridMap& m) {
    auto it = map_hashes.find(&m);
    if (it != map_hashes.end()) return it->second;
    std::string rows;
    for (const auto& r : m.toRows()) rows += r + "\n";
    return map_hashes[&m] = runtime::hashText(rows + std::to_string(m.resolution()) + " " +
                                              std::to_string(m.origin().x()) + " " +
                                              std::to_string(m.origin().y()));
  };
  for (const auto& set : c.task_sets) {
    text += "set " + set.name + "\n";
    for (const auto& t : set.tasks) {
      text += std::to_string(t.index) + " " + map_hash(*t.map) + " " + std::to_string(t.start.x) +
              "," + std::to_string(t.start.y) + " " + std::to_string(t.goal.x) + "," +
              std::to_string(t.goal.y) + (t.true_map ? " " + map_hash(*t.true_map) : "") + "\n";
    }
  }
  for (const auto& p : c.planners) {
    if (!p.policy) continue;
    text += "policy " + p.name + " " + toYaml(p.policy->policySection()) +
            toYaml(p.policy->environmentSection()) + " weights " +
            runtime::hashText(readInputFile(p.policy->weightsPath(), "weights file",
                                            InputKind::DataFile, kMaxDataFileBytes)) +
            "\n";
  }
  return runtime::hashText(text);
}

/// The config as written (after --set) and the selection.
std::string hashOf(const Params& root, const BenchSelection& selection) {
  std::string text = toYaml(root) + "--- selection\ntask_sets: [" + namesOf(selection.task_sets) +
                     "]\nplanners: [" + namesOf(selection.planners) + "]\n";
  if (selection.shards > 1)
    text +=
        "shard: " + std::to_string(selection.shard) + "/" + std::to_string(selection.shards) + "\n";
  return runtime::hashText(text);
}

}  // namespace

BenchConfig readBenchConfig(const std::string& config_path,
                            const std::vector<std::string>& overrides,
                            const BenchSelection& selection, OmplSeeding seeding) {
  Params root = loadConfigFile(config_path);
  for (const auto& o : overrides) root.applyOverride(o);
  BenchConfig c;
  c.path = config_path;
  c.config_hash = hashOf(root, selection);
  c.seed = static_cast<std::uint32_t>(root.getIntIn("seed", 0, 0xFFFFFF, 0));
  c.robot_radius = root.getDoubleIn("robot_radius", 0.0, bridge::kMaxRobotRadiusCells,
                                    bridge::kDefaultRobotRadiusCells);
  const double default_time =
      root.getDoubleIn("time_limit", 1e-3, 3600.0, kDefaultPlannerTimeLimit);
  c.max_memory_mb = root.getDoubleIn("max_memory_mb", 64.0, 1e6, 4096.0);
  c.simplify_time = root.getDoubleIn("simplify_time", 0.0, 60.0, kDefaultPlannerSimplifyTime);
  c.progress_every = root.getDoubleIn("progress_every", 0.1, 86400.0, 10.0);
  // OMPL's global sampler seed, before the first OMPL planner (the parameter
  // checks build some) draws from it.
  if (seeding == OmplSeeding::BeforePlanners) ompl::RNG::setSeed(c.seed + 1);
  c.planners = readPlanners(root, default_time, c.simplify_time);
  c.task_sets = readTaskSets(root, c.seed, c.robot_radius, c.planners);
  root.rejectUnusedKeys("bench config");
  for (auto& set : c.task_sets)
    for (std::size_t i = 0; i < set.tasks.size(); ++i) set.tasks[i].index = i;
  // What the YAML points to goes into the hash too: every task (map, start,
  // goal, unknown obstacles) and every learned planner's config and weights,
  // so that an edited map, scenario, environment config or weights file is
  // another run (`qplan sweep` never skips it; `qplan merge` never mixes it).
  c.inputs_hash = inputsHash(c);
  c.config_hash = runtime::hashText(c.config_hash + c.inputs_hash);
  applySelection(c, selection);
  // The largest limit of the planners that run (Benchmark's own limit).
  for (const auto& p : c.planners) c.max_time_limit = std::max(c.max_time_limit, p.time_limit);
  return c;
}

}  // namespace qplan::bench
