#include "qplan/bridge/planner_registry.hpp"

#include <algorithm>
#include <utility>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include "ompl_param_check.hpp"
#include "qplan/bridge/grid_astar_planner.hpp"
#include "qplan/bridge/hybrid_planner.hpp"
#include "qplan/bridge/known_map_planners.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/bridge/unknown_obstacles.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace qplan::bridge {

namespace {

/// "a, b, c" with `last` before the final item ("a, b or c").
std::string joined(const std::vector<std::string>& items, const std::string& last) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += i + 1 == items.size() ? last : ", ";
    out += items[i];
  }
  return out;
}

const std::function<ob::SpaceInformationPtr(const GridMap&)>& requireWorldOf(
    const PlannerTask& task, const std::string& name) {
  if (!task.world_of)
    throw std::invalid_argument("planner '" + name + "': a task with a true map needs world_of");
  return task.world_of;
}

const std::shared_ptr<const GridMap>& requireMap(const PlannerTask& task, const std::string& name) {
  if (!task.map) throw std::invalid_argument("planner '" + name + "': the task has no map");
  return task.map;
}

ob::PlannerPtr newOmplPlanner(const std::string& name, const ob::SpaceInformationPtr& si);

/// A throwaway 2D world to check OMPL planner parameters on at read time.
ob::SpaceInformationPtr parameterCheckWorld() {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0.0);
  bounds.setHigh(1.0);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State*) { return true; });
  si->setup();
  return si;
}

/// "" after setting `key` of OMPL planner `name` to `value` (checked against
/// the parameter's declared type and rewritten as OMPL parses it), else what
/// is wrong. OMPL's setters may throw (std::stod's std::out_of_range, or an
/// ompl::Exception): that is a refusal too, never an escaping exception.
std::string setOmplParam(ob::Planner& planner, const std::string& name, const std::string& key,
                         std::string& value) {
  if (!planner.params().hasParam(key)) {
    std::vector<std::string> names;
    planner.params().getParamNames(names);
    return name + " has no parameter '" + key + "' (it has " + joined(names, ", ") + ")";
  }
  const std::string wrong = checkOmplParamValue(*planner.params().getParam(key), value);
  if (!wrong.empty()) return name + "'s parameter " + key + " is " + wrong;
  try {
    if (planner.params().setParam(key, value)) return "";
  } catch (const std::exception& e) {
    return name + " refuses " + key + " = '" + value + "': " + e.what();
  }
  return name + " refuses " + key + " = '" + value + "'";
}

/// `planner` (`planner_key`, default `fallback`) and its parameters
/// (`params_key`), each checked, at its own key, by setting it on a planner
/// built for the check (which constructs OMPL RNGs: planner_registry.hpp,
/// "Seeding").
std::pair<std::string, OmplParams> readOmplPlanner(Params& p, const std::string& planner_key,
                                                   const std::string& params_key,
                                                   const std::string& fallback) {
  const std::string ompl_name = p.getString(planner_key, fallback);
  const auto& known = omplGeometricPlannerNames();
  if (std::find(known.begin(), known.end(), ompl_name) == known.end())
    p.fail(planner_key, "unknown OMPL planner '" + ompl_name + "' (expected one of " +
                            joined(known, ", ") + ")");
  OmplParams params;
  if (p.has(params_key)) {
    Params section = p.child(params_key);
    const ob::PlannerPtr check = newOmplPlanner(ompl_name, parameterCheckWorld());
    for (const std::string& key : section.keys()) {
      std::string value = section.getString(key);
      const std::string wrong = setOmplParam(*check, ompl_name, key, value);
      if (!wrong.empty()) section.fail(key, wrong);
      params[key] = value;
    }
  }
  return {ompl_name, params};
}

void readOmpl(Params& p, PlannerEntry& entry) {
  auto [ompl_name, params] = readOmplPlanner(p, "planner", "params", entry.name);
  entry.type = "ompl:" + ompl_name;
  entry.global_only = true;
  entry.make_inner = [ompl_name = ompl_name, params = params](const ob::SpaceInformationPtr& si,
                                                              const PlannerTask&) {
    return makeOmplGeometricPlanner(ompl_name, si, params);
  };
}

void readGridAStar(Params& /*p*/, PlannerEntry& entry) {
  entry.global_only = true;
  entry.make_inner = [name = entry.name](const ob::SpaceInformationPtr& si,
                                         const PlannerTask& task) -> ob::PlannerPtr {
    return std::make_shared<GridAStarPlanner>(si, requireMap(task, name), CornerCutting::Forbid);
  };
}

