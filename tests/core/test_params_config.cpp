// Params, YAML configs, weights files and the PRNG (statistics and task seeds,
// runtime's: tests/runtime/test_stats.cpp).
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "config_error.hpp"
#include "qplan/bit_cast.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/params.hpp"
#include "qplan/rng.hpp"
#include "qplan/temp_dir.hpp"
#include "qplan/weights_file.hpp"

namespace qplan {
namespace {

namespace fs = std::filesystem;

using test::configError;

#define EXPECT_CONTAINS(haystack, needle)                          \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) \
      << "'" << (haystack) << "' does not contain '" << (needle) << "'"

// Line numbers below are 1-based, columns too.
const char* kConfig =
    "policy:\n"                          // 1
    "  lr: 0.01\n"                       // 2
    "  name: abc\n"                      // 3
    "  hidden: [8, 4]\n"                 // 4
    "  mode: fast\n"                     // 5
    "env:\n"                             // 6
    "  width: \"wide\"\n"                // 7: the quote is at column 10
    "  height: 21\n"                     // 8
    "  big: 1e4\n"                       // 9
    "  half: 2.5\n"                      // 10
    "  flag: true\n"                     // 11
    "  masks: [table1, motion_valid]\n"  // 12
    "  mask: sensor_rule\n";             // 13

// ---------------------------------------------------------------------------
// Getters and their errors
// ---------------------------------------------------------------------------

TEST(Params, GettersReadTypedValues) {
  Params p = parseConfig(kConfig, "cfg.yaml");
  Params policy = p.child("policy");
  EXPECT_DOUBLE_EQ(policy.getDouble("lr"), 0.01);
  EXPECT_EQ(policy.getString("name"), "abc");
  EXPECT_EQ(policy.getIntList("hidden"), (std::vector<std::int64_t>{8, 4}));
  Params env = p.child("env");
  EXPECT_EQ(env.getInt("height"), 21);
  EXPECT_DOUBLE_EQ(env.getDouble("height"), 21.0);
  EXPECT_EQ(env.getInt("big"), 10000);  // integral values in exponent form are integers
  EXPECT_DOUBLE_EQ(env.getDouble("half"), 2.5);
  EXPECT_TRUE(env.getBool("flag"));
  EXPECT_EQ(env.getStringList("masks", {}), (std::vector<std::string>{"table1", "motion_valid"}));
  EXPECT_EQ(env.getStringList("mask", {}), (std::vector<std::string>{"sensor_rule"}));
  EXPECT_EQ(p.keys(), (std::vector<std::string>{"policy", "env"}));
  EXPECT_EQ(env.path(), "env");
  EXPECT_EQ(env.location(), "cfg.yaml:7:3");  // the map starts at its first key
}

TEST(Params, MissingRequiredKeyNamesFileAndKey) {
  Params p = parseConfig(kConfig, "configs/run.yaml");
  const std::string msg = configError([&] { p.child("policy").getDouble("gamma"); });
  EXPECT_CONTAINS(msg, "configs/run.yaml");
  EXPECT_CONTAINS(msg, "policy");
  EXPECT_CONTAINS(msg, "'gamma'");
  EXPECT_CONTAINS(msg, "missing required key");
  const std::string top = configError([&] { p.getInt("seed"); });
  EXPECT_CONTAINS(top, "configs/run.yaml");
  EXPECT_CONTAINS(top, "'seed'");
  const std::string child = configError([&] { p.child("replay"); });
  EXPECT_CONTAINS(child, "'replay'");
}

TEST(Params, WrongTypeNamesFileLineColumnKeyAndExpectation) {
  Params p = parseConfig(kConfig, "cfg.yaml");
  // env.width is the string "wide" on line 7, its value starting at column 10.
  const std::string msg = configError([&] { p.child("env").getDouble("width"); });
  EXPECT_CONTAINS(msg, "cfg.yaml:7:10");
  EXPECT_CONTAINS(msg, "env.width");
  EXPECT_CONTAINS(msg, "expected a number");
  EXPECT_CONTAINS(msg, "'wide'");
  // 2.5 is not an integer (line 10, column 9).
  const std::string half = configError([&] { p.child("env").getInt("half"); });
  EXPECT_CONTAINS(half, "cfg.yaml:10:9");
  EXPECT_CONTAINS(half, "env.half");
  EXPECT_CONTAINS(half, "expected an integer");
  // A scalar where a list is expected, a list where a scalar is expected.
  EXPECT_CONTAINS(configError([&] { p.child("env").getIntList("height"); }),
                  "expected a list of integers");
  EXPECT_CONTAINS(configError([&] { p.child("policy").getString("hidden"); }),
                  "expected a string, got a list");
  EXPECT_CONTAINS(configError([&] { p.child("env").getBool("height"); }), "expected true or false");
  EXPECT_CONTAINS(configError([&] { p.child("env").child("height"); }), "expected a map");
  // A quoted number is a string, not a number.
  Params q = parseConfig("n: \"3\"\n", "q.yaml");
  EXPECT_CONTAINS(configError([&] { q.getDouble("n"); }), "expected a number");
  EXPECT_EQ(q.getString("n"), "3");
}

TEST(Params, ListItemErrorsNameTheItem) {
  Params p = parseConfig("hidden: [8, x, 4]\n", "l.yaml");
  const std::string msg = configError([&] { p.getIntList("hidden"); });
  EXPECT_CONTAINS(msg, "hidden[1]");
  EXPECT_CONTAINS(msg, "'x'");
  EXPECT_CONTAINS(msg, "l.yaml:1:13");
}

TEST(Params, GetChoiceListsTheChoices) {
  Params p = parseConfig(kConfig, "cfg.yaml");
  Params policy = p.child("policy");
  const std::string msg = configError([&] {
    policy.getChoice("mode", {"slow", "medium"}, "slow");
  });
  EXPECT_CONTAINS(msg, "one of: slow, medium");
  EXPECT_CONTAINS(msg, "'fast'");
  EXPECT_CONTAINS(msg, "policy.mode");
  EXPECT_CONTAINS(msg, "cfg.yaml:5:9");
  EXPECT_EQ(policy.getChoice("mode", {"slow", "fast"}, "slow"), "fast");
  EXPECT_EQ(policy.getChoice("speed", {"slow", "fast"}, "slow"), "slow");  // default
}

TEST(Params, RangeChecks) {
  Params p("code");
  p.set("x", 5.0).set("n", 7);
  EXPECT_DOUBLE_EQ(p.getDoubleIn("x", 0.0, 10.0, 1.0), 5.0);
  const std::string msg = configError([&] { p.getDoubleIn("x", 0.0, 1.0, 0.5); });
  EXPECT_CONTAINS(msg, "x: expected a number in [0, 1], got 5");
  EXPECT_CONTAINS(configError([&] { p.getIntIn("n", 1, 3, 2); }),
                  "n: expected an integer in [1, 3], got 7");
  // Defaults are range-checked too.
  EXPECT_THROW(p.getIntIn("m", 1, 3, 9), ConfigError);
}

TEST(Params, RejectUnusedKeysNamesKeyAndLine) {
  Params p = parseConfig(
      "policy:\n"     // 1
      "  lr: 0.01\n"  // 2
      "  lrr: 3\n"    // 3: misspelt, value at column 8
      "env:\n"        // 4
      "  width: 5\n"  // 5
      "extra: 1\n",   // 6: unknown, value at column 8
      "cfg.yaml");
  p.child("policy").getDouble("lr");
  p.child("env").getInt("width");
  const std::string msg = configError([&] { p.rejectUnusedKeys("qplan run"); });
  EXPECT_CONTAINS(msg, "cfg.yaml:3:8: policy.lrr: unknown key for qplan run");
  EXPECT_CONTAINS(msg, "(known keys here: lr)");
  EXPECT_CONTAINS(msg, "cfg.yaml:6:8: extra: unknown key");
  EXPECT_EQ(msg.find("width"), std::string::npos) << "a read key was reported: " << msg;
  // Once everything is read, nothing is reported.
  p.child("policy").getInt("lrr");
  p.getInt("extra");
  EXPECT_NO_THROW(p.rejectUnusedKeys("qplan run"));
}

TEST(Params, ManyUnknownKeysAreReportedInBoundedSpace) {
  // Issue #10: 100k unknown keys took over a minute (each reported line
  // rescanned every key of its map) and made a message of every key. The
  // first 20 are named, the rest counted.
  std::string text = "a: 1\n";
  for (int i = 0; i < 20000; ++i) text += "junk_" + std::to_string(i) + ": 1\n";
  Params p = parseConfig(text, "many.yaml");
  p.getInt("a");
  const std::string msg = configError([&] { p.rejectUnusedKeys("test"); });
  EXPECT_CONTAINS(msg, "many.yaml:2:9: junk_0: unknown key for test (known keys here: a)");
  EXPECT_CONTAINS(msg, "junk_19: unknown key");
  EXPECT_EQ(msg.find("junk_20:"), std::string::npos);
  EXPECT_CONTAINS(msg, "... and 19980 more unknown keys");
  EXPECT_LT(msg.size(), 4000u);
}

TEST(Params, UnreadNestedMapIsReportedAsOneKey) {
  Params p = parseConfig("a: 1\nopt:\n  x: 1\n  y: 2\n", "n.yaml");
  p.getInt("a");
  const std::string msg = configError([&] { p.rejectUnusedKeys("test"); });
  EXPECT_CONTAINS(msg, "opt: unknown key");
  EXPECT_CONTAINS(msg, "n.yaml:3:");
}

// ---------------------------------------------------------------------------
// YAML parsing
// ---------------------------------------------------------------------------

TEST(Config, YamlSyntaxErrorNamesFileAndLine) {
  // Line 3 has an extra ']' at column 10.
  const std::string flow = configError([] { parseConfig("a: 1\nb: 2\nc: [1, 2]]\n", "bad.yaml"); });
  EXPECT_CONTAINS(flow, "bad.yaml:3:10");
  EXPECT_CONTAINS(flow, "YAML syntax error");
  // Line 3 is indented under a scalar: the ':' at column 3 is illegal.
  const std::string indent = configError([] { parseConfig("a: 1\nb: 2\n c: 3\n", "ind.yaml"); });
  EXPECT_CONTAINS(indent, "ind.yaml:3:3");
  // The top level must be a map.
  EXPECT_CONTAINS(configError([] { parseConfig("- 1\n- 2\n", "seq.yaml"); }),
                  "seq.yaml: expected a YAML map");
}

TEST(Config, DuplicateKeysRejected) {
  EXPECT_CONTAINS(configError([] { parseConfig("a: 1\nb: 2\na: 3\n", "dup.yaml"); }),
                  "dup.yaml:3: duplicate key 'a'");
  EXPECT_CONTAINS(configError([] { parseConfig("m:\n  x: 1\n  y: 2\n  x: 3\n", "dup.yaml"); }),
                  "dup.yaml:4: duplicate key 'x'");
}

TEST(Config, DefaultsAreWrittenBackAndAppearInToYaml) {
  Params p = parseConfig("lr: 0.01\n", "cfg.yaml");
  EXPECT_DOUBLE_EQ(p.getDouble("lr", 0.5), 0.01);  // present: the file wins
  EXPECT_DOUBLE_EQ(p.getDouble("gamma", 0.95), 0.95);
  EXPECT_EQ(p.getInt("batch", 256), 256);
  EXPECT_FALSE(p.getBool("dueling", false));
  EXPECT_EQ(p.getString("activation", "tanh"), "tanh");
  EXPECT_EQ(p.getIntList("hidden", {13}), (std::vector<std::int64_t>{13}));
  EXPECT_DOUBLE_EQ(p.child("epsilon", true).getDouble("start", 0.2), 0.2);
  EXPECT_TRUE(p.has("gamma"));
  EXPECT_TRUE(p.has("epsilon"));
  const std::string yaml = toYaml(p);
  EXPECT_CONTAINS(yaml, "lr: 0.01");
  EXPECT_CONTAINS(yaml, "gamma: 0.95");
  EXPECT_CONTAINS(yaml, "batch: 256");
  EXPECT_CONTAINS(yaml, "dueling: false");
  EXPECT_CONTAINS(yaml, "activation: \"tanh\"");
  EXPECT_CONTAINS(yaml, "hidden: [13]");
  EXPECT_CONTAINS(yaml, "epsilon:\n  start: 0.2");
  // The effective config reads back to the same values.
  Params back = parseConfig(yaml, "back.yaml");
  EXPECT_DOUBLE_EQ(back.getDouble("lr"), 0.01);
  EXPECT_DOUBLE_EQ(back.getDouble("gamma"), 0.95);
  EXPECT_EQ(back.getInt("batch"), 256);
  EXPECT_FALSE(back.getBool("dueling"));
  EXPECT_EQ(back.getString("activation"), "tanh");
  EXPECT_EQ(back.getIntList("hidden"), (std::vector<std::int64_t>{13}));
  EXPECT_DOUBLE_EQ(back.child("epsilon").getDouble("start"), 0.2);
  EXPECT_EQ(back.keys(), p.keys());  // insertion order kept
}

TEST(Config, DoublesRoundTripExactly) {
  Params p("code");
  const double values[] = {0.1, 1.0 / 3.0, 1e-300, 123456789.125, -2.5e17};
  for (int i = 0; i < 5; ++i) p.set("v" + std::to_string(i), values[i]);
  Params back = parseConfig(toYaml(p), "back.yaml");
  for (int i = 0; i < 5; ++i) EXPECT_EQ(back.getDouble("v" + std::to_string(i)), values[i]);
  EXPECT_CONTAINS(toYaml(p), "v0: 0.1\n");  // shortest form that round-trips
}

TEST(Config, CloneIsDeep) {
  Params p = parseConfig("a:\n  b: 1\n", "c.yaml");
  Params c = p.clone();
  c.child("a").set("b", 2);
  EXPECT_EQ(p.child("a").getInt("b"), 1);
  EXPECT_EQ(c.child("a").getInt("b"), 2);
  // A plain copy shares the tree.
  Params shared = p;
  shared.child("a").set("b", 3);
  EXPECT_EQ(p.child("a").getInt("b"), 3);
}

// ---------------------------------------------------------------------------
// Overrides
// ---------------------------------------------------------------------------

TEST(Config, ApplyOverride) {
  Params p = parseConfig("a:\n  b: 1\n  s: x\nc: 2\n", "cfg.yaml");
  p.applyOverride("a.b=3");
  EXPECT_EQ(p.child("a").getInt("b"), 3);
  EXPECT_DOUBLE_EQ(p.child("a").getDouble("b"), 3.0);
  p.applyOverride("a.list=[1,2]");
  EXPECT_EQ(p.child("a").getIntList("list"), (std::vector<std::int64_t>{1, 2}));
  p.applyOverride("a.names=[table1,motion_valid]");
  EXPECT_EQ(p.child("a").getStringList("names", {}),
            (std::vector<std::string>{"table1", "motion_valid"}));
  p.applyOverride("new.deep.key=0.5");  // creates the maps on the way
  EXPECT_DOUBLE_EQ(p.child("new").child("deep").getDouble("key"), 0.5);
  p.applyOverride("a.s=hello");
  EXPECT_EQ(p.child("a").getString("s"), "hello");
  p.applyOverride("flag=true");
  EXPECT_TRUE(p.getBool("flag"));
  p.applyOverride("a.empty=[]");
  EXPECT_TRUE(p.child("a").getIntList("empty").empty());
  // Errors.
  EXPECT_CONTAINS(configError([&] { p.applyOverride("noequals"); }), "expected key.path=value");
  EXPECT_CONTAINS(configError([&] { p.applyOverride("=3"); }), "expected key.path=value");
  EXPECT_CONTAINS(configError([&] { p.applyOverride("a..b=1"); }), "empty key");
  EXPECT_CONTAINS(configError([&] { p.applyOverride("c.x=1"); }), "'c' is not a map");
  // An override's value names the override in errors.
  p.applyOverride("a.b=notanumber");
  EXPECT_CONTAINS(configError([&] { p.child("a").getInt("b"); }), "--set a.b=notanumber");
}

// ---------------------------------------------------------------------------
// Files and paths
// ---------------------------------------------------------------------------

class ConfigFiles : public ::testing::Test {
 protected:
  std::string write(const std::string& relative, const std::string& text) {
    const fs::path p = dir_ / relative;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  static std::string read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  const TempDir tmp_{"qplan_params_test"};
  const fs::path dir_ = tmp_.path();
};

TEST_F(ConfigFiles, ResolveConfigPathIsRelativeToTheConfigFolder) {
  const std::string cfg = write("sub/cfg.yaml", "env:\n  rules_file: rules/t.csv\n");
  Params p = loadConfigFile(cfg);
  const std::string folder = (dir_ / "sub").string();
  EXPECT_EQ(resolveConfigPath(p, "rules/t.csv"), folder + "/rules/t.csv");
  EXPECT_EQ(resolveConfigPath(p, "../maps/m.txt"), dir_.string() + "/maps/m.txt");
  // A nested map resolves against the same file.
  Params env = p.child("env");
  EXPECT_EQ(resolveConfigPath(env, env.getString("rules_file")), folder + "/rules/t.csv");
  // Absolute and empty paths are left alone.
  EXPECT_EQ(resolveConfigPath(p, "/abs/x.csv"), "/abs/x.csv");
  EXPECT_EQ(resolveConfigPath(p, ""), "");
  // Params not read from a file: the path is returned unchanged.
  Params code("built in code");
  EXPECT_EQ(resolveConfigPath(code, "rules/t.csv"), "rules/t.csv");
}

TEST_F(ConfigFiles, LoadConfigFile) {
  const std::string cfg = write("c.yaml", "a: 1\nb:\n  c: [1, 2]\n");
  Params p = loadConfigFile(cfg);
  EXPECT_EQ(p.getInt("a"), 1);
  EXPECT_EQ(p.child("b").getIntList("c"), (std::vector<std::int64_t>{1, 2}));
  // Errors name the real file.
  const std::string msg = configError([&] { p.getInt("zz"); });
  EXPECT_CONTAINS(msg, cfg);
  const std::string missing = (dir_ / "nope" / "missing.yaml").string();
  EXPECT_CONTAINS(configError([&] { loadConfigFile(missing); }), missing);
  const std::string bad = write("bad.yaml", "a: [1\n");
  EXPECT_CONTAINS(configError([&] { loadConfigFile(bad); }), bad + ":");
}

// ---------------------------------------------------------------------------
// Weights files
// ---------------------------------------------------------------------------

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64-bit offset basis
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;  // FNV 64-bit prime
  }
  return h;
}

template <class T>
void putLE(std::string& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i)
    out.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF));
}

