// The planner registry: `qplan bench`'s planner entries as library API (read
// once, a BenchPlanner per task), and its errors naming the key.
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
#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/bridge/planner_registry.hpp"
#include "qplan/bridge/policy_planner.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/maps/map_files.hpp"

namespace ob = ompl::base;
using namespace qplan;
using namespace qplan::bridge;
using namespace qplan_test;

namespace {

Params section(const std::string& yaml) {
  return parseConfig(yaml, kSrc + "/bench.yaml");
}

}  // namespace

TEST(PlannerRegistry, ReadsEntriesAndMakesAPlannerPerTask) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const PlannerRegistry registry;
  EXPECT_EQ(registry.types(), (std::vector<std::string>{"ompl", "grid_astar", "policy", "hybrid",
                                                        "grid_astar_replanning"}));
  const PlannerEntry astar = registry.read("A", section("type: grid_astar\n"), 0.5);
  EXPECT_EQ(astar.type, "grid_astar");
  EXPECT_EQ(astar.time_limit, 0.5);
  EXPECT_EQ(astar.policy, nullptr);
  // A limit far above what RRTConnect needs here (it stops at its first
  // solution): sanitizer builds under load are many times slower.
  const PlannerEntry rrt =
      registry.read("RRTConnect", section("type: ompl\ntime_limit: 30\n"), 1.0);
  EXPECT_EQ(rrt.type, "ompl:RRTConnect");
  EXPECT_EQ(rrt.time_limit, 30.0);
  const PlannerEntry bpq =
      registry.read("BPQ",
                    section("type: policy\nconfig: " + kStage + "config.yaml\nweights: " + kStage +
                            "weights.qpw\nmax_steps: 200\n"),
                    1.0);
  ASSERT_NE(bpq.policy, nullptr);

  auto map = std::make_shared<const GridMap>(maps::loadMovingAiMap(kRoom + ".map"));
  const auto rows = maps::loadMovingAiScenario(kRoom + "-random-1.scen", *map);
  for (int task = 0; task < 2; ++task) {
    auto si = makeSpaceInformation(*map, RobotShape::circle(0.25), SpaceKind::R2);
    for (const PlannerEntry* entry : {&astar, &rrt, &bpq}) {
      auto planner = entry->make(si, {map, nullptr, {}});
      EXPECT_EQ(planner->getName(), entry->name);
      planner->setProblemDefinition(problem(si, rows[task].start, rows[task].goal));
      planner->setup();
      planner->solve(ob::timedPlannerTerminationCondition(60.0));
      if (entry == &bpq) {
        EXPECT_EQ(planner->inner()->as<PolicyPlanner>()->loadedPolicy(), bpq.policy);
        EXPECT_EQ(planner->inner()->as<PolicyPlanner>()->maxSteps(), 200);
      } else {
        EXPECT_TRUE(planner->exact()) << entry->name;
      }
      if (entry == &astar) {
        EXPECT_NEAR(planner->pathLength(), rows[task].optimal_length, 1e-6);
        EXPECT_EQ(planner->checks(), 0u);  // grid A* never asks the validator
      }
    }
  }
}

TEST(PlannerRegistry, RejectsBadEntriesNamingTheKey) {
  const PlannerRegistry registry;
  EXPECT_NE(errorOf([&] { registry.read("X", section("time_limit: 1\n"), 1.0); }).find("type"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { registry.read("X", section("type: astar\n"), 1.0); }).find("type"),
            std::string::npos);
  const std::string unknown =
      errorOf([&] { registry.read("X", section("type: ompl\nplanner: RRTConect\n"), 1.0); });
  EXPECT_NE(unknown.find("RRTConect"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("bench.yaml"), std::string::npos) << unknown;
  EXPECT_NE(errorOf([&] {
              registry.read("X", section("type: grid_astar\nplaner: A\n"), 1.0);
            }).find("planer"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              registry.read("X",
                            section("type: policy\nconfig: " + kStage + "config.yaml\nweights: " +
                                    kStage + "weights.qpw\nmax_steps: 0\n"),
                            1.0);
            }).find("max_steps"),
            std::string::npos);
  auto si = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::SE2StateSpace>());
  EXPECT_NE(errorOf([&] { makeOmplGeometricPlanner("RRTConect", si); }).find("RRTConnect"),
            std::string::npos);

  // A type of one's own.
  PlannerRegistry mine;
  mine.add("rrt_twice", [](Params& p, PlannerEntry& entry) {
    p.getIntIn("times", 1, 2, 2);
    entry.make_inner = [](const ob::SpaceInformationPtr& s, const PlannerTask&) {
      return makeOmplGeometricPlanner("RRT", s);
    };
  });
  EXPECT_EQ(mine.types().back(), "rrt_twice");
  EXPECT_EQ(mine.read("R", section("type: rrt_twice\ntimes: 1\n"), 1.0).type, "rrt_twice");
}

