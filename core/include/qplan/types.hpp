#pragma once
// qplan's small value types that cross the plugin boundary. Frames: the world
// frame has x right and y up (mathematical orientation); angles grow
// counter-clockwise from +x, in radians unless a name says otherwise. Lengths
// are in map units (metres for real maps, cells for generated ones). Grid types
// (GridMap, GridCell, GridPose) live in libqplan_grid: qplan/grid/grid_map.hpp.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "qplan/action_mask.hpp"

namespace qplan {

/// Continuous pose in the world frame. yaw in radians, CCW from +x.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// How an episode ended (or that it has not). Expected results, not errors.
enum class Outcome { Running, Success, Collision, Truncated, Deadlock };
const char* toString(Outcome outcome);

/// A declared continuous box of features: element i lies in [low(i), high(i)].
struct BoxSpace {
  Eigen::VectorXd low;
  Eigen::VectorXd high;
  std::vector<std::string> names;
  int dim() const { return static_cast<int>(low.size()); }
};

/// A finite action set {0, ..., n-1}.
struct DiscreteSpace {
  int n = 0;
  std::vector<std::string> names;
};

/// One environment step as a learner sees it. Replay stores `terminated` only:
/// a truncated step still bootstraps.
struct Transition {
  Eigen::VectorXd observation;
  int action = 0;
  double reward = 0.0;
  Eigen::VectorXd next_observation;
  bool terminated = false;
  ActionMask next_mask;
};

/// A sampled mini-batch, column i is sample i. Sized once by resize() and then
/// reused, so that sampling and learning do not allocate.
struct Batch {
  Eigen::MatrixXd observations;        // obs_dim x size
  Eigen::VectorXi actions;             // size
  Eigen::VectorXd rewards;             // size
  Eigen::MatrixXd next_observations;   // obs_dim x size
  Eigen::VectorXd terminated;          // size, 1.0 or 0.0
  std::vector<ActionMask> next_masks;  // size
  Eigen::VectorXd weights;             // importance weights, 1.0 for uniform replay
  std::vector<std::size_t> indices;    // buffer slots, for update_priorities

  int size() const { return static_cast<int>(actions.size()); }
  void resize(int obs_dim, int batch_size);
};

}  // namespace qplan
