// LoadedPolicy (one loaded policy shared by many planners) and the bridge's
// configuration errors (ConfigError naming the parameter).
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>

#include "planner_test_support.hpp"
#include "qplan/bridge/hybrid_planner.hpp"
#include "qplan/bridge/loaded_policy.hpp"
#include "qplan/bridge/local_policy_stepper.hpp"
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/errors.hpp"
#include "qplan/maps/map_files.hpp"

namespace ob = ompl::base;
using namespace qplan;
using namespace qplan::bridge;
using namespace qplan_test;

namespace {

PolicyPlannerConfig stageConfig() {
  return policyPlannerConfigFromFile(kStage + "config.yaml", kStage + "weights.qpw");
}

struct Rollout {
  ob::PlannerStatus::StatusType status;
  std::vector<GridPose> poses;
};

Rollout solve(PolicyPlanner& planner, const ob::SpaceInformationPtr& si, GridCell start,
              GridCell goal) {
  planner.clear();
  planner.setProblemDefinition(problem(si, start, goal));
  const auto status = planner.solve(ob::timedPlannerTerminationCondition(10.0));
  return {status, planner.lastRollout()};
}

}  // namespace

TEST(LoadedPolicy, SharedPlannersRollOutLikeSelfLoadedOnes) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const GridMap map = maps::loadMovingAiMap(kRoom + ".map");
  const auto rows = maps::loadMovingAiScenario(kRoom + "-random-1.scen", map);
  auto si = makeSpaceInformation(map, RobotShape::circle(0.25), SpaceKind::R2);
  const auto policy = LoadedPolicy::load(stageConfig());
  ASSERT_EQ(policy->plugins().size(), 2u);
  EXPECT_EQ(policy->plugins()[0].role, "environment.sensor");
  EXPECT_EQ(policy->plugins()[0].info.name, "ego_patch");
  EXPECT_EQ(policy->plugins()[1].role, "policy");
  EXPECT_EQ(policy->plugins()[1].info.name, "double_bp_q");
  EXPECT_FALSE(policy->plugins()[1].info.path.empty());
  EXPECT_GT(policy->observationModel().memoryPatchRadius(), 0);

  // Two planners over one policy, queried alternately: each keeps its own
  // memory patch, so both retrace what a planner loading its own copy does.
  PolicyPlanner own(si, stageConfig());
  PolicyPlanner a(si, policy, stageConfig()), b(si, policy, stageConfig());
  EXPECT_EQ(a.loadedPolicy(), policy);
  EXPECT_EQ(a.weights(), kStage + "weights.qpw");
  for (PolicyPlanner* p : {&own, &a, &b}) p->setup();
  int exact = 0;
  for (std::size_t i = 0; i + 1 < 40; i += 2) {
    const Rollout expected_a = solve(own, si, rows[i].start, rows[i].goal);
    const Rollout expected_b = solve(own, si, rows[i + 1].start, rows[i + 1].goal);
    const Rollout got_a = solve(a, si, rows[i].start, rows[i].goal);
    const Rollout got_b = solve(b, si, rows[i + 1].start, rows[i + 1].goal);
    EXPECT_EQ(got_a.status, expected_a.status) << "row " << i;
    EXPECT_EQ(got_b.status, expected_b.status) << "row " << i + 1;
    EXPECT_EQ(got_a.poses, expected_a.poses) << "row " << i;
    EXPECT_EQ(got_b.poses, expected_b.poses) << "row " << i + 1;
    exact += (got_a.status == ob::PlannerStatus::EXACT_SOLUTION) +
             (got_b.status == ob::PlannerStatus::EXACT_SOLUTION);
  }
  EXPECT_GT(exact, 0);  // the comparison covers successes, not only failures

  // The stepper and the hybrid planner take it too.
  PolicyPlannerConfig local = stageConfig();
  LocalPolicyStepper stepper(si, policy, local);
  EXPECT_EQ(stepper.config().weights_path, kStage + "weights.qpw");
  HybridPlanner hybrid(si, policy, local);
  // Limits far above what the solve needs (it ends at the goal): sanitizer
  // builds under load are many times slower than Release.
  hybrid.settings().global_time = 30.0;
  hybrid.setup();
  hybrid.setProblemDefinition(problem(si, rows[0].start, rows[0].goal));
  EXPECT_EQ(hybrid.solve(120.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_THROW(PolicyPlanner(si, nullptr, local), std::invalid_argument);
}

TEST(LoadedPolicy, LoadErrorsAreConfigErrors) {
  PolicyPlannerConfig c = stageConfig();
  c.weights_path.clear();
  EXPECT_NE(errorOf([&] { LoadedPolicy::load(c, "owner"); }).find("weights"), std::string::npos);
}

TEST(BridgeConfigErrors, NameTheParameter) {
  GridMap map(8, 8);
  auto si = makeSpaceInformation(map, RobotShape::point(), SpaceKind::R2);
  const auto policy = LoadedPolicy::load(stageConfig());
  PolicyPlannerConfig c = stageConfig();
  c.max_steps = 0;
  PolicyPlanner steps(si, policy, c);
  EXPECT_NE(errorOf([&] { steps.setup(); }).find("max_steps"), std::string::npos);
  c = stageConfig();
  c.resolution = 0.0;
  PolicyPlanner res(si, policy, c);
  EXPECT_NE(errorOf([&] { res.setup(); }).find("step_size"), std::string::npos);
  EXPECT_NE(errorOf([&] { LocalPolicyStepper(si, policy, c); }).find("resolution"),
            std::string::npos);

  // No world for the sensor: a SpaceInformation without an FclValidityChecker.
  auto plain = std::make_shared<ob::SpaceInformation>(si->getStateSpace());
  plain->setStateValidityChecker([](const ob::State*) { return true; });
  plain->setup();
  PolicyPlanner blind(plain, policy, stageConfig());
  blind.setup();
  blind.setProblemDefinition(problem(plain, {1, 1}, {6, 6}));
  EXPECT_NE(errorOf([&] { blind.solve(1.0); }).find("world"), std::string::npos);

  HybridSettings bad;
  bad.max_replans = -1;
  HybridPlanner hybrid(si, policy, stageConfig(), nullptr, bad);
  EXPECT_NE(errorOf([&] { hybrid.setup(); }).find("max_replans"), std::string::npos);
}
