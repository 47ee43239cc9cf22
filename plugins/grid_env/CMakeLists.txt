add_library(qplan_grid_env_impl STATIC grid_env.cpp task_generator.cpp structured_maps.cpp)
target_include_directories(qplan_grid_env_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qplan_grid_env_impl PUBLIC qplan_core qplan::grid PRIVATE qplan_warnings)
qplan_add_plugin(NAME grid_env SOURCES register.cpp LIBS qplan_grid_env_impl)

if(QPLAN_BUILD_TESTS)
  add_subdirectory(test)
endif()
