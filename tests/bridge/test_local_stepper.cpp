// LocalPolicyStepper (issue #4 §4): greedy policy steps toward sub-goals on
// 21x21 grids, with issue #2's recommended weights.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <ompl/base/ScopedState.h>

#include "qplan/bridge/local_policy_stepper.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/rng.hpp"

namespace ob = ompl::base;
using namespace qplan;
using namespace qplan::bridge;

namespace {

const std::string kSrc = QPLAN_SOURCE_DIR;
const std::string kConfig = kSrc + "/docs/results/weights/qplan-empty-seed1.yaml";
const std::string kWeights = kSrc + "/docs/results/weights/qplan-empty-seed1.qpw";
constexpr int kBudget = 168;

Eigen::Vector2d centre(GridCell c) {
  return {c.x + 0.5, c.y + 0.5};
}

struct Drive {
  StepStatus last = StepStatus::Advanced;
  int steps = 0;
  int invalid = 0;  // returned states that are invalid or whose motion fails
};

// Steps from `state` toward `subgoal` until a non-Advanced status or the
// budget; `state` ends at the last returned state.
Drive drive(LocalPolicyStepper& stepper, const ob::SpaceInformationPtr& si, ob::State* state,
            const Eigen::Vector2d& subgoal, int budget = kBudget) {
  Drive d;
  ob::State* next = si->allocState();
  while (d.steps < budget) {
    const StepOutcome out = stepper.step(state, subgoal, next);
    ++d.steps;
    d.last = out.status;
    if (!si->isValid(next) || !si->checkMotion(state, next)) ++d.invalid;
    si->copyState(state, next);
    if (out.status != StepStatus::Advanced) break;
  }
  si->freeState(next);
  return d;
}

double reachRate(SpaceKind kind, int problems) {
  GridMap map(21, 21);
  auto si = makeSpaceInformation(map, RobotShape::point(), kind);
  LocalPolicyStepper stepper(si, policyPlannerConfigFromFile(kConfig, kWeights));
  Rng rng(2024);
  int reached = 0, invalid = 0;
  ob::ScopedState<> state(si->getStateSpace());
  for (int i = 0; i < problems; ++i) {
    GridCell s, g;
    do {
      s = {rng.uniformInt(0, 20), rng.uniformInt(0, 20)};
      g = {rng.uniformInt(0, 20), rng.uniformInt(0, 20)};
    } while (std::hypot(s.x - g.x, s.y - g.y) < 3.0);
    poseToState(kind, {s.x + 0.5, s.y + 0.5, rng.uniformInt(0, 7) * M_PI / 4.0}, state.get());
    stepper.reset();
    const Drive d = drive(stepper, si, state.get(), centre(g));
    invalid += d.invalid;
    if (d.last == StepStatus::ReachedSubgoal) {
      ++reached;
      EXPECT_EQ(stepper.cellOf(Eigen::Vector2d(stateToPose(kind, state.get()).x,
                                               stateToPose(kind, state.get()).y)),
                g);
    }
  }
  EXPECT_EQ(invalid, 0);
  const double rate = static_cast<double>(reached) / problems;
  std::printf("LocalPolicyStepper %s: reached %d/%d (%.1f%%)\n",
              kind == SpaceKind::SE2 ? "SE2" : "R2", reached, problems, 100.0 * rate);
  return rate;
}

}  // namespace

TEST(LocalPolicyStepper, ReachesSeededSubgoalsSE2) {
  EXPECT_GE(reachRate(SpaceKind::SE2, 200), 0.95);
}

TEST(LocalPolicyStepper, ReachesSeededSubgoalsR2) {
  EXPECT_GE(reachRate(SpaceKind::R2, 200), 0.95);
}

TEST(LocalPolicyStepper, AlreadyAtSubgoalDoesNotMove) {
  GridMap map(21, 21);
  auto si = makeSpaceInformation(map, RobotShape::point(), SpaceKind::SE2);
  LocalPolicyStepper stepper(si, policyPlannerConfigFromFile(kConfig, kWeights));
  ob::ScopedState<> s(si->getStateSpace()), n(si->getStateSpace());
  poseToState(SpaceKind::SE2, {5.5, 5.5, 0.0}, s.get());
  const StepOutcome out = stepper.step(s.get(), {5.2, 5.9}, n.get());
  EXPECT_EQ(out.status, StepStatus::ReachedSubgoal);
  EXPECT_EQ(out.action, -1);
  EXPECT_DOUBLE_EQ(si->distance(s.get(), n.get()), 0.0);
}

