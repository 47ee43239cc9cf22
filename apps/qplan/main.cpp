// qplan: train, evaluate and inspect learned local planners.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "components.hpp"
#include "evaluation.hpp"
#include "qplan/config.hpp"
#include "qplan/errors.hpp"
#include "qplan/plugin_loader.hpp"
#include "qplan/rng.hpp"
#include "training.hpp"

namespace {

using namespace qplan;

/// A bar on a terminal, plain lines otherwise (CI logs, pipes).
class Progress {
 public:
  Progress() : tty_(isatty(STDERR_FILENO) != 0) {}
  ~Progress() {
    if (tty_ && drawn_) std::fputs("\n", stderr);
  }
  void operator()(double fraction, const std::string& status) {
    if (tty_) {
      const int width = 30;
      const int filled = static_cast<int>(fraction * width + 0.5);
      std::fprintf(stderr, "\r[%s%s] %3.0f%% %s\033[K", std::string(filled, '#').c_str(),
                   std::string(width - filled, '.').c_str(), 100.0 * fraction, status.c_str());
      drawn_ = true;
    } else {
      std::fprintf(stderr, "%s\n", status.c_str());
    }
    std::fflush(stderr);
  }

 private:
  bool tty_;
  bool drawn_ = false;
};

Params loadWithOverrides(const std::string& path, const std::vector<std::string>& overrides) {
  Params config = loadConfigFile(path);
  for (const auto& o : overrides) config.applyOverride(o);
  return config;
}

int runTrain(const std::string& config_path, const std::vector<std::string>& overrides,
             const std::string& out_dir, bool quiet) {
  Params config = loadWithOverrides(config_path, overrides);
  Progress progress;
  const auto result =
      app::train(config, out_dir, quiet ? app::ProgressFn() : app::ProgressFn(std::ref(progress)));
  const auto& t = result.test;
  std::printf("trained %zu rounds in %.1f s; weights: %s\n", result.rounds.size(),
              result.train_wall_seconds, result.weights_path.c_str());
  std::printf(
      "test: success %.1f%% [%.1f, %.1f] on %ld tasks; collision %.1f%%, truncation %.1f%%, "
      "deadlock %.1f%%; path ratio %.3f\n",
      100 * t.success_rate, 100 * t.success_ci95[0], 100 * t.success_ci95[1], t.episodes,
      100.0 * t.collisions / t.episodes, 100.0 * t.truncations / t.episodes,
      100.0 * t.deadlocks / t.episodes, t.path_ratio_mean);
  return 0;
}

int runEval(const std::string& config_path, const std::vector<std::string>& overrides,
            const std::string& weights, long episodes, std::uint32_t seed, bool json,
            const std::string& dump_path) {
  Params config = loadWithOverrides(config_path, overrides);
  PluginLoader loader;
  auto env = app::makeEnvironment(loader, config.child("environment"));
  auto policy = app::makePolicy(loader, config.child("policy"), *env, 0);
  policy->load(weights);

  std::ofstream dump;
  const std::string dump_tmp = dump_path + ".partial";
  if (!dump_path.empty()) {
    dump.open(dump_tmp, std::ios::trunc);
    if (!dump) throw Error(dump_path + ": cannot open for writing");
  }
  const auto report = app::evaluate(*env, *policy, TaskStream::Test, seed, episodes,
                                    dump_path.empty() ? nullptr : &dump);
  if (!dump_path.empty()) {
    dump.close();
    std::filesystem::rename(dump_tmp, dump_path);
  }
  if (json) {
    std::printf("%s\n", app::toJson(report).c_str());
  } else {
    std::printf("success %.1f%% [%.1f, %.1f] on %ld tasks; path ratio %.3f; %.2f s\n",
                100 * report.success_rate, 100 * report.success_ci95[0],
                100 * report.success_ci95[1], report.episodes, report.path_ratio_mean,
                report.wall_seconds);
  }
  return 0;
}

int runPlugins() {
  PluginLoader loader;
  std::printf("%-16s %-14s %-8s %s\n", "name", "kind", "version", "path");
  for (const auto& p : loader.list())
    std::printf("%-16s %-14s %-8s %s\n", p.name.c_str(), p.kind.c_str(), p.version.c_str(),
                p.path.c_str());
  std::string dirs;
  for (const auto& d : loader.searchPath()) dirs += (dirs.empty() ? "" : ":") + d;
  std::printf("search path: %s\n", dirs.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"qplan: learned local path planning (Double BP Q-learning and friends)"};
  cli.require_subcommand(1);

  std::string config_path, out_dir, weights, dump_path;
  bool quiet = false, json = false;
  long episodes = 1000;
  std::uint32_t seed = 0;
  std::vector<std::string> overrides;

  auto* train = cli.add_subcommand("train", "Train a policy from a YAML config");
  train->add_option("config", config_path, "YAML config")->required()->check(CLI::ExistingFile);
  train->add_option("--out", out_dir, "Output folder")->required();
  train->add_flag("--quiet", quiet, "No progress on stderr");
  train->add_option("--set", overrides, "Override a config value: key.path=value (repeatable)");

  auto* eval = cli.add_subcommand("eval", "Evaluate saved weights greedily on test tasks");
  eval->add_option("config", config_path, "YAML config")->required()->check(CLI::ExistingFile);
  eval->add_option("--weights", weights, "Weights file (.qpw)")->required();
  eval->add_option("--episodes", episodes, "Number of test tasks")
      ->check(CLI::Range(1L, 100000000L));
  eval->add_option("--seed", seed, "Test-set seed (a stream disjoint from training)")
      ->check(CLI::Range(0u, 0xFFFFFFu));
  eval->add_flag("--json", json, "Print one JSON object");
  eval->add_option("--set", overrides, "Override a config value: key.path=value (repeatable)");
  eval->add_option("--dump-episodes", dump_path, "Write one JSON line per episode");

  cli.add_subcommand("plugins", "List the plugins on the search path");

  CLI11_PARSE(cli, argc, argv);
  try {
    if (*train) return runTrain(config_path, overrides, out_dir, quiet);
    if (*eval) return runEval(config_path, overrides, weights, episodes, seed, json, dump_path);
    return runPlugins();
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "qplan: config error: %s\n", e.what());
    return 2;
  } catch (const PluginError& e) {
    std::fprintf(stderr, "qplan: plugin error: %s\n", e.what());
    return 3;
  } catch (const FileFormatError& e) {
    std::fprintf(stderr, "qplan: file error: %s\n", e.what());
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qplan: error: %s\n", e.what());
    return 1;
  }
}
