#include "plan_rollout.hpp"

#include "qplan/bridge/hybrid_planner.hpp"
#include "qplan/bridge/policy_planner.hpp"

namespace qplan::app {

namespace {

std::string policyStopText(const bridge::PolicyPlanner& p) {
  switch (p.lastRolloutEnd()) {
    case bridge::RolloutEnd::Goal:
      return "the policy reached the goal";
    case bridge::RolloutEnd::MaxSteps:
      return "the policy used its step limit (max_steps " + std::to_string(p.maxSteps()) +
             ") before reaching the goal";
    case bridge::RolloutEnd::Deadlock:
      return "the policy looped: it came back to a grid pose without visiting a new cell since";
    case bridge::RolloutEnd::InvalidMotion:
      return "the policy's next step collides (the motion is invalid)";
    case bridge::RolloutEnd::MaskBlocked:
      return "the action mask allowed no action";
    case bridge::RolloutEnd::Terminated:
      return "the time limit ended the rollout";
    case bridge::RolloutEnd::None:
      break;
  }
  return "the policy took no step";
}

std::string hybridStopText(const bridge::HybridPlanner::Report& r) {
  switch (r.end) {
    case bridge::HybridEnd::Goal:
      return "the local policy reached the goal";
    case bridge::HybridEnd::GlobalPlanFailed:
      return "global plan " + std::to_string(r.global_plans) + " failed (" + r.global_status + ")";
    case bridge::HybridEnd::LocalGaveUp: {
      const std::string why = r.local_end == "blocked"    ? "no allowed step"
                              : r.local_end == "deadlock" ? "it looped"
                                                          : "its step budget ran out";
      return "the local policy gave up on the last waypoint (" + why + ") after " +
             std::to_string(r.global_plans) + " global plans (max_replans spent)";
    }
    case bridge::HybridEnd::Terminated:
      return "the time limit ended the run";
    case bridge::HybridEnd::None:
      break;
  }
  return "nothing was driven";
}

}  // namespace

StopReason stopReasonOf(const ompl::base::Planner& inner) {
  if (const auto* p = dynamic_cast<const bridge::PolicyPlanner*>(&inner))
    return {toString(p->lastRolloutEnd()), policyStopText(*p)};
  if (const auto* h = dynamic_cast<const bridge::HybridPlanner*>(&inner)) {
    const auto& r = h->lastReport();
    std::string code = toString(r.end);
    if (r.end == bridge::HybridEnd::LocalGaveUp && !r.local_end.empty()) code += ":" + r.local_end;
    return {code, hybridStopText(r)};
  }
  return {};
}

const grid::ObservationModel* observationModelOf(const ompl::base::Planner& inner) {
  if (const auto* p = dynamic_cast<const bridge::PolicyPlanner*>(&inner))
    return &p->observationModel();
  if (const auto* h = dynamic_cast<const bridge::HybridPlanner*>(&inner))
    return &h->observationModel();
  return nullptr;
}

}  // namespace qplan::app
