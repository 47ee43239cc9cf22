#pragma once
// Shared by the sweep and sharded-bench tests (test_sweep, test_bench_shards):
// running the qplan binary and reading its outputs.
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace qplan_test {

struct CommandResult {
  int rc = -1;
  std::string output;  // stdout and stderr
};

/// Runs the shell command `command` (its stderr joined to stdout).
inline CommandResult runCommand(const std::string& command_line) {
  const std::string command = command_line + " 2>&1";
  CommandResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) r.output.append(buffer, n);
  const int status = pclose(pipe);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Runs `qplan ARGS` (ARGS: shell words, quoted by the caller) in `cwd`.
inline CommandResult runQplan(const std::string& args, const std::string& cwd = ".") {
  return runCommand("cd '" + cwd + "' && '" + std::string(QPLAN_BINARY) + "' " + args);
}

/// The lines of `text` (a command's output), without their newlines.
inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline nlohmann::json readJson(const std::string& path) {
  return nlohmann::json::parse(readText(path));
}

}  // namespace qplan_test
