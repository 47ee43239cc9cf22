#include "qplan/bridge/bench_planner.hpp"

#include <stdexcept>
#include <utility>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace qplan::bridge {

BenchPlanner::BenchPlanner(const ob::SpaceInformationPtr& si, const std::string& name,
                           ob::PlannerPtr inner, double time_limit)
    : ob::Planner(si, name),
      inner_(std::move(inner)),
      time_limit_(time_limit),
      kind_(detectSpaceKind(*si->getStateSpace())) {
  if (!inner_) throw std::invalid_argument("BenchPlanner '" + name + "': null inner planner");
  if (!(time_limit_ > 0.0))
    throw std::invalid_argument("BenchPlanner '" + name + "': time_limit must be > 0");
  specs_ = inner_->getSpecs();
}

void BenchPlanner::setProblemDefinition(const ob::ProblemDefinitionPtr& pdef) {
  ob::Planner::setProblemDefinition(pdef);
  inner_->setProblemDefinition(pdef);
}

void BenchPlanner::setup() {
  ob::Planner::setup();
  inner_->setup();
}

void BenchPlanner::clear() {
  ob::Planner::clear();
  inner_->clear();
}

ob::PlannerStatus BenchPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  resetCollisionChecks(*si_);
  status_ = inner_->solve(
      ob::plannerOrTerminationCondition(ptc, ob::timedPlannerTerminationCondition(time_limit_)));
  checks_ = collisionChecks(*si_);
  path_.clear();
  exact_ = false;
  if (pdef_->hasSolution()) {
    const auto* path = pdef_->getSolutionPath()->as<og::PathGeometric>();
    for (std::size_t i = 0; i < path->getStateCount(); ++i) {
      const Pose2D p = stateToPose(kind_, path->getState(i));
      path_.emplace_back(p.x, p.y);
    }
    exact_ = status_ == ob::PlannerStatus::EXACT_SOLUTION && !pdef_->hasApproximateSolution();
  }
  return status_;
}

void BenchPlanner::getPlannerData(ob::PlannerData& data) const {
  inner_->getPlannerData(data);
}

double BenchPlanner::pathLength() const {
  double length = 0.0;
  for (std::size_t i = 1; i < path_.size(); ++i) length += (path_[i] - path_[i - 1]).norm();
  return length;
}

}  // namespace qplan::bridge
