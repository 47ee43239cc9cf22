#include "qplan/runtime/sweep.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/runtime/curriculum.hpp"
#include "qplan/runtime/process.hpp"
#include "qplan/runtime/run_folder.hpp"
#include "qplan/runtime/sweep_commands.hpp"
#include "qplan/runtime/sweep_file.hpp"
#include "qplan/runtime/training.hpp"

namespace fs = std::filesystem;

namespace qplan::runtime {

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
  // A registered command (bench): its own computation (sweep_commands.hpp).
  return sweepCommand(job.command).config_hash(job);
}

/// An exclusive flock on a lock file, released on destruction. A job's lock
/// (`inherit`) is also held by the job's process through the descriptor it
/// inherits, so a job whose `qplan sweep` was killed stays locked until the
/// job itself ends.
class FileLock {
 public:
  FileLock(const std::string& path, bool wait, bool inherit) {
    // O_NOFOLLOW: a link planted under the lock's name is never opened.
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | (inherit ? 0 : O_CLOEXEC), 0644);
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

/// What OUT/sweep.digest holds once sweep.json is known to be the record
/// of the grid of `digest`: the digest, then sweep.json's size and
/// modification time ("" when there is no regular sweep.json). While both
/// are unchanged, a later run of the same grid makes no job to check it.
std::string recordStamp(const fs::path& record, const std::string& digest) {
  struct stat st {};
  if (::lstat(record.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return "";
  return digest + " " + std::to_string(st.st_size) + " " + std::to_string(st.st_mtim.tv_sec) + "." +
         std::to_string(st.st_mtim.tv_nsec) + "\n";
}

bool recordIsCurrent(const std::string& out, const std::string& digest) {
  const std::string stamp = recordStamp(fs::path(out) / "sweep.json", digest);
  const fs::path stamp_path = fs::path(out) / "sweep.digest";
  std::error_code ec;
  if (stamp.empty() || !fs::is_regular_file(fs::symlink_status(stamp_path, ec))) return false;
  return readInputFile(stamp_path.string(), "sweep digest", InputKind::DataFile, 4096) == stamp;
}

/// The jobs of the record at `path`, parsed one at a time (never the whole
/// record at once): their ids and a hash of each job's JSON. False when it
/// is not a record of `command` or an id comes twice.
bool recordedJobs(const fs::path& path, const std::string& command,
                  std::unordered_map<std::string, std::string>& hash_by_id,
                  std::string& sweep_file) {
  std::ifstream in(path, std::ios::binary);
  bool ok = true;
  const auto each = [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    if (event != nlohmann::json::parse_event_t::object_end || depth != 2) return true;
    const auto id = parsed.is_object() ? parsed.find("id") : parsed.end();
    ok = ok && id != parsed.end() && id->is_string() &&
         hash_by_id.emplace(id->get<std::string>(), hashText(parsed.dump())).second;
    return false;  // the job is done with: not kept in the parsed record
  };
  nlohmann::json rest;
  try {
    rest = nlohmann::json::parse(in, each);
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(path.string() + ": not valid JSON: " + e.what());
  }
  sweep_file = rest.is_object() ? rest.value("sweep_file", std::string("?")) : "?";
  return ok && rest.is_object() && rest.value("command", "") == command && rest.contains("jobs") &&
         rest["jobs"].is_array() && rest["jobs"].empty();
}

/// OUT/sweep.json: written when absent; an existing record must hold a
/// subset of this sweep's jobs (a sweep grows by seeds or configs; it is
/// then rewritten with all of them). Under OUT/sweep.lock, so that processes
/// starting together do not race. `text` is sweepRecordText(grid), made
/// before anything is written. Linear in the job count: the old jobs are
/// read one at a time and found by id. Then OUT/sweep.digest records that
/// sweep.json is this grid's (recordIsCurrent).
void recordSweep(const SweepGrid& grid, const std::string& text, const std::string& out,
                 const std::string& digest) {
  const fs::path path = fs::path(out) / "sweep.json";
  const FileLock lock((fs::path(out) / "sweep.lock").string(), true, false);
  if (recordIsCurrent(out, digest)) return;  // another process recorded it meanwhile
  std::error_code ec;
  bool same = false;
  if (fs::exists(path, ec)) {
    const std::string existing_text =
        readInputFile(path.string(), "sweep record", InputKind::DataFile, kMaxSweepRecordBytes);
    same = existing_text == text;
  }
  if (!same && fs::exists(path, ec)) {
    std::unordered_map<std::string, std::string> old_by_id;
    std::string sweep_file;
    bool subset = recordedJobs(path, grid.command, old_by_id, sweep_file);
    std::size_t found = 0;
    for (std::size_t i = 0; subset && i < grid.size(); ++i) {
      const SweepJob job = grid.job(i);
      const auto it = old_by_id.find(job.id);
      if (it == old_by_id.end()) continue;
      subset = it->second == hashText(job.toJson().dump());
      ++found;
    }
    subset = subset && found == old_by_id.size();
    if (!subset)
      throw ConfigError(path.string() + ": this folder holds another sweep (" + sweep_file +
                        ", or this one with jobs it no longer has); give another --out, or "
                        "remove " +
                        path.string() + " to record this one");
  }
  if (!same) writeFileAtomically(path.string(), text);
  writeFileAtomically((fs::path(out) / "sweep.digest").string(), recordStamp(path, digest));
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

/// A file that a complete run of the job's kind always has and `dir` has
/// not (relative to `dir`; "" when none is missing). So a complete job
/// whose weights.qpw was deleted is run again, not skipped.
std::string missingOutput(const SweepJob& job, const fs::path& dir) {
  const auto missing = [&dir](const fs::path& name) {
    std::error_code ec;
    return !fs::is_regular_file(dir / name, ec);
  };
  static const std::vector<std::string> kTraining{"config.yaml", "weights.qpw", "metrics.csv",
                                                  "summary.json"};
  std::vector<fs::path> expected;
  if (job.command == "train") {
    expected.assign(kTraining.begin(), kTraining.end());
  } else if (job.command == "bench") {
    expected = {"results.csv", "paths.jsonl.gz", "summary.json", "summary.md"};
  } else {
    if (missing("curriculum.json")) return "curriculum.json";
    nlohmann::json record;
    try {
      record = readJsonFile((dir / "curriculum.json").string(), "curriculum record");
    } catch (const Error&) {
      return "curriculum.json (unreadable)";
    }
    const auto runs = record.is_object() ? record.find("runs") : record.end();
    if (runs == record.end() || !runs->is_array() || runs->empty())
      return "curriculum.json (no runs)";
    for (const auto& run : *runs) {
      const auto d = run.is_object() ? run.find("dir") : run.end();
      const fs::path stage = d != run.end() && d->is_string() ? d->get<std::string>() : "";
      bool inside = !stage.empty() && stage.is_relative();
      for (const auto& part : stage) inside = inside && part != "..";
      if (!inside) return "curriculum.json (a run without its folder in the job)";
      for (const auto& f : kTraining) expected.push_back(stage / f);
      expected.push_back(stage / "run.json");
      expected.push_back(stage / "test_episodes.jsonl.gz");
    }
  }
  for (const auto& name : expected)
    if (missing(name)) return name.string();
  return "";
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
    // The job's folder is a folder of the sweep, never a link out of it
    // (a job run with --overwrite there would remove another run's files).
    requireFoldersInside(out, "jobs/" + job.id);
    manifest = readManifest(dir.string());
  } catch (const std::exception& e) {
    std::printf("%s: FAILED: %s\n", tag.c_str(), e.what());
    return Outcome::Failed;
  }
  bool redo = false;
  if (!manifest.is_null() && manifest["state"] == "complete") {
    const std::string expected = expectedHash(job);
    if (manifest.value("config_hash", "") != expected) {
      std::printf(
          "%s: FAILED: %s/run.json records a complete run of another config (config_hash %s, "
          "this job has %s): its config file changed; remove the folder to run it again\n",
          tag.c_str(), dir.string().c_str(), manifest.value("config_hash", "").c_str(),
          expected.c_str());
      return Outcome::Failed;
    }
    const std::string lost = missingOutput(job, dir);
    if (lost.empty()) {
      std::printf("%s: complete, skipped\n", tag.c_str());
      return Outcome::Skipped;
    }
    // A run of that kind always has the file: the folder is not what
    // run.json says. The run is made again (deterministic: the same result).
    std::printf("%s: run.json says complete, but %s/%s is missing: running it again\n", tag.c_str(),
                dir.string().c_str(), lost.c_str());
    redo = true;
  }
  const bool resume = !redo && !manifest.is_null() && job.command != "bench";
  std::vector<std::string> args{self};
  const auto job_args = job.arguments(dir.string(), resume, redo);
  args.insert(args.end(), job_args.begin(), job_args.end());
  std::string line;
  for (const auto& a : job_args) line += " " + a;
  std::printf("%s: %s:%s\n", tag.c_str(),
              resume ? "resuming"
              : redo ? "running again"
                     : "running",
              line.c_str());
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

/// The grid indices of the --job ids, in --list order; a ConfigError names
/// an id the grid has not. Only the jobs whose readable prefix matches an id
/// are made (and hashed).
std::vector<std::size_t> indicesOf(const SweepGrid& grid, const std::vector<std::string>& ids,
                                   const std::string& sweep_path) {
  const std::set<std::string> wanted(ids.begin(), ids.end());
  std::unordered_map<std::string, std::size_t> prefixes;  // prefix -> wanted ids with it
  for (const auto& id : wanted)
    if (id.size() > 9 && id[id.size() - 9] == '-') ++prefixes[id.substr(0, id.size() - 9)];
  std::map<std::string, std::size_t> found;
  for (std::size_t i = 0; i < grid.size() && found.size() < wanted.size(); ++i) {
    if (!prefixes.count(grid.idPrefix(i))) continue;
    const std::string id = grid.job(i).id;
    if (wanted.count(id)) found.emplace(id, i);
  }
  std::vector<std::size_t> indices;
  for (const auto& id : wanted) {
    const auto it = found.find(id);
    if (it == found.end())
      throw ConfigError("--job " + id + ": no job of that id in " + sweep_path + " (qplan sweep " +
                        sweep_path + " --list prints them)");
    indices.push_back(it->second);
  }
  std::sort(indices.begin(), indices.end());
  return indices;
}

}  // namespace

void parseShard(const std::string& text, const std::string& option, int& shard, int& shards) {
  const auto slash = text.find('/');
  const auto number = [&](const std::string& part, long lo, long hi) {
    std::size_t used = 0;
    long v = -1;
    try {
      v = std::stol(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (part.empty() || used != part.size() || v < lo || v > hi)
      throw ConfigError(option + " " + text +
                        ": expected i/N with whole numbers 0 <= i < N <= 100000 (e.g. 0/4)");
    return static_cast<int>(v);
  };
  if (slash == std::string::npos)
    throw ConfigError(option + " " + text + ": expected i/N (e.g. 0/4 for the first of 4)");
  shards = number(text.substr(slash + 1), 1, 100000);
  shard = number(text.substr(0, slash), 0, shards - 1);
}

int runSweep(const std::string& sweep_path, const SweepOptions& options) {
  const SweepGrid grid = readSweepGrid(sweep_path);
  const std::string out = options.out.empty() ? grid.out : options.out;
  // The selection: --job ids (each must exist), --shard i/N of what is left,
  // as grid indices: no job is made that is not selected.
  const std::vector<std::size_t> wanted =
      options.jobs.empty() ? std::vector<std::size_t>() : indicesOf(grid, options.jobs, sweep_path);
  int shard = 0, shards = 1;
  if (!options.shard.empty()) parseShard(options.shard, "--shard", shard, shards);
  const std::size_t candidates = options.jobs.empty() ? grid.size() : wanted.size();
  std::vector<std::size_t> selected;
  for (std::size_t k = static_cast<std::size_t>(shard); k < candidates;
       k += static_cast<std::size_t>(shards))
    selected.push_back(options.jobs.empty() ? k : wanted[k]);
  if (options.list) {
    DistinctJobIds ids(sweep_path, DistinctJobIds::Source::SweepFile);
    for (const std::size_t i : selected) {
      const SweepJob j = grid.job(i);
      ids.add(j.id);
      if (options.long_list) {
        std::string line;
        for (const auto& a : j.arguments((fs::path(out) / "jobs" / j.id).string(), false))
          line += " " + shellWord(a);
        std::printf("%s\tqplan%s\n", j.id.c_str(), line.c_str());
      } else {
        std::printf("%s\n", j.id.c_str());
      }
    }
    return 0;
  }
  // A command this qplan was built without (bench, -DQPLAN_WITH_OMPL=OFF) is
  // refused before anything is written, not run job by job into failures.
  if (grid.command != "train" && grid.command != "curriculum") {
    try {
      sweepCommand(grid.command);
    } catch (const ConfigError& e) {
      throw ConfigError(sweep_path + ": command: " + e.what());
    }
  }
  // Everything is checked before the first write: the record is made (and
  // its ids found distinct) before the folder is created, unless
  // OUT/sweep.digest says sweep.json is already this grid's record (then no
  // job but the selected ones is made).
  const std::string digest = grid.digest();
  const bool current = recordIsCurrent(out, digest);
  const std::string record = current ? std::string() : sweepRecordText(grid);
  requireFoldersInside(out, "jobs");
  requireFoldersInside(out, "logs");
  fs::create_directories(out);
  if (!current) recordSweep(grid, record, out, digest);
  fs::create_directories(fs::path(out) / "jobs");
  fs::create_directories(fs::path(out) / "logs");
  const std::string self = selfExecutable();
  int done = 0, failed = 0, busy = 0;
  for (std::size_t i = 0; i < selected.size(); ++i) {
    const SweepJob job = grid.job(selected[i]);
    Outcome o;
    try {
      o = runJob(job, out, self, i + 1, selected.size());
    } catch (const std::exception& e) {
      // A job that cannot even be checked (its config no longer loads).
      std::printf("sweep: %s: FAILED: %s\n", job.id.c_str(), e.what());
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

}  // namespace qplan::runtime
