// The interface hashes at load time (docs/plugins.md, "Interface hash"): each
// plugin carries the hashes of the boundary headers it really compiled
// against (qplan_plugin_interface_hash), and the loader refuses one whose core
// hash, or grid hash when it links qplan::grid, differs from this qplan's,
// saying which hash, both values and what to do. The test plugins are built
// against copies of single headers put ahead of qplan's (tests/fixtures/plugins/CMakeLists.txt).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "qplan/environment.hpp"
#include "qplan/errors.hpp"
#include "qplan/interface_hash.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/replay_buffer.hpp"
#include "qplan/sensor.hpp"
#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using namespace qplan;

const std::string kTestDir = QPLAN_TEST_PLUGIN_DIR;
const std::string kBuildDir = QPLAN_BUILD_PLUGIN_DIR;

PluginLoader testLoader() {
  return PluginLoader({kTestDir, kBuildDir});
}

std::string refusalOf(const std::string& name) {
  try {
    testLoader().create<Sensor>(name);
  } catch (const PluginAbiError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": expected a PluginAbiError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << name << " was loaded, it should have been refused";
  return {};
}

/// The refusal of plugin `name`, built against a drifted header of library
/// `which` ("grid", "crowd"), names that library's hash, both values and the
/// `header`.
void expectRefusedNamingTheLibraryHash(const std::string& name, const std::string& which,
                                       const std::string& own_hash, const std::string& header) {
  const std::string msg = refusalOf(name);
  EXPECT_CONTAINS(msg, "qplan_" + name + ".so");
  EXPECT_CONTAINS(msg, "other qplan " + which + " interface headers");
  EXPECT_CONTAINS(msg, "its " + which + " interface hash is ");
  EXPECT_CONTAINS(msg, "this qplan's is " + own_hash);
  EXPECT_CONTAINS(msg, header);
  EXPECT_CONTAINS(msg, "rebuild the plugin");
}

/// Plugin `name` has the same drifted header ahead on its include path but
/// does not link the library: it loads, and carries no hash of that library.
void expectLoadsWithoutTheLibraryHash(const std::string& name,
                                      std::string PluginInfo::*library_hash) {
  const auto sensor = testLoader().create<Sensor>(name);
  const auto info = PluginLoader::provenance(sensor);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->interface_hash, kInterfaceHash);
  EXPECT_EQ((*info).*library_hash, "");
}

TEST(InterfaceHash, HashesAreSixteenHexDigits) {
  for (const std::string hash : {kInterfaceHash, kGridInterfaceHash, kCrowdInterfaceHash}) {
    EXPECT_EQ(hash.size(), 16u) << hash;
    EXPECT_EQ(hash.find_first_not_of("0123456789abcdef"), std::string::npos) << hash;
  }
}

TEST(InterfaceHash, PluginsCarryTheGridHashOnlyWhenTheyLinkTheGrid) {
  const PluginInfo grid_env = PluginLoader::inspect(kBuildDir + "/qplan_grid_env.so");
  EXPECT_EQ(grid_env.interface_hash, kInterfaceHash);
  EXPECT_EQ(grid_env.grid_interface_hash, kGridInterfaceHash);
  const PluginInfo replay = PluginLoader::inspect(kBuildDir + "/qplan_replay_uniform.so");
  EXPECT_EQ(replay.interface_hash, kInterfaceHash);
  EXPECT_EQ(replay.grid_interface_hash, "");
  EXPECT_EQ(replay.crowd_interface_hash, "");
}

TEST(InterfaceHash, PluginsCarryTheCrowdHashOnlyWhenTheyLinkTheCrowd) {
  const PluginInfo crowd_env = PluginLoader::inspect(kBuildDir + "/qplan_crowd_env.so");
  EXPECT_EQ(crowd_env.interface_hash, kInterfaceHash);
  EXPECT_EQ(crowd_env.crowd_interface_hash, kCrowdInterfaceHash);
  const PluginInfo grid_env = PluginLoader::inspect(kBuildDir + "/qplan_grid_env.so");
  EXPECT_EQ(grid_env.crowd_interface_hash, "");
}

