#include "qplan/runtime/curriculum.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/exploration.hpp"
#include "qplan/file_io.hpp"
#include "qplan/runtime/output_names.hpp"
#include "qplan/runtime/run_folder.hpp"
#include "training_checkpoint.hpp"

namespace qplan::runtime {

namespace fs = std::filesystem;

namespace {

struct Stage {
  std::string name;
  std::string parent;  // empty: trained from scratch
  std::string config_path;
};

struct Algorithm {
  std::string name;
  Params adapt;  // the algorithms.<name> section
};

struct Plan {
  std::string name;
  std::uint32_t seed = 0;
  std::vector<Stage> stages;
  std::vector<Algorithm> algorithms;
  nlohmann::json paper = nlohmann::json::object();
};

/// A free-form section as JSON: numbers stay numbers.
class JsonBuilder final : public Params::Visitor {
 public:
  nlohmann::json result;

  void beginMap() override { open(nlohmann::json::object()); }
  void key(const std::string& key) override { key_ = key; }
  void endMap() override { close(); }
  void beginList() override { open(nlohmann::json::array()); }
  void endList() override { close(); }
  void null() override { put(nullptr); }
  void scalar(const std::string& text, bool quoted) override {
    if (!quoted) {
      if (text == "null" || text == "~") return put(nullptr);
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (!text.empty() && end && *end == '\0') return put(value);
    }
    put(text);
  }

