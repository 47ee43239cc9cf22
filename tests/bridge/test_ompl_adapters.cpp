// The OMPL adapters (issue #4 §2, §7) against the grid's own answers on seeded
// random maps, and an OMPL planner on a map with a wall.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "grid_samples.hpp"
#include "qplan/bridge/fcl_world.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/grid_world.hpp"
#include "qplan/grid/motion.hpp"
#include "qplan/rng.hpp"

namespace qplan::bridge {
namespace {

using bridge_test::freeCells;
using bridge_test::nearCellEdge;
using bridge_test::randomMap;

namespace ob = ompl::base;
namespace og = ompl::geometric;

// OMPL logs at INFO by default (setup, planner progress): keep test output
// quiet, and seed OMPL's RNG before any sampler exists.
const bool kOmplQuiet = [] {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(20240604);
  return true;
}();

constexpr SpaceKind kKinds[] = {SpaceKind::SE2, SpaceKind::R2};
const char* kindName(SpaceKind k) {
  return k == SpaceKind::SE2 ? "SE2" : "R2";
}

std::shared_ptr<const FclWorld> worldOf(const ob::SpaceInformationPtr& si) {
  const auto* checker =
      dynamic_cast<const FclValidityChecker*>(si->getStateValidityChecker().get());
  if (checker == nullptr) throw std::logic_error("no FclValidityChecker");
  // The checker holds the world; alias it (the SpaceInformation keeps it alive).
  return std::shared_ptr<const FclWorld>(si, &checker->world());
}

const FclMotionValidator& motionValidatorOf(const ob::SpaceInformationPtr& si) {
  return dynamic_cast<const FclMotionValidator&>(*si->getMotionValidator());
}

// ------------------------------------------------------------ space kinds --

TEST(OmplAdapters, DetectsTheSpaceKindAndRejectsOthers) {
  const auto world = std::make_shared<const FclWorld>(FclWorld::fromGrid(GridMap(4, 4)));
  EXPECT_EQ(detectSpaceKind(ob::SE2StateSpace()), SpaceKind::SE2);
  EXPECT_EQ(detectSpaceKind(ob::RealVectorStateSpace(2)), SpaceKind::R2);
  for (const ob::StateSpacePtr& space :
       {ob::StateSpacePtr(std::make_shared<ob::SO2StateSpace>()),
        ob::StateSpacePtr(std::make_shared<ob::RealVectorStateSpace>(3)),
        ob::StateSpacePtr(std::make_shared<ob::RealVectorStateSpace>(1))}) {
    auto si = std::make_shared<ob::SpaceInformation>(space);
    EXPECT_THROW(FclValidityChecker(si, world), std::invalid_argument) << space->getName();
    EXPECT_THROW(FclMotionValidator(si, world, 0.1), std::invalid_argument) << space->getName();
  }
  auto si = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::SE2StateSpace>());
  EXPECT_THROW(FclValidityChecker(si, nullptr), std::invalid_argument);
  EXPECT_THROW(FclMotionValidator(si, nullptr, 0.1), std::invalid_argument);
  // A bad resolution is configuration: ConfigError naming it.
  EXPECT_THROW(FclMotionValidator(si, world, 0.0), qplan::ConfigError);
  EXPECT_THROW(FclMotionValidator(si, world, -1.0), qplan::ConfigError);
  EXPECT_THROW(FclMotionValidator(si, world, INFINITY), qplan::ConfigError);
  EXPECT_THROW(makeSpaceInformation(world, SpaceKind::SE2, std::nan("")), qplan::ConfigError);
  try {
    FclMotionValidator(si, world, 0.0);
  } catch (const qplan::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
  }
  EXPECT_THROW(makeSpaceInformation(nullptr, SpaceKind::SE2, 0.1), std::invalid_argument);
  const auto unbounded = std::make_shared<const FclWorld>(FclWorld::fromBoxes({}));
  EXPECT_THROW(makeSpaceInformation(unbounded, SpaceKind::R2, 0.1), std::invalid_argument);
}

TEST(OmplAdapters, SpaceInformationHasTheWorldBounds) {
  GridMap map(7, 5, 0.5, {-1.0, 2.0});
  for (const SpaceKind kind : kKinds) {
    const auto si = makeSpaceInformation(map, RobotShape::point(), kind);
    EXPECT_TRUE(si->isSetup());
    const ob::RealVectorBounds bounds =
        kind == SpaceKind::SE2 ? si->getStateSpace()->as<ob::SE2StateSpace>()->getBounds()
                               : si->getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds();
    EXPECT_DOUBLE_EQ(bounds.low[0], -1.0);
    EXPECT_DOUBLE_EQ(bounds.high[0], 2.5);
    EXPECT_DOUBLE_EQ(bounds.low[1], 2.0);
    EXPECT_DOUBLE_EQ(bounds.high[1], 4.5);
    EXPECT_DOUBLE_EQ(motionValidatorOf(si).resolution(), 0.05);
    EXPECT_EQ(motionValidatorOf(si).kind(), kind);
  }
}

TEST(OmplAdapters, PoseRoundTripWrapsTheYaw) {
  ob::ScopedState<ob::SE2StateSpace> s(std::make_shared<ob::SE2StateSpace>());
  poseToState(SpaceKind::SE2, {1.0, 2.0, 3.0 * M_PI / 2.0}, s.get());
  const Pose2D p = stateToPose(SpaceKind::SE2, s.get());
  EXPECT_DOUBLE_EQ(p.x, 1.0);
  EXPECT_DOUBLE_EQ(p.y, 2.0);
  EXPECT_NEAR(p.yaw, -M_PI / 2.0, 1e-12);
  poseToState(SpaceKind::SE2, {0.0, 0.0, M_PI}, s.get());
  EXPECT_DOUBLE_EQ(stateToPose(SpaceKind::SE2, s.get()).yaw, -M_PI);
  ob::ScopedState<ob::RealVectorStateSpace> r(std::make_shared<ob::RealVectorStateSpace>(2));
  poseToState(SpaceKind::R2, {3.0, -4.0, 1.0}, r.get());
  const Pose2D q = stateToPose(SpaceKind::R2, r.get());
  EXPECT_EQ(q.x, 3.0);
  EXPECT_EQ(q.y, -4.0);
  EXPECT_EQ(q.yaw, 0.0);
}

// ------------------------------------------------------ validity checker --

TEST(FclValidityChecker, AgreesWithTheGridOnRandomStates) {
  for (const SpaceKind kind : kKinds) {
    Rng rng(kind == SpaceKind::SE2 ? 1101 : 1102);
    long agree = 0, occupied = 0, skipped = 0;
    for (int trial = 0; trial < 120; ++trial) {
      const GridMap map = randomMap(rng, 30);
      const auto si = makeSpaceInformation(map, RobotShape::point(), kind);
      const auto& checker = dynamic_cast<const FclValidityChecker&>(*si->getStateValidityChecker());
      ob::State* state = si->allocState();
      for (int i = 0; i < 200; ++i) {
        // Two cells of margin around the map: outside counts as occupied.
        const double res = map.resolution();
        const Eigen::Vector2d p =
            map.origin() + res * Eigen::Vector2d(rng.uniform01() * (map.width() + 4) - 2,
                                                 rng.uniform01() * (map.height() + 4) - 2);
        if (nearCellEdge(map, p)) {
          ++skipped;
          continue;
        }
        poseToState(kind, {p.x(), p.y(), (rng.uniform01() * 2.0 - 1.0) * M_PI}, state);
        const bool grid_occupied = map.occupied(map.cellAt(p));
        ASSERT_EQ(si->isValid(state), !grid_occupied)
            << kindName(kind) << " trial " << trial << " at (" << p.x() << ", " << p.y() << ")";
        // Clearance is 0 exactly in collision, positive otherwise.
        ASSERT_EQ(checker.clearance(state) > 0.0, !grid_occupied);
        ++agree;
        occupied += grid_occupied;
      }
      EXPECT_GE(checker.checks(), 1u);
      si->freeState(state);
    }
    std::cout << "[ validity, " << kindName(kind) << " ] " << agree << " states agree (" << occupied
              << " occupied, " << skipped << " skipped near cell edges)\n";
    EXPECT_GT(agree, 20000);
    EXPECT_GT(occupied, 2000);
  }
}

TEST(FclValidityChecker, CountsChecksAndDeclaresClearance) {
  const GridMap map = GridMap::fromRows({"...", ".@.", "..."});
  const auto si = makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::R2);
  const auto& checker = dynamic_cast<const FclValidityChecker&>(*si->getStateValidityChecker());
  EXPECT_EQ(checker.getSpecs().clearanceComputationType, ob::StateValidityCheckerSpecs::EXACT);
  ob::ScopedState<> s(si);
  s[0] = 0.5;
  s[1] = 0.5;
  EXPECT_EQ(collisionChecks(*si), 0u);
  EXPECT_TRUE(si->isValid(s.get()));
  EXPECT_NEAR(checker.clearance(s.get()), 0.25, 1e-9);  // 0.5 to the wall or map edge, minus r
  EXPECT_EQ(checker.checks(), 1u);
  s[0] = 1.5;
  s[1] = 1.5;
  EXPECT_FALSE(si->isValid(s.get()));
  EXPECT_EQ(checker.clearance(s.get()), 0.0);
  EXPECT_EQ(collisionChecks(*si), 2u);
  resetCollisionChecks(*si);
  EXPECT_EQ(collisionChecks(*si), 0u);

