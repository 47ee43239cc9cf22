#include "training_checkpoint.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>

#include "qplan/bit_cast.hpp"
#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/runtime/run_folder.hpp"

namespace qplan::runtime {

namespace fs = std::filesystem;

namespace {

constexpr const char* kIndex = "checkpoint.json";
constexpr const char* kFolder = "checkpoints";
// 2: the trainer counts learn calls, and rounds hold the learner's named
// progress values (format 1 held one exploitation rate).
constexpr int kFormat = 2;

nlohmann::json rngJson(const Rng& rng) {
  const auto s = rng.state();
  return nlohmann::json::array({s[0], s[1], s[2], s[3]});
}

/// The folder, relative to the run, of the checkpoint taken after `round`.
std::string checkpointFolderOf(long round) {
  char name[48];
  std::snprintf(name, sizeof name, "round-%06ld", round);
  return (fs::path(kFolder) / name).string();
}

}  // namespace

const std::vector<std::string>& trainingOutputs() {
  static const std::vector<std::string> names{"run.json",
                                              "config.yaml",
                                              "weights.qpw",
                                              "metrics.csv",
                                              "summary.json",
                                              "best.qpw",
                                              kIndex,
                                              kFolder,
                                              "best.qpw.partial",
                                              "test_episodes.jsonl.gz",
                                              "eval-policy.qpw.partial"};
  return names;
}

void writeCheckpoint(const fs::path& out, const LoopState& s, const CheckpointParts& parts) {
  const fs::path rel = checkpointFolderOf(s.round);
  const std::string name = rel.filename().string();
  const fs::path dir = out / rel;
  fs::remove_all(dir);  // a half-written one from an interrupted attempt
  fs::create_directories(dir);
  parts.learner->saveCheckpoint((dir / "policy.state").string());
  if (parts.replay) parts.replay->saveCheckpoint((dir / "replay.state").string());
  const bool has_best = s.best_round > 0 && fs::exists(parts.best_path);
  if (has_best)
    writeFileAtomically(
        (dir / "best.qpw").string(),
        readInputFile(parts.best_path, "best weights", InputKind::DataFile, kMaxDataFileBytes));

  nlohmann::json j;
  j["format"] = kFormat;
  j["dir"] = rel.string();
  j["episode"] = s.episode;
  j["env_steps"] = s.env_steps;
  j["round"] = s.round;
  j["counted_episodes"] = s.counted_episodes;
  j["episodes_run"] = s.episodes_run;
  j["blocked_starts"] = s.blocked_starts;
  j["loss_sum_bits"] = bitsOf(s.loss_sum);
  j["loss_count"] = s.loss_count;
  j["best_success_bits"] = bitsOf(s.best_success);
  j["best_ratio_bits"] = bitsOf(s.best_ratio);
  j["best_round"] = s.best_round;
  j["has_best"] = has_best;
  j["wall_seconds"] = s.wall_seconds;
  j["explore_rng"] = rngJson(*parts.explore_rng);
  j["replay_rng"] = rngJson(*parts.replay_rng);
  j["learn_calls"] = s.learn_calls;
  j["progress_names"] = s.progress_names;
  nlohmann::json rounds = nlohmann::json::array();
  for (const auto& m : s.rounds) {
    nlohmann::json progress = nlohmann::json::array();
    for (const double v : m.progress) progress.push_back(bitsOf(v));
    rounds.push_back({m.round, m.learn_calls, m.env_steps, m.episodes, progress,
                      bitsOf(m.eval_success), bitsOf(m.mean_loss), bitsOf(m.wall_seconds)});
  }
  j["rounds"] = rounds;
  j["clipped_readings"] = nlohmann::json::parse(toJson(s.clipped));
  writeFileAtomically((out / kIndex).string(), j.dump() + "\n");  // the commit point
  for (const auto& entry : fs::directory_iterator(out / kFolder))
    if (entry.path().filename() != name) fs::remove_all(entry.path());
}

bool readCheckpoint(const fs::path& out, LoopState& s, const CheckpointParts& parts) {
  const fs::path index = out / kIndex;
  if (!fs::exists(index)) return false;
  const std::string text =
      readInputFile(index.string(), "checkpoint index", InputKind::DataFile, kMaxDataFileBytes);
  LoopState r;
  fs::path dir;
  bool has_best = false;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (j.at("format").get<int>() != kFormat)
      throw FileFormatError(index.string() + ": checkpoint format " + j.at("format").dump() +
                            ", this qplan reads " + std::to_string(kFormat));
    r.episode = j.at("episode").get<long>();
    r.env_steps = j.at("env_steps").get<long>();
    r.round = j.at("round").get<long>();
    // The index names its folder, but only the one writeCheckpoint() makes
    // for that round: never a path out of the run (`../other-run/...`).
    const std::string written = j.at("dir").get<std::string>();
    if (written != checkpointFolderOf(r.round))
      throw FileFormatError(index.string() + ": \"dir\" is '" + written +
                            "', but the checkpoint of round " + std::to_string(r.round) +
                            " is in " + checkpointFolderOf(r.round) +
                            " inside the run folder; a checkpoint is never read from elsewhere");
    dir = out / written;
    struct stat st {};
    if (::lstat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      throw FileFormatError(index.string() + ": the checkpoint folder " + dir.string() +
                            " is missing or not a folder (a link is not followed)");
    r.counted_episodes = j.at("counted_episodes").get<long>();
    r.episodes_run = j.at("episodes_run").get<long>();
    r.blocked_starts = j.at("blocked_starts").get<long>();
    r.loss_sum = doubleFromBits(j.at("loss_sum_bits").get<std::uint64_t>());
    r.loss_count = j.at("loss_count").get<long>();
    r.best_success = doubleFromBits(j.at("best_success_bits").get<std::uint64_t>());
    r.best_ratio = doubleFromBits(j.at("best_ratio_bits").get<std::uint64_t>());
    r.best_round = j.at("best_round").get<long>();
    has_best = j.at("has_best").get<bool>();
    r.wall_seconds = j.at("wall_seconds").get<double>();
    r.learn_calls = j.at("learn_calls").get<std::int64_t>();
    r.progress_names = j.at("progress_names").get<std::vector<std::string>>();
    for (const auto& m : j.at("rounds")) {
      std::vector<double> progress;
      for (const auto& v : m.at(4)) progress.push_back(doubleFromBits(v.get<std::uint64_t>()));
      if (progress.size() != r.progress_names.size())
        throw FileFormatError(index.string() + ": a round has " + std::to_string(progress.size()) +
                              " progress values for " + std::to_string(r.progress_names.size()) +
                              " names");
      r.rounds.push_back({m.at(0).get<long>(), m.at(1).get<std::int64_t>(), m.at(2).get<long>(),
                          m.at(3).get<long>(), std::move(progress),
                          doubleFromBits(m.at(5).get<std::uint64_t>()),
                          doubleFromBits(m.at(6).get<std::uint64_t>()),
                          doubleFromBits(m.at(7).get<std::uint64_t>())});
    }
    // Absent in checkpoints of a qplan that did not count them: none so far.
    if (j.contains("clipped_readings"))
      r.clipped = clipCountsFromJson(j["clipped_readings"].dump());
    Rng::State e{}, p{};
    for (std::size_t i = 0; i < 4; ++i) {
      e[i] = j.at("explore_rng").at(i).get<std::uint64_t>();
      p[i] = j.at("replay_rng").at(i).get<std::uint64_t>();
    }
    if (r.episode < 0 || r.env_steps < 0 || r.round < 0 ||
        static_cast<std::size_t>(r.round) != r.rounds.size())
      throw FileFormatError(index.string() + ": inconsistent checkpoint counters");
    // The trainer's learn-call count: never below a round's, rounds in order.
    std::int64_t previous = 0;
    for (const auto& m : r.rounds) {
      if (m.learn_calls <= previous)
        throw FileFormatError(index.string() + ": round " + std::to_string(m.round) +
                              " has learn_calls " + std::to_string(m.learn_calls) +
                              ", not more than the round before it");
      previous = m.learn_calls;
    }
    if (r.learn_calls < previous)
      throw FileFormatError(index.string() + ": learn_calls " + std::to_string(r.learn_calls) +
                            " is below the last round's " + std::to_string(previous));
    if (const std::string problem = progressNamesProblem(r.progress_names); !problem.empty())
      throw FileFormatError(index.string() + ": progress_names: " + problem);
    // Plugins first: each changes nothing when its file is bad.
    parts.learner->loadCheckpoint((dir / "policy.state").string());
    if (parts.replay) parts.replay->loadCheckpoint((dir / "replay.state").string());
    parts.explore_rng->setState(e);
    parts.replay_rng->setState(p);
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(index.string() + ": damaged checkpoint index: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw FileFormatError(index.string() + ": " + e.what());
  }
  if (has_best)
    writeFileAtomically(parts.best_path,
                        readInputFile((dir / "best.qpw").string(), "checkpointed best weights",
                                      InputKind::DataFile, kMaxDataFileBytes));
  s = std::move(r);
  return true;
}

void requireCheckpointFolderInside(const fs::path& out) {
  requireFoldersInside(out.string(), kFolder);
}

void removeCheckpoints(const fs::path& out) {
  // The index first: it is the commit point, so a kill between the two leaves
  // a folder no index names (a resume starts the run again), never an index
  // naming a removed folder (a resume would fail on its missing files).
  fs::remove(out / kIndex);
  fs::remove_all(out / kFolder);
}

}  // namespace qplan::runtime
