#include "bench.hpp"

#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <nlohmann/json.hpp>

#include "qplan/bridge/benchmark_log.hpp"
#include "qplan/bridge/grid_astar_planner.hpp"
#include "qplan/bridge/hybrid_planner.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/grid_episode.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/shortest_path.hpp"
#include "qplan/maps/map_files.hpp"
#include "qplan/runtime/components.hpp"
#include "qplan/runtime/episode_dump.hpp"
#include "qplan/runtime/process.hpp"
#include "qplan/stats.hpp"
#include "qplan/task_seeds.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;
namespace fs = std::filesystem;

namespace qplan::app {

namespace {

struct BenchTask {
  std::shared_ptr<const GridMap> map;
  std::string map_name;
  GridCell start, goal;
  double optimal = 0.0;  // octile, no corner cutting, map units
  // The paper's three-action motion model can drive it at all (no corner
  // cutting, from the heading toward the goal): the ceiling of the learned
  // planners, which cannot turn in place.
  bool drivable = false;
};

bool threeActionDrivable(const GridMap& map, GridCell start, GridCell goal) {
  const GridPose pose{start.x, start.y, grid::headingToward(start, goal)};
  return grid::motionModelMinSteps(map, pose, goal, CornerCutting::Forbid).has_value();
}

struct TaskSet {
  std::string name;
  std::vector<BenchTask> tasks;
};

struct PlannerSpec {
  std::string name, type;
  double time_limit = 1.0;
  std::optional<bridge::PolicyPlannerConfig> policy;  // policy and hybrid
  bridge::HybridSettings hybrid;
};

// One planner under the benchmark: the inner planner with its own time
// limit, the collision checks of its solve alone (OMPL's Benchmark checks and
// simplifies the path after the solve, through the same validator), and its
// raw path at full precision.
class BenchPlanner : public ob::Planner {
 public:
  BenchPlanner(const ob::SpaceInformationPtr& si, const std::string& name, ob::PlannerPtr inner,
               double time_limit)
      : ob::Planner(si, name), inner_(std::move(inner)), time_limit_(time_limit) {
    specs_ = inner_->getSpecs();
  }
  void setProblemDefinition(const ob::ProblemDefinitionPtr& pdef) override {
    ob::Planner::setProblemDefinition(pdef);
    inner_->setProblemDefinition(pdef);
  }
  void setup() override {
    ob::Planner::setup();
    inner_->setup();
  }
  void clear() override {
    ob::Planner::clear();
    inner_->clear();
  }
  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    bridge::resetCollisionChecks(*si_);
    status_ = inner_->solve(
        ob::plannerOrTerminationCondition(ptc, ob::timedPlannerTerminationCondition(time_limit_)));
    checks_ = bridge::collisionChecks(*si_);
    path_.clear();
    exact_ = false;
    if (pdef_->hasSolution()) {
      const auto* path = pdef_->getSolutionPath()->as<og::PathGeometric>();
      for (std::size_t i = 0; i < path->getStateCount(); ++i) {
        const Pose2D p = bridge::stateToPose(bridge::SpaceKind::R2, path->getState(i));
        path_.emplace_back(p.x, p.y);
      }
      exact_ = status_ == ob::PlannerStatus::EXACT_SOLUTION && !pdef_->hasApproximateSolution();
    }
    return status_;
  }
  void getPlannerData(ob::PlannerData& data) const override { inner_->getPlannerData(data); }

  bool exact() const { return exact_; }
  std::uint64_t checks() const { return checks_; }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  ob::PlannerStatus status() const { return status_; }
  double pathLength() const {
    double length = 0.0;
    for (std::size_t i = 1; i < path_.size(); ++i) length += (path_[i] - path_[i - 1]).norm();
    return length;
  }

