#include "qplan/runtime/sweep_file.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/runtime/output_names.hpp"
#include "qplan/runtime/run_folder.hpp"

namespace fs = std::filesystem;

namespace qplan::runtime {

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
                              const std::string& command, const std::string& what) {
  if (!file.has(key)) return {""};
  if (!allowed) file.fail(key, "not a grid axis of command " + command);
  const auto values = file.getStringList(key, {});
  if (values.empty()) file.fail(key, "expected at least one value (or leave the key out)");
  for (const auto& v : values) requireOutputName(file, key, v, what);
  requireUnique(file, key, values);
  return values;
}

/// `name` when it fits `max` characters; else its first max - 9 characters,
/// '-' and 8 hex digits of FNV-1a over the whole (so that two long names
/// stay apart).
std::string boundedName(const std::string& name, std::size_t max) {
  if (name.size() <= max) return name;
  return name.substr(0, max - 9) + "-" + hashText(name).substr(0, 8);
}

std::string joinGridPoint(const std::string& label, const std::string& variant, long seed,
                          const std::string& algorithm, const std::string& task_set,
                          const std::string& planner) {
  std::string name = label;
  if (!variant.empty()) name += "-" + variant;
  if (seed >= 0) name += "-s" + std::to_string(seed);
  if (!algorithm.empty()) name += "-" + algorithm;
  if (!task_set.empty()) name += "-" + task_set;
  if (!planner.empty()) name += "-" + planner;
  return name;
}

/// The readable part of an id: command-gridpoint[-shardKofN], mapped to
/// [A-Za-z0-9._-] and cut so that the whole id fits kMaxJobIdLength.
std::string idPrefixOf(const std::string& command, const std::string& grid_point, int shard,
                       int shards) {
  std::string prefix = command + "-" + grid_point;
  if (shards > 1) prefix += "-shard" + std::to_string(shard) + "of" + std::to_string(shards);
  prefix = safe(prefix);
  if (prefix.size() > kMaxJobIdLength - 9) prefix.resize(kMaxJobIdLength - 9);
  return prefix;
}

std::string idOf(const SweepJob& j, const std::string& config_as_written) {
  // The content: everything that makes the job what it is, unambiguously.
  nlohmann::json content = {
      {"command", j.command},     {"config", config_as_written}, {"label", j.config_label},
      {"variant", j.variant},     {"overrides", j.overrides},    {"seed", j.seed},
      {"algorithm", j.algorithm}, {"task_set", j.task_set},      {"planner", j.planner},
      {"shard", j.shard},         {"shards", j.shards}};
  const std::string grid_point =
      joinGridPoint(j.config_label, j.variant, j.seed, j.algorithm, j.task_set, j.planner);
  return idPrefixOf(j.command, grid_point, j.shard, j.shards) + "-" +
         hashText(content.dump()).substr(0, 8);
}

/// a x b, saturated at the largest value instead of wrapping.
std::uint64_t timesSaturated(std::uint64_t a, std::uint64_t b) {
  std::uint64_t product = 0;
  if (__builtin_mul_overflow(a, b, &product)) return UINT64_MAX;
  return product;
}

/// The job count from the axis sizes, before any job is made: over the
/// maximum, a ConfigError at the largest axis naming every factor.
void requireJobCount(const Params& file, const SweepGrid& g, std::size_t max_jobs) {
  const std::vector<std::pair<const char*, std::size_t>> factors{
      {"configs", g.configs.size()},
      {"variants", g.variants.size()},
      {"algorithms", g.algorithms.size()},
      {"task_sets", g.task_sets.size()},
      {"planners", g.planners.size()},
      {"seeds", g.seeds.size()},
      {"shards", static_cast<std::size_t>(g.shards)}};
  std::uint64_t count = 1;
  const char* largest = "configs";
  std::size_t largest_size = 0;
  std::string product;
  for (const auto& [key, n] : factors) {
    count = timesSaturated(count, n);
    if (!file.has(key)) continue;
    product += std::string(product.empty() ? "" : " x ") + key + " " + std::to_string(n);
    if (n > largest_size) largest = key, largest_size = n;
  }
  if (count <= max_jobs) return;
  file.fail(largest,
            "the grid has " +
                (count == UINT64_MAX ? std::string("more than 2^64") : std::to_string(count)) +
                " jobs (" + product + "), over the maximum of " + std::to_string(max_jobs) +
                "; raise it with the key max_jobs (at most " + std::to_string(kMaxSweepJobsLimit) +
                "), or split the sweep");
}

}  // namespace

