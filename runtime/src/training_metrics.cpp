#include "training_metrics.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "qplan/errors.hpp"

namespace qplan::runtime {

namespace {

/// `format` applied to `value`, whatever its length.
template <class... Args>
std::string formatted(const char* format, Args... args) {
  const int n = std::snprintf(nullptr, 0, format, args...);
  std::string text(static_cast<std::size_t>(n > 0 ? n : 0), '\0');
  std::snprintf(text.data(), text.size() + 1, format, args...);
  return text;
}

std::string joined(const std::vector<ProgressValue>& values) {
  std::string list;
  for (const auto& p : values) list += (list.empty() ? "" : ", ") + p.name;
  return list;
}

}  // namespace

std::string formatValue(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return formatted("%.17g", v);
}

std::string metricsCsv(const TrainingResult& result) {
  std::ostringstream csv;
  csv << "round,learn_calls,env_steps,episodes,";
  for (const auto& name : result.progress_names) csv << name << ",";
  csv << "eval_success_rate,mean_loss,wall_seconds\n";
  for (const auto& m : result.rounds) {
    csv << formatted("%ld,%lld,%ld,%ld,", m.round, static_cast<long long>(m.learn_calls),
                     m.env_steps, m.episodes);
    for (const double v : m.progress) csv << formatted("%.6f,", v);
    csv << formatted("%.6f,%.8g,%.3f\n", m.eval_success, m.mean_loss, m.wall_seconds);
  }
  return csv.str();
}

std::vector<double> progressOf(const Learner& learner, const std::string& policy_name,
                               std::vector<std::string>& names, long round) {
  std::vector<ProgressValue> reported;
  learner.progress(reported);
  const std::string who = "policy '" + policy_name + "'";
  if (names.empty() && round == 1) {
    std::vector<std::string> first;
    for (const auto& p : reported) first.push_back(p.name);
    const std::string problem = progressNamesProblem(first);
    if (!problem.empty()) throw PluginError(who + ": " + problem + " (Learner::progress)");
    names = first;
  }
  std::vector<double> values;
  for (std::size_t k = 0; k < reported.size(); ++k) {
    if (k >= names.size() || reported[k].name != names[k])
      throw PluginError(who + " reported the progress values [" + joined(reported) + "] in round " +
                        std::to_string(round) +
                        ", other names than in its first round: names and order must not change");
    if (!std::isfinite(reported[k].value))
      throw NonFiniteError("training stopped: " + who + " reported a non-finite progress value " +
                           names[k] + " = " + formatValue(reported[k].value) + " (round " +
                           std::to_string(round) + ")");
    values.push_back(reported[k].value);
  }
  if (values.size() != names.size())
    throw PluginError(who + " reported " + std::to_string(values.size()) +
                      " progress values in round " + std::to_string(round) + ", " +
                      std::to_string(names.size()) + " in its first");
  return values;
}

}  // namespace qplan::runtime
