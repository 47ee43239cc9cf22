// `qplan plugins --params NAME`: every key a plugin or a bench planner type
// reads on empty parameters, with its type, default and declared range.
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace {

using namespace qplan_cli_test;

/// The table row of `key` (its first column), or "".
std::string rowOf(const std::string& out, const std::string& key) {
  for (const auto& line : splitLines(out))
    if (line.rfind(key + " ", 0) == 0) return line;
  return "";
}

/// The --json listing's entry for `key` (null when absent).
nlohmann::json keyOf(const nlohmann::json& listing, const std::string& key) {
  for (const auto& k : listing.at("keys"))
    if (k.at("key") == key) return k;
  return nullptr;
}

nlohmann::json listingOf(const std::vector<std::string>& args) {
  const RunResult r = runQplan(args);
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  try {
    return nlohmann::json::parse(r.out);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\n" << describe(r);
    return nlohmann::json::object({{"keys", nlohmann::json::array()}});
  }
}

/// Columns of a table row, split at runs of two or more spaces.
std::vector<std::string> columnsOf(const std::string& row) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < row.size()) {
    const std::size_t gap = row.find("  ", i);
    out.push_back(row.substr(i, gap == std::string::npos ? gap : gap - i));
    if (gap == std::string::npos) break;
    i = row.find_first_not_of(' ', gap);
  }
  return out;
}

