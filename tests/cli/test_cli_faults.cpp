// Issue #10: command-line usage errors exit with one documented code, and a
// write that fails (a full disk, a file-size limit) never leaves a truncated
// file under its final name, in `train`, `eval`, `curriculum` and `bench`.
//
// Write failures are injected with prlimit(1) --fsize: every write past the
// limit fails with EFBIG (qplan ignores SIGXFSZ). For each output file of a
// reference run, a run is limited to one byte less than that file, so that
// every output in turn is the one whose write fails.
#include <zlib.h>

#include <map>
#include <set>

#include "cli_support.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/weights_file.hpp"

namespace {

using namespace qplan_cli_test;
using qplan_test::TempDir;

constexpr int kExitUsage = 64;

TEST(CliUsage, EveryUsageErrorExitsWith64AndSaysWhatIsWrong) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"frobnicate"}, "unknown subcommand 'frobnicate'; the subcommands are: train, eval"},
      {{}, "A subcommand is required"},
      {{"train"}, "config is required"},
      {{"train", kPaperConfig}, "--out is required"},
      {{"train", kPaperConfig, "--out", ""}, "--out: an empty path"},
      {{"train", kPaperConfig, "--out", "x", "--frobnicate"}, "--frobnicate"},
      {{"eval", kPaperConfig, "--weights", "w.qpw", "--episodes", "abc"}, "--episodes"},
      {{"eval", kPaperConfig, "--weights", "w.qpw", "--episodes", "0"}, "--episodes"},
      {{"eval", kPaperConfig, "--weights", ""}, "--weights: an empty path"},
      {{"curriculum", kPaperConfig, "--out", ""}, "--out: an empty path"},
      {{"check-plugin"}, "plugin is required"},
  };
  for (const auto& [args, message] : cases) {
    const RunResult r = runQplan(args);
    EXPECT_EQ(r.exit_code, kExitUsage) << describe(r);
    EXPECT_CONTAINS(r.err, message);
    EXPECT_EQ(r.out, "") << describe(r);
  }
  const RunResult help = runQplan({"train", "--help"});
  EXPECT_EQ(help.exit_code, 0) << describe(help);
  EXPECT_CONTAINS(help.out, "Usage:");
  const RunResult version = runQplan({"--version"});
  EXPECT_EQ(version.exit_code, 0) << describe(version);
}

