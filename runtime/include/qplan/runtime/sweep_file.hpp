#pragma once
// `qplan sweep`, part 1: a sweep file expanded into its jobs. The format
// (every key), the grid's order, job ids and the job-count bound:
// docs/scale-out.md, "The job model".
//
// Contract: the grid is configs x variants x algorithms x task_sets x
// planners x seeds x shards, in that order (the --list order). A job's id
// depends only on the job (a readable prefix, then 8 hex digits of FNV-1a over
// everything that makes it), so adding a seed or a config renames no job; an
// id and a grid point name are at most kMaxJobIdLength characters. Names
// follow the one name rule (output_names.hpp). Errors are ConfigError (a sweep
// file) or FileFormatError (a record) naming the file and key.
#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

#include <nlohmann/json.hpp>

namespace qplan::runtime {

inline constexpr std::size_t kDefaultMaxSweepJobs = 50000;
/// The largest `max_jobs`: where a sweep still costs a few seconds and under
/// 200 MB per command (docs/scale-out.md, measured).
inline constexpr std::size_t kMaxSweepJobsLimit = 100000;  ///< the largest `max_jobs`
/// The longest job id and grid point name: jobs/<id>.lock and
/// logs/<id>.json.partial stay well within a file name's 255 bytes.
inline constexpr std::size_t kMaxJobIdLength = 200;

struct SweepJob {
  std::string id;
  std::string command;                 ///< train | curriculum | bench
  std::string config;                  ///< the config's path, resolved
  std::string config_label;            ///< its label in `configs`
  std::string variant;                 ///< "" without `variants`
  std::string algorithm;               ///< curriculum: "" = every algorithm of the file
  long seed = -1;                      ///< -1: the config's own
  std::string task_set, planner;       ///< bench: "" = all
  int shard = 0, shards = 1;           ///< bench
  std::vector<std::string> overrides;  ///< `set`, then the variant's

  /// The job's grid point without command and shard: label[-variant][-sSEED]
  /// [-algorithm][-task set][-planner] (the readable part of the id; the
  /// shards of one bench point share it), cut to kMaxJobIdLength with a hash
  /// of the whole when longer.
  std::string gridPoint() const;
  /// The id without its last 9 characters ("-" and the hash), from the
  /// job's command, names and shard (a record's id must start with it).
  std::string idPrefix() const;
  /// The qplan arguments (after the program name) that run it into `out_dir`:
  /// train and curriculum with --resume or --overwrite when asked (a bench
  /// always writes its folder anew).
  std::vector<std::string> arguments(const std::string& out_dir, bool resume,
                                     bool overwrite = false) const;
  nlohmann::json toJson() const;
};

struct Sweep {
  std::string path;  ///< the sweep file
  std::string name;
  std::string command;
  std::string out;  ///< the `out` key or its default
  std::vector<SweepJob> jobs;
};

/// A sweep file as read and checked, before expansion: job(i) makes the
/// i-th job of the --list order from the axes, so that --job and --shard
/// never build the whole list.
struct SweepGrid {
  struct Config {
    std::string label, written, resolved;  ///< resolved: absolute, normalised
  };
  std::string path, name, command, out;
  std::vector<Config> configs;
  std::vector<std::pair<std::string, std::vector<std::string>>> variants;  ///< {"", {}}: none
  std::vector<std::string> algorithms, task_sets, planners;                ///< {""}: none
  std::vector<long> seeds;                                                 ///< {-1}: none
  int shards = 1;
  std::vector<std::string> common;  ///< `set`

  std::size_t size() const;
  SweepJob job(std::size_t index) const;
  /// A hash of everything the record of this grid is made from (and of the
  /// record's format): equal digests, byte-identical records. Made from the
  /// axes, without making a job.
  std::string digest() const;
  /// job(index).id without its last 9 characters ("-" and the hash), made
  /// without hashing (to find an id's candidates cheaply).
  std::string idPrefix(std::size_t index) const;
};

/// The one check that no two jobs share an id (the sweep file's jobs, a
/// --list, a record read back): add() throws, naming `where` and the id, a
/// ConfigError for a sweep file, a FileFormatError for a record.
class DistinctJobIds {
 public:
  enum class Source { SweepFile, Record };
  DistinctJobIds(std::string where, Source source) : where_(std::move(where)), source_(source) {}
  void add(const std::string& id);

 private:
  std::string where_;
  Source source_;
  std::unordered_set<std::string> ids_;
};

/// Reads and checks a sweep file; throws ConfigError naming the file, line
/// and key on bad input (unknown keys, an empty axis, an axis the command has
/// not, duplicate values, a name that breaks the name rule, a missing config
/// file, more jobs than max_jobs).
SweepGrid readSweepGrid(const std::string& path);
/// readSweepGrid, then every job (for tests and small sweeps).
Sweep readSweepFile(const std::string& path);

/// DIR/sweep.json: the sweep's name, file, command and every job (the input
/// of `qplan merge`).
nlohmann::json sweepRecord(const Sweep& sweep);
/// The same record as text, sweepRecord(...).dump(2) + "\n" byte for byte,
/// made one job at a time from the grid. Throws ConfigError when two jobs
/// get one id.
std::string sweepRecordText(const SweepGrid& grid);
/// Reads DIR/sweep.json (a data file of at most kMaxSweepRecordBytes).
nlohmann::json readSweepRecord(const std::string& path);
inline constexpr std::uintmax_t kMaxSweepRecordBytes = std::uintmax_t{128} << 20;
/// Reads it back (for `qplan merge`); throws FileFormatError naming the
/// file, job and key: a missing or mistyped key, a name (the sweep name,
/// config_label, variant, algorithm, task_set, planner) that breaks the one
/// name rule (output_names.hpp; the id: the same rule up to kMaxJobIdLength),
/// an id that is not the one its fields give (the readable part, "-" and 8
/// hex digits), another command, a shard outside its count, or two jobs of
/// one id. Every name merge joins to a path is checked here.
Sweep sweepFromRecord(const nlohmann::json& record, const std::string& where);
/// sweepFromRecord(readSweepRecord(path), path), parsing one job at a time
/// (the record is never held whole, as text or parsed).
Sweep readSweepFromRecord(const std::string& path);

}  // namespace qplan::runtime