  const auto box_si = makeSpaceInformation(map, RobotShape::box(0.4, 0.2), SpaceKind::SE2);
  EXPECT_EQ(box_si->getStateValidityChecker()->getSpecs().clearanceComputationType,
            ob::StateValidityCheckerSpecs::APPROXIMATE);
}

// ------------------------------------------------------ motion validator --

struct GridStep {
  Pose2D from, to;
  bool allow_collides, forbid_collides, diagonal;
};

template <typename F>
void forRandomGridSteps(std::uint64_t seed, int maps, F&& f) {
  Rng rng(seed);
  for (int trial = 0; trial < maps; ++trial) {
    const GridMap map = randomMap(rng, 30);
    const auto free = freeCells(map);
    if (free.empty()) continue;
    std::vector<GridStep> steps;
    for (int i = 0; i < 40; ++i) {
      const GridCell c = free[rng.uniformIndex(free.size())];
      const GridPose pose{c.x, c.y, rng.uniformInt(0, 7)};
      for (int action = 0; action < grid::kActions; ++action) {
        const GridPose next = grid::kinematicStep(pose, action);
        steps.push_back({grid::toWorld(map, pose), grid::toWorld(map, next),
                         grid::stepCollides(map, pose, action, CornerCutting::Allow),
                         grid::stepCollides(map, pose, action, CornerCutting::Forbid),
                         grid::isDiagonal(next.heading)});
      }
    }
    f(map, steps);
  }
}