 private:
  ob::PlannerPtr inner_;
  double time_limit_;
  ob::PlannerStatus status_;
  std::uint64_t checks_ = 0;
  bool exact_ = false;
  std::vector<Eigen::Vector2d> path_;
};

ob::PlannerPtr makeOmplPlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "RRTConnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "RRT") return std::make_shared<og::RRT>(si);
  if (name == "RRTstar") return std::make_shared<og::RRTstar>(si);
  if (name == "PRM") return std::make_shared<og::PRM>(si);
  if (name == "PRMstar") return std::make_shared<og::PRMstar>(si);
  if (name == "LazyPRM") return std::make_shared<og::LazyPRM>(si);
  if (name == "BITstar") return std::make_shared<og::BITstar>(si);
  if (name == "KPIECE1") return std::make_shared<og::KPIECE1>(si);
  return nullptr;
}

const char* const kOmplPlanners =
    "RRTConnect, RRT, RRTstar, PRM, PRMstar, LazyPRM, BITstar, KPIECE1";

std::vector<TaskSet> readTaskSets(Params root, std::uint32_t seed) {
  Params sets = root.child("task_sets");
  if (sets.keys().empty()) sets.fail("task_sets", "expected at least one task set");
  std::vector<TaskSet> out;
  for (const std::string& name : sets.keys()) {
    Params s = sets.child(name);
    TaskSet set;
    set.name = name;
    if (s.has("environment")) {
      const std::string env_config = resolveConfigPath(s, s.getString("environment"));
      const auto count = s.getIntIn("tasks", 1, 1000000, 200);
      Params env_root = loadConfigFile(env_config);
      PluginLoader loader;
      auto env = makeEnvironment(loader, env_root.child("environment"));
      if (!gridEpisodeSource(*env))
        s.fail("environment", "the environment of " + env_config + " is not grid based");
      // Test tasks in order, skipping the few that need corner cutting (the
      // generator checks reachability under its own rule), until `tasks`.
      for (std::uint32_t i = 0; static_cast<std::int64_t>(set.tasks.size()) < count; ++i) {
        if (i >= 10 * count) s.fail("tasks", "too few tasks are feasible without corner cutting");
        env->reset(taskSeed(TaskStream::Test, seed, i));
        const GridEpisode& e = gridEpisodeSource(*env)->gridEpisode();
        BenchTask t;
        t.map = std::make_shared<const GridMap>(e.map);
        t.map_name = name + "#" + std::to_string(i);
        t.start = e.start.cell();
        t.goal = e.goal;
        const auto optimal = maps::octileShortestPath(e.map, t.start, t.goal);
        if (!optimal) continue;  // reachable under the motion model, not without corner cutting
        t.optimal = *optimal * e.map.resolution();
        t.drivable = threeActionDrivable(e.map, t.start, t.goal);
        set.tasks.push_back(std::move(t));
      }
    } else if (s.has("map")) {
      const std::string map_path = resolveConfigPath(s, s.getString("map"));
      auto map = std::make_shared<const GridMap>(maps::loadMovingAiMap(map_path));
      if (!s.has("scenario")) s.fail("scenario", "a map task set needs a MovingAI .scen file");
      const auto rows =
          maps::loadMovingAiScenario(resolveConfigPath(s, s.getString("scenario")), *map);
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
    } else {
      s.fail("environment",
             "a task set needs `environment` (a training config) or `map` + `scenario`");
    }
    s.rejectUnusedKeys("task set '" + name + "'");
    if (set.tasks.empty()) s.fail("tasks", "no tasks");
    out.push_back(std::move(set));
  }
  return out;
}

