#include "qplan/bridge/benchmark_log.hpp"

#include <algorithm>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"

namespace ot = ompl::tools;

namespace qplan::bridge {
namespace detail {

// Base-from-member: the placeholder SimpleSetup (a 1-D real vector space,
// never planned on) must exist before the Benchmark that points to it.
struct PlaceholderSetup {
  PlaceholderSetup() : setup(std::make_shared<ompl::base::RealVectorStateSpace>(1)) {}
  ompl::geometric::SimpleSetup setup;
};

// Holds the merged experiment in Benchmark's protected exp_, so OMPL's own
// saveResultsToStream writes it.
class BenchmarkLogWriter : private PlaceholderSetup, public ot::Benchmark {
 public:
  explicit BenchmarkLogWriter(const std::string& name) : ot::Benchmark(setup, name) {}
  CompleteExperiment& data() { return exp_; }
};

}  // namespace detail

namespace {

const char* const kTasksParameter = "tasks INTEGER";

std::string joinNames(const std::vector<std::string>& names) {
  std::ostringstream out;
  for (std::size_t i = 0; i < names.size(); ++i) out << (i ? ", " : "") << names[i];
  return out.str();
}

std::vector<std::string> plannerNames(const ot::Benchmark::CompleteExperiment& e) {
  std::vector<std::string> names;
  for (const auto& p : e.planners) names.push_back(p.name);
  return names;
}

std::string joinValues(const std::vector<std::string>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? " | " : "") + values[i];
  return out;
}

}  // namespace

MergedBenchmarkLog::MergedBenchmarkLog(std::string experiment_name)
    : name_(std::move(experiment_name)) {
  empty_.name = name_;
  empty_.maxTime = 0.0;
  empty_.maxMem = 0.0;
  empty_.runCount = 0;
  empty_.totalDuration = 0.0;
  empty_.seed = 0;
}

MergedBenchmarkLog::~MergedBenchmarkLog() = default;
MergedBenchmarkLog::MergedBenchmarkLog(MergedBenchmarkLog&&) noexcept = default;
MergedBenchmarkLog& MergedBenchmarkLog::operator=(MergedBenchmarkLog&&) noexcept = default;

void MergedBenchmarkLog::addExperimentParameter(const std::string& name, const std::string& type,
                                                const std::string& value) {
  const std::string key = name + " " + type;
  if (key == kTasksParameter)
    throw std::invalid_argument("MergedBenchmarkLog::addExperimentParameter: '" + key +
                                "' is reserved (the number of merged tasks)");
  parameters_[key] = value;
  empty_.parameters[key] = value;
  if (writer_) writer_->data().parameters[key] = value;
}

const MergedBenchmarkLog::CompleteExperiment& MergedBenchmarkLog::experiment() const {
  return writer_ ? writer_->getRecordedExperimentData() : empty_;
}

bool MergedBenchmarkLog::saveResultsToStream(std::ostream& out) const {
  if (!writer_) {
    OMPL_WARN("MergedBenchmarkLog(\"%s\"): no task appended, nothing to save", name_.c_str());
    return false;
  }
  return writer_->saveResultsToStream(out);
}

bool MergedBenchmarkLog::saveResultsToFile(const std::string& path) const {
  if (!writer_) return saveResultsToStream(std::cout);  // warns, writes nothing
  // Written to a partial file and renamed: a full disk never leaves a
  // truncated log under its final name.
  try {
    AtomicOutputFile out(path);
    if (!writer_->saveResultsToStream(out.stream())) return false;
    out.commit();
    return true;
  } catch (const Error& e) {
    OMPL_ERROR("MergedBenchmarkLog: %s", e.what());
    return false;
  }
}

