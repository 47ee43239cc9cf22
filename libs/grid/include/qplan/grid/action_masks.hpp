#pragma once
// Action masks (docs/paper-mapping.md §9): none, table1, sensor_rule, motion_valid, and
// intersections of them; plus qplan's dead_end lookahead (not in the paper).
#include <array>
#include <map>
#include <string>
#include <vector>

#include "qplan/action_mask.hpp"
#include "qplan/grid/grid_map.hpp"

namespace qplan::grid {

/// Paper Table 1 as data: reading (D_UL, D_U, D_UR) -> allowed action bits.
class RulesTable {
 public:
  /// Parses the CSV format of configs/rules/table1.csv; throws FileFormatError
  /// naming file and line.
  static RulesTable load(const std::string& path);
  static RulesTable parse(const std::string& text, const std::string& source);
  /// Allowed actions for a reading; all three when the reading is not listed.
  ActionMask allowed(const std::array<int, 3>& reading) const;
  std::size_t size() const { return rows_.size(); }

 private:
  std::map<std::array<int, 3>, std::uint64_t> rows_;
};

/// The table's rule for every reading: an action whose sector reads 1 is not allowed.
ActionMask sensorRuleMask(const std::array<int, 3>& reading);

/// Actions whose step does not collide under the motion model.
ActionMask motionValidMask(const GridMap& map, const GridPose& pose, CornerCutting rule);

/// Actions after which some `depth` further actions avoid collision (or the
/// goal is reached on the way): a local lookahead that keeps the robot out of
/// pockets its turning radius cannot leave. It looks only at cells within
/// depth + 1 steps, i.e. inside a sensor patch of that radius.
ActionMask deadEndFreeMask(const GridMap& map, const GridPose& pose, GridCell goal,
                           CornerCutting rule, int depth);

struct MaskModes {
  bool table1 = false;
  bool sensor_rule = false;
  bool motion_valid = false;
  bool dead_end = false;
  bool any() const { return table1 || sensor_rule || motion_valid || dead_end; }
  bool needsReading() const { return table1 || sensor_rule; }
  /// From config strings; "none" alone means no mask. Throws std::invalid_argument.
  static MaskModes parse(const std::vector<std::string>& modes);
};

}  // namespace qplan::grid
