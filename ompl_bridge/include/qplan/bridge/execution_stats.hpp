#pragma once
// ExecutionStats: what a planner that plans on a known map and executes in a
// true world did in its last solve (docs/ompl-bridge.md, "Unknown
// obstacles"). BenchPlanner records these
// as run properties for every inner planner that implements
// ReportsExecution: HybridPlanner, ReplanningGridAStar, BlindExecution.
#include <cstdint>

namespace qplan::bridge {

struct ExecutionStats {
  int global_plans = 0;         ///< global plans made (1 + re-plans)
  double global_seconds = 0.0;  ///< in global planning (and simplification)
  double local_seconds = 0.0;   ///< in executing: stepping, sensing, checking
  /// Collision checks on worlds other than the planner's own
  /// SpaceInformation (the known map, a belief), which BenchPlanner's counter
  /// does not see.
  std::uint64_t other_world_checks = 0;
};

/// Implemented by inner planners that report ExecutionStats.
class ReportsExecution {
 public:
  virtual ~ReportsExecution() = default;
  /// The last solve's statistics (zeros before the first solve).
  virtual ExecutionStats executionStats() const = 0;
};

}  // namespace qplan::bridge