TEST(LocalPolicyStepper, SnapsOffGridStateFirst) {
  GridMap map(21, 21);
  auto si = makeSpaceInformation(map, RobotShape::point(), SpaceKind::SE2);
  LocalPolicyStepper stepper(si, policyPlannerConfigFromFile(kConfig, kWeights));
  ob::ScopedState<> s(si->getStateSpace()), n(si->getStateSpace());
  poseToState(SpaceKind::SE2, {3.2, 4.7, 0.7}, s.get());
  const StepOutcome out = stepper.step(s.get(), {15.5, 15.5}, n.get());
  EXPECT_EQ(out.status, StepStatus::Advanced);
  EXPECT_EQ(out.action, -1);
  const Pose2D p = stateToPose(SpaceKind::SE2, n.get());
  EXPECT_DOUBLE_EQ(p.x, 3.5);
  EXPECT_DOUBLE_EQ(p.y, 4.5);
  EXPECT_NEAR(p.yaw, M_PI / 4.0, 1e-9);
  EXPECT_TRUE(si->checkMotion(s.get(), n.get()));
}

TEST(LocalPolicyStepper, WallAheadBlocksOrDetoursWithValidStates) {
  for (SpaceKind kind : {SpaceKind::SE2, SpaceKind::R2}) {
    GridMap map(21, 21);
    for (int y = 4; y <= 16; ++y) map.setOccupied(12, y, true);
    auto si = makeSpaceInformation(map, RobotShape::point(), kind);
    LocalPolicyStepper stepper(si, policyPlannerConfigFromFile(kConfig, kWeights));
    int reached = 0;
    for (int sx : {8, 10, 11}) {
      for (int sy : {7, 10, 13}) {
        ob::ScopedState<> s(si->getStateSpace());
        poseToState(kind, {sx + 0.5, sy + 0.5, 0.0}, s.get());  // facing +x, the wall
        stepper.reset();
        const Drive d = drive(stepper, si, s.get(), centre({16, 10}));
        EXPECT_EQ(d.invalid, 0) << sx << "," << sy;
        if (d.last == StepStatus::ReachedSubgoal)
          ++reached;
        else
          EXPECT_NE(d.last, StepStatus::Advanced) << "budget exhausted";
      }
    }
    std::printf("wall ahead (%s): reached %d/9, the rest blocked or deadlocked\n",
                kind == SpaceKind::SE2 ? "SE2" : "R2", reached);
  }
}

TEST(LocalPolicyStepper, StepIntoWallIsNeverReturned) {
  GridMap map(21, 21);
  for (int y = 0; y <= 20; ++y) map.setOccupied(12, y, true);  // a full wall: unreachable
  auto si = makeSpaceInformation(map, RobotShape::point(), SpaceKind::SE2);
  LocalPolicyStepper stepper(si, policyPlannerConfigFromFile(kConfig, kWeights));
  ob::ScopedState<> s(si->getStateSpace());
  poseToState(SpaceKind::SE2, {11.5, 10.5, 0.0}, s.get());
  const Drive d = drive(stepper, si, s.get(), centre({16, 10}), 500);
  EXPECT_EQ(d.invalid, 0);
  EXPECT_TRUE(d.last == StepStatus::Blocked || d.last == StepStatus::Deadlock) << toString(d.last);
  EXPECT_LT(stateToPose(SpaceKind::SE2, s.get()).x, 12.0);
}

TEST(LocalPolicyStepper, ReportsDeadlockOnForcedLoop) {
  // The caller moves the robot back to where it was: the greedy step from the
  // same pose repeats its previous result.
  GridMap map(21, 21);
  auto si = makeSpaceInformation(map, RobotShape::point(), SpaceKind::SE2);
  LocalPolicyStepper stepper(si, policyPlannerConfigFromFile(kConfig, kWeights));
  ob::ScopedState<> s(si->getStateSpace()), n(si->getStateSpace());
  poseToState(SpaceKind::SE2, {3.5, 3.5, 0.0}, s.get());
  const Eigen::Vector2d g = centre({15, 15});
  EXPECT_EQ(stepper.step(s.get(), g, n.get()).status, StepStatus::Advanced);
  EXPECT_EQ(stepper.step(s.get(), g, n.get()).status, StepStatus::Deadlock);
  EXPECT_TRUE(si->checkMotion(s.get(), n.get()));
  stepper.reset();
  EXPECT_EQ(stepper.step(s.get(), g, n.get()).status, StepStatus::Advanced);
  // A new sub-goal clears the memory as well.
  EXPECT_EQ(stepper.step(s.get(), centre({15, 16}), n.get()).status, StepStatus::Advanced);
}

