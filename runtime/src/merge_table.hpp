#pragma once
// `qplan merge` (merge.hpp), the output side: the table of rows (a config,
// variant, algorithm or planner and stage or task set over seeds) and its
// files in the staging folder: table.csv, table.md, table.json and
// episodes/<row>.jsonl.gz. The names of a row were checked when read
// (merge.cpp: the one name rule), so a row's file stays in episodes/.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "qplan/runtime/sweep_file.hpp"

namespace qplan::runtime {

/// One row of the table: a config, variant, algorithm and stage over seeds.
struct Row {
  std::string config, variant, algorithm, stage;
  struct Seed {
    long seed;
    std::string job, dir;  // dir: relative to the sweep folder ("" for bench)
    double success, path_ratio;
    std::string episodes;  // the seed's test episode dump, if any
  };
  std::vector<Seed> seeds;
};

class Table {
 public:
  Row& row(const std::string& config, const std::string& variant, const std::string& algorithm,
           const std::string& stage) {
    const std::string key = config + '\n' + variant + '\n' + algorithm + '\n' + stage;
    const auto it = index_.find(key);
    if (it != index_.end()) return rows_[it->second];
    index_[key] = rows_.size();
    rows_.push_back({config, variant, algorithm, stage, {}});
    return rows_.back();
  }
  std::vector<Row>& rows() { return rows_; }

 private:
  std::vector<Row> rows_;
  std::map<std::string, std::size_t> index_;
};

/// table.csv, table.md and table.json in `staging`: every row's statistics
/// over seeds, the jobs left out (`missing`, `failed`) and the lost test
/// episode files (`lost`).
void writeTable(Table& table, const Sweep& sweep, const nlohmann::json& paper,
                const std::vector<std::string>& missing, const std::vector<std::string>& failed,
                const std::vector<std::string>& lost, const std::filesystem::path& staging);

/// episodes/<row>.jsonl.gz in `staging`: each row's seeds' test episodes,
/// concatenated in seed order (rows without episodes have no file).
void writeEpisodes(Table& table, const std::filesystem::path& staging);

}  // namespace qplan::runtime
