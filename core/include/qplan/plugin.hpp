#pragma once
// The .so boundary. A plugin is a MODULE library that exports one C symbol,
// qplan_plugin_descriptor(), returning a PluginDescriptor. Its object is
// created with a default constructor and then configured through the
// interface's own configure(); see plugin_loader.hpp.
#include <cstdint>
#include <memory>

#include "qplan/interface_hash.hpp"

namespace qplan {

/// Bumped whenever a boundary header (cmake/QplanInterfaceHash.cmake lists
/// them), a value type crossing the boundary or PluginDescriptor changes. The
/// loader refuses plugins built against another value before touching anything
/// but the descriptor's first field. cmake/interface_hashes.txt pins the
/// boundary's hashes at this value (ctest interface_hash.pinned); drift that was
/// not bumped is caught by PluginDescriptor's hashes (docs/plugins.md).
/// 4: Policy only acts (learning is the Learner side interface); the
/// descriptor carries grid and crowd interface hashes; the hash covers
/// boundary headers.
inline constexpr std::uint32_t kPluginAbiVersion = 4;

/// The plugin kinds (PluginDescriptor::kind), each the kKind of one interface:
/// Sensor, Environment, Policy and ReplayBuffer here in core, and
/// grid::FeatureAugmenter in libs/grid (qplan/grid/feature_augmenter.hpp), of
/// which core knows only the name. The loader refuses a descriptor of any other kind.
inline constexpr const char* kPluginKinds[] = {"sensor", "environment", "policy", "replay_buffer",
                                               "feature_augmenter"};

/// Common root of every plugin interface. No data members; the key function
/// (the out-of-line destructor) keeps its vtable and type_info in libqplan_core.
class PluginBase {
 public:
  virtual ~PluginBase();
};

/// Layout contract: `abi_version` is first and stays first in every ABI;
/// `interface_hash` is second from ABI 2 on, `grid_interface_hash` third and
/// `crowd_interface_hash` fourth from ABI 4 on (the crowd hash joined before
/// ABI 4's first release; a plugin built before it differs in the core hash,
/// which is checked before any later field is read).
struct PluginDescriptor {
  std::uint32_t abi_version;
  /// Hash of the core boundary headers the plugin was compiled against; the
  /// loader refuses a plugin whose value differs from core's kInterfaceHash.
  const char* interface_hash;
  /// Hash of libs/grid's boundary headers for a plugin that links qplan::grid,
  /// else nullptr; a non-null value must equal core's kGridInterfaceHash.
  const char* grid_interface_hash;
  /// The same for libs/crowd (a plugin that links qplan::crowd; else nullptr;
  /// a non-null value must equal core's kCrowdInterfaceHash).
  const char* crowd_interface_hash;
  const char* kind;         // one of kPluginKinds
  const char* name;         // the name configs use
  const char* version;      // the plugin's own version string
  const char* description;  // one line, for `qplan plugins`
  std::unique_ptr<PluginBase> (*create)();
};

class LibraryHandle;

/// Deleter that keeps the plugin's library loaded until its object is gone.
template <class T>
class PluginDeleter {
 public:
  PluginDeleter() = default;
  explicit PluginDeleter(std::shared_ptr<const LibraryHandle> library)
      : library_(std::move(library)) {}
  /// Converting moves (PluginPtr<Derived> -> PluginPtr<Base>) move the reference.
  template <class U>
  PluginDeleter(PluginDeleter<U>&& other) noexcept : library_(other.releaseLibrary()) {}  // NOLINT
  /// Deletes the object, then drops the library reference: the last object of
  /// a plugin unloads its library as soon as it is destroyed.
  void operator()(T* object) const noexcept {
    std::default_delete<T>()(object);
    library_.reset();
  }
  const std::shared_ptr<const LibraryHandle>& library() const { return library_; }
  std::shared_ptr<const LibraryHandle> releaseLibrary() noexcept { return std::move(library_); }

