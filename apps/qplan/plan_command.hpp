#pragma once
// `qplan plan MAP --start x,y[,yaw] --goal x,y --planner NAME --out DIR`: one
// query on a map of any format loadMapFile reads, with any planner `qplan
// bench` runs (bridge::PlannerRegistry), written as DIR/path.json and
// DIR/path.png. The commands, coordinates (world or --cells), outputs and
// every error with its exit code: docs/plan.md.
//
// Units and frames: world coordinates are the map's frame and units (x right,
// y up; metres for a ROS map, cells for MovingAI, PPM and text-grid maps); the
// optional yaw is radians, CCW from +x (SE2; without it R2). The query runs
// between the two cells' centres, as `qplan bench` tasks do.
//
// Errors: malformed flags are usage errors of the CLI parser (exit 64,
// main.cpp); other bad input is a typed exception (ConfigError etc.). Nothing
// is written before the query is solved; both outputs are written atomically
// (file_io.hpp). A query that finds no path is no error: outcome "failed".
#include <cstdint>
#include <string>
#include <vector>

#include "qplan/bridge/ompl_adapters.hpp"

namespace qplan::app {

/// A parsed --start / --goal.
struct PlanPoint {
  double x = 0.0;
  double y = 0.0;
  bool has_yaw = false;
  double yaw = 0.0;  ///< radians
};

/// Parses "x,y", or "x,y,yaw" when `with_yaw`: finite decimal numbers
/// separated by commas (blanks around them allowed). Returns "" on success,
/// else what is wrong (for the CLI parser's message).
std::string parsePlanPoint(const std::string& text, bool with_yaw, PlanPoint* out);

/// --planner names accepted without --bench-config: grid_astar,
/// grid_astar_replanning, policy, hybrid and bridge::omplGeometricPlannerNames().
std::vector<std::string> planPlannerNames();
/// policy and hybrid: they need --config and --weights.
bool planPlannerNeedsPolicy(const std::string& name);

struct PlanOptions {
  std::string map_path;
  PlanPoint start, goal;
  bool cells = false;  ///< --cells: integer cell indices as the file counts them
  std::string planner;
  std::string config, weights;  ///< --config, --weights (policy, hybrid)
  std::string bench_config;     ///< --bench-config: --planner names an entry of its `planners`
  /// Cells (0: a point robot), as qplan bench.
  double robot_radius = bridge::kDefaultRobotRadiusCells;
  bool robot_radius_given = false;
  double time_limit = 1.0;  ///< seconds, unless the bench entry sets its own
  bool time_limit_given = false;
  std::uint32_t seed = 0;  ///< OMPL's sampler seed is seed + 1, as in qplan bench
  std::string out_dir;
  bool overwrite = false;  ///< replace an earlier plan's path.json / path.png in out_dir
  std::string command_line;
  /// --new-obstacles N (0: none): the map is what the planner knows, and it
  /// executes in a true world with N more cells (bridge::placeNewObstacles,
  /// as a bench task set's `new_obstacles`), placed by --obstacle-placement
  /// (on_path|random), --max-detour (cells, or -1: none) and
  /// --obstacle-seed. path.json then holds the true world as `map` and the
  /// added cells as `new_obstacles`; the picture marks them.
  int new_obstacles = 0;
  std::string obstacle_placement = "on_path";
  double max_detour = 4.0;
  std::uint32_t obstacle_seed = 0;
};

/// Runs the query and writes out_dir/path.json and out_dir/path.png; prints
/// one summary line. Returns 0; throws ConfigError, FileFormatError or
/// PluginError on bad input (docs/plan.md, "Errors and exit codes").
int runPlan(const PlanOptions& options);

}  // namespace qplan::app