std::vector<PlannerSpec> readPlanners(Params root, double default_time) {
  Params planners = root.child("planners");
  if (planners.keys().empty()) planners.fail("planners", "expected at least one planner");
  std::vector<PlannerSpec> out;
  for (const std::string& name : planners.keys()) {
    Params p = planners.child(name);
    PlannerSpec spec;
    spec.name = name;
    if (!p.has("type")) p.fail("type", "expected ompl, grid_astar, policy or hybrid");
    spec.type = p.getChoice("type", {"ompl", "grid_astar", "policy", "hybrid"}, "ompl");
    spec.time_limit = p.getDoubleIn("time_limit", 1e-3, 3600.0, default_time);
    if (spec.type == "ompl") {
      const std::string ompl_name = p.getString("planner", name);
      static const std::vector<std::string> known = {"RRTConnect", "RRT",     "RRTstar", "PRM",
                                                     "PRMstar",    "LazyPRM", "BITstar", "KPIECE1"};
      if (std::find(known.begin(), known.end(), ompl_name) == known.end())
        p.fail("planner",
               "unknown OMPL planner '" + ompl_name + "' (expected one of " + kOmplPlanners + ")");
      spec.type = "ompl:" + ompl_name;
    } else if (spec.type == "policy" || spec.type == "hybrid") {
      const std::string config = resolveConfigPath(p, p.getString("config"));
      const std::string weights = resolveConfigPath(p, p.getString("weights"));
      bridge::PolicyPlannerConfig c = bridge::policyPlannerConfigFromFile(config, weights);
      c.max_steps = static_cast<int>(p.getIntIn("max_steps", 1, 1000000, 300));
      c.motion_validator_mask = p.getBool("motion_validator_mask", c.motion_validator_mask);
      spec.policy = std::move(c);
      if (spec.type == "hybrid") {
        spec.hybrid.waypoint_spacing = p.getDoubleIn("waypoint_spacing", 0.5, 100.0, 3.0);
        spec.hybrid.max_replans = static_cast<int>(p.getIntIn("max_replans", 0, 100, 3));
        spec.hybrid.global_time = p.getDoubleIn("global_time", 1e-3, 60.0, 0.5);
        spec.hybrid.turn_in_place = p.getBool("turn_in_place", true);
      }
    }
    p.rejectUnusedKeys("planner '" + name + "'");
    out.push_back(std::move(spec));
  }
  return out;
}

