#pragma once
// The paper's motion model (docs/paper-mapping.md §1): three actions relative to the heading,
// a1 = turn 45° left and step, a2 = step forward, a3 = turn 45° right and step.
// ActionSet::Paper3PlusSpin adds two actions that do not move: 3 = turn 90° left
// in place, 4 = turn 90° right in place (docs/beyond-the-paper.md, "A purely
// local policy for rooms and mazes"). Actions 0..2 mean the same in both sets.
#include <cmath>
#include <optional>

#include "qplan/grid/grid_map.hpp"

namespace qplan::grid {

inline constexpr int kHeadings = 8;
inline constexpr int kActions = 3;
inline constexpr int kTurnLeftAction = 0;   // a1
inline constexpr int kForwardAction = 1;    // a2
inline constexpr int kTurnRightAction = 2;  // a3
inline constexpr int kSpinLeftAction = 3;   // turn 90° left in place (Paper3PlusSpin)
inline constexpr int kSpinRightAction = 4;  // turn 90° right in place (Paper3PlusSpin)
inline constexpr int kMaxGridActions = 5;   // the largest action set's size

/// Number of actions of a set: 3 (Paper3) or 5 (Paper3PlusSpin).
inline constexpr int actionCount(ActionSet set) {
  return set == ActionSet::Paper3 ? kActions : kMaxGridActions;
}
/// True for the actions that turn in place (they never leave the cell).
inline constexpr bool isSpin(int action) {
  return action >= kSpinLeftAction;
}

/// Unit cell offset of heading h (h*45° CCW from +x).
inline constexpr int kHeadingDx[kHeadings] = {1, 1, 0, -1, -1, -1, 0, 1};
inline constexpr int kHeadingDy[kHeadings] = {0, 1, 1, 1, 0, -1, -1, -1};

inline int wrapHeading(int h) {
  return ((h % kHeadings) + kHeadings) % kHeadings;
}
inline bool isDiagonal(int heading) {
  return (heading & 1) != 0;
}
inline double stepLength(int heading) {
  return isDiagonal(heading) ? std::sqrt(2.0) : 1.0;
}

/// Rotates a lattice offset by -90°·quarter_turns: with quarter_turns =
/// heading / 2, the robot's egocentric frame in which forward is +u (axis
/// headings) or the (+u, +v) diagonal (diagonal headings).
inline void canonicalOffset(int dx, int dy, int quarter_turns, int& u, int& v) {
  switch (((quarter_turns % 4) + 4) % 4) {
    case 0:
      u = dx;
      v = dy;
      break;
    case 1:
      u = dy;
      v = -dx;
      break;
    case 2:
      u = -dx;
      v = -dy;
      break;
    default:
      u = -dy;
      v = dx;
      break;
  }
}

/// Heading after taking `action` (0..4) from `heading`.
inline int headingAfter(int heading, int action) {
  if (action == kSpinLeftAction) return wrapHeading(heading + 2);
  if (action == kSpinRightAction) return wrapHeading(heading - 2);
  return wrapHeading(heading + 1 - action);
}

/// Pose reached by `action` (0..4) ignoring obstacles; a spin keeps the cell.
inline GridPose kinematicStep(const GridPose& pose, int action) {
  const int h = headingAfter(pose.heading, action);
  if (isSpin(action)) return {pose.x, pose.y, h};
  return {pose.x + kHeadingDx[h], pose.y + kHeadingDy[h], h};
}

/// Euclidean length the robot travels with `action` from `pose`: 1 or sqrt(2)
/// cells for a step, 0 for a spin.
inline double moveLength(const GridPose& pose, int action) {
  return isSpin(action) ? 0.0 : stepLength(headingAfter(pose.heading, action));
}

/// True when the step collides: its target is occupied or off the map, or
/// (Forbid) a diagonal step passes an occupied orthogonal neighbour. A spin
/// collides only where the robot already is in an occupied cell.
bool stepCollides(const GridMap& map, const GridPose& pose, int action, CornerCutting rule);

/// The yaw of heading h: h * pi / 4 radians (h = 0..7 gives [0, 2 pi)).
double headingYaw(int heading);

/// The nearest of the 8 headings to `yaw` (radians, any finite value):
/// round(yaw / 45°) wrapped to 0..7, an odd multiple of 22.5° rounding away
/// from zero (std::lround's rule: 22.5° gives 1, -22.5° gives 7).
int nearestHeading(double yaw);

/// How far from a multiple of 45° (in units of 45°, inclusive) a yaw may be
/// and still be that lattice heading: rounding from h * pi / 4 and back.
inline constexpr double kLatticeHeadingTolerance = 1e-9;

/// The heading `yaw` is when it is a multiple of 45° (to within
/// kLatticeHeadingTolerance): nearestHeading(yaw); otherwise nullopt.
std::optional<int> latticeHeading(double yaw);

/// nearestHeading of the direction from `from` toward `to`. from != to.
/// (An integer offset never points at an odd multiple of 22.5°: no ties.)
int headingToward(GridCell from, GridCell to);

/// Euclidean length of a path of grid poses.
double pathLength(const std::vector<GridPose>& poses);

}  // namespace qplan::grid
