#include "sweep.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "bench_config.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/runtime/curriculum.hpp"
#include "qplan/runtime/process.hpp"
#include "qplan/runtime/run_folder.hpp"
#include "qplan/runtime/training.hpp"
#include "sweep_file.hpp"

namespace fs = std::filesystem;

namespace qplan::app {

namespace {

/// The config hash the job's run.json holds when it ran this job as it is
/// now (the same computation as the command's own).
std::string expectedHash(const SweepJob& job) {
  if (job.command == "train") {
    Params config = loadConfigFile(job.config);
    for (const auto& o : job.overrides) config.applyOverride(o);
    if (job.seed >= 0) config.applyOverride("seed=" + std::to_string(job.seed));
    return trainingConfigHash(config);
  }
  if (job.command == "curriculum") {
    CurriculumOptions options;
    if (!job.algorithm.empty()) options.algorithms = {job.algorithm};
    options.overrides = job.overrides;
    options.seed = job.seed;
    return curriculumConfigHash(job.config, options);
  }
  // A bench: the whole config is read, so that an edited map, scenario,
  // environment config or weights file changes the hash (bench_config.hpp).
  std::vector<std::string> overrides = job.overrides;
  if (job.seed >= 0) overrides.push_back("seed=" + std::to_string(job.seed));
  BenchSelection selection;
  if (!job.task_set.empty()) selection.task_sets = {job.task_set};
  if (!job.planner.empty()) selection.planners = {job.planner};
  selection.shard = job.shard;
  selection.shards = job.shards;
  return readBenchConfig(job.config, overrides, selection).config_hash;
}

/// An exclusive flock on a lock file, released on destruction. A job's lock
/// (`inherit`) is also held by the job's process through the descriptor it
/// inherits, so a job whose `qplan sweep` was killed stays locked until the
/// job itself ends.
class FileLock {
 public:
  FileLock(const std::string& path, bool wait, bool inherit) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | (inherit ? 0 : O_CLOEXEC), 0644);
    if (fd_ < 0) throw Error(path + ": cannot create the lock file: " + std::strerror(errno));
    while (::flock(fd_, LOCK_EX | (wait ? 0 : LOCK_NB)) != 0) {
      if (errno == EINTR) continue;
      if (errno == EWOULDBLOCK) return;  // held by another process
      throw Error(path + ": cannot lock: " + std::strerror(errno));
    }
    held_ = true;
  }
  ~FileLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  bool held() const { return held_; }

 private:
  int fd_ = -1;
  bool held_ = false;
};

std::string selfExecutable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find the qplan executable (/proc/self/exe): " + ec.message());
  return self.string();
}

/// OUT/sweep.json: written when absent; an existing record must hold a
/// subset of this sweep's jobs (a sweep grows by seeds or configs; it is
/// then rewritten with all of them). Under OUT/sweep.lock, so that processes
/// starting together do not race.
void recordSweep(const Sweep& sweep, const std::string& out) {
  const nlohmann::json record = sweepRecord(sweep);
  const fs::path path = fs::path(out) / "sweep.json";
  const FileLock lock((fs::path(out) / "sweep.lock").string(), true, false);
  std::error_code ec;
  if (fs::exists(path, ec)) {
    const nlohmann::json existing = readJsonFile(path.string(), "sweep record");
    if (existing == record) return;
    bool subset = existing.is_object() && existing.value("command", "") == sweep.command &&
                  existing.contains("jobs") && existing["jobs"].is_array();
    if (subset)
      for (const auto& old_job : existing["jobs"]) {
        bool found = false;
        for (const auto& job : record["jobs"]) found = found || job == old_job;
        subset = subset && found;
      }
    if (!subset)
      throw ConfigError(path.string() + ": this folder holds another sweep (" +
                        existing.value("sweep_file", std::string("?")) +
                        ", or this one with jobs it no longer has); give another --out, or "
                        "remove " +
                        path.string() + " to record this one");
  }
  writeFileAtomically(path.string(), record.dump(2) + "\n");
}

/// `word` as one POSIX shell word: as it is when it needs no quoting, else
/// in single quotes (a ' inside becomes '\'').
std::string shellWord(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                          "0123456789_-./=,:+@%") == std::string::npos;
  if (plain) return word;
  std::string quoted = "'";
  for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

enum class Outcome { Complete, Skipped, Failed, Busy };

