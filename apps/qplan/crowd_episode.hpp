#pragma once
// One episode of a crowd dump (`qplan eval --dump-episodes` of crowd_env;
// the format is docs/crowd.md, "Episode dumps, the verifier and pictures"),
// as much of it as `qplan render` draws, read and checked.
#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace qplan::app {

struct CrowdEpisode {
  std::string source;   ///< "FILE:LINE", for messages
  std::string seed;     ///< as written in the dump ("?" when absent)
  std::string outcome;  ///< "success", "collision", "truncated" (or what the dump says)
  double dt = 0.25;     ///< seconds per step, > 0
  double robot_radius = 0.3;
  Eigen::Vector2d goal{0.0, 0.0};
  double goal_tolerance = 0.0;
  std::vector<std::array<double, 4>> walls;  ///< [xmin, ymin, xmax, ymax]
  std::vector<double> human_radii;
  std::vector<Eigen::Vector3d> robot_poses;  ///< steps + 1 rows: x, y, yaw
  /// (steps + 1) x humans positions, row-major: humanAt(row, h).
  std::vector<Eigen::Vector2d> human_positions;
  /// Humans replaced after a step (the dump's optional human_respawns):
  /// in the step into `row`, human `human` moved to `before`; humanAt(row,
  /// human) is its replacement's start.
  struct Respawn {
    std::size_t row = 0, human = 0;
    Eigen::Vector2d before{0.0, 0.0};
  };
  std::vector<Respawn> respawns;
  std::string collision_with;  ///< "", "human" or "wall"
  int collision_index = -1;

  std::size_t steps() const { return robot_poses.size() - 1; }
  std::size_t humans() const { return human_radii.size(); }
  const Eigen::Vector2d& humanAt(std::size_t row, std::size_t h) const {
    return human_positions[row * humans() + h];
  }
  /// Where human h was at the end of the step into `row` (row >= 1): humanAt
  /// unless it was replaced after that step.
  const Eigen::Vector2d& humanEndOfStep(std::size_t row, std::size_t h) const {
    for (const Respawn& r : respawns)
      if (r.row == row && r.human == h) return r.before;
    return humanAt(row, h);
  }
};

/// Episode `index` (0-based line of the dump `path`, gzip when the name ends
/// in .gz, streamed through runtime::DumpLineReader up to that line). Throws
/// FileFormatError naming the file (and line, and key) when it cannot be read,
/// the line is not JSON, has no "crowd" record or a malformed one (a missing
/// key, a non-finite number, rows of the wrong length, radii < 0, dt <= 0);
/// ConfigError naming --episode when the dump has no line `index`.
CrowdEpisode readCrowdEpisode(const std::string& path, long index);

}  // namespace qplan::app
