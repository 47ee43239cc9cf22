# QplanTesting: GoogleTest and the qplan_test() helper. Included by the
# top-level CMakeLists before plugins/ when QPLAN_BUILD_TESTS is on, so that
# each plugin folder can register its own unit tests (plugins/<name>/test/).
find_package(GTest REQUIRED)
include(GoogleTest)

# qplan_test(<name> SOURCES ... LIBS ...): one GoogleTest binary, discovered
# into ctest. Unit tests link plugin implementations directly; loader,
# conformance and CLI tests go through dlopen and the qplan binary like users.
# tests/support/ holds helpers shared by tests anywhere (alloc_counter.hpp).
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
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

