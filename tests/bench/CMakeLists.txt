# Tests of bench/ (libqplan_bench, qplan::bench): `qplan bench` as a library
# (runBench, readBenchConfig) and through the binary: its outputs, drawn task
# sets, the checks of its config and scenario rows, names that are not paths,
# and `--shard` with the merge of its shards. Built only with OMPL.
if(NOT TARGET qplan_bench)
  return()
endif()
qplan_test(test_bench_app SOURCES test_bench_app.cpp LIBS qplan::bench)
target_compile_definitions(test_bench_app PRIVATE
  QPLAN_OMPL_BENCHMARK_STATISTICS="${QPLAN_OMPL_BENCHMARK_STATISTICS}"
  QPLAN_SYSTEM_PYTHON="${QPLAN_SYSTEM_PYTHON}"
  QPLAN_BINARY="$<TARGET_FILE:qplan>")
add_dependencies(test_bench_app qplan qplan_grid_env qplan_ego_patch qplan_double_bp_q)
qplan_test(test_bench_scenario_check SOURCES test_bench_scenario_check.cpp
           LIBS qplan::bench)
target_compile_definitions(test_bench_scenario_check PRIVATE QPLAN_BINARY="$<TARGET_FILE:qplan>")
add_dependencies(test_bench_scenario_check qplan)
qplan_test(test_bench_paths SOURCES test_bench_paths.cpp)
target_compile_definitions(test_bench_paths PRIVATE QPLAN_BINARY="$<TARGET_FILE:qplan>")
add_dependencies(test_bench_paths qplan)
qplan_test(test_bench_inputs SOURCES test_bench_inputs.cpp LIBS ZLIB::ZLIB)
add_dependencies(test_bench_inputs qplan qplan_ego_patch qplan_double_bp_q)
qplan_test(test_bench_drawn_tasks SOURCES test_bench_drawn_tasks.cpp
           LIBS qplan::bench)
target_compile_definitions(test_bench_drawn_tasks PRIVATE QPLAN_SYSTEM_PYTHON="${QPLAN_SYSTEM_PYTHON}")
# `qplan bench --shard i/N` and `qplan merge` of the shards.
foreach(name test_bench_shards test_bench_shard_names)
  qplan_sweep_test(${name})
endforeach()