std::string SweepJob::gridPoint() const {
  return boundedName(joinGridPoint(config_label, variant, seed, algorithm, task_set, planner),
                     kMaxJobIdLength);
}

std::string SweepJob::idPrefix() const {
  return idPrefixOf(command,
                    joinGridPoint(config_label, variant, seed, algorithm, task_set, planner), shard,
                    shards);
}

void DistinctJobIds::add(const std::string& id) {
  if (ids_.insert(id).second) return;
  const std::string message = where_ + ": two jobs have the id " + id;
  if (source_ == Source::Record) throw FileFormatError(message);
  throw ConfigError(message);
}

std::vector<std::string> SweepJob::arguments(const std::string& out_dir, bool resume,
                                             bool overwrite) const {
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
  } else if (overwrite) {
    a.push_back("--overwrite");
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

SweepGrid readSweepGrid(const std::string& path) {
  Params file = loadConfigFile(path);
  SweepGrid g;
  g.path = path;
  const bool named = file.has("name");
  g.name = file.getString("name", fs::path(path).stem().string());
  requireOutputName(file, "name", g.name,
                    named ? "the sweep name" : "the sweep name (the file's stem)");
  if (!file.has("command")) file.fail("command", "expected train, curriculum or bench");
  g.command = file.getChoice("command", {"train", "curriculum", "bench"}, "train");
  const std::string& command = g.command;

  // configs: a map label -> path, or a list of paths labelled
  // <folder>-<stem> (configs/paper/empty.yaml: paper-empty).
  {
    if (!file.has("configs")) file.fail("configs", "expected a map of label: config path");
    const bool is_map = file.isMap("configs");
    if (is_map) {
      Params c = file.child("configs");
      for (const auto& label : c.keys()) {
        requireOutputName(c, label, label, "a config label (it is part of job ids)");
        g.configs.push_back({label, c.getString(label), ""});
      }
    } else {
      // <folder>-<stem>, whatever else is listed: adding a config renames none.
      for (const auto& p : file.getStringList("configs", {})) {
        const fs::path config_path(p);
        const std::string folder = config_path.parent_path().filename().string();
        const std::string stem = config_path.stem().string();
        const std::string label = safe(folder.empty() ? stem : folder + "-" + stem);
        requireOutputName(file, "configs", label,
                          "the config label of " + p +
                              " (its <folder>-<stem>; or name it: "
                              "configs: {label: path, ...})");
        g.configs.push_back({label, p, ""});
      }
    }
    if (g.configs.empty()) file.fail("configs", "expected at least one config");
    std::set<std::string> labels;
    for (auto& config : g.configs) {
      if (!labels.insert(config.label).second)
        file.fail("configs", "two configs get the label '" + config.label +
                                 "'; name them: configs: {label: path, ...}");
      const std::string resolved = resolveConfigPath(file, config.written);
      std::error_code ec;
      if (!fs::is_regular_file(resolved, ec)) file.fail("configs", "no such file: " + resolved);
      config.resolved = fs::absolute(resolved).lexically_normal().string();
    }
  }
  g.seeds = {-1};
  if (file.has("seeds")) {
    g.seeds.clear();
    for (const auto s : file.getIntList("seeds")) {
      if (s < 0 || s > 0xFFFFFF) file.fail("seeds", "a seed is a whole number in [0, 16777215]");
      g.seeds.push_back(static_cast<long>(s));
    }
    if (g.seeds.empty()) file.fail("seeds", "expected at least one seed (or leave the key out)");
    requireUnique(file, "seeds", g.seeds);
  }
  g.algorithms = axis(file, "algorithms", command == "curriculum", command, "an algorithm");
  g.task_sets = axis(file, "task_sets", command == "bench", command, "a task set");
  g.planners = axis(file, "planners", command == "bench", command, "a planner");
  g.variants = {{"", {}}};
  if (file.has("variants")) {
    g.variants.clear();
    Params v = file.child("variants");
    for (const auto& name : v.keys()) {
      requireOutputName(v, name, name, "a variant name (it is part of job ids)");
      g.variants.emplace_back(name, v.getStringList(name, {}));
    }
    if (g.variants.empty()) file.fail("variants", "expected at least one variant");
  }
  g.common = file.getStringList("set", {});
  if (file.has("shards")) {
    if (command != "bench") file.fail("shards", "only a bench is split into shards");
    g.shards = static_cast<int>(file.getIntIn("shards", 1, 100000, 1));
  }
  const auto max_jobs = static_cast<std::size_t>(file.getIntIn(
      "max_jobs", 1, static_cast<std::int64_t>(kMaxSweepJobsLimit), kDefaultMaxSweepJobs));
  g.out = file.getString("out", "runs/sweeps/" + g.name);
  if (g.out.empty()) file.fail("out", "an empty folder name");
  file.rejectUnusedKeys("sweep file");
  requireJobCount(file, g, max_jobs);
  return g;
}

std::size_t SweepGrid::size() const {
  // Bounded by max_jobs when read: no overflow.
  return configs.size() * variants.size() * algorithms.size() * task_sets.size() * planners.size() *
         seeds.size() * static_cast<std::size_t>(shards);
}

namespace {

/// The axis positions of the index-th job (shards innermost, configs outermost).
struct GridPosition {
  std::size_t config, variant, algorithm, task_set, planner, seed;
  int shard;
};

GridPosition positionOf(const SweepGrid& g, std::size_t index) {
  GridPosition p{};
  const auto take = [&index](std::size_t n) {
    const std::size_t k = index % n;
    index /= n;
    return k;
  };
  p.shard = static_cast<int>(take(static_cast<std::size_t>(g.shards)));
  p.seed = take(g.seeds.size());
  p.planner = take(g.planners.size());
  p.task_set = take(g.task_sets.size());
  p.algorithm = take(g.algorithms.size());
  p.variant = take(g.variants.size());
  p.config = take(g.configs.size());
  return p;
}

}  // namespace

SweepJob SweepGrid::job(std::size_t index) const {
  const GridPosition p = positionOf(*this, index);
  SweepJob j;
  j.command = command;
  j.config = configs[p.config].resolved;
  j.config_label = configs[p.config].label;
  j.variant = variants[p.variant].first;
  j.algorithm = algorithms[p.algorithm];
  j.task_set = task_sets[p.task_set];
  j.planner = planners[p.planner];
  j.seed = seeds[p.seed];
  j.shard = p.shard;
  j.shards = shards;
  j.overrides = common;
  const auto& variant_sets = variants[p.variant].second;
  j.overrides.insert(j.overrides.end(), variant_sets.begin(), variant_sets.end());
  j.id = idOf(j, configs[p.config].written);
  return j;
}

std::string SweepGrid::digest() const {
  nlohmann::json configs_json = nlohmann::json::array();
  for (const auto& c : configs) configs_json.push_back({c.label, c.written, c.resolved});
  // "format": the record's layout and the id rule; a change to either must
  // change it, so that a folder recorded before is compared job by job.
  const nlohmann::json content = {{"format", 1},
                                  {"path", fs::absolute(path).lexically_normal().string()},
                                  {"name", name},
                                  {"command", command},
                                  {"configs", configs_json},
                                  {"variants", variants},
                                  {"algorithms", algorithms},
                                  {"task_sets", task_sets},
                                  {"planners", planners},
                                  {"seeds", seeds},
                                  {"shards", shards},
                                  {"common", common}};
  return hashText(content.dump());
}

std::string SweepGrid::idPrefix(std::size_t index) const {
  const GridPosition p = positionOf(*this, index);
  return idPrefixOf(
      command,
      joinGridPoint(configs[p.config].label, variants[p.variant].first, seeds[p.seed],
                    algorithms[p.algorithm], task_sets[p.task_set], planners[p.planner]),
      p.shard, shards);
}

Sweep readSweepFile(const std::string& path) {
  const SweepGrid grid = readSweepGrid(path);
  Sweep sweep;
  sweep.path = grid.path;
  sweep.name = grid.name;
  sweep.command = grid.command;
  sweep.out = grid.out;
  DistinctJobIds ids(path, DistinctJobIds::Source::SweepFile);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    SweepJob j = grid.job(i);
    ids.add(j.id);
    sweep.jobs.push_back(std::move(j));
  }
  return sweep;
}

}  // namespace qplan::runtime