ob::PlannerPtr makePlanner(const PlannerSpec& spec, const ob::SpaceInformationPtr& si,
                           const std::shared_ptr<const GridMap>& map) {
  ob::PlannerPtr inner;
  if (spec.type.rfind("ompl:", 0) == 0) {
    inner = makeOmplPlanner(spec.type.substr(5), si);
  } else if (spec.type == "grid_astar") {
    inner = std::make_shared<bridge::GridAStarPlanner>(si, map, CornerCutting::Forbid);
  } else if (spec.type == "policy") {
    bridge::PolicyPlannerConfig c = *spec.policy;
    c.resolution = map->resolution();
    c.origin = map->origin();
    inner = std::make_shared<bridge::PolicyPlanner>(si, c);
  } else {
    bridge::PolicyPlannerConfig c = *spec.policy;
    c.resolution = map->resolution();
    c.origin = map->origin();
    inner = std::make_shared<bridge::HybridPlanner>(si, c, nullptr, spec.hybrid);
  }
  return std::make_shared<BenchPlanner>(si, spec.name, inner, spec.time_limit);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

struct PlannerTally {
  int runs = 0, successes = 0;
  std::vector<double> times, ratios, simplified_ratios, checks;
};

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

int runBench(const std::string& config_path, const std::string& out_dir,
             const BenchOptions& options) {
  Params root = loadConfigFile(config_path);
  for (const auto& o : options.overrides) root.applyOverride(o);
  const auto seed = static_cast<std::uint32_t>(root.getIntIn("seed", 0, 0xFFFFFF, 0));
  const double robot_radius = root.getDoubleIn("robot_radius", 0.0, 0.49, 0.25);
  const double default_time = root.getDoubleIn("time_limit", 1e-3, 3600.0, 1.0);
  const double max_memory = root.getDoubleIn("max_memory_mb", 64.0, 1e6, 4096.0);
  // Validate everything (maps, plugins, weights) before the first run.
  std::vector<PlannerSpec> planners = readPlanners(root, default_time);
  std::vector<TaskSet> sets = readTaskSets(root, seed);
  root.rejectUnusedKeys("bench config");
  double max_time = 0.0;
  for (const auto& p : planners) max_time = std::max(max_time, p.time_limit);

  fs::create_directories(out_dir);
  ompl::RNG::setSeed(seed + 1);  // OMPL's global sampler seed: before any sampler exists
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);

  const std::string csv_path = out_dir + "/results.csv";
  std::ofstream csv(csv_path + ".partial");
  csv << "task_set,task,map,start_x,start_y,goal_x,goal_y,three_action_drivable,planner,status,"
         "success,time_s,path_length,optimal_length,length_ratio,simplified_length,"
         "collision_checks\n";
  EpisodeDumpFile dump(out_dir + "/paths.jsonl.gz");

  nlohmann::json summary;
  summary["config"] = config_path;
  summary["seed"] = seed;
  summary["robot_radius_cells"] = robot_radius;
  std::ostringstream table;
  table << "| task set | planner | tasks | success | path ratio | simplified ratio | "
           "median time (ms) | p95 time (ms) | median collision checks |\n"
        << "|---|---|---|---|---|---|---|---|---|\n";
  std::ostringstream ceilings;  // the learned planners' motion-model ceiling
  ceilings << "\nTasks the paper's three-action motion model can drive at all (no corner "
              "cutting, from the heading toward the goal; the ceiling of the policy planners, "
              "which cannot turn in place):\n\n";
  std::vector<std::string> logs;
  const auto t_start = std::chrono::steady_clock::now();

  for (const TaskSet& set : sets) {
    bridge::MergedBenchmarkLog log(set.name);
    log.addExperimentParameter("robot radius cells", "REAL", std::to_string(robot_radius));
    std::map<std::string, PlannerTally> tally;
    for (std::size_t ti = 0; ti < set.tasks.size(); ++ti) {
      const BenchTask& task = set.tasks[ti];
      const GridMap& map = *task.map;
      const double res = map.resolution();
      auto si = bridge::makeSpaceInformation(map,
                                             robot_radius > 0.0
                                                 ? bridge::RobotShape::circle(robot_radius * res)
                                                 : bridge::RobotShape::point(),
                                             bridge::SpaceKind::R2);
      og::SimpleSetup ss(si);
      ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
      const Eigen::Vector2d sc = map.cellCentre(task.start), gc = map.cellCentre(task.goal);
      bridge::poseToState(bridge::SpaceKind::R2, {sc.x(), sc.y(), 0.0}, start.get());
      bridge::poseToState(bridge::SpaceKind::R2, {gc.x(), gc.y(), 0.0}, goal.get());
      ss.setStartAndGoalStates(start, goal, 0.49 * res);  // the goal cell's centre region
      ot::Benchmark bench(ss, set.name);
      std::vector<ob::PlannerPtr> task_planners;
      for (const auto& spec : planners) {
        task_planners.push_back(makePlanner(spec, si, task.map));
        bench.addPlanner(task_planners.back());
      }
      const auto index = static_cast<long>(ti);
      bench.setPostRunEvent(
          [&, index](const ob::PlannerPtr& planner, ot::Benchmark::RunProperties& run) {
            const auto* p = planner->as<BenchPlanner>();
            const double length = p->pathLength();
            const double ratio = p->exact() ? length / task.optimal : std::nan("");
            char buf[64];
            const auto real = [&](double v) {
              std::snprintf(buf, sizeof buf, "%.17g", v);
              return std::string(buf);
            };
            run["task INTEGER"] = std::to_string(index);
            run["exact INTEGER"] = p->exact() ? "1" : "0";
            run["solve collision checks INTEGER"] = std::to_string(p->checks());
            run["path length REAL"] = real(length);
            run["optimal length REAL"] = real(task.optimal);
            if (p->exact()) run["length ratio REAL"] = real(ratio);
          });
      // Progress sampling every 0.05 s (OMPL's default): a longer period delays
      // the end of every run of a planner with progress properties.
      ot::Benchmark::Request request(max_time + 1.0, max_memory, 1, 0.05, false, false, true);
      bench.benchmark(request);
      const auto& exp = bench.getRecordedExperimentData();
      log.append(exp);

      for (const auto& pe : exp.planners) {
        const std::string name = pe.name.substr(pe.name.find('_') + 1);
        const auto& run = pe.runs.at(0);
        const auto get = [&](const std::string& key) -> std::string {
          const auto it = run.find(key);
          return it == run.end() ? std::string() : it->second;
        };
        const bool success = get("exact INTEGER") == "1";
        const double time = std::stod(get("time REAL"));
        const double length = std::stod(get("path length REAL"));
        const std::string simplified = get("simplified solution length REAL");
        PlannerTally& t = tally[name];
        ++t.runs;
        t.times.push_back(time);
        t.checks.push_back(std::stod(get("solve collision checks INTEGER")));
        if (success) {
          ++t.successes;
          t.ratios.push_back(length / task.optimal);
          if (!simplified.empty())
            t.simplified_ratios.push_back(std::stod(simplified) / task.optimal);
        }
        csv << set.name << ',' << ti << ',' << task.map_name << ',' << task.start.x << ','
            << task.start.y << ',' << task.goal.x << ',' << task.goal.y << ','
            << (task.drivable ? 1 : 0) << ',' << name << ',' << get("status ENUM") << ','
            << (success ? 1 : 0) << ',' << get("time REAL") << ',' << get("path length REAL") << ','
            << get("optimal length REAL") << ',' << get("length ratio REAL") << ',' << simplified
            << ',' << get("solve collision checks INTEGER") << '\n';
      }
      // The dump: enough to replay every claimed success without qplan.
      for (std::size_t pi = 0; pi < planners.size(); ++pi) {
        const auto* p = task_planners[pi]->as<BenchPlanner>();
        nlohmann::json j;
        j["task_set"] = set.name;
        j["task"] = ti;
        j["planner"] = planners[pi].name;
        j["map"] = map.toRows();
        j["resolution"] = res;
        j["origin"] = {map.origin().x(), map.origin().y()};
        j["robot_radius"] = robot_radius * res;
        j["start"] = {sc.x(), sc.y()};
        j["goal"] = {gc.x(), gc.y()};
        j["goal_tolerance"] = 0.49 * res;
        j["optimal_length"] = task.optimal;
        j["success"] = p->exact();
        nlohmann::json path = nlohmann::json::array();
        for (const auto& q : p->path()) path.push_back({q.x(), q.y()});
        j["path"] = std::move(path);
        dump.stream() << j.dump() << '\n';
      }
      if (!options.quiet && (ti + 1) % 50 == 0)
        std::fprintf(stderr, "bench: %s %zu/%zu tasks\n", set.name.c_str(), ti + 1,
                     set.tasks.size());
    }
    const std::string log_path = out_dir + "/" + set.name + ".log";
    if (!log.saveResultsToFile(log_path)) throw Error("cannot write " + log_path);
    logs.push_back(log_path);

    nlohmann::json& js = summary["task_sets"][set.name];
    js["tasks"] = set.tasks.size();
    long drivable = 0;
    for (const auto& t : set.tasks) drivable += t.drivable ? 1 : 0;
    js["three_action_drivable"] = drivable;
    ceilings << "- " << set.name << ": " << drivable << " of " << set.tasks.size() << " ("
             << fmt(100.0 * static_cast<double>(drivable) / static_cast<double>(set.tasks.size()),
                    1)
             << "%)\n";
    for (const auto& spec : planners) {
      const PlannerTally& t = tally[spec.name];
      const double success = static_cast<double>(t.successes) / t.runs;
      const auto [lo, hi] = wilsonInterval95(t.successes, t.runs);
      double ratio = std::nan(""), sratio = std::nan("");
      if (!t.ratios.empty()) {
        ratio = 0.0;
        for (double r : t.ratios) ratio += r;
        ratio /= static_cast<double>(t.ratios.size());
      }
      if (!t.simplified_ratios.empty()) {
        sratio = 0.0;
        for (double r : t.simplified_ratios) sratio += r;
        sratio /= static_cast<double>(t.simplified_ratios.size());
      }
      const double median_ms = 1e3 * quantile(t.times, 0.5), p95_ms = 1e3 * quantile(t.times, 0.95);
      const double checks = quantile(t.checks, 0.5);
      nlohmann::json& jp = js["planners"][spec.name];
      jp["type"] = spec.type;
      jp["time_limit_s"] = spec.time_limit;
      jp["runs"] = t.runs;
      jp["successes"] = t.successes;
      jp["success_rate"] = success;
      jp["success_wilson95"] = {lo, hi};
      jp["mean_length_ratio"] = std::isfinite(ratio) ? nlohmann::json(ratio) : nlohmann::json();
      jp["mean_simplified_length_ratio"] =
          std::isfinite(sratio) ? nlohmann::json(sratio) : nlohmann::json();
      jp["median_time_ms"] = median_ms;
      jp["p95_time_ms"] = p95_ms;
      jp["median_collision_checks"] = checks;
      table << "| " << set.name << " | " << spec.name << " | " << t.runs << " | "
            << fmt(100.0 * success, 1) << "% | " << fmt(ratio, 3) << " | " << fmt(sratio, 3)
            << " | " << fmt(median_ms, 2) << " | " << fmt(p95_ms, 2) << " | " << fmt(checks, 0)
            << " |\n";
    }
  }
  summary["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  csv.close();
  if (!csv) throw Error("cannot write " + csv_path);
  fs::rename(csv_path + ".partial", csv_path);
  dump.commit();
  {
    std::ofstream md(out_dir + "/summary.md");
    md << table.str() << ceilings.str();
    std::ofstream js(out_dir + "/summary.json");
    js << summary.dump(2) << '\n';
  }
  std::printf("%s%s", table.str().c_str(), ceilings.str().c_str());

  // Planner Arena: the logs must convert into a database with one run row per
  // (task, planner).
  if (!options.statistics_script.empty() && fs::exists(options.statistics_script)) {
    const std::string db = out_dir + "/bench.db";
    fs::remove(db);
    std::vector<std::string> args{options.python, options.statistics_script};
    args.insert(args.end(), logs.begin(), logs.end());
    args.push_back("-d");
    args.push_back(db);
    const std::string log_out = out_dir + "/ompl_benchmark_statistics.txt";
    if (runProcess(args, log_out) != 0)
      throw Error("ompl_benchmark_statistics failed; see " + log_out);
    std::size_t expected = 0;
    for (const auto& s : sets) expected += s.tasks.size() * planners.size();
    const std::string count_out = out_dir + "/bench.db.runs";
    const int rc = runProcess({options.python, "-c",
                               "import sqlite3, sys\n"
                               "print(sqlite3.connect(sys.argv[1]).execute("
                               "'SELECT COUNT(*) FROM runs').fetchone()[0])",
                               db},
                              count_out);
    long rows = -1;
    if (rc == 0) std::ifstream(count_out) >> rows;
    fs::remove(count_out);
    std::printf("Planner Arena database %s: %ld run rows (expected %zu)\n", db.c_str(), rows,
                expected);
    if (rows != static_cast<long>(expected)) return 1;
  } else {
    std::printf(
        "(ompl_benchmark_statistics.py not found: no bench.db; run scripts/install-deps.sh)\n");
  }
  return 0;
}

}  // namespace qplan::app