// Runs checkMotion over the grid steps in a SpaceInformation of `kind` and
// compares with the chosen grid rule; returns {steps, collisions, differ}.
struct MotionTally {
  long steps = 0, collisions = 0, rule_differs = 0;
};

MotionTally compareWithGridRule(std::uint64_t seed, SpaceKind kind, const RobotShape& robot_cells,
                                CornerCutting rule) {
  MotionTally tally;
  forRandomGridSteps(seed, 120, [&](const GridMap& map, const std::vector<GridStep>& steps) {
    RobotShape robot = robot_cells;
    robot.radius *= map.resolution();
    const auto si = makeSpaceInformation(map, robot, kind);  // resolution 0.1 cells
    ob::State* s1 = si->allocState();
    ob::State* s2 = si->allocState();
    for (const GridStep& s : steps) {
      poseToState(kind, s.from, s1);
      poseToState(kind, s.to, s2);
      const bool expected_collides =
          rule == CornerCutting::Allow ? s.allow_collides : s.forbid_collides;
      ASSERT_EQ(si->checkMotion(s1, s2), !expected_collides)
          << kindName(kind) << " from (" << s.from.x << ", " << s.from.y << ") to (" << s.to.x
          << ", " << s.to.y << ")";
      ++tally.steps;
      tally.collisions += expected_collides;
      tally.rule_differs += s.allow_collides != s.forbid_collides;
    }
    si->freeState(s1);
    si->freeState(s2);
  });
  return tally;
}