TEST(LocalPolicyStepper, FollowsAChainOfWaypoints) {
  for (SpaceKind kind : {SpaceKind::SE2, SpaceKind::R2}) {
    GridMap map(21, 21);
    auto si = makeSpaceInformation(map, RobotShape::point(), kind);
    LocalPolicyStepper stepper(si, policyPlannerConfigFromFile(kConfig, kWeights));
    ob::ScopedState<> s(si->getStateSpace());
    poseToState(kind, {2.5, 2.5, 0.0}, s.get());
    const std::vector<GridCell> waypoints{{17, 3}, {17, 17}, {3, 17}};
    for (const GridCell& w : waypoints) {
      const Drive d = drive(stepper, si, s.get(), centre(w));
      EXPECT_EQ(d.invalid, 0);
      ASSERT_EQ(d.last, StepStatus::ReachedSubgoal) << toString(d.last);
      const Pose2D p = stateToPose(kind, s.get());
      EXPECT_EQ(stepper.cellOf({p.x, p.y}), w);
    }
  }
}

// ---------------------------------------------------------- turning in place

namespace {

const std::string kDenseStage = kSrc + "/docs/results/curriculum/qplan/double_bp_q/dense/";

PolicyPlannerConfig denseStagePolicy() {
  return policyPlannerConfigFromFile(kDenseStage + "config.yaml", kDenseStage + "weights.qpw");
}

// Steps until the sub-goal, Blocked or Deadlock (Rotated and Advanced go on).
Drive driveTurning(LocalPolicyStepper& stepper, const ob::SpaceInformationPtr& si, ob::State* state,
                   const Eigen::Vector2d& subgoal, int budget, int* rotations) {
  Drive d;
  ob::State* next = si->allocState();
  while (d.steps < budget) {
    const StepOutcome out = stepper.step(state, subgoal, next);
    ++d.steps;
    d.last = out.status;
    if (!si->isValid(next) || !si->checkMotion(state, next)) ++d.invalid;
    if (out.status == StepStatus::Rotated) ++*rotations;
    si->copyState(state, next);
    if (out.status != StepStatus::Advanced && out.status != StepStatus::Rotated) break;
  }
  si->freeState(next);
  return d;
}

}  // namespace

TEST(LocalPolicyStepper, TurnsInPlaceOutOfADeadEndCorridor) {
  // A 1-cell corridor along x, closed at x = 10; the robot at its end faces
  // the wall and the sub-goal is behind it. The three forward actions all
  // collide; turning in place, then driving back, reaches it.
  GridMap map(12, 3);
  for (int x = 0; x < 12; ++x) {
    map.setOccupied(x, 0, true);
    map.setOccupied(x, 2, true);
  }
  map.setOccupied(10, 1, true);
  map.setOccupied(11, 1, true);
  for (SpaceKind kind : {SpaceKind::SE2, SpaceKind::R2}) {
    auto si = makeSpaceInformation(map, RobotShape::circle(0.25), kind);
    LocalPolicyStepper stepper(si, denseStagePolicy());
    ob::ScopedState<> s(si->getStateSpace());
    poseToState(kind, {9.5, 1.5, 0.0}, s.get());
    ob::ScopedState<> n(si->getStateSpace());
    // Without turning: stuck. (R2 starts facing the sub-goal, so only SE2.)
    if (kind == SpaceKind::SE2) {
      EXPECT_EQ(stepper.step(s.get(), centre({1, 1}), n.get()).status, StepStatus::Blocked);
    }
    stepper.setTurnInPlace(true);
    stepper.reset();
    int rotations = 0;
    const Drive d = driveTurning(stepper, si, s.get(), centre({1, 1}), 60, &rotations);
    EXPECT_EQ(d.invalid, 0);
    EXPECT_EQ(d.last, StepStatus::ReachedSubgoal) << toString(d.last);
    if (kind == SpaceKind::SE2) {
      EXPECT_EQ(rotations, 3);  // to 135°; the policy's left turn does the rest
    }
  }
}

TEST(LocalPolicyStepper, TurningInPlaceStopsAfterAFullTurn) {
  // Enclosed in one cell: every heading is blocked, so the spin recovery
  // comes back to its first heading and reports Deadlock, never an invalid
  // state.
  GridMap map(3, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x)
      if (x != 1 || y != 1) map.setOccupied(x, y, true);
  auto si = makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::SE2);
  LocalPolicyStepper stepper(si, denseStagePolicy());
  stepper.setTurnInPlace(true);
  ob::ScopedState<> s(si->getStateSpace());
  poseToState(SpaceKind::SE2, {1.5, 1.5, 0.0}, s.get());
  int rotations = 0;
  const Drive d =
      driveTurning(stepper, si, s.get(), centre({2, 1}) + Eigen::Vector2d(5, 0), 40, &rotations);
  EXPECT_EQ(d.invalid, 0);
  EXPECT_EQ(d.last, StepStatus::Deadlock) << toString(d.last);
  EXPECT_LE(d.steps, 9);
  EXPECT_EQ(stateToPose(SpaceKind::SE2, s.get()).x, 1.5);
}
