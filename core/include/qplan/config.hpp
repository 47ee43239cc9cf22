#pragma once
// YAML configs in and out. yaml-cpp stays behind this header.
#include <string>

#include "qplan/params.hpp"

namespace qplan {

/// Maps and lists nest at most this deep in a config (yaml-cpp's own parser
/// guard stops at 2000).
inline constexpr int kMaxConfigDepth = 100;

/// Parses a YAML file into Params. Throws ConfigError naming file and line on
/// a missing file, a YAML syntax error, a key that is not a plain scalar
/// (`? [a, b]: 1`), nesting deeper than kMaxConfigDepth, or a document whose
/// aliases expand to more than max(2^16, its bytes / 2) values or 64 MiB
/// (docs/reliability.md).
///
/// A top-level `base: other.yaml` (relative to this file) loads that file
/// first and deep-merges this one over it: maps merge key by key, anything
/// else replaces, and a null value (`~`) removes the key. Errors still name
/// the file and line each value came from.
Params loadConfigFile(const std::string& path);
/// Parses YAML text; `source` names it in errors.
Params parseConfig(const std::string& yaml_text, const std::string& source);
/// Writes the tree back as YAML (the "config as used").
std::string toYaml(const Params& params);

}  // namespace qplan

namespace qplan {
/// A path read from a config is relative to that config file's folder.
std::string resolveConfigPath(const Params& params, const std::string& path);
}  // namespace qplan