TEST(FclMotionValidator, PointRobotAgreesWithAllow) {
  // Default resolution 0.1 cells: an axis step is 10 segments and meets only
  // the start and target cells; a diagonal step is ceil(10·sqrt(2)) = 15
  // segments, so the corner (t = 1/2) is never sampled and the nearest
  // samples stay sqrt(2)/30 cells away from it: only the target matters.
  for (const SpaceKind kind : kKinds) {
    const MotionTally t =
        compareWithGridRule(1201, kind, RobotShape::point(), CornerCutting::Allow);
    std::cout << "[ motion, point, allow, " << kindName(kind) << " ] " << t.steps
              << " steps agree (" << t.collisions << " collide, " << t.rule_differs
              << " where forbid differs)\n";
    EXPECT_GT(t.rule_differs, 100);
  }
}

TEST(FclMotionValidator, CircleRobotAgreesWithForbid) {
  // r = 0.25 cells with resolution 0.1 cells (fcl_world.hpp: resolution /
  // (2·sqrt(2)) < r < 0.5).
  for (const SpaceKind kind : kKinds) {
    const MotionTally t =
        compareWithGridRule(1202, kind, RobotShape::circle(0.25), CornerCutting::Forbid);
    std::cout << "[ motion, circle r=0.25, forbid, " << kindName(kind) << " ] " << t.steps
              << " steps agree (" << t.collisions << " collide, " << t.rule_differs
              << " where allow differs)\n";
    EXPECT_GT(t.rule_differs, 100);
  }
}

TEST(FclMotionValidator, EqualsFclWorldIsMotionValidAndCountsEverySample) {
  Rng rng(1301);
  long motions = 0, valid = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const GridMap map = randomMap(rng, 30);
    const RobotShape robot = trial % 3 == 0 ? RobotShape::point()
                             : trial % 3 == 1
                                 ? RobotShape::circle(0.3 * map.resolution())
                                 : RobotShape::box(0.6 * map.resolution(), 0.3 * map.resolution());
    const SpaceKind kind = kKinds[trial % 2];
    const auto si = makeSpaceInformation(map, robot, kind);
    const FclWorld& world = *worldOf(si);
    const auto& mv = motionValidatorOf(si);
    ob::State* s1 = si->allocState();
    ob::State* s2 = si->allocState();
    for (int i = 0; i < 100; ++i) {
      const auto randomPose = [&] {
        const double res = map.resolution();
        return Pose2D{map.origin().x() + (rng.uniform01() * (map.width() + 2) - 1) * res,
                      map.origin().y() + (rng.uniform01() * (map.height() + 2) - 1) * res,
                      kind == SpaceKind::SE2 ? (rng.uniform01() * 2 - 1) * M_PI : 0.0};
      };
      Pose2D a = randomPose();
      Pose2D b = i % 10 == 0 ? Pose2D{a.x, a.y, randomPose().yaw} : randomPose();  // rotations
      poseToState(kind, a, s1);
      poseToState(kind, b, s2);
      a = stateToPose(kind, s1);  // yaw as stored (wrapped)
      b = stateToPose(kind, s2);
      const std::uint64_t before = mv.checks();
      const bool ok = si->checkMotion(s1, s2);
      ASSERT_EQ(ok, world.isMotionValid(a, b, mv.resolution()));
      if (ok) {
        const double length = std::hypot(b.x - a.x, b.y - a.y);
        const double span =
            length > 0.0 ? length : std::fabs(std::remainder(b.yaw - a.yaw, 2.0 * M_PI));
        const auto n = static_cast<std::uint64_t>(std::max(1.0, std::ceil(span / mv.resolution())));
        ASSERT_EQ(mv.checks() - before, n + 1);
        ++valid;
      } else {
        ASSERT_GE(mv.checks() - before, 1u);
      }
      ++motions;
    }
    EXPECT_EQ(mv.getCheckedMotionCount(), 100u);
    EXPECT_EQ(mv.getValidMotionCount() + mv.getInvalidMotionCount(), 100u);
    si->freeState(s1);
    si->freeState(s2);
  }
  std::cout << "[ motion = FclWorld::isMotionValid ] " << motions << " motions agree (" << valid
            << " valid)\n";
  EXPECT_GT(valid, 100);
}

