// HybridPlanner (issue #4 §4): a global OMPL path, waypoints, the learned
// local stepper on the true world, and re-plans through the mapping layer.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "qplan/bridge/hybrid_planner.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/errors.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace qplan;
using namespace qplan::bridge;

namespace {

const std::string kStage =
    std::string(QPLAN_SOURCE_DIR) + "/docs/results/curriculum/qplan/double_bp_q/dense/";

PolicyPlannerConfig localPolicy() {
  return policyPlannerConfigFromFile(kStage + "config.yaml", kStage + "weights.qpw");
}

ob::ProblemDefinitionPtr problem(const ob::SpaceInformationPtr& si, GridCell s, GridCell g) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
  poseToState(SpaceKind::R2, {s.x + 0.5, s.y + 0.5, 0.0}, start.get());
  poseToState(SpaceKind::R2, {g.x + 0.5, g.y + 0.5, 0.0}, goal.get());
  pdef->setStartAndGoalStates(start, goal, 0.49);
  return pdef;
}

bool pathValid(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef) {
  const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  for (std::size_t i = 1; i < path->getStateCount(); ++i)
    if (!si->checkMotion(path->getState(i - 1), path->getState(i))) return false;
  return si->isValid(path->getState(0));
}

class HybridPlannerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ompl::RNG::setSeed(5);
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  }
};

}  // namespace

TEST(CutPath, EveryArcLengthSpacingPlusTheEnd) {
  GridMap map(12, 12);
  auto si = makeSpaceInformation(map, RobotShape::point(), SpaceKind::R2);
  og::PathGeometric path(si);
  ob::ScopedState<> a(si->getStateSpace()), b(si->getStateSpace()), c(si->getStateSpace());
  poseToState(SpaceKind::R2, {0.5, 0.5, 0.0}, a.get());
  poseToState(SpaceKind::R2, {4.5, 0.5, 0.0}, b.get());
  poseToState(SpaceKind::R2, {4.5, 6.5, 0.0}, c.get());
  path.append(a.get());
  path.append(b.get());
  path.append(c.get());
  const auto points = cutPath(path, 3.0);  // arc length 10: cuts at 3, 6, 9, then the end
  ASSERT_EQ(points.size(), 4u);
  EXPECT_NEAR(points[0].x(), 3.5, 1e-12);
  EXPECT_NEAR(points[1].y(), 2.5, 1e-12);  // 4 along x, then 2 up
  EXPECT_NEAR(points[2].y(), 5.5, 1e-12);
  EXPECT_NEAR(points[3].y(), 6.5, 1e-12);
  EXPECT_THROW(cutPath(path, 0.0), std::invalid_argument);
}

TEST_F(HybridPlannerTest, SolvesAnOpenMapWithAValidPath) {
  GridMap map(21, 21);
  auto si = makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::R2);
  HybridPlanner planner(si, localPolicy());
  planner.setup();
  auto pdef = problem(si, {2, 2}, {18, 15});
  planner.setProblemDefinition(pdef);
  EXPECT_EQ(planner.solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_TRUE(pathValid(si, pdef));
  EXPECT_EQ(planner.lastReport().global_plans, 1);
  EXPECT_GE(planner.lastReport().waypoints_reached, 4);
  EXPECT_TRUE(planner.params().hasParam("waypoint_spacing"));
}

TEST_F(HybridPlannerTest, ReplansOnWhatTheMappingLayerLearnt) {
  // The known map is empty; the true world has a wall across it with a gap
  // at the top. Waypoints along the straight global path run into the wall;
  // with the mapping layer (here: the true world) the re-plan goes round.
  GridMap known(21, 21), truth(21, 21);
  for (int y = 0; y <= 16; ++y) truth.setOccupied(10, y, true);
  auto known_si = makeSpaceInformation(known, RobotShape::circle(0.25), SpaceKind::R2);
  auto true_si = makeSpaceInformation(truth, RobotShape::circle(0.25), SpaceKind::R2);
  int plans = 0;
  {
    HybridSettings settings;
    settings.max_replans = 2;
    HybridPlanner planner(true_si, localPolicy(), known_si, settings);
    planner.setReplanWorld([&](const og::PathGeometric& driven) {
      EXPECT_GE(driven.getStateCount(), 1u);
      return PlanningWorld{true_si, nullptr};
    });
    planner.setGlobalPathCallback([&](const og::PathGeometric&) { ++plans; });
    planner.setup();
    auto pdef = problem(true_si, {3, 3}, {17, 3});
    planner.setProblemDefinition(pdef);
    const ob::PlannerStatus status = planner.solve(30.0);
    EXPECT_EQ(status, ob::PlannerStatus::EXACT_SOLUTION);
    EXPECT_TRUE(pathValid(true_si, pdef));
    EXPECT_EQ(planner.lastReport().global_plans, plans);
  }
  EXPECT_GE(plans, 2) << "the first plan alone reached the goal: the test checks nothing";
  // Without re-plans the local policy does not find the gap 14 cells away.
  HybridSettings once;
  once.max_replans = 0;
  HybridPlanner planner(true_si, localPolicy(), known_si, once);
  planner.setup();
  auto pdef = problem(true_si, {3, 3}, {17, 3});
  planner.setProblemDefinition(pdef);
  EXPECT_EQ(planner.solve(30.0), ob::PlannerStatus::APPROXIMATE_SOLUTION);
  EXPECT_TRUE(pathValid(true_si, pdef));
}

TEST_F(HybridPlannerTest, InvalidStartAndBadSettingsAreReported) {
  GridMap map(9, 9);
  map.setOccupied(2, 2, true);
  auto si = makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::R2);
  HybridPlanner planner(si, localPolicy());
  planner.setup();
  planner.setProblemDefinition(problem(si, {2, 2}, {6, 6}));
  EXPECT_EQ(planner.solve(1.0), ob::PlannerStatus::INVALID_START);

  HybridSettings bad;
  bad.waypoint_spacing = 0.0;
  HybridPlanner zero(si, localPolicy(), nullptr, bad);
  try {
    zero.setup();
    ADD_FAILURE() << "accepted waypoint_spacing 0";
  } catch (const qplan::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint_spacing"), std::string::npos) << e.what();
  }
  auto se2 = makeSpaceInformation(map, RobotShape::point(), SpaceKind::SE2);
  EXPECT_THROW(HybridPlanner(si, localPolicy(), se2), std::invalid_argument);
}
