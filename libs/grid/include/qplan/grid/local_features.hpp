#pragma once
// Two local features of qplan's grid policies that are not sensor readings:
// the dead-end lookahead mask and the egocentric patch of visited cells
// (grid_env's `dead_end` mask and `memory_patch_radius`, docs/beyond-the-paper.md
// §8). They are free functions over callables, so that grid_env (which asks its
// GridMap) and the OMPL bridge (which asks a motion validator and its own
// visited set) compute the same thing from their own worlds.
//
// Frames: lattice cells and the 8 grid headings of qplan/grid/motion.hpp.
#include <Eigen/Core>

#include <cstdint>
#include <string>

#include "qplan/action_mask.hpp"
#include "qplan/grid/grid_map.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/grid/pose_table.hpp"
#include "qplan/types.hpp"

namespace qplan::grid {

/// A hash key for a lattice pose (cell and heading).
inline std::uint64_t poseKey(const GridPose& p) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(p.x)) << 32) ^
         (static_cast<std::uint64_t>(static_cast<std::uint32_t>(p.y)) << 3) ^
         static_cast<std::uint64_t>(p.heading & 7);
}

/// Deadlock detection for a deterministic policy, grid_env's rule: a repeated
/// pose is a loop, except with the memory patch, whose state also holds the
/// visited cells; there it is a loop only if no new cell was visited since
/// the pose was last seen (the same `memory_stamp`, e.g. the visited-cell
/// count; pass a constant without a memory patch). clear() keeps the storage,
/// so a detector reused across episodes stops allocating once it has held
/// the longest one (PoseTable).
class LoopDetector {
 public:
  void clear() { stamps_.clear(); }
  /// Records `pose` and tells whether the policy is in a loop there.
  bool repeats(const GridPose& pose, std::int64_t memory_stamp) {
    const auto [stamp, inserted] = stamps_.tryEmplace(poseKey(pose), memory_stamp);
    if (inserted) return false;
    const bool loop = *stamp == memory_stamp;
    *stamp = memory_stamp;
    return loop;
  }

 private:
  PoseTable stamps_;
};

/// Whether some sequence of `depth` collision-free steps starts at `pose`
/// (reaching `goal` earlier also counts). `step_free(pose, action)` tells
/// whether that one step is collision-free. Depth-first: at most 3^depth
/// calls, far fewer when the first branches succeed.
template <class StepFree>
bool canContinue(const GridPose& pose, GridCell goal, int depth, StepFree&& step_free) {
  if (depth == 0 || pose.cell() == goal) return true;
  for (int a = 0; a < kActions; ++a)
    if (step_free(pose, a) && canContinue(kinematicStep(pose, a), goal, depth - 1, step_free))
      return true;
  return false;
}

/// Clears from `mask` each allowed action among 0..action_count-1 whose step
/// from `pose` is not collision-free (`step_free(pose, action)`, asked of
/// allowed actions only, in index order): the motion-validity mask.
template <class StepFree>
void maskBlockedSteps(ActionMask& mask, const GridPose& pose, int action_count,
                      StepFree&& step_free) {
  for (int a = 0; a < action_count; ++a)
    if (mask.allowed(a) && !step_free(pose, a)) mask.set(a, false);
}

/// The actions whose step is collision-free and after which `depth` further
/// collision-free steps remain possible: a pocket that the three-action turning
/// radius cannot leave is masked before the robot drives into it.
/// `can_continue(pose, depth)` answers canContinue for the goal.
template <class StepFree, class CanContinue>
ActionMask deadEndFreeMaskOver(const GridPose& pose, int depth, StepFree&& step_free,
                               CanContinue&& can_continue) {
  ActionMask mask = ActionMask::all(kActions);
  for (int a = 0; a < kActions; ++a)
    if (!step_free(pose, a) || !can_continue(kinematicStep(pose, a), depth)) mask.set(a, false);
  return mask;
}
template <class StepFree>
ActionMask deadEndFreeMask(const GridPose& pose, GridCell goal, int depth, StepFree&& step_free) {
  return deadEndFreeMaskOver(pose, depth, step_free, [&](const GridPose& p, int d) {
    return canContinue(p, goal, d, step_free);
  });
}

/// canContinue and deadEndFreeMask with canContinue's answers memoised per
/// pose and depth across calls: the same answers, but the lookahead of the
/// next step reuses the subtrees this step explored. The answers hold for
/// one goal and one world (one query): clear() when either changes. Depth
/// 1..15. Not thread safe.
class LookaheadMemo {
 public:
  void clear() { answers_.clear(); }

  template <class StepFree>
  bool canContinue(const GridPose& pose, GridCell goal, int depth, StepFree&& step_free) {
    if (depth == 0 || pose.cell() == goal) return true;
    // Bit depth: known; bit 16 + depth: can continue.
    const std::int64_t known = std::int64_t{1} << depth, yes = std::int64_t{1} << (16 + depth);
    if (const std::int64_t* a = answers_.find(poseKey(pose)); a != nullptr && (*a & known) != 0)
      return (*a & yes) != 0;
    bool result = false;
    for (int a = 0; a < kActions && !result; ++a)
      result =
          step_free(pose, a) && canContinue(kinematicStep(pose, a), goal, depth - 1, step_free);
    *answers_.tryEmplace(poseKey(pose), 0).first |= known | (result ? yes : 0);
    return result;
  }

  template <class StepFree>
  ActionMask deadEndFreeMask(const GridPose& pose, GridCell goal, int depth, StepFree&& step_free) {
    return deadEndFreeMaskOver(pose, depth, step_free, [&](const GridPose& p, int d) {
      return canContinue(p, goal, d, step_free);
    });
  }

 private:
  PoseTable answers_;
};

/// Number of features of a visited-cell patch of `radius`: a
/// (2r+1) x (2r+1) window without its centre.
inline int visitedPatchSize(int radius) {
  const int side = 2 * radius + 1;
  return side * side - 1;
}

/// Appends the patch's features (names visited_patch_i, range [0, 1]) to an
/// observation space, as grid_env appends them to its sensor's.
inline void appendVisitedPatchFeatures(BoxSpace& space, int radius) {
  const int cells = visitedPatchSize(radius);
  const auto dim = space.low.size();
  space.low.conservativeResize(dim + cells);
  space.high.conservativeResize(dim + cells);
  space.low.tail(cells).setZero();
  space.high.tail(cells).setOnes();
  for (int i = 0; i < cells; ++i) space.names.push_back("visited_patch_" + std::to_string(i));
}

/// Writes the egocentric patch of visited cells around `pose` into `out`
/// (visitedPatchSize(radius) values, 1 = visited, 0 = not or off the map),
/// row-major in the robot frame of canonicalOffset, centre left out.
/// `visited(x, y)` answers for any lattice cell, including off-map ones.
template <class Visited>
void writeVisitedPatch(const GridPose& pose, int radius, Visited&& visited,
                       Eigen::Ref<Eigen::VectorXd> out) {
  out.setZero();
  const int side = 2 * radius + 1;
  const int centre = radius * side + radius;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      if ((dx == 0 && dy == 0) || !visited(pose.x + dx, pose.y + dy)) continue;
      int u = 0, v = 0;
      canonicalOffset(dx, dy, pose.heading / 2, u, v);
      const int flat = (v + radius) * side + (u + radius);
      out(flat < centre ? flat : flat - 1) = 1.0;
    }
}

}  // namespace qplan::grid
