#include "qplan/plugin_loader.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "qplan/data_files.hpp"
#include "qplan/file_io.hpp"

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
  /// Set once the descriptor has passed its checks (before any object exists).
  void setInfo(PluginInfo info) const { info_ = std::move(info); }
  const PluginInfo& info() const { return info_; }

 private:
  void* handle_;
  std::string path_;
  mutable PluginInfo info_;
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

/// Refuses, before dlopen() sees it, a path that is not a regular file with
/// an ELF header: dlopen() would block on a FIFO for ever and read a device
/// without end. Opened with O_NONBLOCK and checked with fstat() on the
/// descriptor; at most 4 bytes are read.
void requireSharedObjectFile(const std::string& path) {
  struct Fd {
    int fd;
    ~Fd() {
      if (fd >= 0) ::close(fd);
    }
  } f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0) throw PluginError("cannot open plugin file " + path + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0)
    throw PluginError("cannot open plugin file " + path + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw PluginError("cannot open plugin file " + path + ": not a regular file (found " +
                      fileTypeName(st.st_mode) + "); a plugin is a shared object file");
  char magic[4] = {};
  ssize_t n = -1;
  do {
    n = ::read(f.fd, magic, sizeof magic);
  } while (n < 0 && errno == EINTR);
  if (n != static_cast<ssize_t>(sizeof magic) || std::memcmp(magic,
                                                             "\x7f"
                                                             "ELF",
                                                             4) != 0)
    throw PluginError("cannot open plugin file " + path +
                      ": not a shared object (no ELF header); a plugin is built with "
                      "qplan_add_plugin()");
}

std::shared_ptr<const LibraryHandle> openLibrary(const std::string& path) {
  requireSharedObjectFile(path);
  std::lock_guard<std::mutex> lock(dlMutex());
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw PluginError("cannot open plugin file " + path + ": " + (why ? why : "unknown error"));
  }
  return std::make_shared<const LibraryHandle>(handle, path);
}

/// The refusal of a plugin whose `which` ("core", "grid" or "crowd") interface hash
/// differs from this qplan's, with both values and what to do.
std::string hashMismatch(const std::string& path, const std::string& which,
                         const std::string& plugin_hash, const std::string& own_hash) {
  const std::string headers =
      which == "core"
          ? "core boundary headers (qplan/plugin.hpp, sensor.hpp, environment.hpp, "
            "policy.hpp, learner.hpp, replay_buffer.hpp, types.hpp, ... and what they include)"
      : which == "grid"
          ? "grid boundary headers (qplan/grid/grid_episode.hpp, grid_map.hpp)"
          : "crowd boundary headers (qplan/crowd/crowd_world.hpp, crowd.hpp, geometry.hpp, "
            "wall_index.hpp)";
  return path + " was built against other qplan " + which + " interface headers: its " + which +
         " interface hash is " + (plugin_hash.empty() ? std::string("none") : plugin_hash) +
         ", this qplan's is " + own_hash + ", although both say plugin ABI " +
         std::to_string(kPluginAbiVersion) + ". The plugin compiled against " + headers +
         " that differ from this qplan's, e.g. an edited copy ahead of the installed ones on "
         "its include path, or another qplan's; rebuild the plugin with qplan_add_plugin "
         "against this qplan's installed headers";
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
  // Only hashes from here on; docs/plugins.md, "Interface hash".
  const std::string hash = d->interface_hash ? d->interface_hash : "";
  if (hash != kInterfaceHash)
    throw PluginAbiError(hashMismatch(lib.path(), "core", hash, kInterfaceHash));
  if (d->grid_interface_hash && std::string(d->grid_interface_hash) != kGridInterfaceHash)
    throw PluginAbiError(
        hashMismatch(lib.path(), "grid", d->grid_interface_hash, kGridInterfaceHash));
  if (d->crowd_interface_hash && std::string(d->crowd_interface_hash) != kCrowdInterfaceHash)
    throw PluginAbiError(
        hashMismatch(lib.path(), "crowd", d->crowd_interface_hash, kCrowdInterfaceHash));
  if (!d->kind || !d->name || !d->create)
    throw PluginSymbolError(lib.path() + ": incomplete plugin descriptor");
  const std::string kind = d->kind;
  if (std::none_of(std::begin(kPluginKinds), std::end(kPluginKinds),
                   [&](const char* known) { return kind == known; })) {
    std::string known;
    for (const char* k : kPluginKinds) known += (known.empty() ? "" : ", ") + std::string(k);
    throw PluginKindError(lib.path() + " declares the plugin kind '" + kind +
                          "', which is none of qplan's (" + known + ")");
  }
  return *d;
}

PluginInfo infoOf(const PluginDescriptor& d, const std::string& path) {
  return {d.name,
          d.kind,
          d.version ? d.version : "",
          d.description ? d.description : "",
          path,
          d.abi_version,
          d.interface_hash ? d.interface_hash : "",
          d.grid_interface_hash ? d.grid_interface_hash : "",
          d.crowd_interface_hash ? d.crowd_interface_hash : ""};
}

/// qplan_<name>.so -> <name>; empty when the file name is not a plugin's.
std::string nameOfFile(const fs::path& file) {
  const std::string base = file.filename().string();
  const std::size_t prefix = std::char_traits<char>::length(kFilePrefix);
  const std::size_t suffix = std::char_traits<char>::length(kFileSuffix);
  if (base.size() <= prefix + suffix) return {};
  return base.substr(prefix, base.size() - prefix - suffix);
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

/// Whether a directory entry exists under `path` (a dangling link too:
/// opening it then says why it cannot be loaded).
bool entryExists(const fs::path& path) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(path, ec));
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

