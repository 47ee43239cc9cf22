// Issue #10, inputs through the `qplan` command: special files and
// directories as weights or base, weights with a valid checksum but NaN or inf
// parameters, defective rules tables (data-file errors, exit 4), and a broken
// plugin first on QPLAN_PLUGIN_PATH (docs/reliability.md, "Inputs").
#include <sys/stat.h>

#include <cmath>
#include <limits>

#include "cli_support.hpp"
#include "qplan/weights_file.hpp"

namespace qplan_cli_test {
namespace {

TEST_F(Cli, SpecialFilesAndFoldersAsWeightsAreRefusedWithTheirPath) {
  const std::string fifo = dir_.file("weights.fifo");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string folder = dir_.file("weights_folder");
  fs::create_directories(folder);
  for (const auto& [weights, found] : std::vector<std::pair<std::string, std::string>>{
           {fifo, "a FIFO"}, {"/dev/zero", "a device"}, {folder, "a directory"}}) {
    SCOPED_TRACE(weights);
    const RunResult r =
        runQplan({"eval", config_, "--weights", weights, "--episodes", "2", "--json"});
    EXPECT_EQ(r.exit_code, 4) << describe(r);
    EXPECT_CONTAINS(r.err, weights + ": not a regular file (found " + found + ")");
    EXPECT_CONTAINS(r.err, "weights file");
    EXPECT_EQ(r.out, "");
    // The same file as training's init_weights.
    expectTrainFails(config_, {weights + ": not a regular file"},
                     {"--set", "init_weights=" + weights});
  }
}

TEST_F(Cli, AFolderAsBaseNamesTheBaseKey) {
  fs::create_directories(dir_.file("base_folder"));
  const std::string config = writeConfig("with_base.yaml", "seed: 1\nbase: base_folder\n");
  const RunResult r = expectTrainFails(
      config, {config + ":2:", "base:", dir_.file("base_folder") + ": not a regular file",
               "found a directory"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
}

// A checksum guards against corruption, not against a file that holds NaN:
// eval must refuse it (exit 6), naming the file and the parameter.
TEST_F(Cli, WeightsWithAValidChecksumAndNonFiniteParametersAreRefused) {
  const qplan::WeightsFile good = qplan::readWeightsFile(trainedWeights());
  ASSERT_GT(good.values.size(), 10u);
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE(bad);
    qplan::WeightsFile file = good;
    file.values[7] = bad;
    const std::string path = dir_.file("nonfinite.qpw");
    qplan::writeWeightsFile(path, file);
    const RunResult r = runQplan({"eval", config_, "--weights", path, "--episodes", "2"});
    EXPECT_EQ(r.exit_code, 6) << describe(r);
    EXPECT_CONTAINS(r.err, path + ": parameter 7");
    EXPECT_EQ(r.out, "");
    expectTrainFails(config_, {path + ": parameter 7"}, {"--set", "init_weights=" + path});
  }
}

// Issue #10: rules-table defects exited 2; they are data-file errors.
TEST_F(Cli, RulesTableDefectsExitFourWithFileAndLine) {
  const std::string rules = dir_.file("rules.csv");
  writeFile(rules, "D_UL,D_U,D_UR,a1,a2,a3\n0,0,0,1,1,1\n0,1,0,1,0,7\n");
  const RunResult r = expectTrainFails(
      config_, {rules + ":3: action marks are 0 or 1", "environment.rules_file"},
      {"--set", "environment.mask=table1", "--set", "environment.rules_file=" + rules});
  EXPECT_EQ(r.exit_code, 4) << describe(r);
  const std::string fifo = dir_.file("rules.fifo");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& special : {fifo, std::string("/dev/zero")}) {
    const RunResult s = expectTrainFails(
        config_, {special + ": not a regular file"},
        {"--set", "environment.mask=table1", "--set", "environment.rules_file=" + special});
    EXPECT_EQ(s.exit_code, 4) << describe(s);
  }
  // A path to nothing stays a config error: the key is wrong, not a file.
  const RunResult missing = expectTrainFails(
      config_, {"environment.rules_file", dir_.file("none.csv") + ": no such file"},
      {"--set", "environment.mask=table1", "--set",
       "environment.rules_file=" + dir_.file("none.csv")});
  EXPECT_EQ(missing.exit_code, 2) << describe(missing);
}

// Issue #10: `plugins` listed a good build-tree grid_env while `train` loaded
// a broken one first on QPLAN_PLUGIN_PATH. Both now agree: the first file of
// a name on the path wins, a broken one is listed as such, and train fails
// naming it instead of falling back to another.
TEST_F(Cli, ABrokenPluginFirstOnThePathIsListedAndRefusedByTrain) {
  const std::string shadow = dir_.file("shadow");
  fs::create_directories(shadow);
  const std::string broken = shadow + "/qplan_grid_env.so";
  writeFile(broken, "not a shared object\n");
  const std::string env = "QPLAN_PLUGIN_PATH=" + shellQuote(shadow);
  const RunResult list = runQplan({"plugins"}, env);
  EXPECT_EQ(list.exit_code, 0) << describe(list);
  const auto broken_at = list.out.find("not loadable:");
  ASSERT_NE(broken_at, std::string::npos) << describe(list);
  EXPECT_CONTAINS(list.out.substr(broken_at), broken);
  // The table names no grid_env file: the name resolves to the broken one, and
  // the build tree's file is listed as shadowed by it.
  const auto shadowed_at = list.out.find("shadowed (never loaded by name");
  ASSERT_NE(shadowed_at, std::string::npos) << describe(list);
  EXPECT_NOT_CONTAINS(list.out.substr(0, shadowed_at), "grid_env");
  EXPECT_CONTAINS(list.out.substr(shadowed_at, broken_at - shadowed_at),
                  "qplan_grid_env.so (shadowed by " + broken + ")");
  const RunResult train = expectTrainFails(config_, {broken}, {}, env);
  EXPECT_EQ(train.exit_code, 3) << describe(train);
}

}  // namespace
}  // namespace qplan_cli_test
