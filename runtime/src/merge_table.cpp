#include "merge_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/runtime/episode_dump.hpp"
#include "qplan/runtime/stats.hpp"

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace qplan::runtime {

namespace {

/// Mean, sd and 95% t interval over the finite values (a seed without a
/// success has no path ratio); a rate's interval is clipped to [0, 1].
MeanInterval overSeeds(const std::vector<double>& with_nan, bool rate) {
  std::vector<double> values;
  for (double v : with_nan)
    if (std::isfinite(v)) values.push_back(v);
  MeanInterval m = meanInterval95(values);
  if (rate && std::isfinite(m.low)) {
    m.low = std::max(0.0, m.low);
    m.high = std::min(1.0, m.high);
  }
  return m;
}

Json statsJson(const std::vector<double>& with_nan, bool rate) {
  Json all = Json::array();
  for (double v : with_nan) all.push_back(std::isfinite(v) ? Json(v) : Json());
  const MeanInterval m = overSeeds(with_nan, rate);
  const auto num = [](double v) { return std::isfinite(v) ? Json(v) : Json(); };
  return {{"values", all},
          {"mean", num(m.mean)},
          {"sd", num(m.sd)},
          {"ci95", std::isfinite(m.low) ? Json::array({m.low, m.high}) : Json()}};
}

std::string fixed(double v, const char* format) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string percent(double v) {
  return std::isfinite(v) ? fixed(100.0 * v, "%.1f") : "-";
}

std::string rowName(const Row& r) {
  std::string name = r.config;
  if (!r.variant.empty()) name += "-" + r.variant;
  return name + "-" + r.algorithm + "-" + r.stage;
}

}  // namespace

void writeTable(Table& table, const Sweep& sweep, const Json& paper,
                const std::vector<std::string>& missing, const std::vector<std::string>& failed,
                const std::vector<std::string>& lost, const fs::path& staging) {
  std::ostringstream csv, md;
  csv << "config,variant,algorithm,stage,n,seeds,success_mean,success_sd,success_ci95_low,"
         "success_ci95_high,success_values,path_ratio_mean,path_ratio_sd\n";
  md << "| config | variant | " << (sweep.command == "bench" ? "planner" : "algorithm") << " | "
     << (sweep.command == "bench" ? "task set" : "stage")
     << " | seeds | success mean ± sd | 95% interval | per seed | path ratio |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  Json rows = Json::array();
  for (Row& r : table.rows()) {
    std::sort(r.seeds.begin(), r.seeds.end(),
              [](const Row::Seed& a, const Row::Seed& b) { return a.seed < b.seed; });
    std::vector<double> success, ratio;
    Json seeds = Json::array(), jobs = Json::array(), dirs = Json::array();
    std::string seed_list, values;
    for (const auto& s : r.seeds) {
      success.push_back(s.success);
      ratio.push_back(s.path_ratio);
      seeds.push_back(s.seed >= 0 ? Json(s.seed) : Json());
      jobs.push_back(s.job);
      if (!s.dir.empty()) dirs.push_back(s.dir);
      seed_list += (seed_list.empty() ? "" : ";") + std::to_string(s.seed);
      values += (values.empty() ? "" : ";") + fixed(s.success, "%.6f");
    }
    const MeanInterval ms = overSeeds(success, true), mr = overSeeds(ratio, false);
    csv << r.config << ',' << r.variant << ',' << r.algorithm << ',' << r.stage << ','
        << r.seeds.size() << ',' << seed_list << ',' << fixed(ms.mean, "%.6f") << ','
        << fixed(ms.sd, "%.6f") << ',' << fixed(ms.low, "%.6f") << ',' << fixed(ms.high, "%.6f")
        << ',' << values << ',' << fixed(mr.mean, "%.6f") << ',' << fixed(mr.sd, "%.6f") << '\n';
    std::string per_seed;
    for (const auto& s : r.seeds) per_seed += (per_seed.empty() ? "" : ", ") + percent(s.success);
    md << "| " << r.config << " | " << (r.variant.empty() ? "-" : r.variant) << " | " << r.algorithm
       << " | " << r.stage << " | " << r.seeds.size() << " | " << percent(ms.mean) << "%"
       << (std::isfinite(ms.sd) ? " ± " + percent(ms.sd) : "") << " | "
       << (std::isfinite(ms.low) ? "[" + percent(ms.low) + ", " + percent(ms.high) + "]" : "-")
       << " | " << per_seed << " | " << fixed(mr.mean, "%.3f") << " |\n";
    Json row = {{"config", r.config},
                {"variant", r.variant},
                {"algorithm", r.algorithm},
                {"stage", r.stage},
                {"n", r.seeds.size()},
                {"seeds", seeds},
                {"jobs", jobs},
                {"success", statsJson(success, true)},
                {"path_ratio", statsJson(ratio, false)}};
    if (!dirs.empty()) row["dirs"] = dirs;
    rows.push_back(std::move(row));
  }
  if (!missing.empty() || !failed.empty())
    md << "\nA partial merge: " << missing.size() << " missing and " << failed.size()
       << " unfinished jobs are left out (see table.json).\n";
  if (!lost.empty())
    md << "\nThe merged episodes are partial: " << lost.size()
       << " test episode files of complete jobs are missing and left out (table.json, "
          "\"missing_files\").\n";
  Json out = {{"name", sweep.name}, {"command", sweep.command}, {"jobs", sweep.jobs.size()},
              {"rows", rows},       {"missing", missing},       {"failed", failed}};
  if (!lost.empty()) out["missing_files"] = lost;
  if (!paper.is_null()) out["paper"] = paper;
  writeFileAtomically((staging / "table.csv").string(), csv.str());
  writeFileAtomically((staging / "table.md").string(), md.str());
  writeFileAtomically((staging / "table.json").string(), out.dump(2) + "\n");
}

/// Each row's seeds' test episodes, concatenated in seed order.
void writeEpisodes(Table& table, const fs::path& staging) {
  std::map<std::string, const Row*> names;
  for (const Row& r : table.rows()) {
    const auto [it, fresh] = names.emplace(rowName(r), &r);
    if (!fresh)
      throw ConfigError(staging.parent_path().string() +
                        ": two table rows share the episode file name " + rowName(r) +
                        "; rename a config label, variant, algorithm or stage");
  }
  for (const Row& r : table.rows()) {
    bool any = false;
    for (const auto& s : r.seeds) any = any || !s.episodes.empty();
    if (!any) continue;
    fs::create_directories(staging / "episodes");
    EpisodeDumpFile out((staging / "episodes" / (rowName(r) + ".jsonl.gz")).string());
    for (const auto& s : r.seeds) {
      if (s.episodes.empty()) continue;
      DumpLineReader in(s.episodes);
      std::string line;
      while (in.next(line)) out.stream() << line << '\n';
    }
    out.commit();
  }
}

}  // namespace qplan::runtime
