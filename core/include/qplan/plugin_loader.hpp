#pragma once
#include <memory>
#include <string>
#include <vector>

#include "qplan/errors.hpp"
#include "qplan/params.hpp"
#include "qplan/plugin.hpp"

namespace qplan {

struct PluginInfo {
  std::string name;
  std::string kind;
  std::string version;
  std::string description;
  std::string path;
  std::uint32_t abi_version = 0;
};

/// Finds and opens plugins by name. Search order: each folder of
/// QPLAN_PLUGIN_PATH (colon-separated), then pluginDirectory() (data_files.hpp:
/// qplan/plugins beside the loaded libqplan_core, in the build tree as in an
/// installed prefix). The current directory is never searched
/// implicitly. Plugin files are named qplan_<name>.so.
/// Thread safety: create() may be called concurrently.
class PluginLoader {
 public:
  /// Uses the default search path described above.
  PluginLoader();
  /// Uses exactly `search_path` (tests, embedding).
  explicit PluginLoader(std::vector<std::string> search_path);

  const std::vector<std::string>& searchPath() const { return search_path_; }
  /// Every loadable plugin on the path (first one wins for duplicate names);
  /// files that fail to open are skipped.
  std::vector<PluginInfo> list() const;

  /// Opens plugin `name` and checks its ABI and kind; the object is not yet
  /// configured. Throws a PluginError subclass.
  template <class Interface>
  PluginPtr<Interface> create(const std::string& name) const {
    auto opened = open(name, Interface::kKind);
    auto* typed = dynamic_cast<Interface*>(opened.object.get());
    if (typed == nullptr)
      throw PluginKindError("plugin '" + name + "' (" + opened.info.path + ") says it is a " +
                            Interface::kKind + " but does not implement that interface");
    opened.object.release();
    return PluginPtr<Interface>(typed, PluginDeleter<Interface>(opened.library));
  }

  /// Reads a plugin file's descriptor without creating anything.
  static PluginInfo inspect(const std::string& path);

 private:
  struct Opened {
    std::shared_ptr<const LibraryHandle> library;
    std::unique_ptr<PluginBase> object;
    PluginInfo info;
  };
  Opened open(const std::string& name, const std::string& kind) const;
  std::string findFile(const std::string& name) const;

  std::vector<std::string> search_path_;
};

/// Runs `configure` and turns anything but a ConfigError into a
/// PluginConfigureError naming the plugin; then rejects unused keys.
template <class Fn>
void configurePlugin(const std::string& plugin_name, Params& params, Fn&& configure) {
  try {
    configure();
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginConfigureError(params.location() + ": plugin '" + plugin_name +
                               "' failed to configure: " + e.what());
  }
  params.rejectUnusedKeys("plugin '" + plugin_name + "'");
}
}  // namespace qplan