 private:
  struct Open {
    nlohmann::json value;
    std::string key;  // where it goes in the map around it
  };
  void open(nlohmann::json value) { open_.push_back({std::move(value), key_}); }
  void close() {
    Open done = std::move(open_.back());
    open_.pop_back();
    key_ = std::move(done.key);
    put(std::move(done.value));
  }
  void put(nlohmann::json value) {
    if (open_.empty()) {
      result = std::move(value);
    } else if (open_.back().value.is_object()) {
      open_.back().value[key_] = std::move(value);
    } else {
      open_.back().value.push_back(std::move(value));
    }
  }
  std::vector<Open> open_;
  std::string key_;
};

nlohmann::json sectionToJson(const Params& section) {
  JsonBuilder builder;
  section.visit(builder);
  return std::move(builder.result);
}

Plan readPlan(Params& file, const CurriculumOptions& options) {
  Plan plan;
  plan.name = file.getString("name");
  plan.seed = static_cast<std::uint32_t>(file.getIntIn("seed", 0, 0xFFFFFF, 0));
  Params stages = file.child("stages");
  std::set<std::string> seen;
  for (const auto& name : stages.keys()) {
    requireOutputName(stages, name, name, "a stage name (the stage's folder)");
    Params s = stages.child(name);
    Stage stage{name, s.has("parent") ? s.getString("parent") : "",
                resolveConfigPath(s, s.getString("config"))};
    if (!stage.parent.empty() && !seen.count(stage.parent))
      s.fail("parent", "'" + stage.parent + "' is not a stage listed before '" + name + "'");
    seen.insert(name);
    plan.stages.push_back(stage);
  }
  if (plan.stages.empty()) file.fail("stages", "expected at least one stage");
  if (!options.stages.empty()) {
    // Keep the requested stages and every ancestor, in the file's order.
    std::set<std::string> keep;
    for (const auto& name : options.stages) {
      if (!seen.count(name)) stages.fail(name, "not a stage of this curriculum");
      for (std::string n = name; !n.empty();) {
        keep.insert(n);
        n = std::find_if(plan.stages.begin(), plan.stages.end(), [&](const Stage& st) {
              return st.name == n;
            })->parent;
      }
    }
    std::vector<Stage> kept;
    for (const auto& st : plan.stages)
      if (keep.count(st.name)) kept.push_back(st);
    plan.stages = kept;
  }
  if (options.seed >= 0) plan.seed = static_cast<std::uint32_t>(options.seed);
  Params algorithms = file.child("algorithms");
  const std::set<std::string> wanted(options.algorithms.begin(), options.algorithms.end());
  std::set<std::string> listed;
  for (const auto& name : algorithms.keys()) {
    requireOutputName(algorithms, name, name, "an algorithm name (its folder)");
    Params adapt = algorithms.child(name);
    listed.insert(name);
    for (const auto& key : adapt.keys())
      if (key != "policy" && key != "replay" && key != "set")
        adapt.fail(key, "unknown key (expected policy, replay or set)");
    // Its contents are checked when applied to each stage config.
    adapt.markAllRead();
    if (wanted.empty() || wanted.count(name)) plan.algorithms.push_back({name, adapt});
  }
  for (const auto& name : wanted)
    if (!listed.count(name)) algorithms.fail(name, "not an algorithm of this curriculum");
  if (plan.algorithms.empty()) file.fail("algorithms", "expected at least one algorithm");
  if (file.has("paper")) {
    const Params paper = file.child("paper");
    paper.markAllRead();
    plan.paper = sectionToJson(paper);
  }
  file.rejectUnusedKeys("qplan curriculum");
  return plan;
}

/// The stage config as this algorithm trains it.
Params stageConfig(const Stage& stage, const Algorithm& algorithm, const Plan& plan,
                   const CurriculumOptions& options) {
  Params config = loadConfigFile(stage.config_path);
  if (config.has("init_weights"))
    config.fail("init_weights", "a curriculum stage is initialised from its parent; remove it");
  Params adapt = algorithm.adapt.clone();
  if (adapt.has("policy")) {
    Params policy = adapt.child("policy").clone();
    Params original = config.child("policy", true);
    declareExploitationAliases(policy);  // either may use the paper's name, epsilon
    declareExploitationAliases(original);
    if (!policy.has(kGreedyProbabilityKey) && original.has(kGreedyProbabilityKey))
      policy.setChild(kGreedyProbabilityKey, original.child(kGreedyProbabilityKey).clone());
    config.setChild("policy", policy);
  }
  if (adapt.has("replay")) {
    if (adapt.isMap("replay")) {
      config.setChild("replay", adapt.child("replay").clone());
    } else if (adapt.getString("replay") == "none") {
      config.erase("replay");
    } else {
      adapt.fail("replay", "expected a replay section or 'none'");
    }
  }
  for (const auto& o : adapt.getStringList("set", {})) config.applyOverride(o);
  for (const auto& o : options.overrides) config.applyOverride(o);
  config.set("seed", static_cast<std::int64_t>(plan.seed));
  return config;
}

void writeJsonAtomically(const fs::path& path, const nlohmann::json& j) {
  writeFileAtomically(path.string(), j.dump(2) + "\n");
}

/// The result of a stage that a resumed curriculum skips, from its outputs.
TrainingResult completedStage(const fs::path& dir) {
  const fs::path path = dir / "summary.json";
  TrainingResult r;
  try {
    const nlohmann::json j = nlohmann::json::parse(
        readInputFile(path.string(), "stage summary", InputKind::DataFile, kMaxConfigFileBytes));
    const nlohmann::json& t = j.at("test");
    EvalReport& e = r.test;
    e.episodes = t.at("episodes").get<long>();
    const double n = static_cast<double>(std::max(1L, e.episodes));
    e.success_rate = t.at("success_rate").get<double>();
    e.successes = std::lround(e.success_rate * n);
    e.success_ci95 = {t.at("success_ci95").at(0).get<double>(),
                      t.at("success_ci95").at(1).get<double>()};
    e.collisions = std::lround(t.at("collision_rate").get<double>() * n);
    e.truncations = std::lround(t.at("truncation_rate").get<double>() * n);
    e.deadlocks = std::lround(t.at("deadlock_rate").get<double>() * n);
    e.path_length_mean = t.at("path_length_mean").get<double>();
    e.path_steps_mean = t.at("path_steps_mean").get<double>();
    e.path_ratio_mean = t.at("path_ratio_mean").get<double>();
    e.path_ratio_max = t.at("path_ratio_max").get<double>();
    e.path_steps_ratio_mean = t.at("path_steps_ratio_mean").get<double>();
    e.wall_seconds = t.at("wall_seconds").get<double>();
    r.train_wall_seconds = j.at("train_wall_seconds").get<double>();
    r.best_round = j.at("best_round").get<long>();
    r.weights_path = j.at("weights").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(path.string() + ": not the summary of a complete stage: " + e.what());
  }
  return r;
}

/// Whether a resumed curriculum may skip the stage in `dir`: its run.json
/// says complete, for this stage config.
bool stageComplete(const fs::path& dir, const Params& config) {
  const nlohmann::json manifest = readManifest(dir.string());
  if (manifest.is_null() || manifest["state"] != "complete") return false;
  return manifest.value("config_hash", "") == trainingConfigHash(config);
}

/// What the curriculum writes at the top of its folder (for --overwrite).
const std::vector<std::string> kCurriculumOutputs{"run.json", "curriculum.json"};

}  // namespace

namespace {

/// Checks every stage config of every algorithm (the curriculum file, then
/// each stage as adapted to each algorithm); returns the run's config hash.
std::string checkedConfigHash(const std::string& curriculum_path, const Params& file,
                              const Plan& plan, const CurriculumOptions& options) {
  std::string all_configs = toYaml(file);
  for (const auto& algorithm : plan.algorithms)
    for (const auto& stage : plan.stages) {
      try {
        const Params config = stageConfig(stage, algorithm, plan, options);
        all_configs += "--- " + algorithm.name + "/" + stage.name + "\n" + toYaml(config);
        validateTrainingConfig(config);
      } catch (const ConfigError& e) {
        throw ConfigError(std::string(e.what()) + " (curriculum " + curriculum_path + ", stage " +
                          stage.name + ", algorithm " + algorithm.name + ")");
      }
    }
  return hashText(all_configs);
}

}  // namespace

std::string curriculumConfigHash(const std::string& curriculum_path,
                                 const CurriculumOptions& options) {
  Params file = loadConfigFile(curriculum_path);
  const Plan plan = readPlan(file, options);
  return checkedConfigHash(curriculum_path, file, plan, options);
}

std::vector<CurriculumRun> runCurriculum(const std::string& curriculum_path,
                                         const std::string& out_dir,
                                         const CurriculumOptions& options,
                                         const ProgressFn& progress) {
  Params file = loadConfigFile(curriculum_path);
  const Plan plan = readPlan(file, options);
  // Check every stage of every algorithm before the first (long) training run.
  const std::string config_hash = checkedConfigHash(curriculum_path, file, plan, options);
  nlohmann::json fields;
  fields["kind"] = "curriculum";
  fields["command"] = options.command_line;
  fields["config_hash"] = config_hash;
  fields["plugins"] = nlohmann::json::array();  // each stage's run.json lists its own
  // Every stage folder stays inside --out: no link on the way (the names
  // themselves were checked by readPlan).
  for (const auto& algorithm : plan.algorithms)
    for (const auto& stage : plan.stages)
      requireFoldersInside(out_dir, algorithm.name + "/" + stage.name);
  const bool resuming = prepareRunFolder(out_dir, options.folder, kCurriculumOutputs);
  if (resuming) {
    const nlohmann::json manifest = readManifest(out_dir);
    requireSameRun(out_dir, manifest, fields);
    if (manifest["state"] == "complete")
      throw ConfigError("--resume " + out_dir +
                        ": the curriculum there is already complete (run.json state complete); "
                        "nothing to resume (use --overwrite to train it again)");
  }
  if (options.folder == FolderMode::Overwrite)
    for (const auto& algorithm : plan.algorithms)
      for (const auto& stage : plan.stages) {
        const fs::path stage_dir = fs::path(out_dir) / algorithm.name / stage.name;
        std::error_code status_error;
        if (!fs::is_directory(fs::symlink_status(stage_dir, status_error))) continue;
        removeOutputs(stage_dir.string(), trainingOutputs());
        std::error_code ec;
        fs::remove(stage_dir, ec);  // only when empty: never a user's files
        fs::remove(stage_dir.parent_path(), ec);
      }

  nlohmann::json record;
  record["name"] = plan.name;
  record["config"] = curriculum_path;
  record["command"] = options.command_line;
  record["seed"] = plan.seed;
  record["algorithms"] = nlohmann::json::array();
  for (const auto& a : plan.algorithms) record["algorithms"].push_back(a.name);
  record["stages"] = nlohmann::json::array();
  for (const auto& s : plan.stages)
    record["stages"].push_back(
        {{"name", s.name},
         {"parent", s.parent.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.parent)},
         {"config", s.config_path}});
  record["paper"] = plan.paper;
  record["runs"] = nlohmann::json::array();
  record["total_wall_seconds"] = nlohmann::json::object();

