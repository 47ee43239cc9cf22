#include "plan_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <nlohmann/json.hpp>

#include "plan_picture.hpp"
#include "plan_rollout.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/planner_registry.hpp"
#include "qplan/bridge/unknown_obstacles.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/maps/drawn_tasks.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/runtime/clip_watch.hpp"
#include "qplan/runtime/output_names.hpp"

namespace fs = std::filesystem;
namespace ob = ompl::base;

namespace qplan::app {

namespace {

constexpr const char* kPathFile = "path.json";
constexpr const char* kPictureFile = "path.png";

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// The cell a --start / --goal names (see plan_command.hpp), or ConfigError.
GridCell cellOf(const PlanPoint& p, const char* option, const PlanOptions& options,
                const GridMap& map, maps::MapFormat format) {
  const std::string given = std::string(option) + " " + number(p.x) + "," + number(p.y);
  GridCell cell;
  if (options.cells) {
    if (p.x != std::floor(p.x) || p.y != std::floor(p.y) || std::abs(p.x) > 1e9 ||
        std::abs(p.y) > 1e9)
      throw ConfigError(given + ": --cells expects integer cell indices");
    const int col = static_cast<int>(p.x), row = static_cast<int>(p.y);
    // Row 0 is the file's top row, except in OMPL's text grid (not flipped).
    cell = format == maps::MapFormat::OmplTextGrid ? GridCell{col, row}
                                                   : GridCell{col, map.height() - 1 - row};
    if (!map.inBounds(cell.x, cell.y))
      throw ConfigError(given + ": off the map: " + options.map_path + " has columns 0.." +
                        std::to_string(map.width() - 1) + " and rows 0.." +
                        std::to_string(map.height() - 1));
  } else {
    cell = map.cellAt({p.x, p.y});
    if (!map.inBounds(cell.x, cell.y)) {
      const Eigen::Vector2d lo = map.origin();
      const Eigen::Vector2d hi = lo + map.resolution() * Eigen::Vector2d(map.width(), map.height());
      throw ConfigError(given + ": off the map: " + options.map_path + " covers x in [" +
                        number(lo.x()) + ", " + number(hi.x()) + ") and y in [" + number(lo.y()) +
                        ", " + number(hi.y()) + ") (world coordinates, map units; --cells for " +
                        "cell indices)");
    }
  }
  return cell;
}

void requireFree(const GridCell& cell, const char* option, const PlanOptions& options,
                 const GridMap& free_map, const GridMap& map) {
  if (!free_map.occupied(cell)) return;
  const Eigen::Vector2d c = map.cellCentre(cell);
  throw ConfigError(std::string(option) + ": cell (" + std::to_string(cell.x) + ", " +
                    std::to_string(cell.y) + ") (centre " + number(c.x()) + ", " + number(c.y()) +
                    ") of " + options.map_path + " is " +
                    (map.occupied(cell) ? "occupied" : "too close to an obstacle") +
                    " for a robot of radius " + number(options.robot_radius) + " cells");
}

/// The planner entry: a named entry of --bench-config, else one built from
/// --planner (and --config / --weights), read by the bench's registry.
bridge::PlannerEntry readEntry(const PlanOptions& options, double* robot_radius) {
  const bridge::PlannerRegistry registry;
  if (!options.bench_config.empty()) {
    Params root = loadConfigFile(options.bench_config);
    if (!options.robot_radius_given)
      *robot_radius =
          root.getDoubleIn("robot_radius", 0.0, bridge::kMaxRobotRadiusCells, options.robot_radius);
    const double default_time = options.time_limit_given
                                    ? options.time_limit
                                    : root.getDoubleIn("time_limit", 1e-3, 3600.0, 1.0);
    Params planners = root.child("planners");
    // The same rule as `qplan bench` reading that file.
    runtime::requireOutputName(planners, options.planner, options.planner,
                               "a planner name (a CSV field and a job id)");
    if (!planners.has(options.planner))
      throw ConfigError(options.bench_config + ": no planner named '" + options.planner +
                        "' under `planners` (it has " + joined(planners.keys()) + ")");
    const double default_simplify = root.getDoubleIn("simplify_time", 0.0, 60.0, 0.0);
    return registry.read(options.planner, planners.child(options.planner), default_time,
                         default_simplify);
  }
  Params section("--planner " + options.planner);
  const auto& ompl_names = bridge::omplGeometricPlannerNames();
  if (std::find(ompl_names.begin(), ompl_names.end(), options.planner) != ompl_names.end()) {
    section.set("type", "ompl");
    section.set("planner", options.planner);
  } else {
    section.set("type", options.planner);  // a registry type (checked by the CLI)
  }
  if (planPlannerNeedsPolicy(options.planner)) {
    section.set("config", options.config);
    section.set("weights", options.weights);
  }
  return registry.read(options.planner, section, options.time_limit);
}

/// Refuses a non-empty --out unless --overwrite and it holds only an earlier
/// plan's outputs (so that --overwrite never removes anyone else's files).
void prepareOutDir(const PlanOptions& options) {
  std::error_code ec;
  if (!fs::exists(options.out_dir, ec)) return;
  if (!fs::is_directory(options.out_dir, ec))
    throw ConfigError("--out " + options.out_dir + ": exists and is not a folder");
  std::vector<std::string> entries, foreign;
  for (const auto& entry : fs::directory_iterator(options.out_dir)) {
    const std::string name = entry.path().filename().string();
    entries.push_back(name);
    const bool ours = name == kPathFile || name == kPictureFile ||
                      name == std::string(kPathFile) + ".partial" ||
                      name == std::string(kPictureFile) + ".partial";
    if (!ours) foreign.push_back(name);
  }
  if (entries.empty()) return;
  std::sort(entries.begin(), entries.end());
  if (!options.overwrite)
    throw ConfigError("--out " + options.out_dir + ": the folder is not empty (it holds " +
                      joined(entries) +
                      "); give --overwrite to replace an earlier plan there, or another --out");
  if (!foreign.empty())
    throw ConfigError("--out " + options.out_dir + ": --overwrite refused: the folder holds " +
                      joined(foreign) + ", which are not `qplan plan` outputs (" + kPathFile +
                      ", " + kPictureFile + "); choose another --out");
}

nlohmann::json pointJson(const Eigen::Vector2d& p) {
  return {p.x(), p.y()};
}

/// The goal of an SE2 query: within `tolerance` of the goal's (x, y), any
/// heading (OMPL's GoalState would also count the yaw difference, which no
/// planner here is asked to reach). Sampled as the goal state itself.
class PlanarGoal : public ob::GoalSampleableRegion {
 public:
  PlanarGoal(const ob::SpaceInformationPtr& si, const ob::State* goal, double tolerance)
      : ob::GoalSampleableRegion(si), goal_(si->getStateSpace(), goal) {
    setThreshold(tolerance);
  }
  double distanceGoal(const ob::State* st) const override {
    const Pose2D a = bridge::stateToPose(bridge::SpaceKind::SE2, st);
    const Pose2D b = bridge::stateToPose(bridge::SpaceKind::SE2, goal_.get());
    return std::hypot(a.x - b.x, a.y - b.y);
  }
  void sampleGoal(ob::State* st) const override { si_->copyState(st, goal_.get()); }
  unsigned int maxSampleCount() const override { return 1; }

