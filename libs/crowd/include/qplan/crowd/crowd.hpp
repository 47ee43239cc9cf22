#pragma once
// Agent motion models of the crowd world: constant velocity ("linear"),
// ORCA (van den Berg, Guy, Lin & Manocha 2011, agents and convex box walls)
// and social force (Helbing & Molnar 1995, in CrowdNav++'s velocity form).
// Units: metres, seconds, metres per second; world frame of qplan/types.hpp.
// Everything here is deterministic: the same agents in the same order give
// bit-identical velocities and positions. Sources of the defaults:
// docs/crowd.md, "Motion models".
#include <limits>
#include <string>
#include <vector>

#include "qplan/crowd/geometry.hpp"

namespace qplan::crowd {

enum class MotionModel { Linear, Orca, SocialForce };
/// "linear", "orca", "social_force".
const char* toString(MotionModel model);
/// Parses toString's names; false (out untouched) for any other name.
bool parseMotionModel(const std::string& name, MotionModel& out);

/// One disc-shaped agent. The robot is an agent too, with controlled = false.
struct Agent {
  Vec2 position{0.0, 0.0};
  Vec2 velocity{0.0, 0.0};  // held over the last step
  Vec2 goal{0.0, 0.0};
  double radius = 0.3;
  /// Preferred speed: the speed it walks at towards its goal, and the largest
  /// speed a model may choose unless max_speed is larger.
  double preferred_speed = 1.0;
  /// > preferred_speed: the largest speed a model may choose when avoiding
  /// (CrowdNav's ORCA humans walk at min(1, v_pref) and avoid at up to
  /// v_pref); otherwise preferred_speed is the limit. See speedLimit().
  double max_speed = 0.0;
  MotionModel model = MotionModel::Orca;
  /// Whether other agents see, and so avoid, this agent (CrowdNav's invisible
  /// robot: false).
  bool visible = true;
  /// True: Crowd::step chooses its velocity and moves it. False: the caller
  /// sets position and velocity (the robot); step() leaves it alone.
  bool controlled = true;
};

/// The largest speed any model chooses for `agent`.
inline double speedLimit(const Agent& agent) {
  return agent.max_speed > agent.preferred_speed ? agent.max_speed : agent.preferred_speed;
}

/// ORCA's parameters (RVO2's names; CrowdNav's values as defaults).
struct OrcaParams {
  double neighbor_distance = 10.0;      // agents farther than this are ignored
  int max_neighbors = 10;               // the nearest ones are kept
  double time_horizon = 5.0;            // s, for other agents
  double time_horizon_obstacles = 5.0;  // s, for walls
  /// Added to every radius inside ORCA only (CrowdNav: 0.01 + safety_space).
  double radius_margin = 0.01;
  /// Share of the avoidance an agent takes on against another agent: 0.5 is
  /// ORCA's reciprocity, 1 takes all of it.
  double responsibility = 0.5;
};

/// Social force parameters (CrowdNav++'s A, B, KI as defaults).
struct SocialForceParams {
  double A = 2.0;                   // interaction strength, m/s^2
  double B = 1.0;                   // interaction range, m
  double KI = 1.0;                  // inverse relaxation time, 1/s
  double neighbor_distance = 10.0;  // agents (and walls) farther are ignored
};

/// The velocity an agent wants before avoiding anything: towards its goal
/// at its preferred speed, slowing linearly within one preferred-speed step
/// (dt) of the goal so that it stops on it; zero at the goal. Throws
/// std::invalid_argument unless dt is positive and finite.
Vec2 preferredVelocity(const Agent& agent, double dt);

/// A uniform grid hash over points, for neighbour queries in time linear in
/// the number of agents. Rebuilt by build(); not thread safe while building,
/// queries are const and may run concurrently.
class NeighborGrid {
 public:
  /// Indexes `points`; precondition: cell_size > 0, points finite.
  void build(const std::vector<Vec2>& points, double cell_size);
  /// Indices of the points within `radius` of `centre` (inclusive), ascending.
  void query(const Vec2& centre, double radius, std::vector<int>& out) const;
  /// Indices of the `count` points nearest to `centre` within `radius`
  /// (inclusive; fewer if fewer are that close), nearest first, ties by the
  /// lower index. Reads the cells in rings around the centre until no unread
  /// cell can hold a nearer point.
  void nearest(const Vec2& centre, double radius, int count, std::vector<int>& out) const;

