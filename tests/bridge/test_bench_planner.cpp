// BenchPlanner's planner data: BIT* and ABIT* give their properties but not
// their graph, since OMPL 1.5.2 keeps every listed BIT* sample alive until
// the process exits (bench_planner.hpp). Counted on a state space that
// counts its live states.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>

#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "qplan/bridge/bench_planner.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

/// RealVector(2) on [0, 8]^2 that counts the states it has allocated and not freed.
class CountingSpace : public ob::RealVectorStateSpace {
 public:
  CountingSpace() : ob::RealVectorStateSpace(2) { setBounds(0.0, 8.0); }
  ob::State* allocState() const override {
    ++live;
    return ob::RealVectorStateSpace::allocState();
  }
  void freeState(ob::State* state) const override {
    --live;
    ob::RealVectorStateSpace::freeState(state);
  }
  static std::atomic<long> live;
};
std::atomic<long> CountingSpace::live{0};

/// One 0.05 s query through a BenchPlanner around `make(si)`, then its planner
/// data as ompl::tools::Benchmark asks for it; everything is destroyed before
/// returning. Returns the planner data's vertex count and property count.
template <class MakeInner>
std::pair<unsigned, std::size_t> runOnce(const MakeInner& make) {
  auto si = std::make_shared<ob::SpaceInformation>(std::make_shared<CountingSpace>());
  si->setStateValidityChecker([](const ob::State* s) {
    const double x = s->as<ob::RealVectorStateSpace::StateType>()->values[0];
    const double y = s->as<ob::RealVectorStateSpace::StateType>()->values[1];
    return !(x > 3.0 && x < 5.0 && y < 6.0);  // a wall with a gap at the top
  });
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  {
    ob::ScopedState<> start(si), goal(si);
    start[0] = 1.0;
    start[1] = 1.0;
    goal[0] = 7.0;
    goal[1] = 1.0;
    pdef->setStartAndGoalStates(start, goal, 0.3);
  }
  qplan::bridge::BenchPlanner planner(si, "under test", make(si), 0.05);
  planner.setProblemDefinition(pdef);
  planner.setup();
  planner.solve(ob::timedPlannerTerminationCondition(10.0));
  ob::PlannerData data(si);
  planner.getPlannerData(data);
  return {data.numVertices(), data.properties.size()};
}

TEST(BenchPlanner, BitStarPlannerDataKeepsNoSampleAlive) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const long before = CountingSpace::live;
  const auto [vertices, properties] =
      runOnce([](const ob::SpaceInformationPtr& si) { return std::make_shared<og::BITstar>(si); });
  EXPECT_EQ(CountingSpace::live, before) << "states of the BIT* run still allocated";
  EXPECT_EQ(vertices, 0U);
  EXPECT_GT(properties, 0U) << "BIT*'s progress properties belong in its planner data";
}

TEST(BenchPlanner, AbitStarPlannerDataKeepsNoSampleAlive) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const long before = CountingSpace::live;
  runOnce([](const ob::SpaceInformationPtr& si) { return std::make_shared<og::ABITstar>(si); });
  EXPECT_EQ(CountingSpace::live, before) << "states of the ABIT* run still allocated";
}

TEST(BenchPlanner, OtherPlannersGiveTheirGraph) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const long before = CountingSpace::live;
  const auto [vertices, properties] = runOnce(
      [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTConnect>(si); });
  EXPECT_GT(vertices, 2U);
  EXPECT_EQ(CountingSpace::live, before);
}

}  // namespace
