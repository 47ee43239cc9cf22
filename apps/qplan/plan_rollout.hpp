#pragma once
// What a `qplan plan` query's learned planner (PolicyPlanner, or
// HybridPlanner's local policy) tells beyond its path: why the rollout
// stopped, and where its observation model counts the readings it clipped
// (docs/plan.md, "Outputs": path.json).
#include <string>

#include <ompl/base/Planner.h>

#include "qplan/grid/observation_model.hpp"

namespace qplan::app {

/// Why a learned planner's last solve ended: `code` a stable name
/// (PolicyPlanner: bridge::RolloutEnd's, e.g. "max_steps", "deadlock",
/// "invalid_motion"; HybridPlanner: bridge::HybridEnd's), `text` a sentence
/// for people. Both empty for any other planner.
struct StopReason {
  std::string code;
  std::string text;
};
StopReason stopReasonOf(const ompl::base::Planner& inner);

/// The observation model of a learned planner; nullptr for any other.
const grid::ObservationModel* observationModelOf(const ompl::base::Planner& inner);

}  // namespace qplan::app
