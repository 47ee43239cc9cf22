// Does the paper's 5-value state tell apart poses that need different actions?
// Over the test tasks of a map kind, take every pose on one motion-model-optimal
// path, and group the poses by their exact sensor reading. A group whose poses
// share no optimal action is state aliasing: no policy of that state can be
// optimal on all of them. A group whose poses share no *safe* action (one after
// which the goal can still be reached) is worse: any policy of that state
// fails one of those tasks, if it reaches that pose.
//
// With a distance quantum and a bearing quantum (degrees), sector3's goal
// distance and bearing are rounded to them first: how many poses a learner
// that resolves the goal vector only that finely cannot tell apart.
//
// Usage: qplan_probe_aliasing KIND [tasks=1000] [sensor=sector3|ego_patch] [patch_radius=3]
//                             [distance_quantum=0] [bearing_quantum_deg=0]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "ego_patch_sensor.hpp"
#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "qplan/runtime/task_seeds.hpp"
#include "sector_sensor.hpp"
#include "task_generator.hpp"

using namespace qplan;
using namespace qplan::plugins;
using namespace qplan::grid;

namespace {

struct Visit {
  int task;
  GridPose pose;
  unsigned safe;     // bit a: action a keeps the goal reachable
  unsigned optimal;  // bit a: action a starts an optimal path
};

struct Group {
  unsigned safe_common = 7;
  unsigned optimal_common = 7;
  std::vector<Visit> visits;
};

void printCrop(const GridTask& t, const GridPose& p) {
  for (int y = p.y + 4; y >= p.y - 4; --y) {
    std::string row;
    for (int x = p.x - 4; x <= p.x + 4; ++x) {
      char c = t.map.occupied(x, y) ? '@' : '.';
      if (GridCell{x, y} == t.goal) c = 'G';
      if (x == p.x && y == p.y) c = "0123456789"[p.heading];
      row += c;
    }
    std::printf("    %s\n", row.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: %s KIND [tasks=1000] [sensor=sector3|ego_patch] [patch_radius=3]\n",
                 argv[0]);
    return 2;
  }
  const std::string kind = argv[1];
  const int tasks = argc > 2 ? std::atoi(argv[2]) : 1000;
  const std::string sensor_name = argc > 3 ? argv[3] : "sector3";
  const int radius = argc > 4 ? std::atoi(argv[4]) : 3;
  const double distance_quantum = argc > 5 ? std::atof(argv[5]) : 0.0;
  const double bearing_quantum = argc > 6 ? std::atof(argv[6]) * M_PI / 180.0 : 0.0;

  TaskGeneratorConfig config;
  config.kind = kind;
  config.obstacle_density = defaultObstacleDensity(kind);
  if (kind == "special") config.min_start_goal_distance = 10.0;
  TaskGenerator generator(config);

  std::unique_ptr<Sensor> sensor;
  Params sensor_params("sensor");
  if (sensor_name == "ego_patch") {
    sensor_params.set("patch_radius", radius);
    sensor = std::make_unique<EgoPatchSensor>();
  } else {
    sensor = std::make_unique<SectorSensor>();
  }
  sensor->configure(sensor_params);
  Eigen::VectorXd reading(sensor->spec().features.dim());

  std::map<std::vector<long long>, Group> groups;
  std::vector<GridTask> all_tasks;
  long states = 0;
  for (int i = 0; i < tasks; ++i) {
    GridTask task = generator.generate(
        runtime::taskSeed(runtime::TaskStream::Test, 0, static_cast<std::uint32_t>(i)));
    const int w = task.map.width();
    const auto cost = costToGoal(task.map, task.goal, CornerCutting::Allow);
    auto costOf = [&](const GridPose& p) {
      return cost[static_cast<std::size_t>((p.y * w + p.x) * kHeadings + p.heading)];
    };
    GridWorld world(task.map);
    GridPose pose = task.start;
    for (int step = 0; step < 4 * w && pose.cell() != task.goal; ++step) {
      Visit v{i, pose, 0, 0};
      int best = -1;
      for (int a = 0; a < kActions; ++a) {
        if (stepCollides(task.map, pose, a, CornerCutting::Allow)) continue;
        const GridPose next = kinematicStep(pose, a);
        const double rest = next.cell() == task.goal ? 0.0 : costOf(next);
        if (!std::isfinite(rest)) continue;
        v.safe |= 1u << a;
        if (std::fabs(stepLength(next.heading) + rest - costOf(pose)) < 1e-9) {
          v.optimal |= 1u << a;
          if (best < 0) best = a;
        }
      }
      if (best < 0) break;  // cannot happen on a solvable task
      sensor->measure(world, toWorld(task.map, pose), task.map.cellCentre(task.goal), reading);
      // sector3 and ego_patch both start with d1 d2 d3, goal distance, bearing.
      if (distance_quantum > 0) reading(3) = std::round(reading(3) / distance_quantum);
      if (bearing_quantum > 0) reading(4) = std::round(reading(4) / bearing_quantum);
      std::vector<long long> key(static_cast<std::size_t>(reading.size()));
      for (Eigen::Index k = 0; k < reading.size(); ++k)
        key[static_cast<std::size_t>(k)] = std::llround(reading(k) * 1e6);
      Group& g = groups[key];
      g.safe_common &= v.safe;
      g.optimal_common &= v.optimal;
      g.visits.push_back(v);
      ++states;
      pose = kinematicStep(pose, best);
    }
    all_tasks.push_back(std::move(task));
  }

  long optimal_conflicts = 0, safe_conflicts = 0, aliased_groups = 0;
  std::vector<char> task_hit(static_cast<std::size_t>(tasks), 0);
  const Group* example = nullptr;
  for (const auto& [key, g] : groups) {
    if (g.optimal_common == 0) {
      optimal_conflicts += static_cast<long>(g.visits.size());
      ++aliased_groups;
    }
    if (g.safe_common == 0) {
      safe_conflicts += static_cast<long>(g.visits.size());
      for (const auto& v : g.visits) task_hit[static_cast<std::size_t>(v.task)] = 1;
      if (!example) example = &g;
    }
  }
  long tasks_hit = 0;
  for (char c : task_hit) tasks_hit += c;
  std::printf(
      "%s, %d test tasks, sensor %s%s, goal quanta %.2g cells %.3g deg: %ld on-path states in "
      "%zu distinct readings\n"
      "  states whose reading is shared with a pose needing a different optimal action: %ld "
      "(%.1f%%, %ld readings)\n"
      "  states whose reading is shared with a pose where none of their safe actions is safe: "
      "%ld (%.1f%%), on %ld tasks (%.1f%%)\n",
      kind.c_str(), tasks, sensor_name.c_str(),
      sensor_name == "ego_patch" ? (" r" + std::to_string(radius)).c_str() : "", distance_quantum,
      bearing_quantum * 180.0 / M_PI, states, groups.size(), optimal_conflicts,
      100.0 * optimal_conflicts / states, aliased_groups, safe_conflicts,
      100.0 * safe_conflicts / states, tasks_hit, 100.0 * tasks_hit / tasks);
  if (example) {
    std::printf(
        "  example: one reading, no action safe for all of its poses "
        "(digit = heading, 0 = east, counter-clockwise; G = goal):\n");
    int shown = 0;
    unsigned seen_safe = 0;
    for (const auto& v : example->visits) {
      if (shown == 2) break;
      if (shown == 1 && (v.safe & seen_safe) != 0) continue;
      std::printf("  task %d pose (%d,%d,h%d): safe actions {%s%s%s}\n", v.task, v.pose.x, v.pose.y,
                  v.pose.heading, v.safe & 1 ? " left" : "", v.safe & 2 ? " forward" : "",
                  v.safe & 4 ? " right" : "");
      printCrop(all_tasks[static_cast<std::size_t>(v.task)], v.pose);
      seen_safe = v.safe;
      ++shown;
    }
  }
  return 0;
}
