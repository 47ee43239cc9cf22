#pragma once
// BenchPlanner: one planner under ompl::tools::Benchmark, as `qplan bench`
// runs it (PlannerRegistry makes them from config entries). It wraps an inner
// planner and adds its own time limit, the solve's own collision checks, the
// raw path at full precision, optional timed simplification and the inner
// planner's ExecutionStats; everything else forwards to the inner planner,
// except BIT*'s and ABIT*'s planner data (their properties only). What each
// adds and why: docs/ompl-bridge.md, "BenchPlanner: what a fair comparison
// adds".
//
// Units: (x, y) in map units, seconds. The state space must be SE2 or
// RealVector(2) (ompl_adapters.hpp). Not thread safe, like the planners it
// wraps.
#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/PlannerData.h>

#include "qplan/bridge/execution_stats.hpp"
#include "qplan/bridge/ompl_adapters.hpp"

namespace qplan::bridge {

class BenchPlanner : public ompl::base::Planner {
 public:
  /// `inner` must be non-null and built on `si`; `time_limit` in seconds
  /// (> 0). Throws std::invalid_argument otherwise, or on an unsupported
  /// state space.
  BenchPlanner(const ompl::base::SpaceInformationPtr& si, const std::string& name,
               ompl::base::PlannerPtr inner, double time_limit, double simplify_time = 0.0);

  void setProblemDefinition(const ompl::base::ProblemDefinitionPtr& pdef) override;
  void setup() override;
  void clear() override;
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  const ompl::base::PlannerPtr& inner() const { return inner_; }
  double timeLimit() const { return time_limit_; }

  /// The last solve: its status, whether it was exact (EXACT_SOLUTION with no
  /// approximate solution in the ProblemDefinition), its
  /// collision checks and its raw path ((x, y) per state; empty when the
  /// ProblemDefinition had no solution).
  ompl::base::PlannerStatus status() const { return status_; }
  bool exact() const { return exact_; }
  std::uint64_t checks() const { return checks_; }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  /// The (x, y) length of path(), map units.
  double pathLength() const;
  /// The (x, y) length of the simplified exact path; NaN when simplification
  /// is off or the solve was not exact.
  double simplifiedLength() const { return simplified_length_; }
  /// The inner planner's statistics; nullopt when it does not report them.
  const std::optional<ExecutionStats>& executionStats() const { return execution_; }

 private:
  ompl::base::PlannerPtr inner_;
  double time_limit_;
  double simplify_time_;
  double simplified_length_ = std::numeric_limits<double>::quiet_NaN();
  std::optional<ExecutionStats> execution_;
  SpaceKind kind_;
  ompl::base::PlannerStatus status_;
  std::uint64_t checks_ = 0;
  bool exact_ = false;
  std::vector<Eigen::Vector2d> path_;
};

}  // namespace qplan::bridge
