// The `qplan` command as a user runs it: real binary, real plugins, configs
// in a temporary folder (configs/paper/empty.yaml with a tiny budget).
// Plugin listing, loading and checking: test_cli_plugins.cpp.
#include <sys/stat.h>

#include <map>

#include "cli_support.hpp"

namespace {

using namespace qplan_cli_test;
namespace fs = std::filesystem;
using qplan_test::readFile;
using qplan_test::TempDir;
using qplan_test::writeFile;

TEST_F(Cli, TrainWritesWeightsConfigMetricsAndSummary) {
  const std::string out = dir_.file("run");
  const RunResult r = runQplan({"train", config_, "--out", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  for (const char* f : {"weights.qpw", "config.yaml", "metrics.csv", "summary.json"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << f;
  EXPECT_TRUE(noPartialFilesIn(out));
  EXPECT_CONTAINS(r.out, out + "/weights.qpw");

  const auto rows = readCsv(readFile(out + "/metrics.csv"));
  ASSERT_GE(rows.size(), 2u) << "a header and at least one round";
  EXPECT_EQ(rows[0], (std::vector<std::string>{"round", "learn_calls", "env_steps", "episodes",
                                               "exploitation_rate", "eval_success_rate",
                                               "mean_loss", "wall_seconds"}));
  long previous_calls = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 8u) << "row " << i;
    EXPECT_EQ(std::stol(rows[i][0]), static_cast<long>(i)) << "rounds count from 1";
    const long calls = std::stol(rows[i][1]);
    EXPECT_EQ(calls, previous_calls + 10) << "learn_step 10 calls per round";
    previous_calls = calls;
    EXPECT_GE(std::stod(rows[i][4]), 0.0);
    EXPECT_LE(std::stod(rows[i][4]), 1.0);
    EXPECT_GE(std::stod(rows[i][5]), 0.0);
    EXPECT_LE(std::stod(rows[i][5]), 1.0);
    EXPECT_TRUE(std::isfinite(std::stod(rows[i][6])));
  }

  const auto summary = nlohmann::json::parse(readFile(out + "/summary.json"));
  EXPECT_EQ(summary.at("seed"), 1);
  EXPECT_EQ(summary.at("rounds").get<std::size_t>(), rows.size() - 1);
  const long best_round = summary.at("best_round").get<long>();
  EXPECT_TRUE(best_round == -1 || (best_round >= 1 && best_round < static_cast<long>(rows.size())))
      << best_round;
  EXPECT_EQ(summary.at("test").at("episodes"), 20);
  EXPECT_EQ(summary.at("test_seed"), 0);

  // The config as used names the plugins and carries the defaults filled in.
  const std::string used = readFile(out + "/config.yaml");
  for (const char* s : {"grid_env", "sector3", "double_bp_q", "replay:", "learn_calls_per_round"})
    EXPECT_CONTAINS(used, s);
  // ... under the self-explaining names, not the paper's aliases the config used.
  for (const char* paper_name :
       {"learn_step", "start_step", "replace_size", " epsilon:", " increment:"})
    EXPECT_EQ(used.find(paper_name), std::string::npos) << paper_name << " in\n" << used;
}

TEST_F(Cli, SummaryLearnCallsCountTheWholeRun) {
  // summary.json puts learn_calls beside rounds and env_steps: the run's
  // totals. With keep_best the kept weights may come from an earlier round,
  // but the run still made every learning call that metrics.csv shows.
  trainInto(dir_.file("run"));
  const auto rows = readCsv(readFile(dir_.file("run/metrics.csv")));
  ASSERT_GE(rows.size(), 2u);
  const long last_row_calls = std::stol(rows.back()[1]);
  const auto summary = nlohmann::json::parse(readFile(dir_.file("run/summary.json")));
  const long calls = summary.at("learn_calls").get<long>();
  // Calls after the last full round are counted but make no row (learn_step 10).
  EXPECT_GE(calls, last_row_calls) << "summary.json: " << summary.dump();
  EXPECT_LT(calls, last_row_calls + 10) << "summary.json: " << summary.dump();
}

TEST_F(Cli, TrainTwiceWithTheSameSeedIsByteIdentical) {
  trainInto(dir_.file("a"));
  trainInto(dir_.file("b"));
  EXPECT_EQ(readFile(dir_.file("a/weights.qpw")), readFile(dir_.file("b/weights.qpw")));
  EXPECT_EQ(withoutWallSeconds(readFile(dir_.file("a/metrics.csv"))),
            withoutWallSeconds(readFile(dir_.file("b/metrics.csv"))));
  EXPECT_EQ(readFile(dir_.file("a/config.yaml")), readFile(dir_.file("b/config.yaml")));
  // ... and another seed trains something else.
  trainInto(dir_.file("c"), "", {"--set", "seed=2"});
  EXPECT_NE(readFile(dir_.file("a/weights.qpw")), readFile(dir_.file("c/weights.qpw")));
}

TEST_F(Cli, PaperNamesAndQplanNamesTrainBitIdentically) {
  // configs/paper/ keeps the paper's names (replace_size, epsilon, start_step,
  // learn_step); the same config under qplan's names trains the same run.
  std::string qplan_names =
      replaceLine(config_text_, "  replace_size:", "  target_update_period: 20");
  qplan_names =
      replaceLine(qplan_names, "  epsilon:",
                  "  greedy_probability: {start: 0.0, end: 0.95, increment_per_learn_call: 0.001}");
  qplan_names = replaceLine(qplan_names, "  start_step:", "  roaming_steps: 200");
  qplan_names = replaceLine(qplan_names, "  learn_step:", "  learn_calls_per_round: 10");
  trainInto(dir_.file("paper"));
  trainInto(dir_.file("qplan"), writeConfig("qplan_names.yaml", qplan_names));
  EXPECT_EQ(readFile(dir_.file("paper/weights.qpw")), readFile(dir_.file("qplan/weights.qpw")));
  EXPECT_EQ(withoutWallSeconds(readFile(dir_.file("paper/metrics.csv"))),
            withoutWallSeconds(readFile(dir_.file("qplan/metrics.csv"))));
  // Both configs as used spell every key the same way.
  EXPECT_EQ(readFile(dir_.file("paper/config.yaml")), readFile(dir_.file("qplan/config.yaml")));
}

TEST_F(Cli, OverridesWorkUnderEitherName) {
  // --set with the paper's name over a config with qplan's name, and back.
  const std::string qplan_names =
      writeConfig("qplan_names.yaml",
                  replaceLine(config_text_, "  learn_step:", "  learn_calls_per_round: 10"));
  trainInto(dir_.file("alias_over_canonical"), qplan_names, {"--set", "training.learn_step=7"});
  trainInto(dir_.file("canonical_over_alias"), "", {"--set", "training.learn_calls_per_round=7"});
  const auto rows = readCsv(readFile(dir_.file("alias_over_canonical/metrics.csv")));
  ASSERT_GE(rows.size(), 2u);
  EXPECT_EQ(rows[1][1], "7") << "the first round ends after 7 learning calls";
  EXPECT_EQ(readFile(dir_.file("alias_over_canonical/weights.qpw")),
            readFile(dir_.file("canonical_over_alias/weights.qpw")));
  EXPECT_EQ(withoutWallSeconds(readFile(dir_.file("alias_over_canonical/metrics.csv"))),
            withoutWallSeconds(readFile(dir_.file("canonical_over_alias/metrics.csv"))));
}

TEST_F(Cli, APaperNameBesideItsQplanNameIsRejectedWithBothLines) {
  const std::string text =
      insertAfter(config_text_, "  learn_step:", "  learn_calls_per_round: 10");
  const std::string both = writeConfig("both.yaml", text);
  const RunResult r = expectTrainFails(
      both, {both + ":" + std::to_string(lineOf(text, "  learn_step:")), "training.learn_step",
             both + ":" + std::to_string(lineOf(text, "  learn_calls_per_round:")),
             "training.learn_calls_per_round"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(Cli, TheConfigAsUsedReproducesTheRun) {
  trainInto(dir_.file("first"));
  // config.yaml is itself a complete config: training from it gives the same weights.
  trainInto(dir_.file("second"), dir_.file("first/config.yaml"));
  EXPECT_EQ(readFile(dir_.file("first/weights.qpw")), readFile(dir_.file("second/weights.qpw")));
  EXPECT_EQ(readFile(dir_.file("first/config.yaml")), readFile(dir_.file("second/config.yaml")));
}

// ---- qplan eval ---------------------------------------------------------------

TEST_F(Cli, EvalJsonHasTheDocumentedKeysAndConsistentNumbers) {
  const nlohmann::json j = evalJson();
  ASSERT_TRUE(j.is_object());
  for (const char* key :
       {"episodes", "success_rate", "success_ci95", "collision_rate", "truncation_rate",
        "deadlock_rate", "path_length_mean", "path_ratio_mean", "wall_seconds"})
    EXPECT_TRUE(j.contains(key)) << key << " missing in " << j.dump();
  if (::testing::Test::HasFailure()) return;
  EXPECT_EQ(j["episodes"], 20);
  ASSERT_TRUE(j["success_ci95"].is_array());
  ASSERT_EQ(j["success_ci95"].size(), 2u);
  ASSERT_TRUE(j["success_ci95"][0].is_number() && j["success_ci95"][1].is_number());
  const double rate = j["success_rate"];
  const double lo = j["success_ci95"][0], hi = j["success_ci95"][1];
  EXPECT_LE(0.0, lo);
  EXPECT_LE(lo, rate);
  EXPECT_LE(rate, hi);
  EXPECT_LE(hi, 1.0);
  const double total = rate + j["collision_rate"].get<double>() +
                       j["truncation_rate"].get<double>() + j["deadlock_rate"].get<double>();
  EXPECT_NEAR(total, 1.0, 1e-12) << "every episode ends in exactly one way: " << j.dump();
  for (const char* key : {"success_rate", "collision_rate", "truncation_rate", "deadlock_rate"}) {
    const double v = j[key];
    EXPECT_DOUBLE_EQ(v * 20, std::round(v * 20)) << key << " is not a count out of 20";
  }
  if (rate > 0) {
    EXPECT_GE(j["path_ratio_mean"].get<double>(), 1.0 - 1e-12);
  }
  EXPECT_GE(j["wall_seconds"].get<double>(), 0.0);
}

TEST_F(Cli, EvalIsDeterministicApartFromWallSeconds) {
  nlohmann::json a = evalJson();
  nlohmann::json b = evalJson();
  ASSERT_TRUE(a.contains("wall_seconds") && b.contains("wall_seconds"));
  a.erase("wall_seconds");
  b.erase("wall_seconds");
  EXPECT_EQ(a.dump(), b.dump());
}

TEST_F(Cli, EvalDumpsOneReplayableLinePerEpisode) {
  const std::string dump_a = dir_.file("a.jsonl"), dump_b = dir_.file("b.jsonl");
  const nlohmann::json report = evalJson({"--dump-episodes", dump_a});
  evalJson({"--dump-episodes", dump_b});
  ASSERT_TRUE(fs::is_regular_file(dump_a));
  EXPECT_FALSE(fs::exists(dump_a + ".partial"));
  const std::string text = readFile(dump_a);
  EXPECT_EQ(text, readFile(dump_b)) << "same seed, same episodes";
  const auto lines = splitLines(text);
  ASSERT_EQ(lines.size(), 20u);
  int successes = 0;
  for (const auto& line : lines) {
    const auto e = nlohmann::json::parse(line);
    for (const char* key :
         {"map", "corner_cutting", "start", "goal", "actions", "poses", "outcome"})
      ASSERT_TRUE(e.contains(key)) << key << " missing: " << line;
    EXPECT_EQ(e["poses"].size(), e["actions"].size() + 1);
    EXPECT_EQ(e["poses"][0], e["start"]);
    successes += e["outcome"] == "success";
  }
  EXPECT_DOUBLE_EQ(report["success_rate"].get<double>(), successes / 20.0);
  // Another test seed is another set of tasks.
  const std::string dump_c = dir_.file("c.jsonl");
  evalJson({"--dump-episodes", dump_c}, "4");
  EXPECT_NE(readFile(dump_c), text);
}

// ---- errors: non-zero exit, a message naming the file and the problem, no debris

TEST_F(Cli, DivergingTrainingStopsWithTheLoss) {
  const std::string out = dir_.file("diverged");
  const RunResult r = runQplan({"train", config_, "--out", out, "--quiet", "--set",
                                "environment.reward.r_target=1e300", "--set", "policy.lr=10"});
  EXPECT_EQ(r.exit_code, 6) << describe(r);
  for (const char* needle : {"non-finite", "double_bp_q", "learning call", "diverged"})
    EXPECT_CONTAINS(r.err, needle) << describe(r);
  EXPECT_FALSE(fs::exists(fs::path(out) / "summary.json"));
}

// Issue #10: a rules table that allows no action in any state used to make
// `qplan train` spin for ever (roaming never advanced), or, with no roaming,
// exit 0 after 0 steps.
TEST_F(Cli, MasksThatAllowNoActionStopTrainingWithAConfigError) {
  std::string table = "D_UL,D_U,D_UR,a1,a2,a3\n";
  for (int l = 0; l <= 3; ++l)
    for (int f = 0; f <= 3; ++f)
      for (int r = 0; r <= 3; ++r)
        table += std::to_string(l) + "," + std::to_string(f) + "," + std::to_string(r) + ",0,0,0\n";
  const std::string rules = dir_.file("nothing_allowed.csv");
  writeFile(rules, table);
  for (const char* roaming : {"200", "0"}) {
    const std::string out = dir_.file(std::string("blocked_") + roaming);
    const RunResult r =
        runQplan({"train", config_, "--out", out, "--quiet", "--set", "environment.mask=table1",
                  "--set", "environment.rules_file=" + rules, "--set",
                  std::string("training.start_step=") + roaming});
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_CONTAINS(r.err, "environment.mask: no legal action") << describe(r);
    EXPECT_FALSE(fs::exists(out)) << "a config error wrote output: " << describe(r);
  }
}

// Issue #10: a FIFO given as config (or as its base) blocked for ever, and
// /dev/zero was read until memory ran out.
TEST_F(Cli, SpecialFilesAsConfigOrBaseAreRefusedWithTheirPath) {
  const std::string fifo = dir_.file("config.fifo");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const RunResult direct = runQplan({"train", fifo, "--out", dir_.file("fifo_run"), "--quiet"});
  EXPECT_EQ(direct.exit_code, 2) << describe(direct);
  EXPECT_CONTAINS(direct.err, fifo + ": not a regular file") << describe(direct);
  const std::string with_base = writeConfig("with_base.yaml", "base: config.fifo\nseed: 1\n");
  const RunResult base = runQplan({"train", with_base, "--out", dir_.file("base_run"), "--quiet"});
  EXPECT_EQ(base.exit_code, 2) << describe(base);
  EXPECT_CONTAINS(base.err, fifo + ": not a regular file") << describe(base);
  const RunResult zero =
      runQplan({"eval", "/dev/zero", "--weights", "w.qpw", "--episodes", "1", "--json"});
  EXPECT_EQ(zero.exit_code, 2) << describe(zero);
  EXPECT_CONTAINS(zero.err, "/dev/zero: not a regular file") << describe(zero);
}

TEST_F(Cli, MissingRequiredKeyNamesTheSection) {
  const std::string bad =
      writeConfig("no_env_plugin.yaml", replaceLine(config_text_, "  plugin: grid_env", {}));
  const RunResult r = expectTrainFails(bad, {bad, "environment", "plugin", "missing"});
  EXPECT_EQ(r.exit_code, 2) << "config errors exit with 2";
}

TEST_F(Cli, WronglyTypedValueNamesFileLineAndExpectation) {
  const std::string text = replaceLine(config_text_, "  lr:", "  lr: \"abc\"");
  const std::string bad = writeConfig("bad_lr.yaml", text);
  const RunResult r = expectTrainFails(
      bad, {bad + ":" + std::to_string(lineOf(text, "  lr:")), "policy.lr", "expected a number"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(Cli, UnknownKeyIsRejectedWithItsLine) {
  const std::string text = insertAfter(config_text_, "  lr:", "  lrr: 0.001");
  const std::string bad = writeConfig("unknown_key.yaml", text);
  const RunResult r = expectTrainFails(
      bad, {bad + ":" + std::to_string(lineOf(text, "  lrr:")), "policy.lrr", "unknown key"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(Cli, UnknownTopLevelAndTrainingKeysAreRejected) {
  const std::string top = writeConfig("top.yaml", "sed: 4\n" + config_text_);
  expectTrainFails(top, {top, "sed", "unknown key"});
  const std::string training =
      writeConfig("training.yaml", insertAfter(config_text_, "  learn_step:", "  learn_stp: 3"));
  expectTrainFails(training, {training, "training.learn_stp", "unknown key"});
}

TEST_F(Cli, BadOverrideIsAConfigError) {
  const RunResult r =
      expectTrainFails(config_, {"policy.lr", "expected a number"}, {"--set", "policy.lr=abc"});
  EXPECT_EQ(r.exit_code, 2);
  const RunResult range =
      expectTrainFails(config_, {"environment.width"}, {"--set", "environment.width=1"});
  EXPECT_EQ(range.exit_code, 2);
}

TEST_F(Cli, NonexistentConfigIsNamed) {
  const std::string missing = dir_.file("does_not_exist.yaml");
  expectTrainFails(missing, {missing});
  const RunResult r = runQplan({"eval", missing, "--weights", dir_.file("w.qpw")});
  EXPECT_NE(r.exit_code, 0) << describe(r);
  EXPECT_CONTAINS(r.err, missing);
}

TEST_F(Cli, MalformedYamlNamesFileAndLine) {
  const std::string bad = writeConfig("broken.yaml", config_text_ + "policy: [unclosed\n");
  expectTrainFails(bad, {bad});
}

TEST_F(Cli, CorruptWeightsAreNamedAndNoDumpIsLeft) {
  const std::string good = readFile(trainedWeights());
  const std::string corrupt = dir_.file("corrupt.qpw");
  std::string bytes = good;
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x40);
  writeFile(corrupt, bytes);
  const std::string truncated = dir_.file("truncated.qpw");
  writeFile(truncated, good.substr(0, good.size() / 3));
  const std::string missing = dir_.file("missing.qpw");
  for (const std::string& weights : {corrupt, truncated, missing}) {
    SCOPED_TRACE(weights);
    const std::string dump = dir_.file("dump.jsonl");
    const RunResult r = runQplan({"eval", config_, "--weights", weights, "--episodes", "5",
                                  "--dump-episodes", dump, "--json"});
    EXPECT_NE(r.exit_code, 0) << describe(r);
    EXPECT_CONTAINS(r.err, weights);
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(fs::exists(dump)) << describe(r);
    EXPECT_FALSE(fs::exists(dump + ".partial")) << describe(r);
  }
}

TEST_F(Cli, WeightsOfAnotherArchitectureAreRejected) {
  const RunResult r = runQplan({"eval", config_, "--weights", trainedWeights(), "--episodes", "5",
                                "--set", "policy.hidden=[7]"});
  EXPECT_EQ(r.exit_code, 4) << describe(r);
  EXPECT_CONTAINS(r.err, trainedWeights());
}

TEST_F(Cli, EvalConfigErrorsAreReportedToo) {
  const std::string text = replaceLine(config_text_, "  lr:", "  lr: \"abc\"");
  const std::string bad = writeConfig("bad_lr.yaml", text);
  const RunResult r = runQplan({"eval", bad, "--weights", trainedWeights(), "--episodes", "5"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_CONTAINS(r.err, bad + ":" + std::to_string(lineOf(text, "  lr:")));
}

}  // namespace