  std::vector<CurriculumRun> runs;
  fs::create_directories(out_dir);
  RunManifest manifest(out_dir, fields);
  manifest.running();
  try {
    for (const auto& algorithm : plan.algorithms) {
      double total = 0.0;
      std::map<std::string, std::string> weights_of;
      for (const auto& stage : plan.stages) {
        Params config = stageConfig(stage, algorithm, plan, options);
        if (!stage.parent.empty())
          config.set("init_weights", fs::absolute(weights_of.at(stage.parent)).string());
        const std::string dir = algorithm.name + "/" + stage.name;
        const fs::path stage_dir = fs::path(out_dir) / dir;
        const std::string label = algorithm.name + "/" + stage.name;
        ProgressFn stage_progress;
        if (progress)
          stage_progress = [&](double f, const std::string& line) {
            progress(f, label + ": " + line);
          };
        TrainingOptions training_options;
        training_options.test_dump_path = (stage_dir / "test_episodes.jsonl.gz").string();
        training_options.command_line = options.command_line;
        training_options.folder = resuming ? FolderMode::Resume : FolderMode::Fresh;
        TrainingResult result;
        if (resuming && stageComplete(stage_dir, config)) {
          result = completedStage(stage_dir);
        } else {
          result = train(config, stage_dir.string(), stage_progress, training_options);
        }
        weights_of[stage.name] = result.weights_path;
        total += result.train_wall_seconds;
        record["runs"].push_back({{"algorithm", algorithm.name},
                                  {"stage", stage.name},
                                  {"dir", dir},
                                  {"train_wall_seconds", result.train_wall_seconds},
                                  {"test_success_rate", result.test.success_rate}});
        record["total_wall_seconds"][algorithm.name] = total;
        writeJsonAtomically(fs::path(out_dir) / "curriculum.json", record);
        runs.push_back({algorithm.name, stage.name, dir, std::move(result)});
      }
    }
  } catch (const std::exception& e) {
    manifest.failed(e);
    throw;
  }
  manifest.complete();
  return runs;
}

}  // namespace qplan::runtime
