#pragma once
#include <memory>
#include <optional>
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
  std::string path;  // the file it was (or would be) loaded from
  std::uint32_t abi_version = 0;
  std::string interface_hash;
  std::string grid_interface_hash;   // empty for a plugin that does not link qplan::grid
  std::string crowd_interface_hash;  // empty for a plugin that does not link qplan::crowd
};

/// Everything on a search path, for listings (`qplan plugins`).
struct PluginScan {
  /// For each name, the file create() uses: the first on the path. Sorted by
  /// search order, then file name.
  std::vector<PluginInfo> plugins;
  /// Further files of a name already found: never loaded by name, and each
  /// named in `shadowing` with the file that wins.
  struct Shadowed {
    PluginInfo info;
    std::string shadowed_by;  // path of the file create() uses instead
  };
  std::vector<Shadowed> shadowed;
  /// Files named qplan_*.so that cannot be used, with the reason. A broken
  /// file still wins its name: create() of that name fails with this reason.
  struct Failure {
    std::string path;
    std::string reason;
    /// The name the file's descriptor declares, when it could be read (a
    /// file named for one plugin that declares another).
    std::string declared_name;
  };
  std::vector<Failure> failures;
};

/// Finds and opens plugins by name. Search order: each folder of
/// QPLAN_PLUGIN_PATH (colon-separated), then pluginDirectory() (data_files.hpp:
/// qplan/plugins beside the loaded libqplan_core, in the build tree as in an
/// installed prefix). The current directory is never searched
/// implicitly. Plugin files are named qplan_<name>.so: the file name decides
/// the lookup, and a file must declare the name it is named for (a name not
/// found says which files declare it under another file name).
/// Thread safety: create() may be called concurrently.
class PluginLoader {
 public:
  /// Uses the default search path described above.
  PluginLoader();
  /// Uses exactly `search_path` (tests, embedding).
  explicit PluginLoader(std::vector<std::string> search_path);

  const std::vector<std::string>& searchPath() const { return search_path_; }
  /// Every loadable plugin on the path (first one wins for duplicate names);
  /// files that fail to open are skipped (scan() reports them).
  std::vector<PluginInfo> list() const;
  /// The plugins create() would use, the files they shadow and the files that
  /// cannot be loaded, with reasons.
  PluginScan scan() const;
  /// Every file on the path named for plugin `name`, in search order; the
  /// first is the one create() opens. Empty when there is none.
  std::vector<std::string> filesNamed(const std::string& name) const;

  /// Opens plugin `name` and checks its ABI and kind; the object is not yet
  /// configured. Throws a PluginError subclass.
  template <class Interface>
  PluginPtr<Interface> create(const std::string& name) const {
    return typed<Interface>(open(name, Interface::kKind));
  }

  /// Opens the plugin file at `path` directly, bypassing the search path (a
  /// relative path is taken from the current directory), and checks its ABI
  /// and kind; the declared name may be anything. Throws a PluginError subclass.
  template <class Interface>
  static PluginPtr<Interface> createFromFile(const std::string& path) {
    return typed<Interface>(openFile(path, Interface::kKind));
  }

  /// Name, kind, version, ABI, interface hash and resolved path of the file
  /// `object` was created from; nullopt for objects made in-process.
  template <class T>
  static std::optional<PluginInfo> provenance(const PluginPtr<T>& object) {
    return libraryInfo(object.get_deleter().library().get());
  }
  static std::optional<PluginInfo> libraryInfo(const LibraryHandle* library);

  /// Reads a plugin file's descriptor without creating anything.
  static PluginInfo inspect(const std::string& path);
  /// Finds plugin `name` on the search path and reads its descriptor.
  /// Throws PluginNotFoundError like create().
  PluginInfo find(const std::string& name) const;

 private:
  struct Opened {
    std::shared_ptr<const LibraryHandle> library;
    std::unique_ptr<PluginBase> object;
    PluginInfo info;
  };
  Opened open(const std::string& name, const std::string& kind) const;
  static Opened openFile(const std::string& path, const std::string& kind);
  template <class Interface>
  static PluginPtr<Interface> typed(Opened opened) {
    auto* object = dynamic_cast<Interface*>(opened.object.get());
    if (object == nullptr)
      throw PluginKindError("plugin '" + opened.info.name + "' (" + opened.info.path +
                            ") says it is a " + Interface::kKind +
                            " but does not implement that interface");
    opened.object.release();
    return PluginPtr<Interface>(object, PluginDeleter<Interface>(opened.library));
  }
  std::string findFile(const std::string& name) const;

  std::vector<std::string> search_path_;
};

/// Reads a config section's `plugin` key (the plugin's name), failing with
/// file:line when it is missing or empty.
std::string pluginNameOf(Params& section);

/// Throws a new exception of `e`'s type (PluginNotFoundError, PluginKindError,
/// ... or PluginError) with `message`: a load error retold with more context.
[[noreturn]] void throwPluginErrorLike(const PluginError& e, const std::string& message);

/// Runs `configure` and turns anything but a ConfigError, a FileFormatError
/// (a data file the plugin reads, e.g. a rules table: exit 4) or a PluginError
/// (a plugin the plugin loads, e.g. grid_env's feature augmenters) into a
/// PluginConfigureError naming the plugin; then rejects unused keys.
/// Those three are re-thrown as copies made here, not the plugin's objects:
/// the caller may destroy the plugin (and unload its library) while it unwinds.
template <class Fn>
void configurePlugin(const std::string& plugin_name, Params& params, Fn&& configure) {
  try {
    configure();
  } catch (const ConfigError& e) {
    throw ConfigError(e.what());
  } catch (const FileFormatError& e) {
    throw FileFormatError(e.what());
  } catch (const PluginError& e) {
    throwPluginErrorLike(e, e.what());
  } catch (const std::exception& e) {
    throw PluginConfigureError(params.location() + ": plugin '" + plugin_name +
                               "' failed to configure: " + e.what());
  }
  params.rejectUnusedKeys("plugin '" + plugin_name + "'");
}
}  // namespace qplan
