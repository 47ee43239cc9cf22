add_library(qplan_double_q_tabular_impl STATIC double_q_tabular.cpp checkpoint.cpp)
target_include_directories(qplan_double_q_tabular_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qplan_double_q_tabular_impl PUBLIC qplan_core PRIVATE qplan_warnings)
qplan_add_plugin(NAME double_q_tabular SOURCES register.cpp LIBS qplan_double_q_tabular_impl)

if(QPLAN_BUILD_TESTS)
  add_subdirectory(test)
endif()
