# point_world: a continuous, non-grid test world (README.md). It links only
# qplan_core: the proof that core and the runtime need no grid types.
add_library(qplan_point_world_impl STATIC point_world.cpp)
target_include_directories(qplan_point_world_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qplan_point_world_impl PUBLIC qplan_core PRIVATE qplan_warnings)
qplan_add_plugin(NAME point_world SOURCES register.cpp LIBS qplan_point_world_impl
  CONFORMANCE_CASES truncating max_steps=5 obstacles=4)

if(QPLAN_BUILD_TESTS)
  add_subdirectory(test)
endif()
