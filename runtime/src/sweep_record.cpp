// sweep.json, the record of a sweep's jobs (sweep_file.hpp): written from
// the grid one job at a time, read back by `qplan merge`.
#include <sys/stat.h>
#include <cctype>

#include <filesystem>
#include <fstream>

#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/runtime/output_names.hpp"
#include "qplan/runtime/sweep_file.hpp"

namespace fs = std::filesystem;

namespace qplan::runtime {

namespace {

/// `value` of `key` (of job `job`, or of the record) follows the one name
/// rule (up to `max_length` characters); "" is allowed where it means "none".
void requireRecordName(const std::string& where, const std::string& job, const char* key,
                       const std::string& value, bool may_be_empty,
                       std::size_t max_length = kMaxOutputNameLength) {
  if (may_be_empty && value.empty()) return;
  const std::string problem = outputNameProblem(value, max_length);
  if (problem.empty()) return;
  throw FileFormatError(where + ": " + job + "\"" + key + "\": " + problem + "; expected " +
                        outputNameRule(max_length) +
                        " (a sweep writes no other; merge joins it "
                        "to paths)");
}

/// The id is the one the job's fields give: their readable part, '-' and 8
/// hex digits (the hash covers the config as written, which the record has
/// not, so it is taken as it is).
void requireIdOfFields(const std::string& where, const std::string& job, const SweepJob& j) {
  const std::string prefix = j.idPrefix();
  const std::string& id = j.id;
  bool ok = id.size() == prefix.size() + 9 && id.compare(0, prefix.size(), prefix) == 0 &&
            id[prefix.size()] == '-';
  for (std::size_t i = prefix.size() + 1; ok && i < id.size(); ++i)
    ok = std::isxdigit(static_cast<unsigned char>(id[i])) && !std::isupper(id[i]);
  if (!ok)
    throw FileFormatError(where + ": " + job + "\"id\" '" + id +
                          "' is not the id its fields give (" + prefix +
                          "-<8 hex digits>): an edited record");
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
  DistinctJobIds ids(grid.path, DistinctJobIds::Source::SweepFile);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const SweepJob j = grid.job(i);
    ids.add(j.id);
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

namespace {

/// The record's own keys (its jobs aside).
void readRecordHead(const nlohmann::json& record, const std::string& where, Sweep& s) {
  s.name = record.at("name").get<std::string>();
  s.path = record.at("sweep_file").get<std::string>();
  s.command = record.at("command").get<std::string>();
  requireRecordName(where, "", "name", s.name, false);
  if (s.command != "train" && s.command != "curriculum" && s.command != "bench")
    throw FileFormatError(where + ": \"command\" '" + s.command.substr(0, 40) +
                          "' is not train, curriculum or bench");
}

/// Job `index` of the record, checked (before `command` is known, "").
SweepJob readRecordJob(const nlohmann::json& j, std::size_t index, const std::string& command,
                       const std::string& where) {
  const std::string job = "job " + std::to_string(index) + ": ";
  SweepJob sj;
  sj.id = j.at("id").get<std::string>();
  sj.command = j.at("command").get<std::string>();
  sj.config = j.at("config").get<std::string>();
  sj.config_label = j.at("config_label").get<std::string>();
  sj.variant = j.at("variant").get<std::string>();
  sj.algorithm = j.at("algorithm").get<std::string>();
  sj.seed = j.at("seed").is_null() ? -1 : j.at("seed").get<long>();
  sj.task_set = j.at("task_set").get<std::string>();
  sj.planner = j.at("planner").get<std::string>();
  sj.shard = j.at("shard").get<int>();
  sj.shards = j.at("shards").get<int>();
  sj.overrides = j.at("overrides").get<std::vector<std::string>>();
  requireRecordName(where, job, "id", sj.id, false, kMaxJobIdLength);
  requireRecordName(where, job, "config_label", sj.config_label, false);
  requireRecordName(where, job, "variant", sj.variant, true);
  requireRecordName(where, job, "algorithm", sj.algorithm, true);
  requireRecordName(where, job, "task_set", sj.task_set, true);
  requireRecordName(where, job, "planner", sj.planner, true);
  if (!command.empty() && sj.command != command)
    throw FileFormatError(where + ": " + job + "\"command\" '" + sj.command.substr(0, 40) +
                          "' is not the sweep's (" + command + ")");
  if (sj.seed < -1 || sj.shards < 1 || sj.shard < 0 || sj.shard >= sj.shards)
    throw FileFormatError(where + ": " + job +
                          "\"seed\", \"shard\" or \"shards\" out of range (seed -1 or "
                          "more, 0 <= shard < shards)");
  requireIdOfFields(where, job, sj);
  return sj;
}

}  // namespace

Sweep sweepFromRecord(const nlohmann::json& record, const std::string& where) {
  Sweep s;
  DistinctJobIds ids(where, DistinctJobIds::Source::Record);
  try {
    readRecordHead(record, where, s);
    std::size_t index = 0;
    for (const auto& j : record.at("jobs")) {
      s.jobs.push_back(readRecordJob(j, index++, s.command, where));
      ids.add(s.jobs.back().id);
    }
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(where + ": not a qplan sweep record: " + e.what());
  }
  return s;
}

Sweep readSweepFromRecord(const std::string& path) {
  // The file checks of readInputFile (a regular file within the limit),
  // then the record parsed one job at a time: each job is read into the
  // Sweep and dropped from the parsed JSON.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw FileFormatError(path + ": not a regular file (a sweep record)");
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxSweepRecordBytes)
    throw FileFormatError(path + ": " + std::to_string(st.st_size) +
                          " bytes, over the limit for a sweep record");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileFormatError(path + ": cannot be opened");
  Sweep s;
  DistinctJobIds ids(path, DistinctJobIds::Source::Record);
  std::size_t index = 0;
  nlohmann::json rest;
  try {
    rest = nlohmann::json::parse(
        in, [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
          if (event != nlohmann::json::parse_event_t::object_end || depth != 2) return true;
          // "command" precedes "jobs" (keys in order): checked at the end.
          s.jobs.push_back(readRecordJob(parsed, index++, "", path));
          ids.add(s.jobs.back().id);
          return false;
        });
  } catch (const nlohmann::json::parse_error& e) {
    throw FileFormatError(path + ": not valid JSON: " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(path + ": not a qplan sweep record: " + e.what());
  }
  try {
    readRecordHead(rest, path, s);
    if (!rest.at("jobs").is_array())
      throw FileFormatError(path + ": not a qplan sweep record: \"jobs\" is not a list");
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(path + ": not a qplan sweep record: " + e.what());
  }
  for (std::size_t i = 0; i < s.jobs.size(); ++i)
    if (s.jobs[i].command != s.command)
      throw FileFormatError(path + ": job " + std::to_string(i) + ": \"command\" '" +
                            s.jobs[i].command.substr(0, 40) + "' is not the sweep's (" + s.command +
                            ")");
  return s;
}

}  // namespace qplan::runtime
