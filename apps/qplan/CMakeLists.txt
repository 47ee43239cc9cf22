# The `qplan` command: main.cpp over libqplan_runtime (runtime/), plus
# `qplan bench`: bench.cpp (the command) over bench_config (the YAML as a
# struct), bench_runner (tasks x planners under ompl::tools::Benchmark) and
# bench_report (the output files), and `qplan plan`: plan_cli (its options)
# over plan_command (one query) and plan_picture (the PNG); the planners themselves come from the OMPL
# bridge's PlannerRegistry.

# `qplan bench` (issue #4 §6): needs the OMPL bridge.
if(TARGET qplan_ompl_bridge)
  # `qplan plan` (issue #11 §4): one query on any map, its picture through libpng.
  find_package(PNG REQUIRED)
  add_library(qplan_bench_app STATIC bench.cpp bench_config.cpp bench_experiments.cpp
                                     bench_merge.cpp bench_report.cpp bench_runner.cpp
                                     bench_summary.cpp merge.cpp sweep.cpp sweep_file.cpp
                                     sweep_record.cpp plan_cli.cpp plan_command.cpp
                                     plan_picture.cpp)
  target_include_directories(qplan_bench_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(qplan_bench_app PUBLIC qplan::runtime PRIVATE qplan_ompl_bridge qplan::maps
                        nlohmann_json::nlohmann_json ZLIB::ZLIB PNG::PNG
                        CLI11::CLI11 qplan_warnings)
endif()

add_executable(qplan main.cpp)
target_link_libraries(qplan PRIVATE qplan::runtime qplan_plugin_checks CLI11::CLI11 qplan_warnings)
if(TARGET qplan_bench_app)
  target_link_libraries(qplan PRIVATE qplan_bench_app)
  target_compile_definitions(qplan PRIVATE QPLAN_HAVE_BENCH=1)
endif()
set_target_properties(qplan PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS qplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
