#include "qplan/bridge/bench_planner.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace qplan::bridge {

BenchPlanner::BenchPlanner(const ob::SpaceInformationPtr& si, const std::string& name,
                           ob::PlannerPtr inner, double time_limit, double simplify_time)
    : ob::Planner(si, name),
      inner_(std::move(inner)),
      time_limit_(time_limit),
      simplify_time_(simplify_time),
      kind_(detectSpaceKind(*si->getStateSpace())) {
  if (!inner_) throw std::invalid_argument("BenchPlanner '" + name + "': null inner planner");
  if (!(time_limit_ > 0.0))
    throw std::invalid_argument("BenchPlanner '" + name + "': time_limit must be > 0");
  if (!(simplify_time_ >= 0.0))
    throw std::invalid_argument("BenchPlanner '" + name + "': simplify_time must be >= 0");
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
  execution_.reset();
  if (const auto* reporting = dynamic_cast<const ReportsExecution*>(inner_.get())) {
    execution_ = reporting->executionStats();
    checks_ += execution_->other_world_checks;
  }
  path_.clear();
  exact_ = false;
  simplified_length_ = std::nan("");
  if (pdef_->hasSolution()) {
    const auto* path = pdef_->getSolutionPath()->as<og::PathGeometric>();
    for (std::size_t i = 0; i < path->getStateCount(); ++i) {
      const Pose2D p = stateToPose(kind_, path->getState(i));
      path_.emplace_back(p.x, p.y);
    }
    exact_ = status_ == ob::PlannerStatus::EXACT_SOLUTION && !pdef_->hasApproximateSolution();
    if (exact_ && simplify_time_ > 0.0) {
      og::PathGeometric simplified(*path);
      og::PathSimplifier(si_).simplify(
          simplified,
          ob::plannerOrTerminationCondition(ptc,
                                            ob::timedPlannerTerminationCondition(simplify_time_)),
          false);
      simplified_length_ = 0.0;
      for (std::size_t i = 1; i < simplified.getStateCount(); ++i) {
        const Pose2D a = stateToPose(kind_, simplified.getState(i - 1));
        const Pose2D b = stateToPose(kind_, simplified.getState(i));
        simplified_length_ += std::hypot(b.x - a.x, b.y - a.y);
      }
    }
  }
  return status_;
}

void BenchPlanner::getPlannerData(ob::PlannerData& data) const {
  // BIT*'s graph listing keeps its samples alive for ever (see the header).
  if (dynamic_cast<const og::BITstar*>(inner_.get()) != nullptr) {
    inner_->ob::Planner::getPlannerData(data);
    return;
  }
  inner_->getPlannerData(data);
}

double BenchPlanner::pathLength() const {
  double length = 0.0;
  for (std::size_t i = 1; i < path_.size(); ++i) length += (path_[i] - path_[i - 1]).norm();
  return length;
}

}  // namespace qplan::bridge
