# libqplan_bench (qplan::bench, installed with its headers qplan/bench/*.hpp):
# what `qplan bench` is, as a library over the OMPL bridge, the map loaders
# and the runtime, so that tests and C++ programs can run a bench:
# - bench_config: the bench YAML as a plain struct, validated (readBenchConfig);
# - bench_runner: tasks x planners under ompl::tools::Benchmark, into a
#   BenchSink (runBenchTasks);
# - bench_report and bench_summary: the output folder's files (BenchReport,
#   a BenchSink) and the summary computed from results.csv rows (BenchSummary);
# - bench: runBench, the whole command (run.json, the files, bench.db);
# - bench_experiments and bench_merge: `qplan bench --shard` and the merge of
#   shards, which sweep_command registers with the runtime's `qplan merge`.
# nlohmann::json appears in its headers (BenchSummary, the shard records): a
# public dependency.
add_library(qplan_bench SHARED src/bench.cpp src/bench_config.cpp src/bench_experiments.cpp
                               src/bench_merge.cpp src/bench_report.cpp src/bench_runner.cpp
                               src/bench_summary.cpp src/sweep_command.cpp)
target_include_directories(qplan_bench PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(qplan_bench PUBLIC qplan::ompl_bridge qplan::maps qplan::runtime
                                         nlohmann_json::nlohmann_json
                                  PRIVATE ZLIB::ZLIB qplan_warnings)
qplan_install_library(qplan_bench EXPORT_NAME bench EXPORT_SET qplanOmplTargets)
install(DIRECTORY include/qplan/bench DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/qplan)