std::string expectFormatError(const std::string& path) {
  try {
    readWeightsFile(path);
  } catch (const FileFormatError& e) {
    EXPECT_CONTAINS(e.what(), path);
    return e.what();
  }
  ADD_FAILURE() << "no FileFormatError for " << path;
  return {};
}

TEST(WeightsFileFormat, Fnv1aKnownAnswers) {
  EXPECT_EQ(fnv1a(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a("a"), 0xaf63dc4c8601ec8cULL);
}

TEST_F(ConfigFiles, WeightsFileRoundTripIsBitExact) {
  WeightsFile wf;
  wf.metadata = {{"plugin", "x"}, {"layers", "5,13,3"}, {"note", "a b c"}};
  wf.values = {1.5,
               -0.0,
               1e-310,  // subnormal
               std::numeric_limits<double>::infinity(),
               std::numeric_limits<double>::quiet_NaN(),
               -123456.789};
  const std::string path = (dir_ / "w.qw").string();
  writeWeightsFile(path, wf);
  EXPECT_FALSE(fs::exists(path + ".tmp"));  // written to a temporary and renamed
  const WeightsFile back = readWeightsFile(path, NonFiniteValues::Keep);
  EXPECT_EQ(back.metadata, wf.metadata);
  ASSERT_EQ(back.values.size(), wf.values.size());
  EXPECT_EQ(std::memcmp(back.values.data(), wf.values.data(), wf.values.size() * sizeof(double)),
            0);
  EXPECT_TRUE(std::signbit(back.values[1]));
  // Empty value list.
  wf.values.clear();
  writeWeightsFile(path, wf);
  EXPECT_TRUE(readWeightsFile(path).values.empty());
}

// Issue #10: a file with a valid checksum but NaN or inf parameters loaded,
// and `qplan eval` exited 0.
TEST_F(ConfigFiles, WeightsWithNonFiniteValuesAreRefusedByDefault) {
  const std::string path = (dir_ / "nan.qpw").string();
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    WeightsFile wf;
    wf.metadata = {{"plugin", "x"}};
    wf.values = {0.5, -1.0, bad, 2.0};
    writeWeightsFile(path, wf);
    try {
      readWeightsFile(path);
      ADD_FAILURE() << "a non-finite parameter " << bad << " was accepted";
    } catch (const NonFiniteError& e) {
      EXPECT_CONTAINS(e.what(), path + ": parameter 2 of 4 is ");
      EXPECT_CONTAINS(e.what(), std::isnan(bad) ? "nan" : bad > 0 ? "inf" : "-inf");
    }
    EXPECT_EQ(readWeightsFile(path, NonFiniteValues::Keep).values.size(), 4u);
  }
}

