#pragma once
// Shared by test_loaded_policy and test_planner_registry: the dense-stage
// policy of the run of record, the room map, an R2 cell-to-cell query and the
// message of an expected ConfigError.
#include <functional>
#include <memory>
#include <string>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>

#include "qplan/bridge/ompl_adapters.hpp"
#include "qplan/errors.hpp"
#include "qplan/grid/grid_map.hpp"

namespace qplan_test {

inline const std::string kSrc = QPLAN_SOURCE_DIR;
// The dense-stage qplan Double BP Q policy: ego_patch, memory patch, dead_end.
inline const std::string kStage = kSrc + "/docs/results/curriculum/qplan/double_bp_q/dense/";
inline const std::string kRoom = kSrc + "/tests/data/real_maps/movingai/room-32-32-4";

/// An R2 query from the centre of `start` to within 0.49 of the centre of `goal`.
inline ompl::base::ProblemDefinitionPtr problem(const ompl::base::SpaceInformationPtr& si,
                                                qplan::GridCell start, qplan::GridCell goal) {
  auto pdef = std::make_shared<ompl::base::ProblemDefinition>(si);
  ompl::base::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
  qplan::bridge::poseToState(qplan::bridge::SpaceKind::R2, {start.x + 0.5, start.y + 0.5, 0.0},
                             s.get());
  qplan::bridge::poseToState(qplan::bridge::SpaceKind::R2, {goal.x + 0.5, goal.y + 0.5, 0.0},
                             g.get());
  pdef->setStartAndGoalStates(s, g, 0.49);
  return pdef;
}

/// The message of the ConfigError `fn` throws, or "(no ConfigError)".
inline std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const qplan::ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

}  // namespace qplan_test
