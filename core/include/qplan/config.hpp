#pragma once
// YAML configs in and out. yaml-cpp stays behind this header.
#include <string>

#include "qplan/params.hpp"

namespace qplan {

/// Parses a YAML file into Params. Throws ConfigError naming file and line on
/// a missing file or a YAML syntax error.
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