 private:
  double cell_size_ = 1.0;
  Vec2 origin_{0.0, 0.0};
  int columns_ = 0, rows_ = 0;
  std::vector<int> cell_start_;       // CSR layout: points of cell c are
  std::vector<int> cell_points_;      // cell_points_[cell_start_[c] .. cell_start_[c+1])
  std::vector<Vec2> cell_positions_;  // their positions, in the same order
  std::vector<Vec2> points_;
};

/// A uniform grid over boxes (the walls): each box is listed in every cell it
/// overlaps, so that a query reads only the boxes near its centre. Same
/// threading rules as NeighborGrid.
class BoxGrid {
 public:
  /// Indexes `boxes`; precondition: cell_size > 0, boxes finite. The cell
  /// size is enlarged where needed to keep the cells at most linear in the
  /// number of boxes.
  void build(const std::vector<Box>& boxes, double cell_size);
  /// Indices of the boxes within `radius` of `centre` (pointBoxDistance,
  /// inclusive), ascending.
  void query(const Vec2& centre, double radius, std::vector<int>& out) const;

 private:
  double cell_size_ = 1.0;
  Vec2 origin_{0.0, 0.0};
  int columns_ = 0, rows_ = 0;
  std::vector<int> cell_start_;  // CSR layout, as in NeighborGrid
  std::vector<int> cell_boxes_;
  std::vector<int> box_cells_;  // per box: the column and row of its first cell
  std::vector<Box> boxes_;
};

/// One ORCA constraint: the velocities v with (v - point) . normal >= 0
/// (|normal| = 1). Crowd keeps its scratch in these; docs/crowd.md, "Motion models".
struct VelocityHalfPlane {
  Vec2 point{0.0, 0.0};
  Vec2 normal{1.0, 0.0};
};

/// A set of agents and static walls, stepped together.
/// Not thread safe; one Crowd per environment.
class Crowd {
 public:
  Crowd() = default;
  Crowd(const OrcaParams& orca, const SocialForceParams& social_force);

  /// Replaces the walls (convex boxes that ORCA and social force avoid).
  void setWalls(std::vector<Box> walls);
  const std::vector<Box>& walls() const { return walls_; }

  /// The agents, in a fixed order; the caller may add, remove and edit them
  /// between steps.
  std::vector<Agent>& agents() { return agents_; }
  const std::vector<Agent>& agents() const { return agents_; }

  /// Advances time by dt > 0: every controlled agent's new velocity is chosen
  /// from the state at the start of the step (all from the same state), then
  /// every controlled agent moves by velocity * dt. A model never chooses a
  /// speed above the agent's speedLimit(). Does not allocate once the
  /// scratch has grown to the crowd's size. Throws std::invalid_argument for
  /// a dt that is not positive and finite, or a non-finite position.
  void step(double dt);

  /// The velocity agents()[self] would choose now under `model`, seeing the
  /// visible agents other than itself and the walls; its own `controlled` and
  /// `model` are ignored. For robot policies that act like a human model.
  /// Throws std::out_of_range for a bad index, else as step().
  /// With a finite `sensing_range` it sees only the agents whose surface lies
  /// within that distance of its own (CrowdNav++'s robot sensor range).
  Vec2 velocityFor(int self, MotionModel model, double dt,
                   double sensing_range = std::numeric_limits<double>::infinity()) const;

  const OrcaParams& orcaParams() const { return orca_; }
  const SocialForceParams& socialForceParams() const { return social_force_; }

 private:
  OrcaParams orca_;
  SocialForceParams social_force_;
  std::vector<Agent> agents_;
  std::vector<Box> walls_;
  BoxGrid wall_grid_;  // rebuilt by setWalls()
  // Scratch, reused so that step() does not allocate in steady state.
  mutable NeighborGrid agent_grid_;   // over the visible agents only
  mutable std::vector<int> visible_;  // grid index -> agent index, ascending
  mutable std::vector<Vec2> scratch_points_;
  mutable std::vector<int> scratch_neighbors_;
  mutable std::vector<int> scratch_walls_;
  mutable std::vector<VelocityHalfPlane> scratch_lines_, scratch_projected_;
  std::vector<Vec2> new_velocities_;

  /// Indexes the visible agents' current positions.
  void indexAgents() const;
  /// The velocity of agents_[self] under `model`, from the indexed state.
  Vec2 chooseVelocity(int self, MotionModel model, double dt, double sensing_range) const;
  /// scratch_neighbors_: the visible agents other than `self` within
  /// `radius` of it; with max_count >= 0 only the max_count nearest, nearest
  /// first (ties by index), else all of them in ascending index order.
  void gatherNeighbors(int self, double radius, int max_count) const;
};

}  // namespace qplan::crowd
