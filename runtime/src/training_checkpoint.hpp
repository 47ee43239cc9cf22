#pragma once
// Private to libqplan_runtime: the trainer's checkpoints (docs/reliability.md,
// "Run folders and exact resume").
//
// Layout in the run folder: checkpoints/round-NNNNNN/ holds policy.state,
// replay.state (when the run has a replay buffer) and best.qpw (with
// keep_best, once a best round exists); checkpoint.json holds the training
// loop's state and RNG streams and names that folder. checkpoint.json is
// written last, atomically: it is the commit point, so a kill at any moment
// leaves the previous checkpoint (or none) valid.
#include <filesystem>
#include <string>
#include <vector>

#include "qplan/policy.hpp"
#include "qplan/replay_buffer.hpp"
#include "qplan/rng.hpp"
#include "qplan/runtime/training.hpp"

namespace qplan::runtime {

/// Everything of the training loop that carries over from one episode to the
/// next. Taken at an episode boundary: environments reset from a seed per
/// episode (taskSeed), so no environment state carries over.
struct LoopState {
  long episode = 0;  // index of the next training episode
  long env_steps = 0;
  long round = 0;
  long counted_episodes = 0;
  long episodes_run = 0;
  long blocked_starts = 0;
  double loss_sum = 0.0;
  long loss_count = 0;
  double best_success = -1.0;
  double best_ratio = 0.0;
  long best_round = -1;
  double wall_seconds = 0.0;  // training time before this checkpoint
  std::int64_t learn_calls = 0;
  std::vector<std::string> progress_names;  // of RoundMetrics::progress
  std::vector<RoundMetrics> rounds;
  ClipCounts clipped;  // the run's readings outside their bounds so far
};

/// The names qplan's `train` writes into its folder (for --overwrite).
const std::vector<std::string>& trainingOutputs();

struct CheckpointParts {
  Rng* explore_rng;
  Rng* replay_rng;
  Learner* learner;
  ReplayBuffer* replay;   // null for online learners
  std::string best_path;  // best.qpw.partial of the run (may not exist)
};

void writeCheckpoint(const std::filesystem::path& out, const LoopState& state,
                     const CheckpointParts& parts);
/// Restores the last checkpoint of `out` into `state` and `parts`; false when
/// there is none. Throws FileFormatError naming the file when it is damaged.
bool readCheckpoint(const std::filesystem::path& out, LoopState& state,
                    const CheckpointParts& parts);
/// Throws ConfigError naming it when `out`/checkpoints exists and is a link
/// or a file: checkpoints are written, and older ones removed, only inside
/// the run, never through a link out of it. Called before training starts.
void requireCheckpointFolderInside(const std::filesystem::path& out);
/// Removes checkpoint.json and checkpoints/ (a complete run needs neither).
void removeCheckpoints(const std::filesystem::path& out);

}  // namespace qplan::runtime