TEST(PluginParams, DoubleBpQListsLrGammaHiddenWithDefaultsAndRanges) {
  const RunResult r = runQplan({"plugins", "--params", "double_bp_q"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_CONTAINS(r.out, "double_bp_q: policy ");
  EXPECT_CONTAINS(r.out, "qplan_double_bp_q.so");
  EXPECT_EQ(columnsOf(rowOf(r.out, "key")),
            (std::vector<std::string>{"key", "type", "default", "range"}));
  EXPECT_EQ(columnsOf(rowOf(r.out, "lr")),
            (std::vector<std::string>{"lr", "number", "0.001", "[1e-12, 10]"}));
  EXPECT_EQ(columnsOf(rowOf(r.out, "gamma")),
            (std::vector<std::string>{"gamma", "number", "0.95", "[0, 1]"}));
  EXPECT_EQ(columnsOf(rowOf(r.out, "hidden")),
            (std::vector<std::string>{"hidden", "integer list", "[13]"}));
  EXPECT_EQ(columnsOf(rowOf(r.out, "greedy_probability.end")),
            (std::vector<std::string>{"greedy_probability.end", "number", "0.95", "[0, 1]"}));
  EXPECT_EQ(columnsOf(rowOf(r.out, "dueling")),
            (std::vector<std::string>{"dueling", "bool", "false"}));
  EXPECT_NOT_CONTAINS(r.out, "stopped");
  // The columns line up: every value starts where its header does.
  const std::string header = rowOf(r.out, "key");
  const std::string lr = rowOf(r.out, "lr");
  EXPECT_EQ(lr.find("number"), header.find("type"));
  EXPECT_EQ(lr.find("0.001"), header.find("default"));
}

TEST(PluginParams, JsonGivesTheSameKeysInReadOrder) {
  const nlohmann::json j = listingOf({"plugins", "--params", "double_bp_q", "--json"});
  EXPECT_EQ(j.at("name"), "double_bp_q");
  EXPECT_EQ(j.at("kind"), "policy");
  EXPECT_TRUE(j.at("stopped").is_null());
  EXPECT_EQ(keyOf(j, "lr").at("default"), "0.001");
  EXPECT_EQ(keyOf(j, "lr").at("range"), "[1e-12, 10]");
  EXPECT_EQ(keyOf(j, "hidden").at("default"), "[13]");
  EXPECT_EQ(keyOf(j, "target_update_period").at("type"), "integer");
  std::vector<std::string> order;
  for (const auto& k : j.at("keys")) order.push_back(k.at("key"));
  ASSERT_GE(order.size(), 3u);
  EXPECT_EQ(order.front(), "hidden");  // double_bp_q reads hidden first
  // Every default is what the plugin writes into the config as used: a
  // policy configured with the listed values explicitly gives the same
  // listing (the defaults are real, not a second copy).
  std::vector<std::string> args{"plugins", "--params", "double_bp_q", "--json"};
  for (const auto& k : j.at("keys"))
    args.insert(args.end(), {"--set", k.at("key").get<std::string>() + "=" +
                                          k.at("default").get<std::string>()});
  const nlohmann::json again = listingOf(args);
  EXPECT_EQ(again.at("keys"), j.at("keys"));
}

TEST(PluginParams, ASensorAndAReplayBuffer) {
  const RunResult sensor = runQplan({"plugins", "--params", "sector3"});
  ASSERT_EQ(sensor.exit_code, 0) << describe(sensor);
  EXPECT_CONTAINS(sensor.out, "sector3: sensor ");
  EXPECT_EQ(columnsOf(rowOf(sensor.out, "range")),
            (std::vector<std::string>{"range", "integer", "3", "[1, 16]"}));
  EXPECT_EQ(columnsOf(rowOf(sensor.out, "goal_distance_max")),
            (std::vector<std::string>{"goal_distance_max", "number", "30", "[1e-06, 1e+09]"}));

  const RunResult replay = runQplan({"plugins", "--params", "replay_per"});
  ASSERT_EQ(replay.exit_code, 0) << describe(replay);
  EXPECT_CONTAINS(replay.out, "replay_per: replay_buffer ");
  EXPECT_EQ(columnsOf(rowOf(replay.out, "capacity")),
            (std::vector<std::string>{"capacity", "integer", "20000", "[1, 100000000]"}));
  EXPECT_EQ(columnsOf(rowOf(replay.out, "variant")),
            (std::vector<std::string>{"variant", "string", "proportional",
                                      "one of: proportional, rank"}));
}

TEST(PluginParams, AnEnvironmentListsItsOwnKeysNotItsSensors) {
  const nlohmann::json j = listingOf({"plugins", "--params", "grid_env", "--json"});
  EXPECT_EQ(j.at("kind"), "environment");
  EXPECT_FALSE(keyOf(j, "mask").is_null());
  EXPECT_TRUE(keyOf(j, "goal_distance_max").is_null());  // sector3's, not grid_env's
  EXPECT_TRUE(keyOf(j, "sensor").is_null());
  // sensor.* configures the sensor it is given, as in check-plugin.
  const nlohmann::json ego =
      listingOf({"plugins", "--params", "grid_env", "--json", "--set", "sensor.plugin=ego_patch"});
  EXPECT_EQ(ego.at("keys"), j.at("keys"));
}

TEST(PluginParams, AFeatureAugmenterAndTheEnvironmentsAugmentersList) {
  const nlohmann::json j = listingOf({"plugins", "--params", "heading_one_hot", "--json"});
  EXPECT_EQ(j.at("kind"), "feature_augmenter");
  EXPECT_EQ(j.at("keys").size(), 0u) << j.dump();  // heading_one_hot reads no key
  const nlohmann::json env = listingOf({"plugins", "--params", "grid_env", "--json"});
  ASSERT_FALSE(keyOf(env, "augmenters").is_null()) << env.dump();
  EXPECT_EQ(keyOf(env, "augmenters").at("type"), "map list");
  EXPECT_EQ(keyOf(env, "augmenters").at("default"), "[]");
}

TEST(PluginParams, SetGivesValuesButTheListedDefaultStaysThePlugins) {
  const nlohmann::json j =
      listingOf({"plugins", "--params", "double_bp_q", "--json", "--set", "lr=0.5"});
  EXPECT_EQ(keyOf(j, "lr").at("default"), "0.001");
  const RunResult bad = runQplan({"plugins", "--params", "double_bp_q", "--set", "lr=fast"});
  EXPECT_EQ(bad.exit_code, 2) << describe(bad);
  EXPECT_CONTAINS(bad.err, "lr: expected a number");
  const RunResult unknown = runQplan({"plugins", "--params", "sector3", "--set", "no_such_key=1"});
  EXPECT_EQ(unknown.exit_code, 2) << describe(unknown);
  EXPECT_CONTAINS(unknown.err, "no_such_key: unknown key for plugin 'sector3'");
  const RunResult no_params = runQplan({"plugins", "--set", "lr=1"});
  EXPECT_EQ(no_params.exit_code, 64) << describe(no_params);
}

TEST(PluginParams, AnUnknownNameIsAPluginErrorNamingTheAvailableOnes) {
  const RunResult r = runQplan({"plugins", "--params", "double_bpq"});
  EXPECT_EQ(r.exit_code, 3) << describe(r);
  EXPECT_CONTAINS(r.err, "no plugin named 'double_bpq'");
  EXPECT_CONTAINS(r.err, "double_bp_q (policy)");
#ifdef QPLAN_TEST_BENCH
  EXPECT_CONTAINS(r.err,
                  "nor is it a bench planner type (ompl, grid_astar, policy, hybrid, "
                  "grid_astar_replanning)");
#else
  // Without OMPL there are no planner types: `hybrid` is just an unknown name.
  const RunResult hybrid = runQplan({"plugins", "--params", "hybrid"});
  EXPECT_EQ(hybrid.exit_code, 3) << describe(hybrid);
  EXPECT_CONTAINS(hybrid.err, "no plugin named 'hybrid'");
#endif
  EXPECT_EQ(r.out, "");
}

#ifdef QPLAN_TEST_BENCH
TEST(PluginParams, BenchPlannerTypes) {
  const RunResult replanning = runQplan({"plugins", "--params", "grid_astar_replanning"});
  ASSERT_EQ(replanning.exit_code, 0) << describe(replanning);
  EXPECT_CONTAINS(replanning.out, "grid_astar_replanning: bench planner type\n");
  EXPECT_EQ(columnsOf(rowOf(replanning.out, "time_limit")),
            (std::vector<std::string>{"time_limit", "number", "1", "[0.001, 3600]"}));
  EXPECT_EQ(columnsOf(rowOf(replanning.out, "sensor_range")),
            (std::vector<std::string>{"sensor_range", "number", "3", "[0, 100]"}));
  EXPECT_EQ(rowOf(replanning.out, "type"), "");  // the selector is not listed

  const nlohmann::json ompl = listingOf({"plugins", "--params", "ompl", "--json"});
  EXPECT_EQ(keyOf(ompl, "planner").at("default"), "(the entry's name)");

  // A required key ends the listing there, says so, and is not an error.
  const RunResult policy = runQplan({"plugins", "--params", "policy"});
  ASSERT_EQ(policy.exit_code, 0) << describe(policy);
  EXPECT_EQ(columnsOf(rowOf(policy.out, "config")),
            (std::vector<std::string>{"config", "string", "required"}));
  EXPECT_CONTAINS(policy.out, "stopped at a required key");
  EXPECT_CONTAINS(policy.out, "missing required key 'config'");
  EXPECT_EQ(rowOf(policy.out, "max_steps"), "");
  // Given with --set, the keys after it are listed.
  const std::string run =
      std::string(QPLAN_SOURCE_DIR) + "/docs/results/curriculum/qplan/double_bp_q/dense/";
  const nlohmann::json given =
      listingOf({"plugins", "--params", "hybrid", "--json", "--set",
                 "config=" + run + "config.yaml", "--set", "weights=" + run + "weights.qpw"});
  EXPECT_TRUE(given.at("stopped").is_null());
  EXPECT_TRUE(keyOf(given, "weights").at("required"));
  EXPECT_EQ(keyOf(given, "max_steps").at("default"), "300");
  EXPECT_EQ(keyOf(given, "max_steps").at("range"), "[1, 1000000]");
  EXPECT_EQ(keyOf(given, "global_planner").at("default"), "RRTConnect");
  EXPECT_EQ(keyOf(given, "waypoint_spacing").at("range"), "[0.5, 100]");
}
#endif

}  // namespace
