// What a run records about what produced it (docs/reliability.md, "What a
// run records"), through the qplan binary: the SHA-256 of every plugin file
// in summary.json and eval --json.
#include <cstdio>

#include "cli_support.hpp"

namespace {

using namespace qplan_cli_test;

/// The first line a shell command prints ("" when it fails).
std::string firstLineOf(const std::string& command) {
  std::FILE* pipe = popen((command + " 2>/dev/null").c_str(), "r");
  if (pipe == nullptr) return "";
  char line[512] = {};
  const bool got = std::fgets(line, sizeof line, pipe) != nullptr;
  pclose(pipe);
  std::string s = got ? line : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

std::string sha256sum(const std::string& path) {
  return firstLineOf("sha256sum " + shellQuote(path)).substr(0, 64);
}

void expectFileHashes(const nlohmann::json& plugins, const std::string& where) {
  ASSERT_FALSE(plugins.empty()) << where;
  for (const auto& p : plugins) {
    const std::string path = p.at("path");
    EXPECT_EQ(p.at("sha256").get<std::string>(), sha256sum(path)) << where << ": " << path;
  }
}

TEST_F(Cli, SummaryAndEvalRecordEachPluginFilesSha256) {
  const std::string out = dir_.file("hashed_run");
  trainInto(out);
  const nlohmann::json summary = nlohmann::json::parse(readFile(out + "/summary.json"));
  expectFileHashes(summary.at("plugins"), "summary.json");
  const nlohmann::json eval = evalJson();
  expectFileHashes(eval.at("plugins"), "eval --json");
  EXPECT_EQ(eval.at("plugins").size(), 3u) << eval.dump(2);  // environment, sensor, policy
}

}  // namespace
