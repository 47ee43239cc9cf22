// Params as hosts inspect it (isMap, locationOf, markAllRead, forEachScalar,
// visit) and the record of what getters read (recordReads, readKeys), which
// `qplan plugins --params` prints.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/params.hpp"

namespace qplan {
namespace {

const char* kConfig =
    "policy:\n"                // 1
    "  lr: 0.5\n"              // 2
    "  name: \"abc\"\n"        // 3
    "  hidden: [8, 4]\n"       // 4
    "  schedule:\n"            // 5
    "    start: 0\n"           // 6
    "    tag: x\n"             // 7
    "  nothing: ~\n"           // 8
    "paper: {a: 1, b: [2]}\n"  // 9
    "seed: 3\n";               // 10

/// One line per read: key|type|required|default|range|present.
std::vector<std::string> summary(const Params& p) {
  std::vector<std::string> out;
  for (const auto& k : p.readKeys())
    out.push_back(k.key + "|" + k.type + "|" + (k.required ? "required" : "optional") + "|" +
                  k.fallback + "|" + k.range + "|" + (k.present ? "given" : "absent"));
  return out;
}

TEST(ParamsInspect, IsMapAndLocationOf) {
  const Params p = parseConfig(kConfig, "cfg.yaml");
  EXPECT_TRUE(p.isMap("policy"));
  EXPECT_TRUE(p.isMap("paper"));
  EXPECT_FALSE(p.isMap("seed"));     // a scalar
  EXPECT_FALSE(p.isMap("missing"));  // absent
  const Params policy = p.child("policy");
  EXPECT_FALSE(policy.isMap("hidden"));  // a list
  EXPECT_FALSE(policy.isMap("nothing"));
  EXPECT_TRUE(policy.isMap("schedule"));
  EXPECT_EQ(policy.locationOf("lr"), "cfg.yaml:2:7");
  EXPECT_EQ(p.locationOf("seed"), "cfg.yaml:10:7");
  EXPECT_EQ(policy.locationOf("absent"), policy.location());
  EXPECT_EQ(Params("built in code").locationOf("x"), "built in code");
}

TEST(ParamsInspect, MarkAllReadAcceptsEveryKeyUnderTheMap) {
  Params p = parseConfig(kConfig, "cfg.yaml");
  EXPECT_THROW(p.rejectUnusedKeys("test"), ConfigError);
  p.child("policy").markAllRead();
  p.child("paper").markAllRead();
  const std::string msg = [&] {
    try {
      p.rejectUnusedKeys("test");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(msg.find("seed: unknown key for test"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("unknown key"), msg.rfind("unknown key")) << msg;  // seed alone
  p.getInt("seed");
  EXPECT_NO_THROW(p.rejectUnusedKeys("test"));
}

TEST(ParamsInspect, ForEachScalarWalksMapsNotLists) {
  const Params p = parseConfig(kConfig, "cfg.yaml");
  std::vector<std::string> seen;
  p.forEachScalar([&](const std::string& path, const std::string& text, bool quoted) {
    seen.push_back(path + "=" + text + (quoted ? " (quoted)" : ""));
  });
  EXPECT_EQ(seen, (std::vector<std::string>{"policy.lr=0.5", "policy.name=abc (quoted)",
                                            "policy.schedule.start=0", "policy.schedule.tag=x",
                                            "paper.a=1", "seed=3"}));
  std::vector<std::string> nested;
  p.child("policy")
      .child("schedule")
      .forEachScalar(
          [&](const std::string& path, const std::string&, bool) { nested.push_back(path); });
  EXPECT_EQ(nested, (std::vector<std::string>{"start", "tag"}));  // relative to the map
}

/// Writes visit()'s events as text.
class EventLog final : public Params::Visitor {
 public:
  std::string text;
  void beginMap() override { text += "{"; }
  void key(const std::string& key) override { text += key + ":"; }
  void endMap() override { text += "}"; }
  void beginList() override { text += "["; }
  void endList() override { text += "]"; }
  void scalar(const std::string& s, bool quoted) override {
    text += (quoted ? "'" + s + "'" : s) + " ";
  }
  void null() override { text += "~ "; }
};

TEST(ParamsInspect, VisitGivesTheTreeInDocumentOrderAndMarksNothingRead) {
  const Params p = parseConfig(kConfig, "cfg.yaml");
  EventLog log;
  p.visit(log);
  EXPECT_EQ(log.text,
            "{policy:{lr:0.5 name:'abc' hidden:[8 4 ]schedule:{start:0 tag:x }nothing:~ }"
            "paper:{a:1 b:[2 ]}seed:3 }");
  EXPECT_THROW(p.rejectUnusedKeys("test"), ConfigError);  // still unread
}

TEST(ParamsRecord, NothingIsRecordedUnlessAsked) {
  Params p;
  p.getDouble("lr", 0.1);
  EXPECT_TRUE(p.readKeys().empty());
}

TEST(ParamsRecord, EveryGetterRecordsItsTypeDefaultAndRange) {
  Params p("plugin params");
  p.recordReads();
  p.getDoubleIn("lr", 1e-12, 10.0, 0.001);
  p.getDouble("gamma", 0.95);
  p.getIntIn("period", 1, 100, 20);
  p.getInt("batch", 32);
  p.getBool("dueling", false);
  p.getString("activation", "tanh");
  p.getString("empty", "");
  p.getChoice("optimizer", {"adam", "sgd"}, "adam");
  p.getIntList("hidden", {13, 7});
  p.getStringList("mask", {"none"});
  p.child("greedy", true).getDoubleIn("start", 0.0, 1.0, 0.0);
  EXPECT_EQ(summary(p), (std::vector<std::string>{
                            "lr|number|optional|0.001|[1e-12, 10]|absent",
                            "gamma|number|optional|0.95||absent",
                            "period|integer|optional|20|[1, 100]|absent",
                            "batch|integer|optional|32||absent",
                            "dueling|bool|optional|false||absent",
                            "activation|string|optional|tanh||absent",
                            "empty|string|optional|\"\"||absent",
                            "optimizer|string|optional|adam|one of: adam, sgd|absent",
                            "hidden|integer list|optional|[13, 7]||absent",
                            "mask|string list|optional|[none]||absent",
                            "greedy.start|number|optional|0|[0, 1]|absent",
                        }));
}

TEST(ParamsRecord, RecordingChangesNeitherValuesNorTheConfigAsUsed) {
  const auto readAll = [](Params& p) {
    std::vector<std::string> values;
    Params policy = p.child("policy");
    values.push_back(std::to_string(policy.getDoubleIn("lr", 0.0, 1.0, 0.1)));
    values.push_back(policy.getString("name", "x"));
    values.push_back(std::to_string(policy.getIntList("hidden", {1}).size()));
    values.push_back(std::to_string(policy.child("schedule").getInt("start", 5)));
    values.push_back(policy.child("schedule").getString("tag", "t"));
    values.push_back(std::to_string(policy.getDouble("gamma", 0.9)));
    values.push_back(std::to_string(p.child("extra", true).getBool("on", true)));
    return values;
  };
  Params plain = parseConfig(kConfig, "cfg.yaml");
  Params recorded = parseConfig(kConfig, "cfg.yaml");
  recorded.recordReads();
  EXPECT_EQ(readAll(plain), readAll(recorded));
  EXPECT_EQ(toYaml(plain), toYaml(recorded));
  // The defaults are recorded as the plugin gives them, given keys or not.
  EXPECT_EQ(summary(recorded), (std::vector<std::string>{
                                   "policy.lr|number|optional|0.1|[0, 1]|given",
                                   "policy.name|string|optional|x||given",
                                   "policy.hidden|integer list|optional|[1]||given",
                                   "policy.schedule.start|integer|optional|5||given",
                                   "policy.schedule.tag|string|optional|t||given",
                                   "policy.gamma|number|optional|0.9||absent",
                                   "extra.on|bool|optional|true||absent",
                               }));
}

TEST(ParamsRecord, ARequiredKeyIsRecordedBeforeItsError) {
  Params p;
  p.recordReads();
  p.getIntIn("max_steps", 1, 1000, 300);
  EXPECT_THROW(p.getString("config"), ConfigError);
  const auto keys = p.readKeys();
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[1].key, "config");
  EXPECT_EQ(keys[1].type, "string");
  EXPECT_TRUE(keys[1].required);
  EXPECT_FALSE(keys[1].present);
  EXPECT_TRUE(keys[1].fallback.empty());
}

TEST(ParamsRecord, AMissingRequiredMapIsRecordedAPresentOneByItsKeys) {
  Params p = parseConfig("given: {x: 1}\n", "cfg.yaml");
  p.recordReads();
  p.child("given").getInt("x", 0);
  EXPECT_THROW(p.child("sensor"), ConfigError);
  EXPECT_EQ(summary(p), (std::vector<std::string>{"given.x|integer|optional|0||given",
                                                  "sensor|map|required|||absent"}));
}

TEST(ParamsRecord, TheFirstReadOfAKeyIsKeptALaterOneAddsARange) {
  Params p;
  p.recordReads();
  p.getDouble("x", 1.0);
  p.getDoubleIn("x", 0.0, 2.0, 1.5);  // the range is new; the default stays the first read's
  p.getString("s", "a");
  p.getString("s");  // a getter without a default after one with it: still optional
  EXPECT_EQ(summary(p), (std::vector<std::string>{"x|number|optional|1|[0, 2]|absent",
                                                  "s|string|optional|a||absent"}));
}

TEST(ParamsRecord, ChildrenAndClonesRecordIntoTheSameRecord) {
  Params p = parseConfig("sensor: {range: 2}\n", "cfg.yaml");
  Params before = p.child("sensor");  // reached before recording starts
  p.recordReads();
  before.getIntIn("range", 1, 16, 3);
  Params copy = p.clone();
  copy.child("reward", true).getDouble("goal", 10.0);
  Params unrelated;
  unrelated.getDouble("other", 1.0);
  EXPECT_EQ(summary(p), (std::vector<std::string>{"sensor.range|integer|optional|3|[1, 16]|given",
                                                  "reward.goal|number|optional|10||absent"}));
  EXPECT_TRUE(unrelated.readKeys().empty());
}

}  // namespace
}  // namespace qplan