TEST(InterfaceHash, AMemberAddedToAgentIsRefusedNamingTheCrowdHash) {
  expectRefusedNamingTheLibraryHash("drifted_crowd_headers", "crowd", kCrowdInterfaceHash,
                                    "crowd_world.hpp");
}

TEST(InterfaceHash, CrowdHeadersDoNotMatterToAPluginThatDoesNotLinkTheCrowd) {
  expectLoadsWithoutTheLibraryHash("crowd_drift_without_crowd", &PluginInfo::crowd_interface_hash);
}

TEST(InterfaceHash, CommentsAndBlankLinesInABoundaryHeaderChangeNothing) {
  // Built against a sensor.hpp with comments and blank lines added.
  const auto sensor = testLoader().create<Sensor>("commented_headers");
  const auto info = PluginLoader::provenance(sensor);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->interface_hash, kInterfaceHash);
  EXPECT_EQ(sensor->spec().features.dim(), 2);
}

TEST(InterfaceHash, AMemberAddedToSensorSpecIsRefusedNamingTheCoreHash) {
  const std::string msg = refusalOf("drifted_headers");
  EXPECT_CONTAINS(msg, "qplan_drifted_headers.so");
  EXPECT_CONTAINS(msg, "other qplan core interface headers");
  EXPECT_CONTAINS(msg, "this qplan's is " + std::string(kInterfaceHash));
  EXPECT_CONTAINS(msg, "plugin ABI " + std::to_string(kPluginAbiVersion));
  EXPECT_CONTAINS(msg, "edited copy");
  EXPECT_CONTAINS(msg, "rebuild the plugin");
  const PluginInfo info = PluginLoader::inspect(kTestDir + "/qplan_commented_headers.so");
  EXPECT_CONTAINS(msg, "its core interface hash is ");
  EXPECT_NOT_CONTAINS(msg, "its core interface hash is " + info.interface_hash);
}

TEST(InterfaceHash, AMemberAddedToGridEpisodeIsRefusedNamingTheGridHash) {
  expectRefusedNamingTheLibraryHash("drifted_grid_headers", "grid", kGridInterfaceHash,
                                    "grid_episode.hpp");
}

TEST(InterfaceHash, GridHeadersDoNotMatterToAPluginThatDoesNotLinkTheGrid) {
  // Same edited grid_episode.hpp ahead on its include path, no qplan::grid.
  expectLoadsWithoutTheLibraryHash("grid_drift_without_grid", &PluginInfo::grid_interface_hash);
}

TEST(InterfaceHash, ScanListsARefusedPluginAsNotLoadableWithTheReason) {
  const PluginScan scan = testLoader().scan();
  bool core = false;
  bool grid = false;
  bool crowd = false;
  for (const auto& failure : scan.failures) {
    if (failure.path.find("qplan_drifted_headers.so") != std::string::npos)
      core = failure.reason.find("core interface hash") != std::string::npos;
    if (failure.path.find("qplan_drifted_grid_headers.so") != std::string::npos)
      grid = failure.reason.find("grid interface hash") != std::string::npos;
    if (failure.path.find("qplan_drifted_crowd_headers.so") != std::string::npos)
      crowd = failure.reason.find("crowd interface hash") != std::string::npos;
  }
  EXPECT_TRUE(core);
  EXPECT_TRUE(grid);
  EXPECT_TRUE(crowd);
  for (const auto& info : scan.plugins) {
    EXPECT_NE(info.name, "drifted_headers");
    EXPECT_NE(info.name, "drifted_grid_headers");
    EXPECT_NE(info.name, "drifted_crowd_headers");
  }
}

}  // namespace