 private:
  mutable std::shared_ptr<const LibraryHandle> library_;
};

/// Owning pointer to a plugin object. Moving it moves the library reference.
template <class T>
using PluginPtr = std::unique_ptr<T, PluginDeleter<T>>;

/// Wraps an object built in-process (tests, statically linked code) so it can
/// go where a loaded plugin would.
template <class T, class U>
PluginPtr<T> adoptInProcess(std::unique_ptr<U> object) {
  return PluginPtr<T>(object.release(), PluginDeleter<T>());
}

}  // namespace qplan

#ifndef QPLAN_PLUGIN_ABI_VERSION
#define QPLAN_PLUGIN_ABI_VERSION ::qplan::kPluginAbiVersion
#endif
// qplan_add_plugin hashes the headers the plugin really compiles against at
// build time (qplan_plugin_interface_hash); without it the installed
// interface_hash.hpp's values are used. The build's hashes are char arrays,
// so that the descriptor holds only address constants: it is initialised
// statically, never by code at its first call (which a thread sanitizer
// reports as a race once a library is unloaded and loaded again at the same
// address).
#ifdef QPLAN_PLUGIN_HASH_FROM_BUILD
namespace qplan::plugin_build {
extern const char kInterfaceHash[];
extern const char kGridInterfaceHash[];   // defined only with QPLAN_LINKS_GRID
extern const char kCrowdInterfaceHash[];  // defined only with QPLAN_LINKS_CROWD
}  // namespace qplan::plugin_build
#ifndef QPLAN_PLUGIN_INTERFACE_HASH
#define QPLAN_PLUGIN_INTERFACE_HASH ::qplan::plugin_build::kInterfaceHash
#endif
#if !defined(QPLAN_PLUGIN_GRID_INTERFACE_HASH) && defined(QPLAN_LINKS_GRID)
#define QPLAN_PLUGIN_GRID_INTERFACE_HASH ::qplan::plugin_build::kGridInterfaceHash
#endif
#if !defined(QPLAN_PLUGIN_CROWD_INTERFACE_HASH) && defined(QPLAN_LINKS_CROWD)
#define QPLAN_PLUGIN_CROWD_INTERFACE_HASH ::qplan::plugin_build::kCrowdInterfaceHash
#endif
#endif
#ifndef QPLAN_PLUGIN_INTERFACE_HASH
#define QPLAN_PLUGIN_INTERFACE_HASH ::qplan::kInterfaceHash
#endif
#ifndef QPLAN_PLUGIN_GRID_INTERFACE_HASH
#ifdef QPLAN_LINKS_GRID  // defined for everything that links qplan::grid
#define QPLAN_PLUGIN_GRID_INTERFACE_HASH ::qplan::kGridInterfaceHash
#else
#define QPLAN_PLUGIN_GRID_INTERFACE_HASH nullptr
#endif
#endif
#ifndef QPLAN_PLUGIN_CROWD_INTERFACE_HASH
#ifdef QPLAN_LINKS_CROWD  // defined for everything that links qplan::crowd
#define QPLAN_PLUGIN_CROWD_INTERFACE_HASH ::qplan::kCrowdInterfaceHash
#else
#define QPLAN_PLUGIN_CROWD_INTERFACE_HASH nullptr
#endif
#endif

/// Exports `Class` (default-constructible, derived from the interface whose
/// kKind is used) under `name`. Use once per MODULE library.
#define QPLAN_REGISTER_PLUGIN(Class, Interface, name, version, description)                  \
  extern "C" __attribute__((visibility("default"))) const ::qplan::PluginDescriptor*         \
  qplan_plugin_descriptor() {                                                                \
    static const ::qplan::PluginDescriptor descriptor{                                       \
        QPLAN_PLUGIN_ABI_VERSION,                                                            \
        QPLAN_PLUGIN_INTERFACE_HASH,                                                         \
        QPLAN_PLUGIN_GRID_INTERFACE_HASH,                                                    \
        QPLAN_PLUGIN_CROWD_INTERFACE_HASH,                                                   \
        Interface::kKind,                                                                    \
        name,                                                                                \
        version,                                                                             \
        description,                                                                         \
        []() -> std::unique_ptr<::qplan::PluginBase> { return std::make_unique<Class>(); }}; \
    return &descriptor;                                                                      \
  }
