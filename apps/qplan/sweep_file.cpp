#include "sweep_file.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/runtime/run_folder.hpp"

namespace fs = std::filesystem;

namespace qplan::app {

namespace {

/// Keeps [A-Za-z0-9._-], replaces anything else by '_' (ids are folder
/// names and words on a shell command line).
std::string safe(const std::string& text) {
  std::string out = text;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  return out;
}

template <typename T>
void requireUnique(Params& file, const char* key, const std::vector<T>& values) {
  std::set<T> seen;
  for (const auto& v : values)
    if (!seen.insert(v).second) file.fail(key, "a value is given twice");
}

/// An axis: the listed values, or one "" entry when the key is absent.
std::vector<std::string> axis(Params& file, const char* key, bool allowed,
                              const std::string& command) {
  if (!file.has(key)) return {""};
  if (!allowed) file.fail(key, "not a grid axis of command " + command);
  const auto values = file.getStringList(key, {});
  if (values.empty()) file.fail(key, "expected at least one value (or leave the key out)");
  for (const auto& v : values)
    if (v.empty()) file.fail(key, "an empty name");
  requireUnique(file, key, values);
  return values;
}

std::string idOf(const SweepJob& j, const std::string& config_as_written) {
  std::string prefix = j.command + "-" + j.gridPoint();
  if (j.shards > 1) prefix += "-shard" + std::to_string(j.shard) + "of" + std::to_string(j.shards);
  // The content: everything that makes the job what it is, unambiguously.
  nlohmann::json content = {
      {"command", j.command},     {"config", config_as_written}, {"label", j.config_label},
      {"variant", j.variant},     {"overrides", j.overrides},    {"seed", j.seed},
      {"algorithm", j.algorithm}, {"task_set", j.task_set},      {"planner", j.planner},
      {"shard", j.shard},         {"shards", j.shards}};
  return safe(prefix) + "-" + hashText(content.dump()).substr(0, 8);
}

}  // namespace

std::string SweepJob::gridPoint() const {
  std::string name = config_label;
  if (!variant.empty()) name += "-" + variant;
  if (seed >= 0) name += "-s" + std::to_string(seed);
  if (!algorithm.empty()) name += "-" + algorithm;
  if (!task_set.empty()) name += "-" + task_set;
  if (!planner.empty()) name += "-" + planner;
  return name;
}

std::vector<std::string> SweepJob::arguments(const std::string& out_dir, bool resume) const {
  std::vector<std::string> a{command, config, "--out", out_dir, "--quiet"};
  for (const auto& o : overrides) {
    a.push_back("--set");
    a.push_back(o);
  }
  if (command == "curriculum") {
    a.push_back("--no-report");
    if (seed >= 0) {
      a.push_back("--seed");
      a.push_back(std::to_string(seed));
    }
    if (!algorithm.empty()) {
      a.push_back("--algorithm");
      a.push_back(algorithm);
    }
  } else if (seed >= 0) {
    a.push_back("--set");
    a.push_back("seed=" + std::to_string(seed));
  }
  if (command == "bench") {
    if (!task_set.empty()) a.insert(a.end(), {"--task-set", task_set});
    if (!planner.empty()) a.insert(a.end(), {"--planner", planner});
    if (shards > 1)
      a.insert(a.end(), {"--shard", std::to_string(shard) + "/" + std::to_string(shards)});
  } else if (resume) {
    a.push_back("--resume");
  }
  return a;
}

nlohmann::json SweepJob::toJson() const {
  return {{"id", id},
          {"command", command},
          {"config", config},
          {"config_label", config_label},
          {"variant", variant},
          {"algorithm", algorithm},
          {"seed", seed >= 0 ? nlohmann::json(seed) : nlohmann::json()},
          {"task_set", task_set},
          {"planner", planner},
          {"shard", shard},
          {"shards", shards},
          {"overrides", overrides},
          {"args", arguments("<out>", false)}};
}

Sweep readSweepFile(const std::string& path) {
  Params file = loadConfigFile(path);
  Sweep sweep;
  sweep.path = path;
  sweep.name = file.getString("name", fs::path(path).stem().string());
  if (sweep.name.empty() || safe(sweep.name) != sweep.name)
    file.fail("name", "expected letters, digits, '.', '_' or '-' (it names folders)");
  if (!file.has("command")) file.fail("command", "expected train, curriculum or bench");
  sweep.command = file.getChoice("command", {"train", "curriculum", "bench"}, "train");
  const std::string& command = sweep.command;

  // configs: a map label -> path, or a list of paths labelled
  // <folder>-<stem> (configs/paper/empty.yaml: paper-empty).
  std::vector<std::pair<std::string, std::string>> configs;  // label, path as written
  {
    if (!file.has("configs")) file.fail("configs", "expected a map of label: config path");
    const bool is_map = file.node()->find("configs")->kind == Params::Node::Kind::Map;
    if (is_map) {
      Params c = file.child("configs");
      for (const auto& label : c.keys()) configs.emplace_back(label, c.getString(label));
    } else {
      // <folder>-<stem>, whatever else is listed: adding a config renames none.
      for (const auto& p : file.getStringList("configs", {})) {
        const fs::path config_path(p);
        const std::string folder = config_path.parent_path().filename().string();
        const std::string stem = config_path.stem().string();
        configs.emplace_back(safe(folder.empty() ? stem : folder + "-" + stem), p);
      }
    }
    if (configs.empty()) file.fail("configs", "expected at least one config");
    std::set<std::string> labels;
    for (const auto& [label, written] : configs) {
      if (label.empty() || safe(label) != label)
        file.fail("configs", "config label '" + label +
                                 "': letters, digits, '.', '_' or '-' (it is part of job ids)");
      if (!labels.insert(label).second)
        file.fail("configs", "two configs get the label '" + label +
                                 "'; name them: configs: {label: path, ...}");
      const std::string resolved = resolveConfigPath(file, written);
      std::error_code ec;
      if (!fs::is_regular_file(resolved, ec)) file.fail("configs", "no such file: " + resolved);
    }
  }
  std::vector<long> seeds{-1};
  if (file.has("seeds")) {
    seeds.clear();
    for (const auto s : file.getIntList("seeds")) {
      if (s < 0 || s > 0xFFFFFF) file.fail("seeds", "a seed is a whole number in [0, 16777215]");
      seeds.push_back(static_cast<long>(s));
    }
    if (seeds.empty()) file.fail("seeds", "expected at least one seed (or leave the key out)");
    requireUnique(file, "seeds", seeds);
  }
  const auto algorithms = axis(file, "algorithms", command == "curriculum", command);
  const auto task_sets = axis(file, "task_sets", command == "bench", command);
  const auto planners = axis(file, "planners", command == "bench", command);
  std::vector<std::pair<std::string, std::vector<std::string>>> variants{{"", {}}};
  if (file.has("variants")) {
    variants.clear();
    Params v = file.child("variants");
    for (const auto& name : v.keys()) {
      if (safe(name) != name)
        v.fail(name, "a variant name is letters, digits, '.', '_' or '-' (it is part of job ids)");
      variants.emplace_back(name, v.getStringList(name, {}));
    }
    if (variants.empty()) file.fail("variants", "expected at least one variant");
  }
  const auto common = file.getStringList("set", {});
  int shards = 1;
  if (file.has("shards")) {
    if (command != "bench") file.fail("shards", "only a bench is split into shards");
    shards = static_cast<int>(file.getIntIn("shards", 1, 100000, 1));
  }
  sweep.out = file.getString("out", "runs/sweeps/" + sweep.name);
  if (sweep.out.empty()) file.fail("out", "an empty folder name");
  file.rejectUnusedKeys("sweep file");

  std::set<std::string> ids;
  for (const auto& [label, written] : configs)
    for (const auto& [variant, variant_sets] : variants)
      for (const auto& algorithm : algorithms)
        for (const auto& task_set : task_sets)
          for (const auto& planner : planners)
            for (const long seed : seeds)
              for (int shard = 0; shard < shards; ++shard) {
                SweepJob j;
                j.command = command;
                j.config =
                    fs::absolute(resolveConfigPath(file, written)).lexically_normal().string();
                j.config_label = label;
                j.variant = variant;
                j.algorithm = algorithm;
                j.task_set = task_set;
                j.planner = planner;
                j.seed = seed;
                j.shard = shard;
                j.shards = shards;
                j.overrides = common;
                j.overrides.insert(j.overrides.end(), variant_sets.begin(), variant_sets.end());
                j.id = idOf(j, written);
                if (!ids.insert(j.id).second)
                  throw ConfigError(path + ": two jobs have the id " + j.id);
                sweep.jobs.push_back(std::move(j));
              }
  return sweep;
}

nlohmann::json sweepRecord(const Sweep& sweep) {
  nlohmann::json jobs = nlohmann::json::array();
  for (const auto& j : sweep.jobs) jobs.push_back(j.toJson());
  return {{"name", sweep.name},
          {"sweep_file", fs::absolute(sweep.path).lexically_normal().string()},
          {"command", sweep.command},
          {"jobs", std::move(jobs)}};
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
      if (job.id.empty() || safe(job.id) != job.id)
        throw FileFormatError(where + ": job id '" + job.id + "' is not a folder name");
      s.jobs.push_back(std::move(job));
    }
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(where + ": not a qplan sweep record: " + e.what());
  }
  return s;
}

}  // namespace qplan::app
