add_library(qplan_double_bp_q_impl STATIC double_bp_q.cpp checkpoint.cpp)
target_include_directories(qplan_double_bp_q_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qplan_double_bp_q_impl PUBLIC qplan_core qplan_nn PRIVATE qplan_warnings)
# As qplan_nn's (libs/nn/CMakeLists.txt): no errno branch, no FMA contraction.
target_compile_options(qplan_double_bp_q_impl PRIVATE -fno-math-errno -ffp-contract=off)
qplan_add_plugin(NAME double_bp_q SOURCES register.cpp LIBS qplan_double_bp_q_impl
  CONFORMANCE_CASES relu_two_layers activation=relu "hidden=[8,6]")

if(QPLAN_BUILD_TESTS)
  add_subdirectory(test)
endif()
