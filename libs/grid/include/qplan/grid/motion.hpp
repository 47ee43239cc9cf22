#pragma once
// The paper's motion model (docs/paper-mapping.md §1): three actions relative to the heading,
// a1 = turn 45° left and step, a2 = step forward, a3 = turn 45° right and step.
#include <cmath>

#include "qplan/grid/grid_map.hpp"

namespace qplan::grid {

inline constexpr int kHeadings = 8;
inline constexpr int kActions = 3;
inline constexpr int kTurnLeftAction = 0;   // a1
inline constexpr int kForwardAction = 1;    // a2
inline constexpr int kTurnRightAction = 2;  // a3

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

/// Heading after taking `action` from `heading`.
inline int headingAfter(int heading, int action) {
  return wrapHeading(heading + 1 - action);
}

/// Pose reached by `action` ignoring obstacles.
inline GridPose kinematicStep(const GridPose& pose, int action) {
  const int h = headingAfter(pose.heading, action);
  return {pose.x + kHeadingDx[h], pose.y + kHeadingDy[h], h};
}

/// True when the step collides: its target is occupied or off the map, or
/// (Forbid) a diagonal step passes an occupied orthogonal neighbour.
bool stepCollides(const GridMap& map, const GridPose& pose, int action, CornerCutting rule);

/// The nearest of the 8 headings pointing from `from` toward `to`
/// (ties broken toward the lower heading index). from != to.
int headingToward(GridCell from, GridCell to);

/// Euclidean length of a path of grid poses.
double pathLength(const std::vector<GridPose>& poses);

}  // namespace qplan::grid