 private:
  ob::ScopedState<> goal_;
};

}  // namespace

std::string parsePlanPoint(const std::string& text, bool with_yaw, PlanPoint* out) {
  std::vector<double> values;
  std::size_t at = 0;
  while (true) {
    const std::size_t comma = text.find(',', at);
    const std::string part =
        text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    const auto begin = part.find_first_not_of(" \t");
    const auto end = part.find_last_not_of(" \t");
    const std::string trimmed =
        begin == std::string::npos ? std::string() : part.substr(begin, end - begin + 1);
    char* stop = nullptr;
    const double v = trimmed.empty() ? 0.0 : std::strtod(trimmed.c_str(), &stop);
    if (trimmed.empty() || stop != trimmed.c_str() + trimmed.size())
      return "'" + text + "': expected " + (with_yaw ? "x,y or x,y,yaw" : "x,y") +
             " (numbers separated by commas), found '" + trimmed + "'";
    if (!std::isfinite(v)) return "'" + text + "': '" + trimmed + "' is not a finite number";
    values.push_back(v);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (values.size() < 2 || values.size() > (with_yaw ? 3u : 2u))
    return "'" + text + "': expected " + (with_yaw ? "x,y or x,y,yaw" : "x,y") + ", found " +
           std::to_string(values.size()) + " numbers";
  out->x = values[0];
  out->y = values[1];
  out->has_yaw = values.size() == 3;
  out->yaw = out->has_yaw ? values[2] : 0.0;
  return "";
}

std::vector<std::string> planPlannerNames() {
  std::vector<std::string> names{"grid_astar", "grid_astar_replanning", "policy", "hybrid"};
  for (const auto& n : bridge::omplGeometricPlannerNames()) names.push_back(n);
  return names;
}

bool planPlannerNeedsPolicy(const std::string& name) {
  return name == "policy" || name == "hybrid";
}

/// --new-obstacles: the true world, drawn on the cells free for the robot
/// (map unset without them).
struct TrueWorldOfPlan {
  std::shared_ptr<const GridMap> map;
  std::vector<GridCell> added;
  GridMap free_map;  ///< the true world's cells free for the robot
};

TrueWorldOfPlan trueWorld(const PlanOptions& options, const GridMap& map, const GridMap& free_map,
                          GridCell start, GridCell goal, double robot_radius) {
  TrueWorldOfPlan out{nullptr, {}, free_map};
  if (options.new_obstacles == 0) return out;
  if (!maps::octileShortestPath(free_map, start, goal, CornerCutting::Forbid))
    throw ConfigError("--new-obstacles: the goal is unreachable on " + options.map_path +
                      " itself, so no obstacles can be placed on the way");
  bridge::NewObstacleSettings settings;
  settings.count = options.new_obstacles;
  settings.placement = options.obstacle_placement == "random"
                           ? bridge::NewObstacleSettings::Placement::Random
                           : bridge::NewObstacleSettings::Placement::OnPath;
  if (options.max_detour >= 0.0)
    settings.max_detour_cells = options.max_detour;
  else
    settings.max_detour_cells.reset();
  settings.seed = options.obstacle_seed;
  bridge::TrueWorld world = bridge::placeNewObstacles(free_map, start, goal, settings);
  if (world.search_limit_reached)
    throw ConfigError(
        "--new-obstacles " + std::to_string(options.new_obstacles) + ": placed " +
        std::to_string(world.added.size()) + " on " + options.map_path + " before the bound of " +
        std::to_string(world.max_searches) +
        " shortest-path searches for a map of its size (a drawn cell the current optimal path "
        "needs costs one; the bound is " +
        std::to_string(bridge::kPlacementSearchCells) + " / map cells); ask for fewer" +
        (options.obstacle_placement == "on_path" ? ", or use --obstacle-placement random" : ""));
  GridMap truth = map;
  for (const GridCell& c : world.added) truth.setOccupied(c.x, c.y, true);
  out.added = std::move(world.added);
  out.free_map = maps::robotFreeCells(truth, robot_radius);
  out.map = std::make_shared<const GridMap>(std::move(truth));
  return out;
}

int runPlan(const PlanOptions& options) {
  // Everything is loaded and checked before the first byte is written.
  const maps::MapFormat format = maps::mapFormatOf(options.map_path);
  auto map = std::make_shared<const GridMap>(maps::loadMapFile(options.map_path));
  double robot_radius = options.robot_radius;
  ompl::RNG::setSeed(options.seed + 1);  // before any sampler exists, as qplan bench
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const bridge::PlannerEntry entry = readEntry(options, &robot_radius);
  PlanOptions checked = options;
  checked.robot_radius = robot_radius;
  const GridMap free_map = maps::robotFreeCells(*map, robot_radius);
  const GridCell start = cellOf(options.start, "--start", checked, *map, format);
  const GridCell goal = cellOf(options.goal, "--goal", checked, *map, format);
  requireFree(start, "--start", checked, free_map, *map);
  requireFree(goal, "--goal", checked, free_map, *map);
  prepareOutDir(options);

  const double res = map->resolution();
  const bridge::SpaceKind kind =
      options.start.has_yaw ? bridge::SpaceKind::SE2 : bridge::SpaceKind::R2;
  const auto robot = robot_radius > 0.0 ? bridge::RobotShape::circle(robot_radius * res)
                                        : bridge::RobotShape::point();
  const auto world_of = [robot, kind](const GridMap& grid) {
    return bridge::makeSpaceInformation(grid, robot, kind);
  };
  const TrueWorldOfPlan world = trueWorld(options, *map, free_map, start, goal, robot_radius);
  // The world the planner executes in: the true one when it differs.
  auto si = world_of(world.map ? *world.map : *map);
  const Eigen::Vector2d sc = map->cellCentre(start), gc = map->cellCentre(goal);
  ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
  bridge::poseToState(kind, {sc.x(), sc.y(), options.start.yaw}, s.get());
  bridge::poseToState(kind, {gc.x(), gc.y(), 0.0}, g.get());
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  if (kind == bridge::SpaceKind::SE2) {
    pdef->addStartState(s);
    pdef->setGoal(std::make_shared<PlanarGoal>(si, g.get(), bridge::kGoalToleranceCells * res));
  } else {
    pdef->setStartAndGoalStates(s, g, bridge::kGoalToleranceCells * res);  // as qplan bench
  }
  bridge::PlannerTask task;
  task.map = map;  // what the planner knows
  task.true_map = world.map;
  task.world_of = world_of;
  auto planner = entry.make(si, task);
  planner->setProblemDefinition(pdef);
  planner->setup();
  runtime::ClipWatch clips;  // warns once per feature the learned planner's readings exceeded
  if (const grid::ObservationModel* model = observationModelOf(*planner->inner()))
    clips.watch(model->clippedReadings(), model->observationSpace(),
                "planner '" + entry.name + "'");
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status =
      planner->solve(ob::timedPlannerTerminationCondition(entry.time_limit + 1.0));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  clips.poll();
  const std::vector<Eigen::Vector2d>& path = planner->path();
  const std::string outcome = planner->exact() ? "exact" : path.empty() ? "failed" : "approximate";
  const StopReason stop = stopReasonOf(*planner->inner());
  const auto optimal = maps::octileShortestPath(world.free_map, start, goal, CornerCutting::Forbid);

  // path.json: the bench dump's fields (scripts/verify_bench_paths.py replays
  // it), then the query as given.
  nlohmann::json j;
  j["task_set"] = "plan";
  j["task"] = 0;
  j["planner"] = entry.name;
  j["map"] = (world.map ? *world.map : *map).toRows();  // the world it moved in
  if (world.map) {
    nlohmann::json added = nlohmann::json::array();
    for (const GridCell& c : world.added) added.push_back({c.x, c.y});
    j["new_obstacles"] = std::move(added);  // cells of `map` the planner did not know
  }
  j["resolution"] = res;
  j["origin"] = pointJson(map->origin());
  j["robot_radius"] = robot_radius * res;
  j["start"] = pointJson(sc);
  j["goal"] = pointJson(gc);
  j["goal_tolerance"] = bridge::kGoalToleranceCells * res;
  j["optimal_length"] = optimal ? nlohmann::json(*optimal * res) : nlohmann::json();
  j["success"] = planner->exact();
  nlohmann::json states = nlohmann::json::array();
  for (const auto& q : path) states.push_back(pointJson(q));
  j["path"] = std::move(states);
  j["outcome"] = outcome;
  j["status"] = status.asString();
  if (!stop.code.empty()) j["stop_reason"] = {{"code", stop.code}, {"text", stop.text}};
  if (observationModelOf(*planner->inner()))
    j["clipped_readings"] = nlohmann::json::parse(toJson(clips.counts()));
  j["length"] = planner->pathLength();
  j["time_s"] = seconds;
  j["planner_type"] = entry.type;
  j["time_limit_s"] = entry.time_limit;
  j["seed"] = options.seed;
  j["map_file"] = options.map_path;
  j["map_format"] = maps::toString(format);
  j["map_size_cells"] = {map->width(), map->height()};
  j["coordinates"] = options.cells ? "cells" : "world";
  j["start_given"] = {options.start.x, options.start.y};
  if (options.start.has_yaw) j["start_yaw"] = options.start.yaw;
  j["goal_given"] = {options.goal.x, options.goal.y};
  j["start_cell"] = {start.x, start.y};
  j["goal_cell"] = {goal.x, goal.y};
  j["space"] = kind == bridge::SpaceKind::SE2 ? "SE2" : "R2";
  j["command_line"] = options.command_line;
  const PlanPicture picture = renderPlanPicture(*map, path, sc, gc, world.added);
  j["picture"] = {{"file", kPictureFile},
                  {"width", picture.width},
                  {"height", picture.height},
                  {"pixels_per_cell", planPictureScale(*map)}};

  fs::create_directories(options.out_dir);
  writeFileAtomically((fs::path(options.out_dir) / kPathFile).string(), j.dump(1) + "\n");
  writeFileAtomically((fs::path(options.out_dir) / kPictureFile).string(), picture.png);
  // Why a learned planner stopped short, when it did.
  const std::string why =
      !planner->exact() && !stop.text.empty() ? " (" + stop.text + ")" : std::string();
  std::printf(
      "plan: %s%s, %zu states, length %s map units (optimal %s), %.2f ms; %s on %s; wrote %s\n",
      outcome.c_str(), why.c_str(), path.size(), number(planner->pathLength()).c_str(),
      optimal ? number(*optimal * res).c_str() : "none", 1e3 * seconds, entry.name.c_str(),
      options.map_path.c_str(), options.out_dir.c_str());
  return 0;
}

}  // namespace qplan::app
