#include "qplan/bridge/planner_registry.hpp"

#include <algorithm>
#include <utility>

#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include "qplan/bridge/grid_astar_planner.hpp"
#include "qplan/bridge/hybrid_planner.hpp"
#include "qplan/bridge/policy_planner.hpp"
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

const std::shared_ptr<const GridMap>& requireMap(const PlannerTask& task, const std::string& name) {
  if (!task.map) throw std::invalid_argument("planner '" + name + "': the task has no map");
  return task.map;
}

void readOmpl(Params& p, PlannerEntry& entry) {
  const std::string ompl_name = p.getString("planner", entry.name);
  const auto& known = omplGeometricPlannerNames();
  if (std::find(known.begin(), known.end(), ompl_name) == known.end())
    p.fail("planner", "unknown OMPL planner '" + ompl_name + "' (expected one of " +
                          joined(known, ", ") + ")");
  entry.type = "ompl:" + ompl_name;
  entry.make_inner = [ompl_name](const ob::SpaceInformationPtr& si, const PlannerTask&) {
    return makeOmplGeometricPlanner(ompl_name, si);
  };
}

void readGridAStar(Params& /*p*/, PlannerEntry& entry) {
  entry.make_inner = [name = entry.name](const ob::SpaceInformationPtr& si,
                                         const PlannerTask& task) -> ob::PlannerPtr {
    return std::make_shared<GridAStarPlanner>(si, requireMap(task, name), CornerCutting::Forbid);
  };
}

/// The policy keys of `policy` and `hybrid`; loads the policy.
PolicyPlannerConfig readPolicy(Params& p, PlannerEntry& entry) {
  const std::string config = resolveConfigPath(p, p.getString("config"));
  const std::string weights = resolveConfigPath(p, p.getString("weights"));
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

void readHybrid(Params& p, PlannerEntry& entry) {
  const PolicyPlannerConfig c = readPolicy(p, entry);
  HybridSettings s;
  s.waypoint_spacing = p.getDoubleIn("waypoint_spacing", 0.5, 100.0, 3.0);
  s.max_replans = static_cast<int>(p.getIntIn("max_replans", 0, 100, 3));
  s.global_time = p.getDoubleIn("global_time", 1e-3, 60.0, 0.5);
  s.turn_in_place = p.getBool("turn_in_place", true);
  entry.make_inner = [c, s, policy = entry.policy, name = entry.name](
                         const ob::SpaceInformationPtr& si,
                         const PlannerTask& task) -> ob::PlannerPtr {
    return std::make_shared<HybridPlanner>(si, policy, onTaskGrid(c, task, name), nullptr, s);
  };
}

}  // namespace

std::shared_ptr<BenchPlanner> PlannerEntry::make(const ob::SpaceInformationPtr& si,
                                                 const PlannerTask& task) const {
  return std::make_shared<BenchPlanner>(si, name, make_inner(si, task), time_limit);
}

PlannerRegistry::PlannerRegistry() {
  add("ompl", readOmpl);
  add("grid_astar", readGridAStar);
  add("policy", readPolicyPlanner);
  add("hybrid", readHybrid);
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
                                   double default_time_limit) const {
  PlannerEntry entry;
  entry.name = name;
  if (!section.has("type")) section.fail("type", "expected " + joined(types_, " or "));
  entry.type = section.getChoice("type", types_, types_.front());
  entry.time_limit = section.getDoubleIn("time_limit", 1e-3, 3600.0, default_time_limit);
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

ob::PlannerPtr makeOmplGeometricPlanner(const std::string& name,
                                        const ob::SpaceInformationPtr& si) {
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

}  // namespace qplan::bridge
