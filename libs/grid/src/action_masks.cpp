#include "qplan/grid/action_masks.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/grid/local_features.hpp"
#include "qplan/grid/motion.hpp"

namespace qplan::grid {

RulesTable RulesTable::load(const std::string& path) {
  return parse(readInputFile(path, "rules table", InputKind::DataFile, kMaxDataFileBytes), path);
}

RulesTable RulesTable::parse(const std::string& text, const std::string& source) {
  RulesTable table;
  std::istringstream lines(text);
  std::string line;
  int line_no = 0;
  bool header_seen = false;
  while (std::getline(lines, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    auto bad = [&](const std::string& what) {
      return FileFormatError(source + ":" + std::to_string(line_no) + ": " + what);
    };
    if (!header_seen) {
      if (line != "D_UL,D_U,D_UR,a1,a2,a3")
        throw bad("expected the header 'D_UL,D_U,D_UR,a1,a2,a3', got '" + line + "'");
      header_seen = true;
      continue;
    }
    std::vector<int> fields;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) {
      if (field.size() != 1 || field[0] < '0' || field[0] > '9')
        throw bad("expected a single digit, got '" + field + "'");
      fields.push_back(field[0] - '0');
    }
    if (fields.size() != 6) throw bad("expected 6 fields, got " + std::to_string(fields.size()));
    for (int i = 0; i < 3; ++i)
      if (fields[i] > 3) throw bad("sensor readings are 0..3, got " + std::to_string(fields[i]));
    std::uint64_t bits = 0;
    for (int a = 0; a < 3; ++a) {
      if (fields[3 + a] > 1) throw bad("action marks are 0 or 1");
      if (fields[3 + a]) bits |= 1ULL << a;
    }
    const std::array<int, 3> reading{fields[0], fields[1], fields[2]};
    if (!table.rows_.emplace(reading, bits).second) throw bad("duplicate reading");
  }
  if (!header_seen) throw FileFormatError(source + ": rules table is empty");
  return table;
}

ActionMask RulesTable::allowed(const std::array<int, 3>& reading) const {
  const auto it = rows_.find(reading);
  return it == rows_.end() ? ActionMask::all(3) : ActionMask::fromBits(3, it->second);
}

ActionMask sensorRuleMask(const std::array<int, 3>& reading) {
  ActionMask m = ActionMask::all(3);
  for (int a = 0; a < 3; ++a)
    if (reading[a] == 1) m.set(a, false);
  return m;
}

ActionMask motionValidMask(const GridMap& map, const GridPose& pose, CornerCutting rule) {
  ActionMask m = ActionMask::all(kActions);
  for (int a = 0; a < kActions; ++a)
    if (stepCollides(map, pose, a, rule)) m.set(a, false);
  return m;
}

ActionMask deadEndFreeMask(const GridMap& map, const GridPose& pose, GridCell goal,
                           CornerCutting rule, int depth) {
  return grid::deadEndFreeMask(pose, goal, depth, [&](const GridPose& p, int action) {
    return !stepCollides(map, p, action, rule);
  });
}

MaskModes MaskModes::parse(const std::vector<std::string>& modes) {
  MaskModes m;
  for (const auto& mode : modes) {
    if (mode == "none") {
      if (modes.size() > 1)
        throw std::invalid_argument("'none' cannot be combined with other modes");
    } else if (mode == "table1") {
      m.table1 = true;
    } else if (mode == "sensor_rule") {
      m.sensor_rule = true;
    } else if (mode == "motion_valid") {
      m.motion_valid = true;
    } else if (mode == "dead_end") {
      m.dead_end = true;
    } else {
      throw std::invalid_argument("unknown mask mode '" + mode +
                                  "' (expected none, table1, sensor_rule, motion_valid, dead_end, "
                                  "or a list of them for their intersection)");
    }
  }
  return m;
}

}  // namespace qplan::grid
