#pragma once
// The transfer curriculum (paper §4.4, Figure 5; docs/paper-mapping.md,
// "Reading 11: transfer learning"): stages trained in order, each initialised
// from its parent's weights, for every algorithm. A curriculum file names its
// stage configs (paths relative to itself) and, per algorithm, how a stage
// config is adapted to it; the format and a run step by step:
// docs/architecture.md, "A curriculum".
#include <string>
#include <vector>

#include "qplan/params.hpp"
#include "qplan/runtime/training.hpp"

namespace qplan::runtime {

struct CurriculumRun {
  std::string algorithm;
  std::string stage;
  std::string dir;  // relative to the output folder
  TrainingResult result;
};

struct CurriculumOptions {
  std::vector<std::string> algorithms;  // empty: all
  std::vector<std::string> stages;      // empty: all; else these and their ancestors
  std::vector<std::string> overrides;   // applied to every stage config of every algorithm
  long seed = -1;                       // >= 0: replaces the curriculum's seed
  std::string command_line;             // recorded in curriculum.json and run.json
  /// Fresh: refuse a non-empty --out; Overwrite: replace qplan's outputs;
  /// Resume: skip stages whose run.json is complete (same config hash) and
  /// continue the interrupted one from its checkpoint.
  FolderMode folder = FolderMode::Fresh;
};

/// The config_hash a curriculum run of `curriculum_path` with `options`
/// records in its run.json (after checking every stage config, like
/// runCurriculum). Throws ConfigError as runCurriculum does.
std::string curriculumConfigHash(const std::string& curriculum_path,
                                 const CurriculumOptions& options);

/// Checks every stage config of every algorithm before training anything,
/// then trains stage by stage. Writes <out>/<algorithm>/<stage>/ (the outputs
/// of `qplan train`, plus test_episodes.jsonl.gz) and <out>/curriculum.json.
/// Throws ConfigError naming the file, line and key on bad input.
std::vector<CurriculumRun> runCurriculum(const std::string& curriculum_path,
                                         const std::string& out_dir,
                                         const CurriculumOptions& options,
                                         const ProgressFn& progress);

}  // namespace qplan::runtime
