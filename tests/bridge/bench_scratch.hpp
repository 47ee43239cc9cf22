#pragma once
// Shared by the `qplan bench` config tests (test_bench_scenario_check,
// test_bench_drawn_tasks): a scratch folder, removed at the end of the test,
// and small files written into it.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace qplan_test {

struct BenchScratch {
  std::filesystem::path dir;
  explicit BenchScratch(const std::string& tag)
      : dir(std::filesystem::temp_directory_path() /
            ("qplan-bench-" + tag + "-" + std::to_string(getpid()))) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~BenchScratch() { std::filesystem::remove_all(dir); }
  BenchScratch(const BenchScratch&) = delete;
  BenchScratch& operator=(const BenchScratch&) = delete;
  /// Writes `text` to dir/name; returns the path.
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

}  // namespace qplan_test