TEST_F(ConfigFiles, WeightsFileHasTheDocumentedLayout) {
  // Build a file byte by byte from the header's description and read it.
  const std::string meta = "k=v\nplugin=hand\n";  // keys in sorted order
  std::string bytes = "QPLANWT1";
  putLE<std::uint32_t>(bytes, 1);
  putLE<std::uint32_t>(bytes, static_cast<std::uint32_t>(meta.size()));
  bytes += meta;
  putLE<std::uint64_t>(bytes, 2);
  const double vals[2] = {0.25, -3.0};
  for (double v : vals) putLE<std::uint64_t>(bytes, bitsOf(v));
  putLE<std::uint64_t>(bytes, fnv1a(bytes));
  const std::string path = write("hand.qw", bytes);
  const WeightsFile wf = readWeightsFile(path);
  EXPECT_EQ(wf.metadata.at("plugin"), "hand");
  EXPECT_EQ(wf.metadata.at("k"), "v");
  EXPECT_EQ(wf.values, (std::vector<double>{0.25, -3.0}));
  // And the writer produces exactly these bytes.
  WeightsFile same;
  same.metadata = {{"k", "v"}, {"plugin", "hand"}};  // std::map: written sorted by key
  same.values = {0.25, -3.0};
  const std::string written = (dir_ / "written.qw").string();
  writeWeightsFile(written, same);
  EXPECT_EQ(read(written), bytes);
}

