find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests link implementations directly; conformance and loader tests go
# through dlopen like users do.
function(qplan_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest_main qplan_core qplan_warnings ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    QPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    QPLAN_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    QPLAN_TEST_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_plugins")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

qplan_test(test_mlp SOURCES test_mlp.cpp LIBS qplan_double_bp_q_impl)