Outcome runJob(const SweepJob& job, const std::string& out, const std::string& self, std::size_t k,
               std::size_t n) {
  const fs::path jobs = fs::path(out) / "jobs";
  const fs::path dir = jobs / job.id;
  const FileLock lock((jobs / (job.id + ".lock")).string(), false, true);
  const std::string tag = "sweep: [" + std::to_string(k) + "/" + std::to_string(n) + "] " + job.id;
  if (!lock.held()) {
    std::printf("%s: busy (another process holds %s.lock)\n", tag.c_str(), job.id.c_str());
    return Outcome::Busy;
  }
  nlohmann::json manifest;
  try {
    manifest = readManifest(dir.string());
  } catch (const std::exception& e) {
    std::printf("%s: FAILED: %s\n", tag.c_str(), e.what());
    return Outcome::Failed;
  }
  if (!manifest.is_null() && manifest["state"] == "complete") {
    const std::string expected = expectedHash(job);
    if (manifest.value("config_hash", "") == expected) {
      std::printf("%s: complete, skipped\n", tag.c_str());
      return Outcome::Skipped;
    }
    std::printf(
        "%s: FAILED: %s/run.json records a complete run of another config (config_hash %s, "
        "this job has %s): its config file changed; remove the folder to run it again\n",
        tag.c_str(), dir.string().c_str(), manifest.value("config_hash", "").c_str(),
        expected.c_str());
    return Outcome::Failed;
  }
  const bool resume = !manifest.is_null() && job.command != "bench";
  std::vector<std::string> args{self};
  const auto job_args = job.arguments(dir.string(), resume);
  args.insert(args.end(), job_args.begin(), job_args.end());
  std::string line;
  for (const auto& a : job_args) line += " " + a;
  std::printf("%s: %s:%s\n", tag.c_str(), resume ? "resuming" : "running", line.c_str());
  std::fflush(stdout);
  fs::create_directories(dir);
  const auto t0 = std::chrono::steady_clock::now();
  ProcessUsage usage;
  const int rc = runProcess(args, "", &usage);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  char host[256] = "";
  gethostname(host, sizeof host - 1);
  const nlohmann::json log = {{"id", job.id},
                              {"exit_code", rc},
                              {"wall_seconds", wall},
                              {"user_seconds", usage.user_seconds},
                              {"system_seconds", usage.system_seconds},
                              {"max_rss_kb", usage.max_rss_kb},
                              {"host", host},
                              {"resumed", resume}};
  writeFileAtomically((fs::path(out) / "logs" / (job.id + ".json")).string(), log.dump(2) + "\n");
  nlohmann::json after;
  try {
    after = readManifest(dir.string());
  } catch (const std::exception&) {
  }
  if (rc == 0 && !after.is_null() && after["state"] == "complete") {
    std::printf("%s: complete in %.1f s\n", tag.c_str(), wall);
    return Outcome::Complete;
  }
  std::printf("%s: FAILED (exit %d after %.1f s; see %s/run.json and the messages above)\n",
              tag.c_str(), rc, wall, dir.string().c_str());
  return Outcome::Failed;
}

}  // namespace

int runSweep(const std::string& sweep_path, const SweepOptions& options) {
  const Sweep sweep = readSweepFile(sweep_path);
  const std::string out = options.out.empty() ? sweep.out : options.out;
  // The selection: --job ids (each must exist), --shard i/N of what is left.
  std::vector<const SweepJob*> selected;
  std::set<std::string> wanted(options.jobs.begin(), options.jobs.end());
  for (const auto& id : wanted) {
    bool known = false;
    for (const auto& j : sweep.jobs) known = known || j.id == id;
    if (!known)
      throw ConfigError("--job " + id + ": no job of that id in " + sweep_path + " (qplan sweep " +
                        sweep_path + " --list prints them)");
  }
  int shard = 0, shards = 1;
  if (!options.shard.empty()) parseShard(options.shard, "--shard", shard, shards);
  std::size_t k = 0;
  for (const auto& j : sweep.jobs) {
    if (!wanted.empty() && !wanted.count(j.id)) continue;
    if (k++ % static_cast<std::size_t>(shards) == static_cast<std::size_t>(shard))
      selected.push_back(&j);
  }
  if (options.list) {
    for (const SweepJob* j : selected) {
      if (options.long_list) {
        std::string line;
        for (const auto& a : j->arguments((fs::path(out) / "jobs" / j->id).string(), false))
          line += " " + shellWord(a);
        std::printf("%s\tqplan%s\n", j->id.c_str(), line.c_str());
      } else {
        std::printf("%s\n", j->id.c_str());
      }
    }
    return 0;
  }
  fs::create_directories(fs::path(out) / "jobs");
  fs::create_directories(fs::path(out) / "logs");
  recordSweep(sweep, out);
  const std::string self = selfExecutable();
  int done = 0, failed = 0, busy = 0;
  for (std::size_t i = 0; i < selected.size(); ++i) {
    Outcome o;
    try {
      o = runJob(*selected[i], out, self, i + 1, selected.size());
    } catch (const std::exception& e) {
      // A job that cannot even be checked (its config no longer loads).
      std::printf("sweep: %s: FAILED: %s\n", selected[i]->id.c_str(), e.what());
      o = Outcome::Failed;
    }
    std::fflush(stdout);
    if (o == Outcome::Complete || o == Outcome::Skipped) ++done;
    if (o == Outcome::Failed) ++failed;
    if (o == Outcome::Busy) ++busy;
  }
  std::printf("sweep: %d of %zu selected jobs complete, %d failed, %d busy (%s)\n", done,
              selected.size(), failed, busy, out.c_str());
  return failed + busy == 0 ? 0 : 1;
}

}  // namespace qplan::app