TEST_F(ConfigFiles, WeightsFileErrors) {
  WeightsFile wf;
  wf.metadata = {{"plugin", "x"}};
  wf.values = {1.0, 2.0, 3.0};
  const std::string good = (dir_ / "good.qw").string();
  writeWeightsFile(good, wf);
  const std::string bytes = read(good);

  std::string flipped = bytes;
  flipped[bytes.size() - 12] ^= 0x40;
  EXPECT_CONTAINS(expectFormatError(write("flip.qw", flipped)), "checksum");
  std::string checksum = bytes;
  checksum.back() ^= 0x01;
  EXPECT_CONTAINS(expectFormatError(write("sum.qw", checksum)), "checksum");
  EXPECT_CONTAINS(expectFormatError(write("trunc.qw", bytes.substr(0, bytes.size() - 1))),
                  "truncated");
  EXPECT_CONTAINS(expectFormatError(write("meta.qw", bytes.substr(0, 20))), "truncated");
  EXPECT_CONTAINS(expectFormatError(write("empty.qw", "")), "QPLANWT1");
  std::string magic = bytes;
  magic[7] = '2';
  EXPECT_CONTAINS(expectFormatError(write("magic.qw", magic)), "QPLANWT1");
  std::string version = bytes;
  version[8] = 9;
  EXPECT_CONTAINS(expectFormatError(write("version.qw", version)), "format version 9");
  EXPECT_CONTAINS(expectFormatError((dir_ / "missing.qw").string()), "cannot open");

  // Metadata without a plugin entry.
  WeightsFile anonymous;
  anonymous.metadata = {{"layers", "1"}};
  const std::string anon = (dir_ / "anon.qw").string();
  writeWeightsFile(anon, anonymous);
  EXPECT_CONTAINS(expectFormatError(anon), "'plugin'");

  // Keys and values that would break the key=value lines are refused on write.
  WeightsFile bad_key;
  bad_key.metadata = {{"plugin", "x"}, {"a=b", "c"}};
  EXPECT_THROW(writeWeightsFile((dir_ / "bk.qw").string(), bad_key), Error);
  WeightsFile bad_value;
  bad_value.metadata = {{"plugin", "x\ny"}};
  EXPECT_THROW(writeWeightsFile((dir_ / "bv.qw").string(), bad_value), Error);
  // An unwritable location.
  EXPECT_THROW(writeWeightsFile((dir_ / "no" / "such" / "dir.qw").string(), wf), Error);
}