// Checks OMPL's lastValid contract for one invalid motion.
void expectConsistentLastValid(const ob::SpaceInformationPtr& si, const ob::State* s1,
                               const ob::State* s2, long& at_start) {
  const auto& mv = motionValidatorOf(si);
  ob::State* last = si->allocState();
  ob::State* expected = si->allocState();
  std::pair<ob::State*, double> lv{last, -1.0};
  ASSERT_FALSE(mv.checkMotion(s1, s2, lv));
  ASSERT_GE(lv.second, 0.0);
  ASSERT_LT(lv.second, 1.0);
  ASSERT_TRUE(si->isValid(last));
  // The state is the motion's point at the reported fraction.
  si->getStateSpace()->interpolate(s1, s2, lv.second, expected);
  ASSERT_LT(si->distance(last, expected), 1e-9);
  // The motion up to it is valid; one resolution step further is not (an
  // invalid pose, or for a circle robot a sweep that grazes an obstacle).
  ASSERT_TRUE(mv.checkMotion(s1, last));
  const Pose2D a = stateToPose(mv.kind(), s1);
  const Pose2D b = stateToPose(mv.kind(), s2);
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const double span = length > 0.0 ? length : std::fabs(std::remainder(b.yaw - a.yaw, 2.0 * M_PI));
  const double n = std::max(1.0, std::ceil(span / mv.resolution()));
  si->getStateSpace()->interpolate(s1, s2, std::min(1.0, lv.second + 1.0 / n), expected);
  ASSERT_FALSE(mv.checkMotion(last, expected));
  // Without storage only the fraction is reported.
  std::pair<ob::State*, double> no_state{nullptr, -1.0};
  ASSERT_FALSE(mv.checkMotion(s1, s2, no_state));
  ASSERT_EQ(no_state.second, lv.second);
  at_start += lv.second == 0.0;
  si->freeState(last);
  si->freeState(expected);
}

TEST(FclMotionValidator, LastValidOnAMotionIntoAWall) {
  // A wall at x in [5, 6); the motion from (1.5, 2.5) to (8.5, 2.5) is cut at
  // the last sample before x = 5 - r.
  GridMap map(10, 5);
  for (int y = 0; y < 5; ++y) map.setOccupied(5, y, true);
  for (const SpaceKind kind : kKinds) {
    const auto si = makeSpaceInformation(map, RobotShape::circle(0.25), kind);
    ob::State* s1 = si->allocState();
    ob::State* s2 = si->allocState();
    poseToState(kind, {1.5, 2.5, 0.0}, s1);
    poseToState(kind, {8.5, 2.5, 1.0}, s2);
    long not_at_start = 0;
    expectConsistentLastValid(si, s1, s2, not_at_start);
    EXPECT_EQ(not_at_start, 0);
    ob::State* last = si->allocState();
    std::pair<ob::State*, double> lv{last, -1.0};
    ASSERT_FALSE(si->getMotionValidator()->checkMotion(s1, s2, lv));
    // 70 segments of 0.1: samples at x = 1.5 + 0.1 i. The disc touches the
    // wall from x = 4.75 on, so the last valid sample is i = 32, x = 4.7.
    EXPECT_NEAR(stateToPose(kind, last).x, 4.7, 1e-9) << kindName(kind);
    EXPECT_NEAR(lv.second, 32.0 / 70.0, 1e-12);
    // Cut at the start: from x = 4.7 the first sample (x = 4.8) touches.
    poseToState(kind, {4.7, 2.5, 0.0}, s1);
    long at_start = 0;
    expectConsistentLastValid(si, s1, s2, at_start);
    EXPECT_EQ(at_start, 1);
    ASSERT_FALSE(si->getMotionValidator()->checkMotion(s1, s2, lv));
    EXPECT_EQ(lv.second, 0.0);
    EXPECT_EQ(stateToPose(kind, last).x, 4.7);
    // An invalid start (OMPL assumes it valid): the motion is invalid and
    // lastValid is a copy of s1 at t = 0.
    poseToState(kind, {5.5, 2.5, 0.0}, s1);
    ASSERT_FALSE(si->getMotionValidator()->checkMotion(s1, s2, lv));
    EXPECT_EQ(lv.second, 0.0);
    EXPECT_EQ(stateToPose(kind, last).x, 5.5);
    // A valid motion leaves lastValid untouched.
    poseToState(kind, {1.5, 2.5, 0.0}, s2);
    poseToState(kind, {3.5, 1.5, 0.5}, s1);
    std::pair<ob::State*, double> untouched{last, -7.0};
    const Pose2D before = stateToPose(kind, last);
    EXPECT_TRUE(si->getMotionValidator()->checkMotion(s1, s2, untouched));
    EXPECT_EQ(untouched.second, -7.0);
    EXPECT_EQ(stateToPose(kind, last).x, before.x);
    si->freeState(s1);
    si->freeState(s2);
    si->freeState(last);
  }
}

