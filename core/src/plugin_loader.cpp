#include "qplan/plugin_loader.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>

#include "qplan/data_files.hpp"

namespace qplan {

namespace fs = std::filesystem;

/// An open dlopen handle; closed when the last plugin object using it is gone.
class LibraryHandle {
 public:
  LibraryHandle(void* handle, std::string path) : handle_(handle), path_(std::move(path)) {}
  ~LibraryHandle() {
    if (handle_) dlclose(handle_);
  }
  LibraryHandle(const LibraryHandle&) = delete;
  LibraryHandle& operator=(const LibraryHandle&) = delete;
  void* symbol(const char* name) const { return dlsym(handle_, name); }
  const std::string& path() const { return path_; }

 private:
  void* handle_;
  std::string path_;
};

namespace {

constexpr const char* kEntryPoint = "qplan_plugin_descriptor";
constexpr const char* kFilePrefix = "qplan_";
constexpr const char* kFileSuffix = ".so";

using DescriptorFn = const PluginDescriptor* (*)();

std::mutex& dlMutex() {
  static std::mutex m;  // dlerror() is per-thread but dlopen+dlerror pairs must not interleave
  return m;
}

std::shared_ptr<const LibraryHandle> openLibrary(const std::string& path) {
  std::lock_guard<std::mutex> lock(dlMutex());
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw PluginError("cannot open plugin file " + path + ": " + (why ? why : "unknown error"));
  }
  return std::make_shared<const LibraryHandle>(handle, path);
}

const PluginDescriptor& descriptorOf(const LibraryHandle& lib) {
  auto fn = reinterpret_cast<DescriptorFn>(lib.symbol(kEntryPoint));
  if (!fn)
    throw PluginSymbolError(lib.path() + " is not a qplan plugin: it does not export " +
                            kEntryPoint + "() (build it with QPLAN_REGISTER_PLUGIN)");
  const PluginDescriptor* d = fn();
  if (!d) throw PluginSymbolError(lib.path() + ": " + kEntryPoint + "() returned null");
  // Only abi_version may be read before it is checked.
  if (d->abi_version != kPluginAbiVersion)
    throw PluginAbiError(lib.path() + " was built against qplan plugin ABI " +
                         std::to_string(d->abi_version) + ", but this qplan uses ABI " +
                         std::to_string(kPluginAbiVersion) + "; rebuild the plugin");
  if (!d->kind || !d->name || !d->create)
    throw PluginSymbolError(lib.path() + ": incomplete plugin descriptor");
  return *d;
}

PluginInfo infoOf(const PluginDescriptor& d, const std::string& path) {
  return {d.name, d.kind,       d.version ? d.version : "", d.description ? d.description : "",
          path,   d.abi_version};
}

std::vector<std::string> defaultSearchPath() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("QPLAN_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string dir;
    while (std::getline(ss, dir, ':'))
      if (!dir.empty()) dirs.push_back(dir);
  }
  // Beside the loaded libqplan_core, in the build tree and in any (moved) prefix.
  dirs.push_back(pluginDirectory());
  return dirs;
}

std::vector<std::string> pluginFilesIn(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kFilePrefix, 0) == 0 && name.size() > 3 &&
        name.compare(name.size() - 3, 3, kFileSuffix) == 0)
      files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

PluginLoader::PluginLoader() : search_path_(defaultSearchPath()) {}
PluginLoader::PluginLoader(std::vector<std::string> search_path)
    : search_path_(std::move(search_path)) {}

PluginInfo PluginLoader::inspect(const std::string& path) {
  auto lib = openLibrary(path);
  return infoOf(descriptorOf(*lib), path);
}

std::vector<PluginInfo> PluginLoader::list() const {
  std::vector<PluginInfo> out;
  std::set<std::string> seen;
  for (const auto& dir : search_path_)
    for (const auto& file : pluginFilesIn(dir)) {
      try {
        PluginInfo info = inspect(file);
        // Only names that create() can find: the file name decides the lookup.
        const std::string expected = std::string(kFilePrefix) + info.name + kFileSuffix;
        if (fs::path(file).filename() != expected) continue;
        if (seen.insert(info.name).second) out.push_back(std::move(info));
      } catch (const PluginError&) {
        // Not loadable here; `qplan plugins` is a listing, open() reports why.
      }
    }
  return out;
}

std::string PluginLoader::findFile(const std::string& name) const {
  const bool valid = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (valid)
    for (const auto& dir : search_path_) {
      const fs::path candidate = fs::path(dir) / (kFilePrefix + name + kFileSuffix);
      std::error_code ec;
      if (fs::is_regular_file(candidate, ec)) return candidate.string();
    }
  std::string available;
  for (const auto& info : list()) available += "\n  " + info.name + " (" + info.kind + ")";
  std::string dirs;
  for (const auto& d : search_path_) dirs += (dirs.empty() ? "" : ":") + d;
  throw PluginNotFoundError("no plugin named '" + name + "' on the search path [" + dirs + "]" +
                            (available.empty() ? std::string("; no plugins found at all")
                                               : "; available plugins:" + available));
}

PluginLoader::Opened PluginLoader::open(const std::string& name, const std::string& kind) const {
  const std::string path = findFile(name);
  auto lib = openLibrary(path);
  const PluginDescriptor& d = descriptorOf(*lib);
  PluginInfo info = infoOf(d, path);
  if (info.name != name)
    throw PluginSymbolError(path + " is named '" + name + "' on disk but declares itself '" +
                            info.name + "'");
  if (info.kind != kind)
    throw PluginKindError("plugin '" + name + "' (" + path + ") is a " + info.kind + ", but a " +
                          kind + " was asked for here");
  std::unique_ptr<PluginBase> object = d.create();
  if (!object) throw PluginError("plugin '" + name + "' (" + path + ") created no object");
  return {std::move(lib), std::move(object), std::move(info)};
}

}  // namespace qplan