TEST(WeightsFileFormat, MetadataCountReadsANonNegativeIntegerOrTheFallback) {
  WeightsFile wf;
  wf.metadata = {{"plugin", "p"}, {"learn_calls", "400"}, {"zero", "0"}, {"big", "9000000000"}};
  EXPECT_EQ(metadataCount(wf, "f.qw", "learn_calls", 7), 400);
  EXPECT_EQ(metadataCount(wf, "f.qw", "zero", 7), 0);
  EXPECT_EQ(metadataCount(wf, "f.qw", "big", 7), 9000000000LL);
  EXPECT_EQ(metadataCount(wf, "f.qw", "absent", 7), 7);
  for (const char* bad : {"", "-3", "12abc", "abc", "1.5", "99999999999999999999", "4 "}) {
    wf.metadata["learn_calls"] = bad;
    try {
      metadataCount(wf, "f.qw", "learn_calls", 7);
      ADD_FAILURE() << "'" << bad << "' was accepted";
    } catch (const FileFormatError& e) {
      EXPECT_CONTAINS(e.what(), "f.qw");
      EXPECT_CONTAINS(e.what(), "learn_calls '" + std::string(bad) + "'");
      EXPECT_CONTAINS(e.what(), "not a non-negative integer");
    }
  }
}

TEST(WeightsFileFormat, ExpectMetadata) {
  WeightsFile wf;
  wf.metadata = {{"plugin", "double_bp_q"}, {"layers", "5,13,3"}};
  EXPECT_NO_THROW(expectMetadata(wf, "f.qw", "layers", "5,13,3"));
  try {
    expectMetadata(wf, "f.qw", "layers", "5,8,3");
    ADD_FAILURE();
  } catch (const FileFormatError& e) {
    EXPECT_CONTAINS(e.what(), "f.qw");
    EXPECT_CONTAINS(e.what(), "layers=5,13,3");
    EXPECT_CONTAINS(e.what(), "layers=5,8,3");
  }
  try {
    expectMetadata(wf, "f.qw", "activation", "tanh");
    ADD_FAILURE();
  } catch (const FileFormatError& e) {
    EXPECT_CONTAINS(e.what(), "activation=<missing>");
  }
}

