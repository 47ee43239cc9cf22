# QplanTesting: GoogleTest and the qplan_test() helper. Included by the
# top-level CMakeLists before plugins/ when QPLAN_BUILD_TESTS is on, so that
# each plugin folder can register its own unit tests (plugins/<name>/test/).
find_package(GTest REQUIRED)
include(GoogleTest)

# Sanitizer builds run the same tests with the same budgets and thresholds,
# only slower (ASan about 3x, TSan 5-15x). Their presets raise this factor, and
# every ctest TIMEOUT in the tree is scaled by it through qplan_test_timeout().
set(QPLAN_TEST_TIMEOUT_SCALE 1 CACHE STRING "Factor applied to every ctest TIMEOUT (sanitizer presets raise it)")
if(NOT QPLAN_TEST_TIMEOUT_SCALE MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "QPLAN_TEST_TIMEOUT_SCALE must be a positive integer, got '${QPLAN_TEST_TIMEOUT_SCALE}'")
endif()

# qplan_test_timeout(<out-var> <seconds>): <seconds> times the scale factor.
function(qplan_test_timeout out seconds)
  math(EXPR scaled "${seconds} * ${QPLAN_TEST_TIMEOUT_SCALE}")
  set(${out} ${scaled} PARENT_SCOPE)
endfunction()

# qplan_test(<name> SOURCES ... LIBS ...): one GoogleTest binary, discovered
# into ctest. Unit tests link plugin implementations directly; loader,
# conformance and CLI tests go through dlopen and the qplan binary like users.
# tests/support/ holds helpers shared by tests anywhere (alloc_counter.hpp, the
# qplan command runner cli_support.hpp, test_util.hpp, ...).
function(qplan_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main qplan_core qplan_warnings ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE
    QPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    QPLAN_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/real_maps"
    QPLAN_BUILD_PLUGIN_DIR="${QPLAN_BUILD_PLUGIN_DIR}"
    QPLAN_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/test_plugins"
    QPLAN_BINARY="$<TARGET_FILE:qplan>")
  qplan_test_timeout(timeout 300)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout})
endfunction()

