#pragma once
// `qplan plugins`: the plugins on the search path; with `--params NAME`,
// every key a plugin or a bench planner type reads when configured on empty
// parameters, with its type, default and declared range (docs/plugins.md,
// "Every key of a plugin").
#include <functional>
#include <string>
#include <vector>

#include "qplan/params.hpp"

namespace qplan::app {

/// What configuring one thing on empty parameters read.
struct ParamsListing {
  std::string name;
  std::string kind;     ///< a plugin kind, or "bench planner type"
  std::string version;  ///< plugins only
  std::string path;     ///< plugins only: the file it was loaded from
  std::vector<Params::ReadKey> keys;
  /// The ConfigError at a missing required key where configuring stopped
  /// (keys read after it are not listed), or empty.
  std::string stopped;
};

/// Runs `configure(params)` with `params` recording its reads
/// (Params::recordReads) and returns them, leaving out `hidden` keys (the
/// selector a caller set, e.g. a planner's `type`). A ConfigError at a
/// missing required key ends the listing there (ParamsListing::stopped);
/// every other error escapes.
ParamsListing listReads(Params params, const std::function<void(Params&)>& configure,
                        const std::vector<std::string>& hidden = {});

/// `qplan plugins`: prints the search path's plugins; returns 0.
int runPlugins();

/// `qplan plugins --params NAME`: `name` is a plugin on the search path or,
/// `planner_types` listing it, a bench planner type that `planner_params`
/// reads. `overrides` (key=value) are applied first, to give required keys.
/// Prints an aligned table, or one JSON object with `json`; returns 0.
/// Throws PluginNotFoundError (exit 3) for a name that is neither.
int runPluginParams(
    const std::string& name, const std::vector<std::string>& overrides, bool json,
    const std::vector<std::string>& planner_types,
    const std::function<ParamsListing(const std::string&, const std::vector<std::string>&)>&
        planner_params);

}  // namespace qplan::app