// ---------------------------------------------------------------------------
// PRNG
// ---------------------------------------------------------------------------

TEST(Rng, Splitmix64KnownAnswers) {
  // The reference splitmix64 sequence from state 0.
  std::uint64_t state = 0;
  EXPECT_EQ(splitmix64(state), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitmix64(state), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(state, 2 * 0x9E3779B97F4A7C15ULL);
}

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.nextU64();
    EXPECT_EQ(x, b.nextU64());
    differs |= x != c.nextU64();
  }
  EXPECT_TRUE(differs);
  // reseed restarts the sequence.
  Rng d(42);
  const std::uint64_t first = d.nextU64();
  d.nextU64();
  d.reseed(42);
  EXPECT_EQ(d.nextU64(), first);
}

TEST(Rng, UniformIndexRangeAndUniformity) {
  Rng rng(7);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(rng.uniformIndex(1), 0u);
  const std::uint64_t huge = (1ULL << 63) + 12345;
  for (int i = 0; i < 1000; ++i) EXPECT_LT(rng.uniformIndex(huge), huge);
  std::vector<int> counts(10, 0);
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const std::uint64_t k = rng.uniformIndex(10);
    ASSERT_LT(k, 10u);
    ++counts[k];
  }
  double chi = 0.0;
  for (int c : counts) chi += (c - n / 10.0) * (c - n / 10.0) / (n / 10.0);
  EXPECT_LT(chi, 27.9);  // χ², 9 dof, 0.1%
  // uniformInt is inclusive at both ends.
  std::set<int> ends;
  for (int i = 0; i < 2000; ++i) {
    const int v = rng.uniformInt(-2, 2);
    EXPECT_GE(v, -2);
    EXPECT_LE(v, 2);
    ends.insert(v);
  }
  EXPECT_EQ(ends, (std::set<int>{-2, -1, 0, 1, 2}));
}

TEST(Rng, Uniform01NormalBernoulli) {
  Rng rng(8);
  double sum = 0.0, sum_n = 0.0, sum_n2 = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    const double z = rng.normal();
    sum_n += z;
    sum_n2 += z * z;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);    // σ of the mean ≈ 0.0009
  EXPECT_NEAR(sum_n / n, 0.0, 0.015);  // σ ≈ 0.003
  EXPECT_NEAR(sum_n2 / n, 1.0, 0.02);  // σ ≈ 0.0045
  for (int i = 0; i < 100; ++i) {
    EXPECT_FALSE(rng.bernoulli(0.0));
    EXPECT_TRUE(rng.bernoulli(1.0));
  }
}

TEST(Rng, DeriveSeedDiffersPerStreamAndSeed) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t seed : {0ULL, 1ULL, 2ULL, 0xFFFFFFFFFFFFFFFFULL})
    for (std::uint64_t stream = 0; stream < 256; ++stream) {
      const std::uint64_t d = deriveSeed(seed, stream);
      EXPECT_EQ(d, deriveSeed(seed, stream));  // deterministic
      seeds.insert(d);
    }
  EXPECT_EQ(seeds.size(), 4u * 256u);
  // Derived streams give different sequences.
  Rng a(deriveSeed(5, 0)), b(deriveSeed(5, 1));
  EXPECT_NE(a.nextU64(), b.nextU64());
}

}  // namespace
}  // namespace qplan

namespace qplan {
namespace {

TEST(ParamsMerge, NestedMapsMergeAndScalarsReplace) {
  Params base = parseConfig("a: 1\nreward: {mu: 1, eta: 3}\nmask: none\n", "base.yaml");
  const Params over = parseConfig("reward: {mu: 0.2}\nmask: [sensor_rule]\nnew: 5\n", "over.yaml");
  base.merge(over);
  EXPECT_EQ(base.getInt("a"), 1);
  EXPECT_DOUBLE_EQ(base.child("reward").getDouble("mu"), 0.2);
  EXPECT_DOUBLE_EQ(base.child("reward").getDouble("eta"), 3.0);
  EXPECT_EQ(base.getStringList("mask", {}), std::vector<std::string>{"sensor_rule"});
  EXPECT_EQ(base.getInt("new"), 5);
  EXPECT_NO_THROW(over.rejectUnusedKeys("test"));  // merged keys count as read
}

TEST(ParamsMerge, MergedKeysMustStillBeReadByTheirConsumer) {
  Params base = parseConfig("a: 1\n", "base.yaml");
  base.merge(parseConfig("bogus: 2\n", "over.yaml"));
  base.getInt("a");
  EXPECT_THROW(base.rejectUnusedKeys("test"), ConfigError);
}

}  // namespace
}  // namespace qplan

