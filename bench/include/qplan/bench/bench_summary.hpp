#pragma once
// `qplan bench`: summary.md and summary.json, computed from results.csv rows.
// The single-process run feeds each row as it writes it; `qplan merge` feeds
// the merged rows of a sharded bench, so both summaries come from
// the same code and the same numbers (the CSV holds every value the summary
// reads at full precision: %.17g, or OMPL's own string for `time`).
#include <cstddef>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace qplan::bench {

/// results.csv's first line (without '\n').
const char* resultsCsvHeader();

/// One results.csv row, parsed.
struct BenchRow {
  std::string task_set;
  std::size_t task = 0;
  bool drivable = false;
  std::string planner;
  bool success = false;
  double time_s = 0.0;
  double path_length = 0.0;
  double optimal_length = 0.0;
  double simplified_length = 0.0;  ///< NaN when the planner did not simplify
  double collision_checks = 0.0;
  long new_obstacles = 0;
  bool has_execution_stats = false;  ///< replans and global_planning_time_s are given
  double replans = 0.0;
  double global_planning_time_s = 0.0;
};

/// Parses one data line of results.csv; throws FileFormatError naming
/// `where` (file:line) and the column when it is malformed.
BenchRow parseResultsRow(const std::string& line, const std::string& where);

/// A planner of a task set, as the summary lists it.
struct SummaryPlanner {
  std::string name, type;
  double time_limit = 0.0;
};

struct SummaryTaskSet {
  std::string name;
  std::vector<SummaryPlanner> planners;  ///< in config order
  bool has_new_obstacles = false;        ///< the set adds unknown obstacles
};

/// A task set of a sharded bench's plan (summary.json `task_set_plan`):
/// the set, and its task count before the split.
nlohmann::json toJson(const SummaryTaskSet& set, std::size_t tasks);
/// Reads it back; throws FileFormatError naming `where` and the key.
SummaryTaskSet summaryTaskSetFromJson(const nlohmann::json& j, const std::string& where,
                                      std::size_t& tasks);

class BenchSummary {
 public:
  /// `header`: the summary.json fields before `task_sets` (config, seed,
  /// robot_radius_cells, plugins, ...).
  explicit BenchSummary(nlohmann::json header);
  /// A row of the current task set.
  void add(const BenchRow& row);
  /// Ends the current task set: its rows become its summary rows. A set
  /// without rows (a shard that holds none of its tasks) is left out.
  void endTaskSet(const SummaryTaskSet& set);
  /// summary.md's text.
  std::string markdown() const;
  /// summary.json, with `extra` fields (wall_time_s, shards) added.
  nlohmann::json json(const nlohmann::json& extra) const;

 private:
  struct Tally {
    int runs = 0, successes = 0;
    std::vector<double> times, ratios, simplified_ratios, checks;
    std::vector<double> replans, global_times;  // planners that report ExecutionStats
  };
  nlohmann::json summary_;
  std::ostringstream table_, ceilings_;
  std::map<std::string, Tally> tally_;  // the current task set's, by planner name
  // The current task set's tasks: drivable and new obstacles, by task index.
  std::map<std::size_t, std::pair<bool, long>> tasks_;
};

}  // namespace qplan::bench
