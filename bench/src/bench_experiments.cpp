#include "qplan/bench/bench_experiments.hpp"

#include <chrono>

#include "qplan/errors.hpp"
#include "qplan/runtime/episode_dump.hpp"

namespace ot = ompl::tools;

namespace qplan::bench {

namespace {

using Json = nlohmann::json;

template <typename T>
T field(const Json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) throw FileFormatError(where + ": no \"" + key + "\"");
  try {
    return it->get<T>();
  } catch (const Json::exception& e) {
    throw FileFormatError(where + ": \"" + key + "\": " + e.what());
  }
}

}  // namespace

Json toJson(const TaskExperiment& e) {
  const ot::Benchmark::CompleteExperiment& x = e.experiment;
  Json planners = Json::array();
  for (const auto& p : x.planners)
    planners.push_back({{"name", p.name},
                        {"common", p.common},
                        {"runs", p.runs},
                        {"progress_names", p.progressPropertyNames},
                        {"progress", p.runsProgressData}});
  const auto start =
      std::chrono::duration_cast<std::chrono::microseconds>(x.startTime.time_since_epoch()).count();
  return {{"task", e.task},
          {"name", x.name},
          {"planners", std::move(planners)},
          {"max_time", x.maxTime},
          {"max_mem", x.maxMem},
          {"run_count", x.runCount},
          {"start_time_us", start},
          {"total_duration", x.totalDuration},
          {"setup_info", x.setupInfo},
          {"seed", x.seed},
          {"host", x.host},
          {"cpu_info", x.cpuInfo},
          {"parameters", x.parameters}};
}

TaskExperiment taskExperimentFromJson(const Json& j, const std::string& where) {
  if (!j.is_object()) throw FileFormatError(where + ": expected a JSON object");
  TaskExperiment e;
  ot::Benchmark::CompleteExperiment& x = e.experiment;
  e.task = field<std::size_t>(j, "task", where);
  x.name = field<std::string>(j, "name", where);
  const Json planners = field<Json>(j, "planners", where);
  if (!planners.is_array()) throw FileFormatError(where + ": \"planners\" is not an array");
  for (const Json& p : planners) {
    ot::Benchmark::PlannerExperiment pe;
    pe.name = field<std::string>(p, "name", where);
    pe.common = field<ot::Benchmark::RunProperties>(p, "common", where);
    pe.runs = field<std::vector<ot::Benchmark::RunProperties>>(p, "runs", where);
    pe.progressPropertyNames = field<std::vector<std::string>>(p, "progress_names", where);
    pe.runsProgressData = field<std::vector<ot::Benchmark::RunProgressData>>(p, "progress", where);
    x.planners.push_back(std::move(pe));
  }
  x.maxTime = field<double>(j, "max_time", where);
  x.maxMem = field<double>(j, "max_mem", where);
  x.runCount = field<unsigned>(j, "run_count", where);
  x.startTime = ompl::time::point(std::chrono::duration_cast<ompl::time::point::duration>(
      std::chrono::microseconds(field<std::int64_t>(j, "start_time_us", where))));
  x.totalDuration = field<double>(j, "total_duration", where);
  x.setupInfo = field<std::string>(j, "setup_info", where);
  x.seed = field<std::uint_fast32_t>(j, "seed", where);
  x.host = field<std::string>(j, "host", where);
  x.cpuInfo = field<std::string>(j, "cpu_info", where);
  x.parameters = field<std::map<std::string, std::string>>(j, "parameters", where);
  return e;
}

std::string experimentsFileName(const std::string& task_set) {
  return task_set + ".experiments.jsonl.gz";
}

std::vector<TaskExperiment> readExperimentsFile(const std::string& path) {
  runtime::DumpLineReader reader(path);
  std::vector<TaskExperiment> out;
  std::string line;
  while (reader.next(line)) {
    const std::string where = path + ":" + std::to_string(reader.lineNumber());
    Json j;
    try {
      j = Json::parse(line);
    } catch (const Json::exception& e) {
      throw FileFormatError(where + ": not valid JSON: " + e.what());
    }
    out.push_back(taskExperimentFromJson(j, where));
  }
  return out;
}

}  // namespace qplan::bench
