# Plugin-level tests: the loader against deliberately broken plugins, the
# conformance suite every plugin of a kind must pass, the `qplan` command, and
# an independent replay of dumped episodes (scripts/verify_episodes.py).

# ---- test plugins: MODULE libraries in <build>/tests/test_plugins, never installed.
set(QPLAN_TEST_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/tests/test_plugins)
set(QPLAN_TEST_PLUGIN_TARGETS "")

# qplan_test_plugin(<file name> SOURCES ... [DEFINITIONS ...] [LIBS ...]) -> qplan_<file name>.so,
# with the interface hashes of the headers it compiles against, as qplan_add_plugin's.
function(qplan_test_plugin file_name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEFINITIONS;LIBS" ${ARGN})
  set(target qplan_test_plugin_${file_name})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE qplan_core qplan_warnings ${ARG_LIBS})
  qplan_plugin_interface_hash(${target})
  target_compile_definitions(${target} PRIVATE ${ARG_DEFINITIONS})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME qplan_${file_name}
    LIBRARY_OUTPUT_DIRECTORY ${QPLAN_TEST_PLUGIN_OUTPUT_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  set(QPLAN_TEST_PLUGIN_TARGETS ${QPLAN_TEST_PLUGIN_TARGETS} ${target} PARENT_SCOPE)
endfunction()

set(test_sensor ${CMAKE_CURRENT_SOURCE_DIR}/test_plugins/test_sensor.cpp)
qplan_test_plugin(bad_abi SOURCES ${test_sensor}
  DEFINITIONS TEST_PLUGIN_NAME="bad_abi" QPLAN_PLUGIN_ABI_VERSION=999)
qplan_test_plugin(no_symbol SOURCES test_plugins/no_symbol.cpp)
qplan_test_plugin(throws_in_configure SOURCES ${test_sensor}
  DEFINITIONS TEST_PLUGIN_NAME="throws_in_configure" TEST_SENSOR_THROWS)
qplan_test_plugin(wrong_kind SOURCES ${test_sensor} DEFINITIONS TEST_PLUGIN_NAME="wrong_kind")
qplan_test_plugin(misnamed SOURCES ${test_sensor} DEFINITIONS TEST_PLUGIN_NAME="something_else")
qplan_test_plugin(kind_lie SOURCES ${test_sensor}
  DEFINITIONS TEST_PLUGIN_NAME="kind_lie" TEST_KIND_LIE)
qplan_test_plugin(unknown_kind SOURCES ${test_sensor}
  DEFINITIONS TEST_PLUGIN_NAME="unknown_kind" TEST_UNKNOWN_KIND)
qplan_test_plugin(null_descriptor SOURCES ${test_sensor}
  DEFINITIONS TEST_PLUGIN_NAME="null_descriptor" TEST_NULL_DESCRIPTOR)
qplan_test_plugin(roleless_sensor SOURCES ${test_sensor} DEFINITIONS TEST_PLUGIN_NAME="roleless_sensor")
qplan_test_plugin(nan_reading SOURCES ${test_sensor}
  DEFINITIONS TEST_PLUGIN_NAME="nan_reading" TEST_SENSOR_ROLES TEST_SENSOR_NAN)
# Interface-header drift: the same sensor compiled against copies of the
# headers, put ahead of qplan's on its include path (as a user copying and
# editing the installed headers would). qplan_plugin_interface_hash hashes what
# it really compiles against, so the descriptor carries the copy's hash.
# qplan_drifted_copy(<folder> <header> <text>): <folder>/<header> is qplan's
# <header> (core/include or libs/grid/include) with <text> put after its line
# "struct SensorSpec {" or "struct GridEpisode {".
function(qplan_drifted_copy folder header text)
  set(from ${PROJECT_SOURCE_DIR}/core/include/${header})
  if(NOT EXISTS ${from})
    set(from ${PROJECT_SOURCE_DIR}/libs/grid/include/${header})
  endif()
  file(READ ${from} contents)
  string(REGEX MATCH "\nstruct (SensorSpec|GridEpisode) {\n" anchor "${contents}")
  if(NOT anchor)
    message(FATAL_ERROR "qplan_drifted_copy: ${from} has no line 'struct SensorSpec {' or 'struct GridEpisode {'")
  endif()
  string(REPLACE "${anchor}" "${anchor}${text}" contents "${contents}")
  file(WRITE ${folder}/${header}.new "${contents}")
  configure_file(${folder}/${header}.new ${folder}/${header} COPYONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${from})
endfunction()
# A data member added to SensorSpec without an ABI bump: refused (core hash).
set(drifted_include ${CMAKE_CURRENT_BINARY_DIR}/drift/sensor_member)
qplan_drifted_copy(${drifted_include} qplan/sensor.hpp "  int drifted_member = 0;\n")
qplan_test_plugin(drifted_headers SOURCES ${test_sensor}
  DEFINITIONS TEST_PLUGIN_NAME="drifted_headers" TEST_SENSOR_ROLES)
target_include_directories(qplan_test_plugin_drifted_headers BEFORE PRIVATE ${drifted_include})
# Only comments and blank lines added: the same hash, so it loads.
set(commented_include ${CMAKE_CURRENT_BINARY_DIR}/drift/comments)
qplan_drifted_copy(${commented_include} qplan/sensor.hpp
  "\n  // A comment added to a boundary header changes nothing.\n\n  /* Nor does a\n     block comment. */\n\n")
qplan_test_plugin(commented_headers SOURCES ${test_sensor}
  DEFINITIONS TEST_PLUGIN_NAME="commented_headers" TEST_SENSOR_ROLES)
target_include_directories(qplan_test_plugin_commented_headers BEFORE PRIVATE ${commented_include})
# A member added to GridEpisode: refused (grid hash) for a plugin that links
# qplan::grid; the same headers do not matter to one that does not.
set(grid_drifted_include ${CMAKE_CURRENT_BINARY_DIR}/drift/grid_member)
qplan_drifted_copy(${grid_drifted_include} qplan/grid/grid_episode.hpp "  int drifted_member = 0;\n")
qplan_test_plugin(drifted_grid_headers SOURCES ${test_sensor} LIBS qplan::grid
  DEFINITIONS TEST_PLUGIN_NAME="drifted_grid_headers" TEST_SENSOR_ROLES)
target_include_directories(qplan_test_plugin_drifted_grid_headers BEFORE PRIVATE ${grid_drifted_include})
qplan_test_plugin(grid_drift_without_grid SOURCES ${test_sensor}
  DEFINITIONS TEST_PLUGIN_NAME="grid_drift_without_grid" TEST_SENSOR_ROLES)
target_include_directories(qplan_test_plugin_grid_drift_without_grid BEFORE PRIVATE
                           ${grid_drifted_include})
# A policy that does not learn and needs no weights (Policy without Learner).
qplan_test_plugin(straight_ahead SOURCES test_plugins/straight_ahead_policy.cpp)
# A sensor that reads NaN on some poses: check-plugin must refuse it; one that
# crashes or hangs, and one whose roles lie.
set(goal_sensor ${CMAKE_CURRENT_SOURCE_DIR}/test_plugins/goal_sensor.cpp)
qplan_test_plugin(nan_sensor SOURCES ${goal_sensor}
  DEFINITIONS TEST_PLUGIN_NAME="nan_sensor" TEST_NAN_FACING_WEST)
qplan_test_plugin(crash_sensor SOURCES ${goal_sensor}
  DEFINITIONS TEST_PLUGIN_NAME="crash_sensor" TEST_FAULTS)
qplan_test_plugin(swapped_roles SOURCES ${goal_sensor}
  DEFINITIONS TEST_PLUGIN_NAME="swapped_roles" TEST_SWAPPED_ROLES)
# A replay buffer that samples only its newest entries, by design.
qplan_test_plugin(recent_replay SOURCES test_plugins/recent_replay.cpp)
# A sensor whose readings leave their declared bounds: warned about and counted.
qplan_test_plugin(overrange_sensor SOURCES ${goal_sensor}
  DEFINITIONS TEST_PLUGIN_NAME="overrange_sensor" TEST_OVERRANGE)
# Feature augmenters with one defect each: check-plugin must refuse them.
foreach(defect out_of_bounds nan drifting)
  string(TOUPPER ${defect} upper)
  qplan_test_plugin(augmenter_${defect} SOURCES test_plugins/broken_augmenter.cpp LIBS qplan::grid
    DEFINITIONS TEST_PLUGIN_NAME="augmenter_${defect}" TEST_AUGMENTER_${upper})
endforeach()
# Not a shared object at all: list() must skip it, create() must say why.
file(MAKE_DIRECTORY ${QPLAN_TEST_PLUGIN_OUTPUT_DIR})
file(WRITE ${QPLAN_TEST_PLUGIN_OUTPUT_DIR}/qplan_not_elf.so "this is not an ELF file\n")

add_custom_target(qplan_test_plugins DEPENDS ${QPLAN_TEST_PLUGIN_TARGETS})
# What the dlopen-based tests need built, though nothing links it: the CLI and
# every plugin (cmake/QplanPlugin.cmake collects them in QPLAN_PLUGIN_TARGETS).
get_property(qplan_plugin_targets GLOBAL PROPERTY QPLAN_PLUGIN_TARGETS)
set(QPLAN_RUNTIME_TARGETS qplan ${qplan_plugin_targets})

# ---- GoogleTest binaries.
find_package(Threads REQUIRED)
qplan_test(test_plugin_loader SOURCES test_plugin_loader.cpp LIBS ${CMAKE_DL_LIBS} Threads::Threads)
add_dependencies(test_plugin_loader qplan_test_plugins ${QPLAN_RUNTIME_TARGETS})
qplan_test(test_interface_hash SOURCES test_interface_hash.cpp)
add_dependencies(test_interface_hash qplan_test_plugins ${QPLAN_RUNTIME_TARGETS})

# ---- conformance: the checks of qplan_plugin_checks on every plugin the build
# makes, with its default params and the CONFORMANCE_CASES of its
# qplan_add_plugin (in its own folder). Each case runs twice: as a
# `qplan check-plugin` ctest (check_plugin.<label>, the command a plugin
# author runs; added by qplan_add_plugin) and as GoogleTests of
# test_conformance, one per check.
get_property(conformance_labels GLOBAL PROPERTY QPLAN_CONFORMANCE_CASES)
set(conformance_cases_inc "")
foreach(label IN LISTS conformance_labels)
  get_property(plugin GLOBAL PROPERTY QPLAN_CONFORMANCE_PLUGIN_${label})
  get_property(overrides GLOBAL PROPERTY QPLAN_CONFORMANCE_OVERRIDES_${label})
  set(cpp_overrides "")
  foreach(assignment IN LISTS overrides)
    string(REPLACE "\\" "\\\\" assignment "${assignment}")
    string(REPLACE "\"" "\\\"" assignment "${assignment}")
    string(APPEND cpp_overrides "\"${assignment}\", ")
  endforeach()
  string(APPEND conformance_cases_inc "    {\"${label}\", \"${plugin}\", {${cpp_overrides}}},\n")
endforeach()
# The test policy that does not learn passes every check that applies to it.
add_test(NAME check_plugin.straight_ahead
         COMMAND $<TARGET_FILE:qplan> check-plugin $<TARGET_FILE:qplan_test_plugin_straight_ahead>)
qplan_test_timeout(check_timeout 300)
set_tests_properties(check_plugin.straight_ahead PROPERTIES TIMEOUT ${check_timeout})
# The malloc interposer is in the allocation checker, not in qplan.
set(checker_interposes ON)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[a-z,]*(address|thread)")
  set(checker_interposes OFF)
endif()
add_test(NAME check_plugin.allocation_interposer_only_in_the_checker
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DQPLAN=$<TARGET_FILE:qplan>
                 -DCHECKER=$<TARGET_FILE:qplan_check_allocations>
                 -DCHECKER_INTERPOSES=${checker_interposes}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/no_interposer.cmake)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/conformance_cases.inc.new "${conformance_cases_inc}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/conformance_cases.inc.new
               ${CMAKE_CURRENT_BINARY_DIR}/conformance_cases.inc COPYONLY)

