# Tests of ompl_bridge/ (libqplan_ompl_bridge): the FCL world, the OMPL
# adapters, PolicyPlanner, LocalPolicyStepper, HybridPlanner, LoadedPolicy,
# grid A*, the bench's planners and benchmark logs, the unknown-obstacle
# planners, and the rollouts that retrace grid_env's dumped episodes. Built
# only with OMPL.
if(TARGET qplan_ompl_bridge)
  qplan_test(test_fcl_world SOURCES test_fcl_world.cpp LIBS qplan_ompl_bridge qplan::maps qplan_sector3_impl)
endif()
if(TARGET qplan_ompl_bridge)
  qplan_test(test_ompl_adapters SOURCES test_ompl_adapters.cpp LIBS qplan_ompl_bridge)
  qplan_test(test_bench_planner SOURCES test_bench_planner.cpp LIBS qplan_ompl_bridge)
endif()
if(TARGET qplan_ompl_bridge)
  qplan_test(test_policy_planner SOURCES test_policy_planner.cpp LIBS qplan_ompl_bridge)
  add_dependencies(test_policy_planner qplan_sector3 qplan_ego_patch qplan_double_bp_q)
endif()
if(TARGET qplan_ompl_bridge)
  qplan_test(test_local_stepper SOURCES test_local_stepper.cpp LIBS qplan_ompl_bridge)
  add_dependencies(test_local_stepper qplan_ego_patch qplan_double_bp_q)
endif()
if(TARGET qplan_ompl_bridge)
  qplan_test(test_hybrid_example SOURCES test_hybrid_example.cpp
             LIBS qplan_ompl_bridge)
  target_include_directories(test_hybrid_example PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  add_dependencies(test_hybrid_example qplan_ego_patch qplan_double_bp_q)
  if(TARGET qplan_example_hybrid)
    target_compile_definitions(test_hybrid_example PRIVATE
      QPLAN_EXAMPLE_HYBRID="$<TARGET_FILE:qplan_example_hybrid>")
    add_dependencies(test_hybrid_example qplan_example_hybrid)
  endif()
endif()
if(TARGET qplan_ompl_bridge)
  qplan_test(test_grid_astar SOURCES test_grid_astar.cpp LIBS qplan_ompl_bridge)
endif()
# test_benchmark_log runs OMPL's ompl_benchmark_statistics.py (fetched by
# scripts/fetch-ompl-tools.sh, which scripts/install-deps.sh calls) with
# Debian's python3; a missing script fails the test, naming install-deps.sh.
if(TARGET qplan_ompl_bridge)
  # Debian's python3, as tests/CMakeLists.txt finds it for the report tests.
  find_program(QPLAN_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT QPLAN_SYSTEM_PYTHON)
    find_program(QPLAN_SYSTEM_PYTHON NAMES python3 REQUIRED)
  endif()
  qplan_test(test_benchmark_log SOURCES test_benchmark_log.cpp LIBS qplan_ompl_bridge)
  target_compile_definitions(test_benchmark_log PRIVATE
    QPLAN_OMPL_BENCHMARK_STATISTICS="${QPLAN_OMPL_BENCHMARK_STATISTICS}"
    QPLAN_SYSTEM_PYTHON="${QPLAN_SYSTEM_PYTHON}")
endif()
if(TARGET qplan_ompl_bridge)
  qplan_test(test_feature_augmenter SOURCES test_feature_augmenter.cpp
             LIBS qplan_ompl_bridge qplan::runtime nlohmann_json::nlohmann_json ZLIB::ZLIB)
  add_dependencies(test_feature_augmenter qplan_grid_env qplan_sector3 qplan_heading_one_hot
                   qplan_double_bp_q qplan_replay_per)
endif()
if(TARGET qplan_ompl_bridge)
  qplan_test(test_dump_replay SOURCES test_dump_replay.cpp
             LIBS qplan_ompl_bridge nlohmann_json::nlohmann_json ZLIB::ZLIB)
  add_dependencies(test_dump_replay qplan_sector3 qplan_ego_patch qplan_double_bp_q
                   qplan_double_q_tabular)
endif()
if(TARGET qplan_ompl_bridge)
  qplan_test(test_loaded_policy SOURCES test_loaded_policy.cpp LIBS qplan_ompl_bridge)
  add_dependencies(test_loaded_policy qplan_ego_patch qplan_double_bp_q)
endif()
if(TARGET qplan_ompl_bridge)
  qplan_test(test_planner_registry SOURCES test_planner_registry.cpp LIBS qplan_ompl_bridge)
  add_dependencies(test_planner_registry qplan_ego_patch qplan_double_bp_q)
  qplan_test(test_unknown_obstacles SOURCES test_unknown_obstacles.cpp LIBS qplan_ompl_bridge)
  add_dependencies(test_unknown_obstacles qplan_ego_patch qplan_double_bp_q)
endif()
if(TARGET qplan_ompl_bridge)
  qplan_test(test_hybrid_planner SOURCES test_hybrid_planner.cpp LIBS qplan_ompl_bridge)
  add_dependencies(test_hybrid_planner qplan_ego_patch qplan_double_bp_q)
endif()
if(TARGET qplan_ompl_bridge)
  qplan_test(test_policy_fast_path SOURCES test_policy_fast_path.cpp
             LIBS qplan_ompl_bridge qplan::maps qplan_alloc_counter)
  add_dependencies(test_policy_fast_path qplan_ego_patch qplan_double_bp_q)
endif()
