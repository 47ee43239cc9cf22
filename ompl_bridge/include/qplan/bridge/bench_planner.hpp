#pragma once
// BenchPlanner: one planner under ompl::tools::Benchmark, as `qplan bench`
// runs it (planner_registry.hpp makes them from config entries).
//
// It wraps an inner planner and adds what a fair comparison needs:
// - its own time limit: the inner solve ends at the first of the
//   Benchmark's termination condition and `time_limit` seconds;
// - the collision checks of the solve alone: the SpaceInformation's counters
//   (ompl_adapters.hpp) are reset before and read after the inner solve, so
//   the checks OMPL's Benchmark makes afterwards (path validation and
//   simplification, through the same validator) are not counted;
// - the raw solution path at full precision, (x, y) in map units, before the
//   Benchmark simplifies it, and whether it is exact: EXACT_SOLUTION and the
//   ProblemDefinition holds no approximate solution.
//
// - optional path simplification (`simplify_time` > 0): an exact solution
//   is shortcut by OMPL's PathSimplifier for at most that many seconds (a
//   step that has started is finished), inside solve(), so its time counts in
//   the time Benchmark measures; simplifiedLength() gives the result, the
//   ProblemDefinition keeps the raw path;
// - the inner planner's ExecutionStats (execution_stats.hpp), when it
//   reports them, and its collision checks on other worlds added to checks().
//
// Everything else (setup, clear, planner data, specs) forwards to the inner
// planner, with one exception: for BIT* and ABIT*, getPlannerData() gives
// only the planner's properties (its progress properties at the end of the
// run: graph vertices, free states, collision checks, best cost), not its
// graph. OMPL 1.5.2's BITstar::ImplicitGraph::getGraphAsPlannerData keeps
// every sample it lists in a function-local static set, alive until the
// process exits, and ompl::tools::Benchmark asks for the planner data after
// every run: about 1 MB kept per query (docs/benchmarks.md "Bench memory"). The state space must be
// SE2 or RealVector(2) (ompl_adapters.hpp). Not thread safe, like the planners it wraps.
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

  /// The last solve: its status, whether it was exact (see above), its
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
