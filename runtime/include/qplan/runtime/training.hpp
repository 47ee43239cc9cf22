#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "qplan/params.hpp"
#include "qplan/runtime/evaluation.hpp"

namespace qplan::runtime {

/// The learning schedule (docs/paper-mapping.md §5).
struct TrainingSchedule {
  long episodes = 600;  // training episodes, roaming ones included
  /// Random roaming env steps before any learning (the paper's start_step).
  long roaming_steps = 3000;
  /// Whether episodes that start during roaming count toward `episodes`
  /// (open in the paper: with short collision episodes on dense maps, counting
  /// them can leave no episode for learning at all).
  bool count_roaming_episodes = true;
  int batch_size = 256;
  long learn_every = 1;  // env steps between learning calls
  /// Learning calls per round of parameter update, p_step (the paper's learn_step).
  long learn_calls_per_round = 50;
  long eval_episodes = 100;     // fixed evaluation-curve set, greedy, after each round
  long test_episodes = 1000;    // final test set
  std::uint32_t test_seed = 0;  // selects the test set (disjoint seed stream)
  bool keep_best = false;  // keep the best evaluation round's weights (success, then path ratio)
  double target_success = 1.1;  // stop early once an evaluation round reaches it (>1: never)
  /// Rounds between checkpoints (0: none). Checkpoints never change a number
  /// of the run; they let `--resume` continue it exactly (docs/reliability.md).
  long checkpoint_every = 10;
  bool checkpoint_every_given = false;  // set in the config (else: default)
  /// Least training wall time between two checkpoints, in seconds (0: every
  /// checkpoint_every rounds). A checkpoint of a big replay buffer costs
  /// milliseconds to a second; this bounds its share of a short run without
  /// changing any number of the run (docs/reliability.md "Checkpoints").
  double checkpoint_seconds = 30.0;
};

struct RoundMetrics {
  long round = 0;
  std::int64_t learn_calls = 0;
  long env_steps = 0;
  long episodes = 0;
  /// The learner's progress values (Learner::progress) at the end of the
  /// round, in the order of TrainingResult::progress_names.
  std::vector<double> progress;
  double eval_success = 0.0;
  double mean_loss = 0.0;
  double wall_seconds = 0.0;
};

struct TrainingResult {
  /// The names of RoundMetrics::progress (metrics.csv columns), e.g.
  /// {"exploitation_rate"}.
  std::vector<std::string> progress_names;
  std::vector<RoundMetrics> rounds;
  EvalReport test;
  long best_round = -1;
  double train_wall_seconds = 0.0;
  std::string weights_path;
};

/// Progress callback: (fraction done, one-line status).
using ProgressFn = std::function<void(double, const std::string&)>;

/// What to do with an output folder that already holds files.
enum class FolderMode {
  Fresh,      // refuse a non-empty folder (ConfigError naming it and what is in it)
  Overwrite,  // remove qplan's own outputs first; refuse a folder without run.json
  Resume      // continue the run recorded in its run.json (same config hash and plugins)
};

struct TrainingOptions {
  /// Where the final test's episodes go (JSON lines; gzip for ".gz"), or empty.
  std::string test_dump_path;
  std::string command_line;  // recorded in run.json
  FolderMode folder = FolderMode::Fresh;
};

/// Runs a whole training job from a parsed config and writes weights,
/// config.yaml (as used), metrics.csv, summary.json and the manifest run.json
/// into `out_dir`, and checkpoints every schedule.checkpoint_every rounds.
/// Throws ConfigError/PluginError before anything is written (the folder is
/// not even created) when the config is bad, and ConfigError when
/// options.folder refuses `out_dir`. With FolderMode::Resume it continues
/// from the folder's last checkpoint (from the start when there is none) and
/// gives the same outputs as an uninterrupted run; an empty or missing folder
/// starts a new run.
///
/// A policy whose specs() say it uses no replay (tabular Double Q) learns
/// online: one learning call per `learn_every` steps on the latest transition
/// alone, and the config must then have no `replay` section.
TrainingResult train(Params config, const std::string& out_dir, const ProgressFn& progress,
                     const TrainingOptions& options = {});

/// Everything train() checks before it writes anything: builds the plugins
/// and rejects bad or unused keys. Does not read `init_weights`.
void validateTrainingConfig(Params config);

/// The config_hash train() records in run.json for `config` (checked like
/// validateTrainingConfig; `qplan sweep` compares it to skip complete jobs).
std::string trainingConfigHash(Params config);

/// Reads the `training` section (filling in defaults).
TrainingSchedule readSchedule(Params& section);

}  // namespace qplan::runtime
