// sweep.json, the record of a sweep's jobs (sweep_file.hpp): written from
// the grid one job at a time, read back by `qplan merge`.
#include <filesystem>
#include <unordered_set>

#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/runtime/sweep_file.hpp"

namespace fs = std::filesystem;

namespace qplan::app {

namespace {

/// A job id read back from a record: a folder name of at most kMaxJobIdLength,
/// of the characters an id is made of ([A-Za-z0-9._-]).
bool validJobId(const std::string& id) {
  if (id.empty() || id.size() > kMaxJobIdLength || id == "." || id == "..") return false;
  for (const char c : id)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-')
      return false;
  return true;
}

}  // namespace

nlohmann::json sweepRecord(const Sweep& sweep) {
  nlohmann::json jobs = nlohmann::json::array();
  for (const auto& j : sweep.jobs) jobs.push_back(j.toJson());
  return {{"name", sweep.name},
          {"sweep_file", fs::absolute(sweep.path).lexically_normal().string()},
          {"command", sweep.command},
          {"jobs", std::move(jobs)}};
}

std::string sweepRecordText(const SweepGrid& grid) {
  // sweepRecord(...).dump(2): the keys in order, each job's own dump(2)
  // indented by the two levels it sits at.
  const auto str = [](const std::string& v) { return nlohmann::json(v).dump(); };
  std::string text = "{\n  \"command\": " + str(grid.command) + ",\n  \"jobs\": [\n";
  std::unordered_set<std::string> ids;
  ids.reserve(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const SweepJob j = grid.job(i);
    if (!ids.insert(j.id).second) throw ConfigError(grid.path + ": two jobs have the id " + j.id);
    const std::string dumped = j.toJson().dump(2);
    text += i == 0 ? "    " : ",\n    ";
    for (const char c : dumped) {
      text += c;
      if (c == '\n') text += "    ";
    }
  }
  text += "\n  ],\n  \"name\": " + str(grid.name) +
          ",\n  \"sweep_file\": " + str(fs::absolute(grid.path).lexically_normal().string()) +
          "\n}\n";
  return text;
}

nlohmann::json readSweepRecord(const std::string& path) {
  const std::string text =
      readInputFile(path, "sweep record", InputKind::DataFile, kMaxSweepRecordBytes);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(path + ": not valid JSON: " + e.what());
  }
}

Sweep sweepFromRecord(const nlohmann::json& record, const std::string& where) {
  Sweep s;
  try {
    s.name = record.at("name").get<std::string>();
    s.path = record.at("sweep_file").get<std::string>();
    s.command = record.at("command").get<std::string>();
    for (const auto& j : record.at("jobs")) {
      SweepJob job;
      job.id = j.at("id").get<std::string>();
      job.command = j.at("command").get<std::string>();
      job.config = j.at("config").get<std::string>();
      job.config_label = j.at("config_label").get<std::string>();
      job.variant = j.at("variant").get<std::string>();
      job.algorithm = j.at("algorithm").get<std::string>();
      job.seed = j.at("seed").is_null() ? -1 : j.at("seed").get<long>();
      job.task_set = j.at("task_set").get<std::string>();
      job.planner = j.at("planner").get<std::string>();
      job.shard = j.at("shard").get<int>();
      job.shards = j.at("shards").get<int>();
      job.overrides = j.at("overrides").get<std::vector<std::string>>();
      if (!validJobId(job.id))
        throw FileFormatError(where + ": job id '" + job.id.substr(0, 300) +
                              "' is not a folder name of at most " +
                              std::to_string(kMaxJobIdLength) + " characters");
      s.jobs.push_back(std::move(job));
    }
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(where + ": not a qplan sweep record: " + e.what());
  }
  return s;
}

}  // namespace qplan::app