namespace qplan {
namespace {

class BaseFiles : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  const TempDir tmp_{"qplan_base_test"};
  const std::filesystem::path dir_ = tmp_.path();
};

TEST_F(BaseFiles, ChildMergesOverItsBase) {
  write("base.yaml",
        "seed: 1\nenv:\n  width: 21\n  generator: empty\n  reward: {mu: 0.1, eta: 100}\n"
        "replay: {plugin: replay_per}\n");
  const std::string child = write(
      "child.yaml", "base: base.yaml\nenv:\n  generator: sparse\n  reward: {eta: 3}\nreplay: ~\n");
  Params p = loadConfigFile(child);
  EXPECT_FALSE(p.has("base"));
  EXPECT_FALSE(p.has("replay"));
  EXPECT_EQ(p.getInt("seed"), 1);
  Params env = p.child("env");
  EXPECT_EQ(env.getInt("width"), 21);
  EXPECT_EQ(env.getString("generator"), "sparse");
  EXPECT_EQ(env.child("reward").getDouble("mu"), 0.1);
  EXPECT_EQ(env.child("reward").getDouble("eta"), 3.0);
}

TEST_F(BaseFiles, ErrorsNameTheFileTheValueCameFrom) {
  write("base.yaml", "env:\n  width: wide\n");
  const std::string child = write("child.yaml", "base: base.yaml\nenv:\n  height: tall\n");
  Params p = loadConfigFile(child);
  try {
    p.child("env").getInt("width");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("base.yaml:2"), std::string::npos) << e.what();
  }
  try {
    p.child("env").getInt("height");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("child.yaml:3"), std::string::npos) << e.what();
  }
}