qplan_test(test_conformance SOURCES test_conformance.cpp
           LIBS qplan_plugin_checks qplan_alloc_counter qplan::grid)
target_include_directories(test_conformance PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(test_conformance ${qplan_plugin_targets})

qplan_test(test_grid_episode_source SOURCES test_grid_episode_source.cpp LIBS qplan::grid)
add_dependencies(test_grid_episode_source qplan_grid_env qplan_sector3)

qplan_test(test_cli SOURCES test_cli.cpp LIBS nlohmann_json::nlohmann_json)
qplan_test(test_cli_plugins SOURCES test_cli_plugins.cpp LIBS nlohmann_json::nlohmann_json)
qplan_test(test_check_augmenter SOURCES test_check_augmenter.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_check_augmenter qplan_test_plugins ${QPLAN_RUNTIME_TARGETS})
add_dependencies(test_cli_plugins qplan_test_plugins ${QPLAN_RUNTIME_TARGETS})
add_dependencies(test_cli qplan_test_plugins ${QPLAN_RUNTIME_TARGETS})
qplan_test(test_cli_checks SOURCES test_cli_checks.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_checks qplan_test_plugins ${QPLAN_RUNTIME_TARGETS})
qplan_test(test_cli_plugin_params SOURCES test_cli_plugin_params.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_plugin_params ${QPLAN_RUNTIME_TARGETS})
if(TARGET qplan_bench)
  target_compile_definitions(test_cli_plugin_params PRIVATE QPLAN_TEST_BENCH=1)
endif()
qplan_test(test_cli_faults SOURCES test_cli_faults.cpp
           LIBS nlohmann_json::nlohmann_json qplan::core ZLIB::ZLIB)
add_dependencies(test_cli_faults ${QPLAN_RUNTIME_TARGETS})
if(TARGET qplan_bench)
  target_compile_definitions(test_cli_faults PRIVATE QPLAN_TEST_BENCH=1)
endif()
qplan_test(test_cli_sizes SOURCES test_cli_sizes.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_sizes ${QPLAN_RUNTIME_TARGETS})
qplan_test(test_cli_inputs SOURCES test_cli_inputs.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_inputs ${QPLAN_RUNTIME_TARGETS})
qplan_test(test_cli_paths SOURCES test_cli_paths.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_paths ${QPLAN_RUNTIME_TARGETS})
qplan_test(test_cli_clipping SOURCES test_cli_clipping.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_clipping qplan_test_plugins ${QPLAN_RUNTIME_TARGETS})
qplan_test(test_cli_records SOURCES test_cli_records.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_records ${QPLAN_RUNTIME_TARGETS})
if(TARGET qplan_bench)
  # `qplan plan`; the test decodes its PNG with libpng.
  find_package(PNG REQUIRED)
  qplan_test(test_cli_plan SOURCES test_cli_plan.cpp LIBS nlohmann_json::nlohmann_json PNG::PNG)
  target_compile_definitions(test_cli_plan PRIVATE QPLAN_SYSTEM_PYTHON="${QPLAN_SYSTEM_PYTHON}")
  add_dependencies(test_cli_plan ${QPLAN_RUNTIME_TARGETS})
endif()

# ---- scripts/verify_episodes.py: an independent replay of `qplan eval --dump-episodes`.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(verify_script ${PROJECT_SOURCE_DIR}/scripts/verify_episodes.py)
  set(expect ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.py)
  set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/verify_episodes)

  # Train a tiny config, dump 50 greedy test episodes, replay them all.
  add_test(NAME verify_episodes.trained_dump
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/trained_dump_check.py
            --qplan $<TARGET_FILE:qplan> --verifier ${verify_script}
            --config ${PROJECT_SOURCE_DIR}/configs/paper/empty.yaml --work ${work}/trained
            --episodes 50)
  # Hand-made dumps: the valid one must pass with exact counts, every tampered
  # one must be rejected with exit code 1 and a summary line (not a crash).
  add_test(NAME verify_episodes.valid_fixture
    COMMAND ${Python3_EXECUTABLE} ${expect} --exit 0
            --stdout "^5 episodes, 2 successes verified, 0 failed$"
            -- ${Python3_EXECUTABLE} ${verify_script} ${data}/valid.jsonl)
  # Turning in place (actions 3 and 4, "action_set": "paper3_plus_spin"): the
  # committed rooms dump replays in full; a spin without the action set does not.
  add_test(NAME verify_episodes.spin_dump
    COMMAND ${Python3_EXECUTABLE} ${expect} --exit 0
            --stdout "^500 episodes, 242 successes verified, 0 failed$"
            -- ${Python3_EXECUTABLE} ${verify_script}
               ${PROJECT_SOURCE_DIR}/docs/results/curriculum/rooms/double_bp_q/mixed/test_episodes.jsonl.gz)
  set_tests_properties(verify_episodes.spin_dump PROPERTIES TIMEOUT 120)
  foreach(tampered success_not_on_goal success_through_wall success_cuts_corner pose_mismatch
                   collision_without_collision action_after_collision spin_without_action_set)
    add_test(NAME verify_episodes.rejects_${tampered}
      COMMAND ${Python3_EXECUTABLE} ${expect} --exit 1
              --stdout "^1 episodes, 0 successes verified, 1 failed$"
              -- ${Python3_EXECUTABLE} ${verify_script} ${data}/tampered_${tampered}.jsonl)
  endforeach()
  qplan_test_timeout(timeout 120)
  set_tests_properties(verify_episodes.trained_dump PROPERTIES TIMEOUT ${timeout})

  # Exact resume (docs/reliability.md): kill -9 at seeded moments, resume,
  # byte-identical outputs. Tiny budgets derived from the committed configs.
  set(resume_check ${CMAKE_CURRENT_SOURCE_DIR}/resume_check.py)
  set(tiny --set training.episodes=80 --set training.start_step=200 --set training.batch_size=32
           --set training.learn_step=20 --set training.eval_episodes=5
           --set training.test_episodes=20 --set training.checkpoint_every=1
           --set training.checkpoint_seconds=0)
  add_test(NAME resume.double_bp_q_per
    COMMAND ${Python3_EXECUTABLE} ${resume_check} --qplan $<TARGET_FILE:qplan> --seed 1
            --config ${PROJECT_SOURCE_DIR}/configs/paper/empty.yaml --work ${work}/../resume/per
            ${tiny} --set replay.capacity=2000)
  add_test(NAME resume.double_bp_q_uniform
    COMMAND ${Python3_EXECUTABLE} ${resume_check} --qplan $<TARGET_FILE:qplan> --seed 2
            --config ${PROJECT_SOURCE_DIR}/tests/plugin/data/uniform_empty.yaml
            --work ${work}/../resume/uniform ${tiny} --set replay.capacity=2000)
  add_test(NAME resume.double_q_tabular
    COMMAND ${Python3_EXECUTABLE} ${resume_check} --qplan $<TARGET_FILE:qplan> --seed 3
            --config ${PROJECT_SOURCE_DIR}/tests/plugin/data/tabular_empty.yaml
            --work ${work}/../resume/tabular ${tiny} --set training.episodes=200)
  # Clipped readings (a goal_distance bound of 5 cells) are counted across resumes.
  add_test(NAME resume.clipped_readings
    COMMAND ${Python3_EXECUTABLE} ${resume_check} --qplan $<TARGET_FILE:qplan> --seed 5
            --config ${PROJECT_SOURCE_DIR}/configs/paper/empty.yaml --work ${work}/../resume/clipped
            ${tiny} --set replay.capacity=2000 --set environment.sensor.goal_distance_max=5
            --expect-clipped)
  add_test(NAME resume.curriculum
    COMMAND ${Python3_EXECUTABLE} ${resume_check} --qplan $<TARGET_FILE:qplan> --seed 4
            --mode curriculum --config ${PROJECT_SOURCE_DIR}/configs/paper/curriculum.yaml
            --work ${work}/../resume/curriculum ${tiny} --set training.episodes=20 --stage sparse)
  add_test(NAME run_folder.rules
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_folder_check.py
            --qplan $<TARGET_FILE:qplan> --config ${PROJECT_SOURCE_DIR}/configs/paper/empty.yaml
            --work ${work}/../run_folder ${tiny})
  qplan_test_timeout(timeout 300)
  set_tests_properties(resume.double_bp_q_per resume.double_bp_q_uniform resume.double_q_tabular
                       resume.clipped_readings resume.curriculum run_folder.rules PROPERTIES TIMEOUT ${timeout})
else()
  message(WARNING "python3 not found: verify_episodes tests are not registered")
endif()

# ---- the APIs documented as thread safe, from several threads (run under tsan too).
qplan_test(test_thread_safety SOURCES test_thread_safety.cpp LIBS qplan::grid Threads::Threads)
add_dependencies(test_thread_safety qplan_sector3 qplan_ego_patch qplan_heading_one_hot)