std::optional<PluginInfo> PluginLoader::libraryInfo(const LibraryHandle* library) {
  if (library == nullptr) return std::nullopt;
  return library->info();
}

PluginScan PluginLoader::scan() const {
  PluginScan out;
  std::map<std::string, std::string> winner;  // plugin name (from the file name) -> file
  for (const auto& dir : search_path_)
    for (const auto& file : pluginFilesIn(dir)) {
      const std::string name = nameOfFile(file);
      const auto [it, first] = winner.try_emplace(name, file);
      std::string declared;
      try {
        PluginInfo info = inspect(file);
        declared = info.name;
        // The file name decides the lookup; a file declaring another name is unusable.
        if (info.name != name)
          throw PluginSymbolError("named '" + name + "' on disk but declares itself '" + info.name +
                                  "'");
        if (first)
          out.plugins.push_back(std::move(info));
        else
          out.shadowed.push_back({std::move(info), it->second});
      } catch (const PluginError& e) {
        std::string reason = e.what();
        if (!first) reason += " (shadowed by " + it->second + " anyway)";
        out.failures.push_back({file, reason, declared});
      }
    }
  return out;
}

std::vector<PluginInfo> PluginLoader::list() const {
  return scan().plugins;
}

std::vector<std::string> PluginLoader::filesNamed(const std::string& name) const {
  std::vector<std::string> files;
  for (const auto& dir : search_path_) {
    const fs::path candidate = fs::path(dir) / (kFilePrefix + name + kFileSuffix);
    if (entryExists(candidate)) files.push_back(candidate.string());
  }
  return files;
}

std::string PluginLoader::findFile(const std::string& name) const {
  const bool valid = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (valid)
    for (const auto& dir : search_path_) {
      // Whatever is there wins, and is checked when opened: a FIFO or a
      // broken file first on the path is refused, never skipped for another.
      const fs::path candidate = fs::path(dir) / (kFilePrefix + name + kFileSuffix);
      if (entryExists(candidate)) return candidate.string();
    }
  const PluginScan found = scan();
  std::string available;
  for (const auto& info : found.plugins) available += "\n  " + info.name + " (" + info.kind + ")";
  // A file that declares the name under another file name is never found by it.
  std::string misnamed;
  for (const auto& f : found.failures)
    if (valid && f.declared_name == name)
      misnamed += "; " + f.path + " declares the name '" + name +
                  "', but plugins are found by file name (qplan_<name>.so): rename it " +
                  kFilePrefix + name + kFileSuffix + ", or build it with qplan_add_plugin(NAME " +
                  name + " ...)";
  std::string dirs;
  for (const auto& d : search_path_) dirs += (dirs.empty() ? "" : ":") + d;
  throw PluginNotFoundError("no plugin named '" + name + "' on the search path [" + dirs + "]" +
                            misnamed +
                            (available.empty() ? std::string("; no plugins found at all")
                                               : "; available plugins:" + available));
}

PluginLoader::Opened PluginLoader::open(const std::string& name, const std::string& kind) const {
  const std::string path = findFile(name);
  auto lib = openLibrary(path);
  const PluginDescriptor& d = descriptorOf(*lib);
  PluginInfo info = infoOf(d, path);
  lib->setInfo(info);
  if (info.name != name)
    throw PluginSymbolError(path + " is named '" + name + "' on disk but declares itself '" +
                            info.name + "'; a plugin file must declare the name it is named for " +
                            "(qplan_<name>.so): rebuild it with the name its " +
                            "QPLAN_REGISTER_PLUGIN declares, or rename it " + kFilePrefix +
                            info.name + kFileSuffix);
  if (info.kind != kind)
    throw PluginKindError("plugin '" + name + "' (" + path + ") is a " + info.kind + ", but a " +
                          kind + " was asked for here");
  std::unique_ptr<PluginBase> object = d.create();
  if (!object) throw PluginError("plugin '" + name + "' (" + path + ") created no object");
  return {std::move(lib), std::move(object), std::move(info)};
}

PluginInfo PluginLoader::find(const std::string& name) const {
  return inspect(findFile(name));
}

PluginLoader::Opened PluginLoader::openFile(const std::string& path, const std::string& kind) {
  // dlopen searches the system library path for a bare file name.
  const std::string file = fs::absolute(path).string();
  auto lib = openLibrary(file);
  const PluginDescriptor& d = descriptorOf(*lib);
  PluginInfo info = infoOf(d, file);
  lib->setInfo(info);
  if (info.kind != kind)
    throw PluginKindError("plugin '" + info.name + "' (" + file + ") is a " + info.kind +
                          ", but a " + kind + " was asked for here");
  std::unique_ptr<PluginBase> object = d.create();
  if (!object) throw PluginError("plugin '" + info.name + "' (" + file + ") created no object");
  return {std::move(lib), std::move(object), std::move(info)};
}

void throwPluginErrorLike(const PluginError& e, const std::string& message) {
  if (dynamic_cast<const PluginNotFoundError*>(&e)) throw PluginNotFoundError(message);
  if (dynamic_cast<const PluginKindError*>(&e)) throw PluginKindError(message);
  if (dynamic_cast<const PluginAbiError*>(&e)) throw PluginAbiError(message);
  if (dynamic_cast<const PluginSymbolError*>(&e)) throw PluginSymbolError(message);
  if (dynamic_cast<const PluginConfigureError*>(&e)) throw PluginConfigureError(message);
  throw PluginError(message);
}

std::string pluginNameOf(Params& section) {
  const std::string name = section.getString("plugin");
  if (name.empty()) section.fail("plugin", "expected a plugin name");
  return name;
}

}  // namespace qplan
