#include "plugins_command.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "qplan/check/plugin_checks.hpp"
#include "qplan/errors.hpp"
#include "qplan/plugin_loader.hpp"

namespace qplan::app {

namespace {

bool contains(const std::vector<std::string>& items, const std::string& item) {
  return std::find(items.begin(), items.end(), item) != items.end();
}

/// The plugin `name` configured on empty params plus `overrides`, as
/// check-plugin configures it (check::configureOn). For an environment,
/// `sensor.` overrides configure its sensor, as in check-plugin.
ParamsListing pluginParams(const PluginLoader& loader, const std::string& name,
                           const std::vector<std::string>& overrides) {
  const PluginInfo info = loader.find(name);
  if (!contains(check::checkedKinds(), info.kind))
    throw PluginError(
        "plugin '" + info.name + "' (" + info.path + ") is a " + info.kind +
        "; --params lists sensors, environments, policies, replay buffers and feature "
        "augmenters");
  Params params("qplan plugins --params " + name);
  for (const auto& o : overrides)
    if (info.kind != "environment" || o.rfind("sensor.", 0) != 0) params.applyOverride(o);
  const check::PluginUnderTest target{name, overrides, &loader};
  ParamsListing listing =
      listReads(params, [&](Params& p) { check::configureOn(info.kind, target, p); });
  listing.name = info.name;
  listing.kind = info.kind;
  listing.version = info.version;
  listing.path = info.path;
  return listing;
}

std::string defaultText(const Params::ReadKey& key) {
  return key.required ? "required" : key.fallback;
}

void printTable(const ParamsListing& listing) {
  std::string header = listing.name + ": " + listing.kind;
  if (!listing.version.empty()) header += " " + listing.version;
  if (!listing.path.empty()) header += " (" + listing.path + ")";
  std::printf("%s\n", header.c_str());
  std::vector<std::vector<std::string>> rows{{"key", "type", "default", "range"}};
  for (const auto& k : listing.keys) rows.push_back({k.key, k.type, defaultText(k), k.range});
  std::vector<std::size_t> width(4, 0);
  for (const auto& row : rows)
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size()) line += std::string(width[c] - row[c].size() + 2, ' ');
    }
    line.erase(line.find_last_not_of(' ') + 1);
    std::printf("%s\n", line.c_str());
  }
  std::printf("%zu key%s read on empty parameters%s\n", listing.keys.size(),
              listing.keys.size() == 1 ? "" : "s",
              listing.stopped.empty() ? "" : ", up to the first required key");
  if (!listing.stopped.empty())
    std::printf(
        "stopped at a required key (give it with --set KEY=VALUE to list the keys read after "
        "it):\n  %s\n",
        listing.stopped.c_str());
}

void printJson(const ParamsListing& listing) {
  nlohmann::json keys = nlohmann::json::array();
  for (const auto& k : listing.keys)
    keys.push_back({{"key", k.key},
                    {"type", k.type},
                    {"required", k.required},
                    {"default", k.required ? nlohmann::json(nullptr) : nlohmann::json(k.fallback)},
                    {"range", k.range}});
  nlohmann::json j = {{"name", listing.name}, {"kind", listing.kind}, {"keys", keys}};
  if (!listing.version.empty()) j["version"] = listing.version;
  if (!listing.path.empty()) j["path"] = listing.path;
  j["stopped"] =
      listing.stopped.empty() ? nlohmann::json(nullptr) : nlohmann::json(listing.stopped);
  std::printf("%s\n", j.dump(2).c_str());
}

}  // namespace

ParamsListing listReads(Params params, const std::function<void(Params&)>& configure,
                        const std::vector<std::string>& hidden) {
  params.recordReads();
  ParamsListing listing;
  try {
    configure(params);
  } catch (const ConfigError& e) {
    const auto read = params.readKeys();
    if (read.empty() || !read.back().required || read.back().present) throw;
    listing.stopped = e.what();
  }
  for (auto& k : params.readKeys())
    if (!contains(hidden, k.key)) listing.keys.push_back(std::move(k));
  return listing;
}

int runPlugins() {
  PluginLoader loader;
  const PluginScan scan = loader.scan();
  std::printf("%-16s %-17s %-8s %s\n", "name", "kind", "version", "path");
  for (const auto& p : scan.plugins)
    std::printf("%-16s %-17s %-8s %s\n", p.name.c_str(), p.kind.c_str(), p.version.c_str(),
                p.path.c_str());
  if (!scan.shadowed.empty()) {
    std::printf("shadowed (never loaded by name; the file above wins):\n");
    for (const auto& s : scan.shadowed)
      std::printf("  %-16s %s (shadowed by %s)\n", s.info.name.c_str(), s.info.path.c_str(),
                  s.shadowed_by.c_str());
  }
  if (!scan.failures.empty()) {
    std::printf("not loadable:\n");
    for (const auto& f : scan.failures) std::printf("  %s: %s\n", f.path.c_str(), f.reason.c_str());
  }
  std::string dirs;
  for (const auto& d : loader.searchPath()) dirs += (dirs.empty() ? "" : ":") + d;
  std::printf("search path: %s\n", dirs.c_str());
  return 0;
}

int runPluginParams(
    const std::string& name, const std::vector<std::string>& overrides, bool json,
    const std::vector<std::string>& planner_types,
    const std::function<ParamsListing(const std::string&, const std::vector<std::string>&)>&
        planner_params) {
  ParamsListing listing;
  if (contains(planner_types, name)) {
    listing = planner_params(name, overrides);
  } else {
    PluginLoader loader;
    try {
      listing = pluginParams(loader, name, overrides);
    } catch (const PluginNotFoundError& e) {
      if (planner_types.empty()) throw;
      std::string types;
      for (const auto& t : planner_types) types += (types.empty() ? "" : ", ") + t;
      throw PluginNotFoundError(std::string(e.what()) + "\nnor is it a bench planner type (" +
                                types + ")");
    }
  }
  if (json)
    printJson(listing);
  else
    printTable(listing);
  return 0;
}

}  // namespace qplan::app