TEST(PlannerRegistry, OmplParameterValuesAreCheckedAgainstTheTypeOmplDeclares) {
  // OMPL's std::stod / std::stoul parsing let std::out_of_range and
  // ompl::Exception escape, wrapped negative counts and read any word as a
  // true bool: each bad value is a ConfigError naming the key and the type.
  const PlannerRegistry registry;
  const auto error = [&](const std::string& planner, const std::string& params) {
    return errorOf([&] {
      registry.read(
          "P", section("type: ompl\nplanner: " + planner + "\nparams: {" + params + "}\n"), 1.0);
    });
  };
  for (const std::string value : {"abc", ".nan", ".inf", "-.inf", "1e400", "''", "2abc", "nan"}) {
    const std::string e = error("RRTConnect", "range: " + value);
    EXPECT_NE(e.find("bench.yaml:"), std::string::npos) << e;
    EXPECT_NE(e.find("params.range: RRTConnect's parameter range is a real number (double): "
                     "expected a finite number"),
              std::string::npos)
        << e;
  }
  for (const std::string value : {"-5", "2.5", "4294967296", "many"})
    EXPECT_NE(error("PRM", "max_nearest_neighbors: " + value)
                  .find("params.max_nearest_neighbors: PRM's parameter max_nearest_neighbors is "
                        "an integer (unsigned int): expected a whole number from 0 to 4294967295"),
              std::string::npos)
        << value;
  EXPECT_NE(error("RRT", "intermediate_states: maybe").find("is a bool"), std::string::npos);
  // Valid values, written the way OMPL parses them.
  const PlannerEntry prm = registry.read(
      "P", section("type: ompl\nplanner: PRM\nparams: {max_nearest_neighbors: 1e1}\n"), 1.0);
  EXPECT_EQ(prm.type, "ompl:PRM");
  auto si = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::SE2StateSpace>());
  std::string value;
  makeOmplGeometricPlanner("PRM", si, {{"max_nearest_neighbors", "1e1"}})
      ->params()
      .getParam("max_nearest_neighbors", value);
  EXPECT_EQ(value, "10");
  makeOmplGeometricPlanner("RRT", si, {{"intermediate_states", "TRUE"}, {"range", "0.5"}})
      ->params()
      .getParam("intermediate_states", value);
  EXPECT_EQ(value, "1");
  // The library call refuses as the reader does, with a ConfigError.
  EXPECT_NE(errorOf([&] {
              makeOmplGeometricPlanner("RRT", si, {{"range", "1e400"}});
            }).find("RRT's parameter range is a real number"),
            std::string::npos);
}

TEST(PlannerRegistry, OmplParameterValuesAreWithinTheRangeOmplDeclaresAndDecimal) {
  // OMPL declares a range for most parameters (goal_bias "0.:.05:1.", range
  // "0.:1.:10000."): a value outside it is a ConfigError naming the file,
  // line, planner entry, key and range; a hexadecimal number is refused.
  const PlannerRegistry registry;
  const auto error = [&](const std::string& name, const std::string& planner,
                         const std::string& params) {
    return errorOf([&] {
      registry.read(
          name, section("type: ompl\nplanner: " + planner + "\nparams: {" + params + "}\n"), 1.0);
    });
  };
  const std::string range = error("MyRRT", "RRTConnect", "range: -1");
  EXPECT_NE(range.find("bench.yaml:3"), std::string::npos) << range;
  EXPECT_NE(range.find("params.range: RRTConnect's parameter range is out of the range OMPL "
                       "declares for it (\"0.:1.:10000.\": from 0 to 10000), got -1"),
            std::string::npos)
      << range;
  const std::string bias = error("Star", "RRTstar", "goal_bias: 2");
  EXPECT_NE(bias.find("params.goal_bias: RRTstar's parameter goal_bias is out of the range OMPL "
                      "declares for it (\"0.:.05:1.\": from 0 to 1), got 2"),
            std::string::npos)
      << bias;
  EXPECT_NE(error("P", "PRM", "max_nearest_neighbors: 5").find("(\"8:1000\": from 8 to 1000)"),
            std::string::npos);
  for (const std::string hex : {"0x10", "0x1p-2", "0X8"}) {
    const std::string e = error("H", "RRTConnect", "range: " + hex);
    EXPECT_NE(e.find("range is a real number (double): expected a finite number, got '" + hex +
                     "' (a number is written in decimal, not hexadecimal)"),
              std::string::npos)
        << e;
    EXPECT_NE(error("H", "PRM", "max_nearest_neighbors: " + hex).find("an integer"),
              std::string::npos)
        << hex;
  }
  // The bounds themselves and a value between the steps are accepted.
  for (const std::string ok : {"goal_bias: 0", "goal_bias: 1", "goal_bias: 0.07", "range: 10000",
                               "range: 0", "rewire_factor: 1.5"})
    EXPECT_NO_THROW(
        registry.read("Star", section("type: ompl\nplanner: RRTstar\nparams: {" + ok + "}\n"), 1.0))
        << ok;
}
