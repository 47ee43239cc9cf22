#pragma once
// Private to libqplan_runtime: the trainer's metrics.csv (one row per round:
// round, learn_calls, env_steps, episodes, the learner's progress values,
// eval_success_rate, mean_loss, wall_seconds; docs/architecture.md) and the
// learner's progress values it holds.
#include <string>
#include <vector>

#include "qplan/learner.hpp"
#include "qplan/runtime/training.hpp"

namespace qplan::runtime {

/// metrics.csv of `result`: the header, then one row per round.
std::string metricsCsv(const TrainingResult& result);

/// The learner's progress values at the end of `round`. The first round fixes
/// `names` (progressNamesProblem's rule; PluginError naming `policy_name`
/// otherwise); a learner that later reports other names, or a non-finite
/// value (NonFiniteError), stops the run naming it.
std::vector<double> progressOf(const Learner& learner, const std::string& policy_name,
                               std::vector<std::string>& names, long round);

/// A double for messages: "%.17g", or nan / inf / -inf.
std::string formatValue(double v);

}  // namespace qplan::runtime
