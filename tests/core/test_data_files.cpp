// qplan/data_files.hpp: plugins and data relative to the loaded libqplan_core,
// in the build tree exactly as in an installed prefix.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "qplan/data_files.hpp"
#include "qplan/errors.hpp"

namespace fs = std::filesystem;
using namespace qplan;

TEST(DataFiles, CoreLibraryDirectoryHoldsLibqplanCore) {
  const fs::path dir = coreLibraryDirectory();
  EXPECT_TRUE(dir.is_absolute()) << dir;
  EXPECT_EQ(dir, fs::path(QPLAN_BUILD_PLUGIN_DIR).parent_path().parent_path());
  bool found = false;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename().string().rfind("libqplan_core.so", 0) == 0) found = true;
  EXPECT_TRUE(found) << "no libqplan_core.so* in " << dir;
}

TEST(DataFiles, PluginDirectoryIsTheBuildTreesPluginFolder) {
  EXPECT_EQ(pluginDirectory(), QPLAN_BUILD_PLUGIN_DIR);
}

TEST(DataFiles, DataDirectoryIsShareQplanBesideLib) {
  EXPECT_EQ(fs::path(dataDirectory()),
            (fs::path(coreLibraryDirectory()) / ".." / "share" / "qplan").lexically_normal());
  EXPECT_EQ(dataSearchPath().front(), dataDirectory());
}

TEST(DataFiles, FindsTheBuildsCopiesOfTheDataFiles) {
  for (const char* relative :
       {"rules/table1.csv", "report/make_report.py", "report/sweep_report.py", "slurm/sweep.sbatch",
        "slurm/merge.sbatch"}) {
    const std::string path = findDataFile(relative);
    EXPECT_EQ(fs::path(path), fs::path(dataDirectory()) / relative);
    EXPECT_EQ(tryFindDataFile(relative), path);
  }
  // A copy of the source tree's file (the same size).
  EXPECT_EQ(fs::file_size(findDataFile("rules/table1.csv")),
            fs::file_size(fs::path(QPLAN_SOURCE_DIR) / "configs/rules/table1.csv"));
}

TEST(DataFiles, MissingFileNamesItAndEveryFolderSearched) {
  EXPECT_EQ(tryFindDataFile("rules/no_such_table.csv"), "");
  try {
    findDataFile("rules/no_such_table.csv");
    FAIL() << "findDataFile did not throw";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rules/no_such_table.csv"), std::string::npos) << what;
    for (const auto& dir : dataSearchPath()) EXPECT_NE(what.find(dir), std::string::npos) << what;
  }
}
