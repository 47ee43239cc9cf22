#pragma once
// Shared by the `qplan bench` config tests (test_bench_scenario_check,
// test_bench_drawn_tasks): a scratch folder, removed at the end of the test,
// and small files written into it.
#include <filesystem>
#include <fstream>
#include <string>

#include "qplan/temp_dir.hpp"

namespace qplan_test {

struct BenchScratch {
  qplan::TempDir tmp;
  std::filesystem::path dir;
  explicit BenchScratch(const std::string& tag) : tmp("qplan-bench-" + tag), dir(tmp.path()) {}
  /// Writes `text` to dir/name; returns the path.
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

}  // namespace qplan_test