TEST(CliUsage, AMissingConfigIsAConfigErrorNamingIt) {
  TempDir dir("qplan_cli_usage");
  const std::string missing = dir.file("missing.yaml");
  const RunResult r = runQplan({"train", missing, "--out", dir.file("run"), "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_CONTAINS(r.err, missing + ": cannot open config file: no such file");
  EXPECT_FALSE(fs::exists(dir.file("run")));
}

// ------------------------------------------------------- write failures --

bool endsWithText(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Every regular file under `dir`, relative path → size.
std::map<std::string, std::uintmax_t> filesUnder(const fs::path& dir) {
  std::map<std::string, std::uintmax_t> files;
  if (!fs::exists(dir)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = e.file_size();
  return files;
}

/// Empty when the file at `path` is complete for its kind; else the defect.
std::string defectOf(const std::string& path) {
  const std::string text = readFile(path);
  try {
    if (endsWithText(path, ".qpw")) {
      qplan::readWeightsFile(path);
    } else if (endsWithText(path, ".json")) {
      if (nlohmann::json::parse(text).is_discarded()) return "does not parse";
    } else if (endsWithText(path, ".yaml")) {
      qplan::parseConfig(text, path);
    } else if (endsWithText(path, ".gz")) {
      gzFile gz = gzopen(path.c_str(), "rb");
      if (!gz) return "cannot open as gzip";
      char buffer[1 << 14];
      int n = 0;
      while ((n = gzread(gz, buffer, sizeof buffer)) > 0) {
      }
      int error = Z_OK;
      gzerror(gz, &error);
      const bool at_end = gzeof(gz) != 0;
      gzclose(gz);
      if (n < 0 || error != Z_OK || !at_end) return "a truncated gzip stream";
    } else if (endsWithText(path, ".jsonl")) {
      for (const auto& line : splitLines(text))
        if (nlohmann::json::parse(line).is_discarded()) return "a line does not parse";
    } else if (endsWithText(path, ".csv")) {
      const auto lines = splitLines(text);
      if (lines.empty()) return "no header";
      const auto commas = [](const std::string& l) { return std::count(l.begin(), l.end(), ','); };
      for (const auto& line : lines)
        if (commas(line) != commas(lines[0])) return "a row cut short: " + line;
    } else if (endsWithText(path, ".db")) {
      if (text.rfind("SQLite format 3", 0) != 0) return "not an SQLite database";
    }
  } catch (const std::exception& e) {
    return std::string("does not parse: ") + e.what();
  }
  if (!endsWithText(path, ".qpw") && !endsWithText(path, ".gz") && !endsWithText(path, ".db") &&
      !text.empty() && text.back() != '\n')
    return "does not end with a newline";
  return {};
}

/// Runs `args` (with `{OUT}` replaced by a fresh folder, created first when
/// `create_out`) once without a limit, and then once per output file limited
/// to one byte less than that file, and to half of it.
void expectNoTruncatedOutputs(const std::vector<std::string>& args, bool create_out = false) {
  TempDir dir("qplan_write_faults");
  const auto run = [&](const std::string& out, const std::string& prefix) {
    std::vector<std::string> a = args;
    for (auto& s : a)
      if (const auto at = s.find("{OUT}"); at != std::string::npos) s.replace(at, 5, out);
    if (create_out) fs::create_directories(out);
    return runQplan(a, prefix);
  };
  const std::string reference = dir.file("reference");
  const RunResult ok = run(reference, "");
  ASSERT_EQ(ok.exit_code, 0) << describe(ok);
  const auto reference_files = filesUnder(reference);
  ASSERT_FALSE(reference_files.empty());
  std::set<std::uintmax_t> limits = {0, 1};
  for (const auto& [name, size] : reference_files) {
    EXPECT_EQ(defectOf(reference + "/" + name), "") << name;
    if (size > 0) limits.insert({size - 1, size / 2});
  }
  for (const std::uintmax_t limit : limits) {
    const std::string out = dir.file("limit_" + std::to_string(limit));
    const RunResult r = run(out, "prlimit --fsize=" + std::to_string(limit));
    SCOPED_TRACE("file-size limit " + std::to_string(limit) + " bytes: " + r.command);
    // A failed write is an error exit, never a signal (SIGXFSZ) or a crash.
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << describe(r);
    for (const auto& [name, size] : filesUnder(out)) {
      EXPECT_EQ(name.find(".partial"), std::string::npos) << name << " was left behind";
      EXPECT_EQ(name.find(".tmp"), std::string::npos) << name << " was left behind";
      if (name.find(".partial") == std::string::npos) {
        EXPECT_EQ(defectOf(out + "/" + name), "") << name << " (" << size << " bytes)";
      }
    }
  }
}

std::vector<std::string> tinyTrainingOverrides() {
  return {"--set", "training.episodes=30",     "--set", "training.start_step=200",
          "--set", "training.batch_size=32",   "--set", "training.learn_step=10",
          "--set", "training.eval_episodes=5", "--set", "training.test_episodes=20"};
}

/// prlimit --fsize under ThreadSanitizer: the process is killed by SIGXFSZ
/// (exit 153) although qplan ignores that signal, so these tests run in the
/// release and asan builds only (docs/reliability.md, "Sanitizer presets").
class WriteFaults : public ::testing::Test {
 protected:
  void SetUp() override {
#if defined(__SANITIZE_THREAD__)
    GTEST_SKIP() << "prlimit --fsize kills a ThreadSanitizer build with SIGXFSZ";
#endif
  }
};

TEST_F(WriteFaults, TrainNeverLeavesATruncatedFile) {
  std::vector<std::string> args = {"train", kPaperConfig, "--out", "{OUT}", "--quiet"};
  for (const auto& a : tinyTrainingOverrides()) args.push_back(a);
  expectNoTruncatedOutputs(args);
}

TEST_F(WriteFaults, EvalNeverLeavesATruncatedDump) {
  TempDir dir("qplan_write_faults_eval");
  const std::string trained = dir.file("trained");
  std::vector<std::string> train = {"train", kPaperConfig, "--out", trained, "--quiet"};
  for (const auto& a : tinyTrainingOverrides()) train.push_back(a);
  const RunResult r = runQplan(train);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  for (const char* dump : {"{OUT}/episodes.jsonl", "{OUT}/episodes.jsonl.gz"})
    expectNoTruncatedOutputs({"eval", kPaperConfig, "--weights", trained + "/weights.qpw",
                              "--episodes", "40", "--json", "--dump-episodes", dump},
                             /*create_out=*/true);
}

TEST_F(WriteFaults, CurriculumNeverLeavesATruncatedFile) {
  std::vector<std::string> args = {
      "curriculum",  std::string(QPLAN_SOURCE_DIR) + "/configs/paper/curriculum.yaml",
      "--out",       "{OUT}",
      "--stage",     "sparse",
      "--algorithm", "double_bp_q",
      "--no-report", "--quiet"};
  for (const auto& a : tinyTrainingOverrides()) args.push_back(a);
  expectNoTruncatedOutputs(args);
}

#ifdef QPLAN_TEST_BENCH
TEST_F(WriteFaults, BenchNeverLeavesATruncatedFile) {
  TempDir dir("qplan_write_faults_bench");
  const std::string src = QPLAN_SOURCE_DIR;
  const std::string stage = src + "/docs/results/curriculum/qplan/double_bp_q/dense/";
  const std::string maps = src + "/tests/data/real_maps/movingai/";
  const std::string config = dir.file("bench.yaml");
  writeFile(config, "time_limit: 0.5\ntask_sets:\n  room:\n    map: " + maps +
                        "room-32-32-4.map\n    scenario: " + maps +
                        "room-32-32-4-random-1.scen\n    rows: 3\nplanners:\n"
                        "  GridAStar: {type: grid_astar}\n  BPQ:\n    type: policy\n"
                        "    config: " +
                        stage + "config.yaml\n    weights: " + stage + "weights.qpw\n");
  expectNoTruncatedOutputs({"bench", config, "--out", "{OUT}", "--quiet"});
}
#endif

}  // namespace
