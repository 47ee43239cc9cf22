# The runtime (trainer, evaluator, config -> plugins) as a library so tests
# can drive it, and the `qplan` command on top.
add_library(qplan_runtime STATIC components.cpp curriculum.cpp episode_dump.cpp evaluation.cpp
                              process.cpp training.cpp)
target_include_directories(qplan_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qplan_runtime PUBLIC qplan_core PRIVATE nlohmann_json::nlohmann_json
                                                               ZLIB::ZLIB qplan_warnings)

# `qplan bench` (issue #4 §6): needs the OMPL bridge.
if(TARGET qplan_bench_support)
  add_library(qplan_bench_app STATIC bench.cpp)
  target_link_libraries(qplan_bench_app PUBLIC qplan_runtime PRIVATE qplan_bench_support
                        qplan_policy_planner nlohmann_json::nlohmann_json ZLIB::ZLIB qplan_warnings)
endif()

add_executable(qplan main.cpp)
target_link_libraries(qplan PRIVATE qplan_runtime CLI11::CLI11 qplan_warnings)
if(TARGET qplan_bench_app)
  target_link_libraries(qplan PRIVATE qplan_bench_app)
  target_compile_definitions(qplan PRIVATE QPLAN_HAVE_BENCH=1)
endif()
set_target_properties(qplan PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS qplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
