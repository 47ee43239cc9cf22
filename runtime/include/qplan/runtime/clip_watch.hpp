#pragma once
// ClipWatch: the readings outside their declared bounds that one run's
// environments clipped (qplan/clipped_readings.hpp). It warns on stderr once
// per feature name, with the first reading's value, bound and pose (as
// Gymnasium's passive environment checker does), and counts them for the
// run's outputs (summary.json, eval --json: "clipped_readings").
// docs/reliability.md, "Readings outside their bounds". One thread, like the
// environments it watches.
#include <cstdint>
#include <string>
#include <vector>

#include "qplan/clipped_readings.hpp"
#include "qplan/environment.hpp"

namespace qplan::runtime {

/// Clipped readings of one feature, by name.
struct ClipCount {
  std::string feature;
  std::int64_t count = 0;
};
/// In the order the features were first clipped; features never clipped are
/// left out.
using ClipCounts = std::vector<ClipCount>;

class ClipWatch {
 public:
  /// `warn` false: counts only (a caller that warns through a watch of its own).
  explicit ClipWatch(bool warn = true) : warn_(warn) {}

  /// Watches `env` from now on: what it counted before is not this run's. An
  /// environment that counts nothing (clippedReadings() null) is ignored.
  /// `label` names it in warnings, e.g. "environment 'grid_env' with sensor
  /// 'sector3'". `env` must outlive every later call.
  void watch(const Environment& env, std::string label = "");
  /// The same for readings counted elsewhere (an observation model), with
  /// the feature names of `space`.
  void watch(const ClippedReadings& clipped, const BoxSpace& space, std::string label);
  /// Warns about each feature clipped for the first time in this run. One
  /// comparison per watched source when nothing new was clipped; allocates
  /// only when it warns.
  void poll();
  /// The run's counts: restore()d ones plus each source's since watch(),
  /// summed by feature name.
  ClipCounts counts() const;
  /// Counts of an earlier part of this run (a checkpoint of it): added to
  /// counts(), and their features are not warned about again.
  void restore(const ClipCounts& earlier);

 private:
  struct Source {
    const ClippedReadings* clipped = nullptr;
    std::vector<std::string> names;
    std::string label;
    std::vector<std::int64_t> baseline;  // counts before watch()
    std::vector<char> warned;            // per feature
    std::int64_t seen_total = 0;         // clipped->total() at the last poll
  };
  bool warned(const std::string& feature) const;

  bool warn_;
  std::vector<Source> sources_;
  ClipCounts restored_;
  std::vector<std::string> warned_;  // feature names
};

/// `counts` as a JSON object text, feature name -> count ("{}" when empty).
std::string toJson(const ClipCounts& counts);
/// Reads toJson()'s object back; throws std::invalid_argument naming what is
/// wrong (a count that is not a non-negative integer).
ClipCounts clipCountsFromJson(const std::string& text);

}  // namespace qplan::runtime
