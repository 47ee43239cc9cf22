// PluginLoader against the real plugins and against deliberately broken ones
// (tests/fixtures/plugins). Every failure must be its own typed exception
// with a message that says what went wrong and what to do.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "qplan/environment.hpp"
#include "qplan/errors.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/policy.hpp"
#include "qplan/replay_buffer.hpp"
#include "qplan/sensor.hpp"
#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using namespace qplan;
using qplan_test::TempDir;

const std::string kTestDir = QPLAN_TEST_PLUGIN_DIR;
const std::string kBuildDir = QPLAN_BUILD_PLUGIN_DIR;

/// The real plugins the build produces, with their kinds.
const std::vector<std::pair<std::string, std::string>> kRealPlugins = {
    {"sector3", "sensor"},
    {"ego_patch", "sensor"},
    {"grid_env", "environment"},
    {"double_bp_q", "policy"},
    {"replay_uniform", "replay_buffer"}};

PluginLoader testLoader() {
  return PluginLoader({kTestDir, kBuildDir});
}

std::string testPluginFile(const std::string& name) {
  return (fs::path(kTestDir) / ("qplan_" + name + ".so")).string();
}

/// Runs `fn`, expects exception E and returns its message.
template <class E, class Fn>
std::string messageOf(Fn&& fn) {
  try {
    fn();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected another exception type, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected an exception, none was thrown";
  return {};
}

std::optional<PluginInfo> findInfo(const std::vector<PluginInfo>& list, const std::string& name) {
  for (const auto& info : list)
    if (info.name == name) return info;
  return std::nullopt;
}

/// True while `path` is mapped into the process (RTLD_NOLOAD does not load it).
bool libraryLoaded(const std::string& path) {
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (!h) return false;
  dlclose(h);  // NOLOAD still took a reference
  return true;
}

/// Sets or unsets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      setenv(name, value, 1);
    else
      unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

/// Changes the working directory for one scope.
class ScopedCwd {
 public:
  explicit ScopedCwd(const fs::path& dir) : old_(fs::current_path()) { fs::current_path(dir); }
  ~ScopedCwd() { fs::current_path(old_); }
  ScopedCwd(const ScopedCwd&) = delete;
  ScopedCwd& operator=(const ScopedCwd&) = delete;

 private:
  fs::path old_;
};

TEST(PluginLoaderFixtures, TestPluginsWereBuilt) {
  for (const char* name : {"bad_abi", "no_symbol", "throws_in_configure", "wrong_kind", "misnamed",
                           "kind_lie", "unknown_kind", "null_descriptor", "not_elf"})
    EXPECT_TRUE(fs::is_regular_file(testPluginFile(name))) << testPluginFile(name);
  for (const auto& [name, kind] : kRealPlugins)
    EXPECT_TRUE(fs::is_regular_file(fs::path(kBuildDir) / ("qplan_" + name + ".so"))) << name;
}

TEST(PluginLoader, SearchPathIsExactlyTheOneGiven) {
  const PluginLoader loader({kTestDir, kBuildDir});
  EXPECT_EQ(loader.searchPath(), (std::vector<std::string>{kTestDir, kBuildDir}));
}

TEST(PluginLoader, CreatesEveryRealPluginAsItsKind) {
  const PluginLoader loader = testLoader();
  for (const auto& [name, kind] : kRealPlugins) {
    SCOPED_TRACE(name);
    if (kind == "sensor") {
      EXPECT_NE(loader.create<Sensor>(name), nullptr);
    }
    if (kind == "environment") {
      EXPECT_NE(loader.create<Environment>(name), nullptr);
    }
    if (kind == "policy") {
      EXPECT_NE(loader.create<Policy>(name), nullptr);
    }
    if (kind == "replay_buffer") {
      EXPECT_NE(loader.create<ReplayBuffer>(name), nullptr);
    }
  }
}

TEST(PluginLoader, UnknownNameListsAvailablePlugins) {
  const PluginLoader loader = testLoader();
  const std::string msg =
      messageOf<PluginNotFoundError>([&] { loader.create<Sensor>("no_such_sensor"); });
  EXPECT_CONTAINS(msg, "no_such_sensor");
  EXPECT_CONTAINS(msg, kBuildDir);  // the search path
  for (const auto& [name, kind] : kRealPlugins) {
    EXPECT_CONTAINS(msg, name);
    EXPECT_CONTAINS(msg, name + " (" + kind + ")");
  }
  EXPECT_CONTAINS(msg, "wrong_kind");
}

TEST(PluginLoader, NotFoundIsAPluginError) {
  const PluginLoader loader = testLoader();
  EXPECT_THROW(loader.create<Policy>("nope"), PluginError);
  EXPECT_THROW(loader.create<Policy>("nope"), Error);
}

TEST(PluginLoader, NamesThatAreNotPlainIdentifiersAreNotFound) {
  const PluginLoader loader = testLoader();
  // A name must not be able to walk out of the search path or pick a file by path.
  for (const std::string name : {"", "../plugins/qplan_sector3", "/tmp/sector3", "sector3.so",
                                 "sector3/", "test_plugins/qplan_wrong_kind", "wrong kind"})
    EXPECT_THROW(loader.create<Sensor>(name), PluginNotFoundError) << "'" << name << "'";
}

TEST(PluginLoader, NotFoundWithEmptySearchPathSaysSo) {
  const PluginLoader loader(std::vector<std::string>{});
  const std::string msg = messageOf<PluginNotFoundError>([&] { loader.create<Sensor>("sector3"); });
  EXPECT_CONTAINS(msg, "sector3");
  EXPECT_CONTAINS(msg, "no plugins found");
}

TEST(PluginLoader, WrongKindIsPluginKindError) {
  const PluginLoader loader = testLoader();
  const std::string msg = messageOf<PluginKindError>([&] { loader.create<Policy>("wrong_kind"); });
  EXPECT_CONTAINS(msg, "wrong_kind");
  EXPECT_CONTAINS(msg, "sensor");  // what it is
  EXPECT_CONTAINS(msg, "policy");  // what was asked for
  // ... and it is still perfectly usable as what it is.
  auto sensor = loader.create<Sensor>("wrong_kind");
  ASSERT_NE(sensor, nullptr);
  EXPECT_EQ(sensor->spec().features.dim(), 2);
}

TEST(PluginLoader, RealPluginsRequestedAsAnotherKindAreKindErrors) {
  const PluginLoader loader = testLoader();
  EXPECT_THROW(loader.create<Policy>("sector3"), PluginKindError);
  EXPECT_THROW(loader.create<Sensor>("grid_env"), PluginKindError);
  EXPECT_THROW(loader.create<Environment>("double_bp_q"), PluginKindError);
  EXPECT_THROW(loader.create<Policy>("replay_uniform"), PluginKindError);
  EXPECT_THROW(loader.create<ReplayBuffer>("ego_patch"), PluginKindError);
  EXPECT_THROW(loader.create<Sensor>("heading_one_hot"), PluginKindError);  // a feature_augmenter
}

TEST(PluginLoader, AKindOfNoInterfaceIsRefusedNamingQplansKinds) {
  // kPluginKinds is the list: a descriptor declaring anything else never loads.
  const PluginLoader loader = testLoader();
  const std::string msg =
      messageOf<PluginKindError>([&] { loader.create<Sensor>("unknown_kind"); });
  EXPECT_CONTAINS(msg, "qplan_unknown_kind.so");
  EXPECT_CONTAINS(msg, "'teleporter'");
  for (const char* kind : kPluginKinds) EXPECT_CONTAINS(msg, kind);
  bool listed = false;
  for (const auto& failure : loader.scan().failures)
    listed = listed || (failure.path.find("qplan_unknown_kind.so") != std::string::npos &&
                        failure.reason.find("'teleporter'") != std::string::npos);
  EXPECT_TRUE(listed) << "scan() does not list it as not loadable";
}

TEST(PluginLoader, DescriptorKindThatTheClassDoesNotImplementIsKindError) {
  // kind_lie declares "policy" but its object is a Sensor: the dynamic_cast must catch it.
  const PluginLoader loader = testLoader();
  const std::string msg = messageOf<PluginKindError>([&] { loader.create<Policy>("kind_lie"); });
  EXPECT_CONTAINS(msg, "kind_lie");
  EXPECT_CONTAINS(msg, "does not implement");
}

TEST(PluginLoader, OtherAbiIsPluginAbiErrorWithBothNumbers) {
  const PluginLoader loader = testLoader();
  const std::string msg = messageOf<PluginAbiError>([&] { loader.create<Sensor>("bad_abi"); });
  EXPECT_CONTAINS(msg, "999");
  EXPECT_CONTAINS(msg, "ABI " + std::to_string(kPluginAbiVersion));
  EXPECT_CONTAINS(msg, "rebuild");
  EXPECT_CONTAINS(msg, "qplan_bad_abi.so");
}

TEST(PluginLoader, MissingEntryPointIsPluginSymbolError) {
  const PluginLoader loader = testLoader();
  const std::string msg = messageOf<PluginSymbolError>([&] { loader.create<Sensor>("no_symbol"); });
  EXPECT_CONTAINS(msg, "qplan_plugin_descriptor");
  EXPECT_CONTAINS(msg, "qplan_no_symbol.so");
}

TEST(PluginLoader, NullDescriptorIsPluginSymbolError) {
  const PluginLoader loader = testLoader();
  const std::string msg =
      messageOf<PluginSymbolError>([&] { loader.create<Sensor>("null_descriptor"); });
  EXPECT_CONTAINS(msg, "qplan_null_descriptor.so");
}

TEST(PluginLoader, FileThatIsNotASharedObjectIsPluginErrorNamingIt) {
  const PluginLoader loader = testLoader();
  const std::string msg = messageOf<PluginError>([&] { loader.create<Sensor>("not_elf"); });
  EXPECT_CONTAINS(msg, "qplan_not_elf.so");
}

TEST(PluginLoader, MisnamedPluginIsRejectedNamingBothNames) {
  const PluginLoader loader = testLoader();
  const std::string msg = messageOf<PluginSymbolError>([&] { loader.create<Sensor>("misnamed"); });
  EXPECT_CONTAINS(msg, "misnamed");
  EXPECT_CONTAINS(msg, "something_else");
  EXPECT_CONTAINS(msg, "rename it qplan_something_else.so");
  // Nor can it be reached under the name it declares: files are found by
  // name, and the lookup says which file declares it under another file name.
  const std::string missing =
      messageOf<PluginNotFoundError>([&] { loader.create<Sensor>("something_else"); });
  EXPECT_CONTAINS(missing, "no plugin named 'something_else'");
  EXPECT_CONTAINS(missing, testPluginFile("misnamed") + " declares the name 'something_else'");
  EXPECT_CONTAINS(missing, "rename it qplan_something_else.so");
  // A name no file declares has no such hint.
  const std::string unknown =
      messageOf<PluginNotFoundError>([&] { loader.create<Sensor>("nobody_declares_this"); });
  EXPECT_EQ(unknown.find("declares the name"), std::string::npos) << unknown;
}

TEST(PluginLoader, ConfigureThatThrowsBecomesPluginConfigureError) {
  const PluginLoader loader = testLoader();
  auto sensor = loader.create<Sensor>("throws_in_configure");
  Params params("test.yaml");
  const std::string msg = messageOf<PluginConfigureError>(
      [&] { configurePlugin("throws_in_configure", params, [&] { sensor->configure(params); }); });
  EXPECT_CONTAINS(msg, "throws_in_configure");
  EXPECT_CONTAINS(msg, "boom");
  EXPECT_CONTAINS(msg, "test.yaml");  // the config location
}

TEST(PluginLoader, ConfigErrorFromConfigurePassesThroughUnwrapped) {
  const PluginLoader loader = testLoader();
  auto sensor = loader.create<Sensor>("throws_in_configure");
  Params params("test.yaml");
  params.set("config_error", true);
  try {
    configurePlugin("throws_in_configure", params, [&] { sensor->configure(params); });
    FAIL() << "expected ConfigError";
  } catch (const PluginError& e) {
    FAIL() << "a ConfigError must not be wrapped: " << e.what();
  } catch (const ConfigError& e) {
    EXPECT_CONTAINS(std::string(e.what()), "requested by the test");
  }
}

TEST(PluginLoader, ConfigurePluginRejectsKeysThePluginDidNotRead) {
  const PluginLoader loader = testLoader();
  auto sensor = loader.create<Sensor>("wrong_kind");  // a working sensor reading `value`
  Params ok("test.yaml");
  ok.set("value", 0.25);
  EXPECT_NO_THROW(configurePlugin("wrong_kind", ok, [&] { sensor->configure(ok); }));

  Params bad("test.yaml");
  bad.set("value", 0.25);
  bad.set("valeu", 0.25);
  const std::string msg = messageOf<ConfigError>(
      [&] { configurePlugin("wrong_kind", bad, [&] { sensor->configure(bad); }); });
  EXPECT_CONTAINS(msg, "valeu");
  EXPECT_CONTAINS(msg, "wrong_kind");
}

TEST(PluginLoader, ListReturnsRealPluginsWithKindVersionAndPath) {
  const auto list = testLoader().list();
  for (const auto& [name, kind] : kRealPlugins) {
    SCOPED_TRACE(name);
    const auto info = findInfo(list, name);
    ASSERT_TRUE(info.has_value());
    EXPECT_EQ(info->kind, kind);
    EXPECT_FALSE(info->version.empty());
    EXPECT_FALSE(info->description.empty());
    EXPECT_EQ(info->abi_version, kPluginAbiVersion);
    EXPECT_EQ(fs::path(info->path), fs::path(kBuildDir) / ("qplan_" + name + ".so"));
  }
  // The loadable test plugin is listed from the test folder.
  const auto wrong_kind = findInfo(list, "wrong_kind");
  ASSERT_TRUE(wrong_kind.has_value());
  EXPECT_EQ(wrong_kind->kind, "sensor");
  EXPECT_EQ(fs::path(wrong_kind->path), fs::path(testPluginFile("wrong_kind")));
}

TEST(PluginLoader, ListSkipsBrokenFiles) {
  const auto list = testLoader().list();
  for (const auto& info : list) {
    EXPECT_NE(info.abi_version, 999u) << info.path;
    for (const char* broken :
         {"qplan_bad_abi.so", "qplan_no_symbol.so", "qplan_not_elf.so", "qplan_null_descriptor.so"})
      EXPECT_NE(fs::path(info.path).filename(), broken);
  }
  EXPECT_FALSE(findInfo(list, "bad_abi"));
  EXPECT_FALSE(findInfo(list, "null_descriptor"));
}

TEST(PluginLoader, ListDoesNotOfferNamesThatCannotBeCreated) {
  // qplan_misnamed.so declares "something_else". list() is what `qplan plugins`
  // prints and what a not-found error offers as "available": every name in it
  // must be one that create() accepts.
  const PluginLoader loader = testLoader();
  for (const auto& info : loader.list()) {
    SCOPED_TRACE(info.name + " at " + info.path);
    EXPECT_EQ(fs::path(info.path).filename().string(), "qplan_" + info.name + ".so");
  }
  EXPECT_FALSE(findInfo(loader.list(), "something_else"));
}

TEST(PluginLoader, ListFirstDirectoryWinsForDuplicateNames) {
  TempDir dir("qplan_test_loader");
  const fs::path copy = dir.path() / "qplan_sector3.so";
  fs::copy_file(fs::path(kBuildDir) / "qplan_sector3.so", copy);
  const auto list = PluginLoader({dir.path().string(), kBuildDir}).list();
  EXPECT_EQ(std::count_if(list.begin(), list.end(),
                          [](const PluginInfo& p) { return p.name == "sector3"; }),
            1);
  const auto info = findInfo(list, "sector3");
  ASSERT_TRUE(info);
  EXPECT_EQ(fs::path(info->path), copy);
}

TEST(PluginLoader, EnvironmentVariableIsSearchedFirst) {
  TempDir dir("qplan_test_loader");
  const fs::path copy = dir.path() / "qplan_sector3.so";
  fs::copy_file(fs::path(kBuildDir) / "qplan_sector3.so", copy);
  const std::string value = dir.path().string() + "::" + kTestDir;  // empty entries are ignored
  ScopedEnv env("QPLAN_PLUGIN_PATH", value.c_str());
  const PluginLoader loader;
  ASSERT_GE(loader.searchPath().size(), 3u);
  EXPECT_EQ(loader.searchPath()[0], dir.path().string());
  EXPECT_EQ(loader.searchPath()[1], kTestDir);
  EXPECT_NE(std::find(loader.searchPath().begin(), loader.searchPath().end(), kBuildDir),
            loader.searchPath().end())
      << "the build tree's plugin folder comes after QPLAN_PLUGIN_PATH";
  // sector3 exists in both the variable's folder and the build tree: the variable wins.
  const auto info = findInfo(loader.list(), "sector3");
  ASSERT_TRUE(info);
  EXPECT_EQ(fs::path(info->path), copy);
  // A plugin only in the variable's folders is found at all.
  EXPECT_NE(loader.create<Sensor>("wrong_kind"), nullptr);
  EXPECT_NE(loader.create<Sensor>("sector3"), nullptr);
  // Real plugins still come from the build tree.
  EXPECT_NE(loader.create<Environment>("grid_env"), nullptr);
}

TEST(PluginLoader, DefaultSearchPathWithoutVariableIsBuildTreeThenInstall) {
  ScopedEnv env("QPLAN_PLUGIN_PATH", nullptr);
  const PluginLoader loader;
  ASSERT_FALSE(loader.searchPath().empty());
  EXPECT_EQ(loader.searchPath()[0], kBuildDir);
  EXPECT_NE(loader.create<Sensor>("sector3"), nullptr);
  EXPECT_THROW(loader.create<Sensor>("wrong_kind"), PluginNotFoundError);
}

TEST(PluginLoader, CurrentDirectoryIsNotSearchedImplicitly) {
  ScopedEnv env("QPLAN_PLUGIN_PATH", nullptr);
  ScopedCwd cwd(kTestDir);
  ASSERT_TRUE(fs::is_regular_file("qplan_wrong_kind.so"));
  const PluginLoader empty(std::vector<std::string>{});
  EXPECT_THROW(empty.create<Sensor>("wrong_kind"), PluginNotFoundError);
  EXPECT_TRUE(empty.list().empty());
  const PluginLoader by_default;
  EXPECT_THROW(by_default.create<Sensor>("wrong_kind"), PluginNotFoundError);
  EXPECT_FALSE(findInfo(by_default.list(), "wrong_kind"));
}

/// A world with nothing in it, for calling measure().
struct EmptyWorld final : WorldQuery {
  bool occupiedAt(const Eigen::Vector2d&) const override { return false; }
  double resolution() const override { return 1.0; }
};

TEST(PluginLoader, PluginPtrKeepsItsLibraryLoaded) {
  const std::string path = testPluginFile("wrong_kind");
  ASSERT_FALSE(libraryLoaded(path)) << "another test left the library open";
  {
    PluginPtr<Sensor> sensor;
    {
      const PluginLoader loader = testLoader();
      sensor = loader.create<Sensor>("wrong_kind");
    }  // the loader is gone
    ASSERT_TRUE(libraryLoaded(path));
    Params params;
    params.set("value", 0.75);
    sensor->configure(params);  // code from the .so
    const SensorSpec spec = sensor->spec();
    ASSERT_EQ(spec.features.dim(), 2);
    Eigen::VectorXd out(2);
    sensor->measure(EmptyWorld(), Pose2D{}, Eigen::Vector2d(1, 1), out);
    EXPECT_EQ(out(0), 0.75);
    // Moved into a base-class pointer, the object still keeps its library.
    PluginPtr<PluginBase> base = std::move(sensor);
    EXPECT_TRUE(libraryLoaded(path));
    EXPECT_NE(dynamic_cast<Sensor*>(base.get()), nullptr);
  }
  EXPECT_FALSE(libraryLoaded(path)) << "every PluginPtr is gone: the library should be closed";
}

TEST(PluginLoader, ObjectsRecordTheFileTheyCameFromByNameAndByPath) {
  const std::string path = testPluginFile("wrong_kind");
  const PluginLoader loader = testLoader();
  const auto by_name = loader.create<Sensor>("wrong_kind");
  const auto by_path = PluginLoader::createFromFile<Sensor>(path);
  for (const auto* object : {&by_name, &by_path}) {
    const auto info = PluginLoader::provenance(*object);
    ASSERT_TRUE(info.has_value());
    EXPECT_EQ(info->name, "wrong_kind");
    EXPECT_EQ(info->kind, "sensor");
    EXPECT_EQ(fs::canonical(info->path), fs::canonical(path));
    EXPECT_FALSE(info->version.empty());
    EXPECT_EQ(info->interface_hash, kInterfaceHash);
  }
  // Objects made in-process have no file.
  EXPECT_FALSE(PluginLoader::provenance(PluginPtr<Sensor>()).has_value());
}

TEST(PluginLoader, EveryObjectHoldsItsOwnReference) {
  const std::string path = testPluginFile("wrong_kind");
  const PluginLoader loader = testLoader();
  {
    auto b = loader.create<Sensor>("wrong_kind");
    { auto a = loader.create<Sensor>("wrong_kind"); }  // a is gone, b still needs the code
    ASSERT_TRUE(libraryLoaded(path));
    EXPECT_EQ(b->spec().features.dim(), 2);
  }
  EXPECT_FALSE(libraryLoaded(path));
}

// plugin.hpp / docs/plugins.md: "the .so stays loaded until the last object
// created from it is destroyed"; "Moving it moves the library reference".
TEST(PluginLoader, DestroyingTheLastObjectClosesTheLibrary) {
  const std::string path = testPluginFile("wrong_kind");
  const PluginLoader loader = testLoader();
  auto sensor = loader.create<Sensor>("wrong_kind");
  ASSERT_TRUE(libraryLoaded(path));
  sensor.reset();  // the object is destroyed; the (now empty) pointer lives on
  EXPECT_FALSE(libraryLoaded(path)) << "reset() destroyed the last object, yet the library is open";
}

TEST(PluginLoader, ConvertingMoveMovesTheLibraryReference) {
  const std::string path = testPluginFile("wrong_kind");
  const PluginLoader loader = testLoader();
  auto sensor = loader.create<Sensor>("wrong_kind");
  {
    PluginPtr<PluginBase> base = std::move(sensor);
    ASSERT_EQ(sensor, nullptr);
  }  // the only object is gone
  EXPECT_FALSE(libraryLoaded(path))
      << "the moved-from PluginPtr<Sensor> still holds a library reference";
}

TEST(PluginLoader, FailedCreateDoesNotLeaveTheLibraryOpen) {
  const PluginLoader loader = testLoader();
  EXPECT_THROW(loader.create<Policy>("wrong_kind"), PluginKindError);
  EXPECT_FALSE(libraryLoaded(testPluginFile("wrong_kind")));
  EXPECT_THROW(loader.create<Sensor>("bad_abi"), PluginAbiError);
  EXPECT_FALSE(libraryLoaded(testPluginFile("bad_abi")));
}

TEST(PluginLoader, InspectReadsTheDescriptor) {
  const std::string path = (fs::path(kBuildDir) / "qplan_sector3.so").string();
  const PluginInfo info = PluginLoader::inspect(path);
  EXPECT_EQ(info.name, "sector3");
  EXPECT_EQ(info.kind, "sensor");
  EXPECT_EQ(info.version, "1.0.0");
  EXPECT_FALSE(info.description.empty());
  EXPECT_EQ(info.path, path);
  EXPECT_EQ(info.abi_version, kPluginAbiVersion);

  const PluginInfo misnamed = PluginLoader::inspect(testPluginFile("misnamed"));
  EXPECT_EQ(misnamed.name, "something_else");
  EXPECT_EQ(misnamed.kind, "sensor");
  EXPECT_EQ(misnamed.version, "0.0.1");
}

TEST(PluginLoader, InspectReportsEachDefectTyped) {
  EXPECT_THROW(PluginLoader::inspect(testPluginFile("bad_abi")), PluginAbiError);
  EXPECT_THROW(PluginLoader::inspect(testPluginFile("no_symbol")), PluginSymbolError);
  EXPECT_THROW(PluginLoader::inspect(testPluginFile("null_descriptor")), PluginSymbolError);
  EXPECT_THROW(PluginLoader::inspect(testPluginFile("not_elf")), PluginError);
  const std::string missing = kTestDir + "/qplan_does_not_exist.so";
  const std::string msg = messageOf<PluginError>([&] { PluginLoader::inspect(missing); });
  EXPECT_CONTAINS(msg, missing);
}

TEST(PluginLoader, ConcurrentCreateIsSafe) {
  const PluginLoader loader = testLoader();
  std::atomic<int> created{0};
  std::atomic<int> failed{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 25; ++i) {
        try {
          if ((i + t) % 2 == 0) {
            auto s = loader.create<Sensor>("sector3");
            if (s) ++created;
          } else {
            auto p = loader.create<Policy>("double_bp_q");
            if (p) ++created;
          }
          EXPECT_THROW(loader.create<Sensor>("bad_abi"), PluginAbiError);
        } catch (...) {
          ++failed;
        }
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(created.load(), 100);
  EXPECT_EQ(failed.load(), 0);
}

}  // namespace