TEST(FclMotionValidator, LastValidIsConsistentOnRandomMotions) {
  Rng rng(1401);
  long invalid = 0, at_start = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const GridMap map = randomMap(rng, 30);
    const auto free = freeCells(map);
    if (free.empty()) continue;
    const SpaceKind kind = kKinds[trial % 2];
    const RobotShape robot =
        trial % 4 < 2 ? RobotShape::point() : RobotShape::circle(0.25 * map.resolution());
    const auto si = makeSpaceInformation(map, robot, kind);
    ob::State* s1 = si->allocState();
    ob::State* s2 = si->allocState();
    for (int i = 0; i < 30; ++i) {
      // From a (valid) free-cell centre to anywhere around the map.
      const Eigen::Vector2d c = map.cellCentre(free[rng.uniformIndex(free.size())]);
      const double res = map.resolution();
      poseToState(kind, {c.x(), c.y(), (rng.uniform01() * 2 - 1) * M_PI}, s1);
      poseToState(kind,
                  {map.origin().x() + (rng.uniform01() * (map.width() + 2) - 1) * res,
                   map.origin().y() + (rng.uniform01() * (map.height() + 2) - 1) * res,
                   (rng.uniform01() * 2 - 1) * M_PI},
                  s2);
      ASSERT_TRUE(si->isValid(s1));
      if (si->checkMotion(s1, s2)) continue;
      expectConsistentLastValid(si, s1, s2, at_start);
      if (HasFatalFailure()) return;
      ++invalid;
    }
    si->freeState(s1);
    si->freeState(s2);
  }
  std::cout << "[ lastValid ] " << invalid << " invalid motions consistent (" << at_start
            << " cut at the start state)\n";
  EXPECT_GT(invalid, 300);
}

// --------------------------------------------------------- planner smoke --

TEST(OmplPlanner, RRTConnectCrossesAWallThroughItsGap) {
  // 21 x 21 with a wall at x = 10 from y = 0 to 16; the gap is at the top.
  GridMap map(21, 21);
  for (int y = 0; y <= 16; ++y) map.setOccupied(10, y, true);
  for (const SpaceKind kind : kKinds) {
    const auto si = makeSpaceInformation(map, RobotShape::circle(0.25), kind);
    const FclWorld& world = *worldOf(si);
    og::SimpleSetup ss(si);
    ob::ScopedState<> start(si), goal(si);
    poseToState(kind, {2.5, 2.5, 0.0}, start.get());
    poseToState(kind, {18.5, 2.5, M_PI / 2.0}, goal.get());
    ss.setStartAndGoalStates(start, goal);
    ss.setPlanner(std::make_shared<og::RRTConnect>(si));
    const ob::PlannerStatus status = ss.solve(10.0);
    ASSERT_TRUE(status == ob::PlannerStatus::EXACT_SOLUTION)
        << kindName(kind) << ": " << status.asString();
    EXPECT_GT(collisionChecks(*si), 0u);
    og::PathGeometric path = ss.getSolutionPath();
    EXPECT_TRUE(path.check());
    path.interpolate(400);
    ASSERT_GE(path.getStateCount(), 400u);
    bool above_wall = false;
    const double res = motionValidatorOf(si).resolution();
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      const Pose2D p = stateToPose(kind, path.getState(i));
      ASSERT_TRUE(world.isValid(p)) << kindName(kind) << " state " << i;
      if (i > 0) {
        ASSERT_TRUE(world.isMotionValid(stateToPose(kind, path.getState(i - 1)), p, res))
            << kindName(kind) << " segment " << i;
      }
      above_wall |= p.y > 17.0 && std::fabs(p.x - 10.5) < 0.5;
    }
    EXPECT_TRUE(above_wall) << "the path must pass through the gap";
    std::cout << "[ RRTConnect, " << kindName(kind) << " ] solved, length " << path.length() << ", "
              << collisionChecks(*si) << " collision checks\n";
  }
}

}  // namespace
}  // namespace qplan::bridge