TEST_F(BaseFiles, MissingBaseAndCyclesAreClearErrors) {
  const std::string missing = write("missing.yaml", "base: nowhere.yaml\n");
  try {
    loadConfigFile(missing);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.yaml:1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nowhere.yaml"), std::string::npos) << e.what();
  }
  const std::string a = write("a.yaml", "base: b.yaml\n");
  write("b.yaml", "base: a.yaml\n");
  try {
    loadConfigFile(a);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("levels of base files"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------
// Aliases: the paper's names beside qplan's self-explaining ones
// ---------------------------------------------------------------------------

TEST(ParamsAlias, AliasIsReadUnderItsCanonicalName) {
  Params p = parseConfig(
      "training:\n"        // 1
      "  learn_step: 7\n"  // 2
      "  episodes: 3\n",   // 3
      "paper.yaml");
  Params t = p.child("training");
  t.declareAlias("learn_step", "learn_calls_per_round");
  EXPECT_TRUE(t.has("learn_calls_per_round"));
  EXPECT_FALSE(t.has("learn_step"));
  EXPECT_EQ(t.getInt("learn_calls_per_round", 50), 7);
  EXPECT_EQ(t.getInt("episodes"), 3);
  // The alias counts as used, and the key order is kept.
  EXPECT_NO_THROW(p.rejectUnusedKeys("test"));
  EXPECT_EQ(t.keys(), (std::vector<std::string>{"learn_calls_per_round", "episodes"}));
  // The config as used writes the canonical name.
  const std::string yaml = toYaml(p);
  EXPECT_CONTAINS(yaml, "learn_calls_per_round: 7");
  EXPECT_EQ(yaml.find("learn_step"), std::string::npos) << yaml;
}

TEST(ParamsAlias, CanonicalNameAndNoKeyAtAllWorkAsBefore) {
  Params p = parseConfig("learn_calls_per_round: 9\n", "qplan.yaml");
  p.declareAlias("learn_step", "learn_calls_per_round");
  EXPECT_EQ(p.getInt("learn_calls_per_round", 50), 9);
  Params empty("code");
  empty.declareAlias("learn_step", "learn_calls_per_round");
  EXPECT_EQ(empty.getInt("learn_calls_per_round", 50), 50);
  EXPECT_TRUE(empty.has("learn_calls_per_round"));
  EXPECT_FALSE(empty.has("learn_step"));
}

TEST(ParamsAlias, ErrorsNameTheKeyTheUserWrote) {
  Params p = parseConfig(
      "policy:\n"               // 1
      "  replace_size: zero\n"  // 2: the value is at column 17
      "  epsilon: {end: 2}\n",  // 3
      "paper.yaml");
  Params policy = p.child("policy");
  policy.declareAlias("replace_size", "target_update_period");
  const std::string type_error = configError([&] { policy.getInt("target_update_period", 20); });
  EXPECT_CONTAINS(type_error, "paper.yaml:2:17");
  EXPECT_CONTAINS(type_error, "policy.replace_size");
  EXPECT_EQ(type_error.find("target_update_period"), std::string::npos) << type_error;

  policy.declareAlias("epsilon", "greedy_probability");
  Params greedy = policy.child("greedy_probability");
  const std::string range_error = configError([&] { greedy.getDoubleIn("end", 0.0, 1.0, 0.95); });
  EXPECT_CONTAINS(range_error, "paper.yaml:3");
  EXPECT_CONTAINS(range_error, "policy.epsilon.end");
  EXPECT_EQ(greedy.path(), "policy.epsilon");

  // An unknown key inside an aliased map names the user's spelling too, and
  // the known keys are listed by their canonical names.
  Params q = parseConfig("policy:\n  epsilon: {strat: 0.1}\n  replace_size: 3\n", "typo.yaml");
  Params qp = q.child("policy");
  qp.declareAlias("replace_size", "target_update_period");
  qp.declareAlias("epsilon", "greedy_probability");
  qp.getInt("target_update_period", 20);
  qp.child("greedy_probability").getDouble("start", 0.0);
  const std::string unknown = configError([&] { q.rejectUnusedKeys("test"); });
  EXPECT_CONTAINS(unknown, "typo.yaml:2");
  EXPECT_CONTAINS(unknown, "policy.epsilon.strat");
  EXPECT_CONTAINS(unknown, "known keys here: start");
}

TEST(ParamsAlias, BothNamesInOneFileIsAnErrorNamingBothLines) {
  Params p = parseConfig(
      "training:\n"                     // 1
      "  learn_step: 50\n"              // 2
      "  episodes: 3\n"                 // 3
      "  learn_calls_per_round: 50\n",  // 4
      "both.yaml");
  Params t = p.child("training");
  const std::string message =
      configError([&] { t.declareAlias("learn_step", "learn_calls_per_round"); });
  EXPECT_CONTAINS(message, "both.yaml:2");
  EXPECT_CONTAINS(message, "training.learn_step");
  EXPECT_CONTAINS(message, "both.yaml:4");
  EXPECT_CONTAINS(message, "training.learn_calls_per_round");
  // Equal values are no excuse: the reader could not know which one is meant.
}

TEST(ParamsAlias, BothNamesInOneMergedFileIsAnError) {
  Params base = parseConfig("training: {episodes: 3}\n", "base.yaml");
  base.merge(parseConfig("training:\n  learn_step: 5\n  learn_calls_per_round: 6\n", "child.yaml"));
  Params t = base.child("training");
  const std::string message =
      configError([&] { t.declareAlias("learn_step", "learn_calls_per_round"); });
  EXPECT_CONTAINS(message, "child.yaml:2");
  EXPECT_CONTAINS(message, "child.yaml:3");
}

TEST(ParamsAlias, ALaterLayerOverridesEitherSpelling) {
  // A file over its base, in either direction: the later value wins.
  for (const auto& [base_key, child_key] : std::vector<std::pair<std::string, std::string>>{
           {"learn_step", "learn_calls_per_round"}, {"learn_calls_per_round", "learn_step"}}) {
    SCOPED_TRACE(base_key + " in the base, " + child_key + " over it");
    Params base = parseConfig("training:\n  " + base_key + ": 50\n  episodes: 3\n", "base.yaml");
    base.merge(parseConfig("training:\n  " + child_key + ": 10\n", "child.yaml"));
    Params t = base.child("training");
    t.declareAlias("learn_step", "learn_calls_per_round");
    EXPECT_EQ(t.keys(), (std::vector<std::string>{"learn_calls_per_round", "episodes"}));
    EXPECT_EQ(t.getInt("learn_calls_per_round"), 10);
    EXPECT_EQ(t.getInt("episodes"), 3);
    EXPECT_NO_THROW(base.rejectUnusedKeys("test"));
  }
  // A --set override with the alias over the canonical name, and back.
  Params p = parseConfig("training:\n  learn_calls_per_round: 50\n", "qplan.yaml");
  p.applyOverride("training.learn_step=10");
  Params t = p.child("training");
  t.declareAlias("learn_step", "learn_calls_per_round");
  EXPECT_EQ(t.getInt("learn_calls_per_round"), 10);
  p.applyOverride("training.learn_step=12");  // after the first read, too
  t.declareAlias("learn_step", "learn_calls_per_round");
  EXPECT_EQ(t.getInt("learn_calls_per_round"), 12);
  Params q = parseConfig("training:\n  learn_step: 50\n", "paper.yaml");
  q.applyOverride("training.learn_calls_per_round=11");
  q.child("training").declareAlias("learn_step", "learn_calls_per_round");
  EXPECT_EQ(q.child("training").getInt("learn_calls_per_round"), 11);
}

TEST(ParamsAlias, MapsGivenInDifferentLayersDeepMerge) {
  // The paper's special stage sets epsilon.increment over a base that may
  // spell the section either way; the base's other keys stay.
  Params base = parseConfig(
      "policy:\n  greedy_probability: {start: 0.2, end: 0.9, increment_per_learn_call: 0.001}\n",
      "base.yaml");
  base.merge(parseConfig("policy:\n  epsilon: {increment: 0.002}\n", "special.yaml"));
  Params policy = base.child("policy");
  policy.declareAlias("epsilon", "greedy_probability");
  Params greedy = policy.child("greedy_probability");
  greedy.declareAlias("increment", "increment_per_learn_call");
  EXPECT_EQ(greedy.keys(), (std::vector<std::string>{"start", "end", "increment_per_learn_call"}));
  EXPECT_DOUBLE_EQ(greedy.getDouble("start"), 0.2);
  EXPECT_DOUBLE_EQ(greedy.getDouble("end"), 0.9);
  EXPECT_DOUBLE_EQ(greedy.getDouble("increment_per_learn_call"), 0.002);
  EXPECT_NO_THROW(base.rejectUnusedKeys("test"));
}

}  // namespace
}  // namespace qplan