/// `sensor_range`: cells; the ego patch of the qplan policies sees 3.
double readSensorRange(Params& p) {
  return p.getDoubleIn("sensor_range", 0.0, 100.0, 3.0);
}

void readReplanningGridAStar(Params& p, PlannerEntry& entry) {
  const double range = readSensorRange(p);
  entry.make_inner = [name = entry.name, range](const ob::SpaceInformationPtr& si,
                                                const PlannerTask& task) -> ob::PlannerPtr {
    const auto& map = requireMap(task, name);
    return std::make_shared<ReplanningGridAStar>(si, map, task.true_map ? task.true_map : map,
                                                 range);
  };
}

/// The policy keys of `policy` and `hybrid`; loads the policy.
PolicyPlannerConfig readPolicy(Params& p, PlannerEntry& entry) {
  const std::string config = resolveConfigPath(p, p.getString("config"));
  // A policy that needs no weights (specs().needs_weights false) is given none.
  const std::string weights =
      p.has("weights") ? resolveConfigPath(p, p.getString("weights")) : std::string();
  PolicyPlannerConfig c = policyPlannerConfigFromFile(config, weights);
  c.max_steps = static_cast<int>(p.getIntIn("max_steps", 1, 1000000, 300));
  c.motion_validator_mask = p.getBool("motion_validator_mask", c.motion_validator_mask);
  entry.policy = LoadedPolicy::load(c, p.location() + ": planner '" + entry.name + "'");
  return c;
}

/// `base` on the task's grid.
PolicyPlannerConfig onTaskGrid(PolicyPlannerConfig base, const PlannerTask& task,
                               const std::string& name) {
  const auto& map = requireMap(task, name);
  base.resolution = map->resolution();
  base.origin = map->origin();
  return base;
}

void readPolicyPlanner(Params& p, PlannerEntry& entry) {
  const PolicyPlannerConfig c = readPolicy(p, entry);
  entry.make_inner = [c, policy = entry.policy, name = entry.name](
                         const ob::SpaceInformationPtr& si,
                         const PlannerTask& task) -> ob::PlannerPtr {
    return std::make_shared<PolicyPlanner>(si, policy, onTaskGrid(c, task, name));
  };
}

/// The global planner of a hybrid entry: grid_astar or an OMPL planner.
HybridPlanner::GlobalPlannerAllocator readGlobalPlanner(Params& p) {
  if (p.getString("global_planner", "RRTConnect") == "grid_astar") {
    if (p.has("global_params")) p.fail("global_params", "grid_astar has no parameters");
    return [](const PlanningWorld& world) -> ob::PlannerPtr {
      if (!world.map) throw std::invalid_argument("hybrid: grid_astar needs the world's grid");
      return std::make_shared<GridAStarPlanner>(world.si, world.map, CornerCutting::Forbid);
    };
  }
  auto [ompl_name, params] = readOmplPlanner(p, "global_planner", "global_params", "RRTConnect");
  return [ompl_name = ompl_name, params = params](const PlanningWorld& world) {
    return makeOmplGeometricPlanner(ompl_name, world.si, params);
  };
}

void readHybrid(Params& p, PlannerEntry& entry) {
  const PolicyPlannerConfig c = readPolicy(p, entry);
  HybridSettings s;
  s.waypoint_spacing = p.getDoubleIn("waypoint_spacing", 0.5, 100.0, 3.0);
  s.max_replans = static_cast<int>(p.getIntIn("max_replans", 0, 100, 3));
  s.global_time = p.getDoubleIn("global_time", 1e-3, 60.0, 0.5);
  s.turn_in_place = p.getBool("turn_in_place", true);
  // A grid A* path is optimal on the grid already; shortcutting it only
  // pulls it toward corners (docs/ompl-bridge.md, "qplan bench").
  const bool grid_global = p.getString("global_planner", "RRTConnect") == "grid_astar";
  s.simplify_global = p.getBool("simplify_global", !grid_global);
  s.simplify_time = p.getDoubleIn("global_simplify_time", 0.0, 60.0, s.simplify_time);
  const double range = readSensorRange(p);
  const auto global = readGlobalPlanner(p);
  entry.make_inner = [c, s, range, global, policy = entry.policy, name = entry.name](
                         const ob::SpaceInformationPtr& si,
                         const PlannerTask& task) -> ob::PlannerPtr {
    const auto& known = requireMap(task, name);
    ob::SpaceInformationPtr known_si;
    if (task.true_map) known_si = requireWorldOf(task, name)(*known);
    auto planner =
        std::make_shared<HybridPlanner>(si, policy, onTaskGrid(c, task, name), known_si, s);
    planner->setKnownMap(known);
    planner->setGlobalPlanner(global);
    if (task.true_map) {
      // The mapping layer: the known map plus every true obstacle within
      // sensor range of a driven state.
      planner->setReplanWorld(
          [known, truth = task.true_map, range, world_of = task.world_of,
           kind = detectSpaceKind(*si->getStateSpace())](const og::PathGeometric& driven) {
            SensedMap sensed(*known, truth, range);
            for (std::size_t i = 0; i < driven.getStateCount(); ++i) {
              const Pose2D q = stateToPose(kind, driven.getState(i));
              sensed.sense({q.x, q.y});
            }
            auto belief = std::make_shared<const GridMap>(sensed.belief());
            return PlanningWorld{world_of(*belief), belief};
          });
    }
    return planner;
  };
}

}  // namespace