void MergedBenchmarkLog::append(const CompleteExperiment& task) {
  const std::string where =
      "MergedBenchmarkLog(\"" + name_ + "\")::append, task " + std::to_string(tasks_ + 1) + ": ";
  const std::vector<std::string> names = plannerNames(task);
  if (names.empty()) throw std::invalid_argument(where + "the task experiment has no planners");
  {
    std::set<std::string> unique(names.begin(), names.end());
    if (unique.size() != names.size())
      throw std::invalid_argument(where + "planner names must be unique to be matched, got " +
                                  joinNames(names));
  }

  // Validate everything before changing anything.
  const CompleteExperiment& current = experiment();
  std::vector<std::size_t> task_index;  // merged planner i <- task planner task_index[i]
  if (tasks_ == 0) {
    for (std::size_t i = 0; i < names.size(); ++i) task_index.push_back(i);
  } else {
    const std::vector<std::string> merged = plannerNames(current);
    std::vector<std::string> a = merged, b = names;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a != b)
      throw std::invalid_argument(where + "planner set differs: the experiment has " +
                                  joinNames(merged) + ", the task has " + joinNames(names));
    for (const auto& name : merged)
      task_index.push_back(
          static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin()));
    for (std::size_t i = 0; i < merged.size(); ++i) {
      const auto& mine = current.planners[i];
      const auto& theirs = task.planners[task_index[i]];
      if (mine.progressPropertyNames != theirs.progressPropertyNames)
        throw std::invalid_argument(where + "planner " + mine.name +
                                    ": progress properties differ: the experiment has [" +
                                    joinNames(mine.progressPropertyNames) + "], the task has [" +
                                    joinNames(theirs.progressPropertyNames) + "]");
    }
    if (task.maxTime != current.maxTime || task.maxMem != current.maxMem)
      throw std::invalid_argument(
          where + "maxTime / maxMem differ: the experiment has " + std::to_string(current.maxTime) +
          " s / " + std::to_string(current.maxMem) + " MB, the task has " +
          std::to_string(task.maxTime) + " s / " + std::to_string(task.maxMem) + " MB");
  }
  for (const auto& [key, value] : task.parameters) {
    if (key == kTasksParameter)
      throw std::invalid_argument(where + "the experiment parameter '" + key +
                                  "' is reserved (the number of merged tasks)");
    const auto it = current.parameters.find(key);
    if (it != current.parameters.end() && it->second != value)
      throw std::invalid_argument(where + "experiment parameter '" + key + "' is '" + value +
                                  "', an earlier one is '" + it->second +
                                  "' (record per-task values as run properties)");
  }

  // Merge.
  if (tasks_ == 0) {
    auto writer = std::make_unique<detail::BenchmarkLogWriter>(name_);
    CompleteExperiment& e = writer->data();
    e = task;
    e.name = name_;
    e.parameters = parameters_;
    for (const auto& p : e.planners)
      for (const auto& [key, value] : p.common) common_values_[p.name][key] = {value};
    first_setup_info_ = task.setupInfo;
    writer_ = std::move(writer);
  } else {
    CompleteExperiment& e = writer_->data();
    for (std::size_t i = 0; i < e.planners.size(); ++i) {
      auto& mine = e.planners[i];
      const auto& theirs = task.planners[task_index[i]];
      mine.runs.insert(mine.runs.end(), theirs.runs.begin(), theirs.runs.end());
      mine.runsProgressData.insert(mine.runsProgressData.end(), theirs.runsProgressData.begin(),
                                   theirs.runsProgressData.end());
      auto& values = common_values_[mine.name];
      std::set<std::string> keys;
      for (const auto& kv : mine.common) keys.insert(kv.first);
      for (const auto& kv : theirs.common) keys.insert(kv.first);
      for (const auto& key : keys) {
        const auto it = theirs.common.find(key);
        const std::string value = it == theirs.common.end() ? "" : it->second;
        auto& seen = values[key];
        if (seen.empty()) seen.push_back("");  // absent from the earlier tasks
        if (std::find(seen.begin(), seen.end(), value) == seen.end()) seen.push_back(value);
        mine.common[key] = joinValues(seen);
      }
    }
    e.runCount += task.runCount;
    e.totalDuration += task.totalDuration;
  }
  CompleteExperiment& e = writer_->data();
  for (const auto& [key, value] : task.parameters) {
    e.parameters[key] = value;
    parameters_[key] = value;
  }
  ++tasks_;
  e.parameters[kTasksParameter] = std::to_string(tasks_);
  e.setupInfo = tasks_ == 1 ? first_setup_info_
                            : "The setup of task 1 of " + std::to_string(tasks_) +
                                  " merged tasks:\n" + first_setup_info_;
}

}  // namespace qplan::bridge
