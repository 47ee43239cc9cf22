#pragma once
// HybridPlanner: a global OMPL plan on the map the robot knows, cut into
// waypoints, and the learned local policy (LocalPolicyStepper) driving between
// them on the world it actually moves in, re-planning when the waypoints run
// out. How it plans, drives and re-plans: docs/ompl-bridge.md, "HybridPlanner";
// one step of it: docs/architecture.md, "One planning query".
//
// Two SpaceInformations: `si` (the planner's own) is the true world, which
// checks every driven motion, so the solution path is valid in it;
// `global_si` (default `si`) is the known map the global planner plans on, the
// same kind of space (SE2 or RealVector(2)) with the same bounds and frame.
//
// Statuses: EXACT_SOLUTION at the goal; else APPROXIMATE_SOLUTION with the
// driven path up to its state closest to the goal, or TIMEOUT when the
// termination condition fired first; a global failure before any motion gives
// the global planner's status.
//
// Frames and units: world-frame map units; `waypoint_spacing` is in grid
// cells of the local policy's resolution. Not thread safe.
#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>

#include "qplan/bridge/execution_stats.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/grid/grid_map.hpp"

namespace qplan::bridge {

class LoadedPolicy;        // loaded_policy.hpp
class LocalPolicyStepper;  // local_policy_stepper.hpp

struct HybridSettings {
  double waypoint_spacing = 3.0;  ///< arc length between waypoints, cells
  /// Step budget per waypoint: spacing * budget_factor policy steps (the
  /// policy cannot turn in place, and detours cost extra steps).
  double budget_factor = 6.0;
  int goal_budget = 60;         ///< extra steps for the last waypoint (the goal)
  int max_replans = 3;          ///< global re-plans from the robot's pose
  double global_time = 1.0;     ///< time limit of each global plan, seconds
  bool simplify_global = true;  ///< shortcut the global path before cutting
  /// Time limit of that simplification, seconds (0: none). One simplification
  /// step that has started is finished (OMPL's PathSimplifier).
  double simplify_time = 0.1;
  /// LocalPolicyStepper::setTurnInPlace: rotate on the spot when blocked
  /// (the paper's motion model cannot; see local_policy_stepper.hpp).
  bool turn_in_place = true;
};

/// Cuts a path into points every `spacing` map units of arc length (in the
/// xy plane), ending with its last state's position.
std::vector<Eigen::Vector2d> cutPath(const ompl::geometric::PathGeometric& path, double spacing);

/// Why the last HybridPlanner solve ended.
enum class HybridEnd {
  None,
  Goal,
  GlobalPlanFailed,  ///< a global plan was not exact (Report::global_status)
  LocalGaveUp,       ///< every plan's last waypoint failed, re-plans spent (Report::local_end)
  Terminated,        ///< the termination condition fired
};
const char* toString(HybridEnd end);

/// A world to plan on: its SpaceInformation and, when it is a grid, the grid
/// (null otherwise; grid planners need it).
struct PlanningWorld {
  ompl::base::SpaceInformationPtr si;
  std::shared_ptr<const GridMap> map;
};

class HybridPlanner : public ompl::base::Planner, public ReportsExecution {
 public:
  using GlobalPlannerAllocator = std::function<ompl::base::PlannerPtr(const PlanningWorld&)>;

  /// Loads the local policy (throws like LocalPolicyStepper). The global
  /// planner defaults to RRTConnect on `global_si` (null: `si`).
  HybridPlanner(const ompl::base::SpaceInformationPtr& si, PolicyPlannerConfig local,
                ompl::base::SpaceInformationPtr global_si = nullptr, HybridSettings settings = {});
  /// The same over an already loaded policy (loads nothing; shared under its
  /// threading rule, loaded_policy.hpp); `local` gives the stepper's grid and
  /// options as for LocalPolicyStepper's constructor of the same form.
  HybridPlanner(const ompl::base::SpaceInformationPtr& si,
                std::shared_ptr<const LoadedPolicy> policy, PolicyPlannerConfig local,
                ompl::base::SpaceInformationPtr global_si = nullptr, HybridSettings settings = {});
  ~HybridPlanner() override;

  using ompl::base::Planner::solve;  // solve(double seconds) etc.
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;

  /// setup() throws ConfigError naming the first bad setting: waypoint_spacing,
  /// budget_factor and global_time must be > 0, goal_budget, max_replans and
  /// simplify_time >= 0.
  void setGlobalPlanner(GlobalPlannerAllocator allocator) { global_alloc_ = std::move(allocator); }
  /// The grid of `global_si`, passed to the global planner with it (default:
  /// none). Must describe the same world.
  void setKnownMap(std::shared_ptr<const GridMap> map) { known_map_ = std::move(map); }
  /// The robot's mapping layer: before each re-plan, returns the world to
  /// plan on, given the path driven so far (e.g. the known map plus the
  /// obstacles seen from that path, SensedMap). Default: global_si and the
  /// known map.
  using ReplanWorld = std::function<PlanningWorld(const ompl::geometric::PathGeometric& driven)>;
  void setReplanWorld(ReplanWorld provider) { replan_world_ = std::move(provider); }
  /// Called with each global path (simplified, before it is cut), e.g. to
  /// record or check it; must not keep references to its states.
  void setGlobalPathCallback(std::function<void(const ompl::geometric::PathGeometric&)> callback) {
    on_global_path_ = std::move(callback);
  }
  const HybridSettings& settings() const { return settings_; }
  HybridSettings& settings() { return settings_; }

  /// What the last solve did.
  struct Report {
    int global_plans = 0;  ///< global planner calls (1 + re-plans)
    int waypoints = 0;     ///< waypoints cut, over all global plans
    int waypoints_reached = 0;
    int waypoints_skipped = 0;        ///< inside an obstacle of the true world
    int policy_steps = 0;             ///< motions driven by the local policy
    int rotations = 0;                ///< turn-in-place recoveries
    double global_seconds = 0.0;      ///< in global planning and simplification
    double local_seconds = 0.0;       ///< in local policy steps
    std::uint64_t global_checks = 0;  ///< collision checks of the global plans' worlds
    HybridEnd end = HybridEnd::None;
    std::string global_status;  ///< the last global plan's OMPL status
    /// Why the local policy last gave up on a waypoint: "blocked", "deadlock"
    /// or "step_budget" ("" when it never did).
    std::string local_end;
  };
  const Report& lastReport() const { return report_; }
  /// The local stepper's observation model.
  const grid::ObservationModel& observationModel() const;
  ExecutionStats executionStats() const override {
    return {report_.global_plans, report_.global_seconds, report_.local_seconds,
            report_.global_checks};
  }

 private:
  HybridPlanner(const ompl::base::SpaceInformationPtr& si, PolicyPlannerConfig local,
                ompl::base::SpaceInformationPtr global_si, HybridSettings settings, int);
  ompl::base::SpaceInformationPtr global_si_;
  PolicyPlannerConfig local_;
  HybridSettings settings_;
  GlobalPlannerAllocator global_alloc_;
  std::shared_ptr<const GridMap> known_map_;
  std::function<void(const ompl::geometric::PathGeometric&)> on_global_path_;
  ReplanWorld replan_world_;
  std::unique_ptr<LocalPolicyStepper> stepper_;  // bound to si_
  Report report_;
};

}  // namespace qplan::bridge