std::shared_ptr<BenchPlanner> PlannerEntry::make(const ob::SpaceInformationPtr& si,
                                                 const PlannerTask& task) const {
  ob::PlannerPtr inner;
  if (global_only && task.true_map) {
    auto known_si = requireWorldOf(task, name)(*requireMap(task, name));
    inner = std::make_shared<BlindExecution>(si, known_si, make_inner(known_si, task));
  } else {
    inner = make_inner(si, task);
  }
  return std::make_shared<BenchPlanner>(si, name, std::move(inner), time_limit, simplify_time);
}

PlannerRegistry::PlannerRegistry() {
  add("ompl", readOmpl);
  add("grid_astar", readGridAStar);
  add("policy", readPolicyPlanner);
  add("hybrid", readHybrid);
  add("grid_astar_replanning", readReplanningGridAStar);
}

void PlannerRegistry::add(const std::string& type, Reader reader) {
  const auto it = std::find(types_.begin(), types_.end(), type);
  if (it != types_.end()) {
    readers_[static_cast<std::size_t>(it - types_.begin())] = std::move(reader);
    return;
  }
  types_.push_back(type);
  readers_.push_back(std::move(reader));
}

PlannerEntry PlannerRegistry::read(const std::string& name, Params section,
                                   double default_time_limit, double default_simplify_time) const {
  PlannerEntry entry;
  entry.name = name;
  if (!section.has("type")) section.fail("type", "expected " + joined(types_, " or "));
  entry.type = section.getChoice("type", types_, types_.front());
  entry.time_limit = section.getDoubleIn("time_limit", 1e-3, 3600.0, default_time_limit);
  entry.simplify_time = section.getDoubleIn("simplify_time", 0.0, 60.0, default_simplify_time);
  const auto index = static_cast<std::size_t>(std::find(types_.begin(), types_.end(), entry.type) -
                                              types_.begin());
  readers_[index](section, entry);
  section.rejectUnusedKeys("planner '" + name + "'");
  return entry;
}

const std::vector<std::string>& omplGeometricPlannerNames() {
  static const std::vector<std::string> names = {"RRTConnect", "RRT",     "RRTstar", "PRM",
                                                 "PRMstar",    "LazyPRM", "BITstar", "KPIECE1"};
  return names;
}

namespace {

ob::PlannerPtr newOmplPlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "RRTConnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "RRT") return std::make_shared<og::RRT>(si);
  if (name == "RRTstar") return std::make_shared<og::RRTstar>(si);
  if (name == "PRM") return std::make_shared<og::PRM>(si);
  if (name == "PRMstar") return std::make_shared<og::PRMstar>(si);
  if (name == "LazyPRM") return std::make_shared<og::LazyPRM>(si);
  if (name == "BITstar") return std::make_shared<og::BITstar>(si);
  if (name == "KPIECE1") return std::make_shared<og::KPIECE1>(si);
  throw ConfigError("unknown OMPL planner '" + name + "' (expected one of " +
                    joined(omplGeometricPlannerNames(), ", ") + ")");
}

}  // namespace

ob::PlannerPtr makeOmplGeometricPlanner(const std::string& name, const ob::SpaceInformationPtr& si,
                                        const OmplParams& params) {
  ob::PlannerPtr planner = newOmplPlanner(name, si);
  for (const auto& [key, given] : params) {
    std::string value = given;
    const std::string wrong = setOmplParam(*planner, name, key, value);
    if (!wrong.empty()) throw ConfigError(wrong);
  }
  return planner;
}

}  // namespace qplan::bridge
