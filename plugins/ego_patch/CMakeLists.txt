add_library(qplan_ego_patch_impl STATIC ego_patch_sensor.cpp)
target_include_directories(qplan_ego_patch_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qplan_ego_patch_impl PUBLIC qplan_core qplan::grid PRIVATE qplan_warnings)
qplan_add_plugin(NAME ego_patch SOURCES register.cpp LIBS qplan_ego_patch_impl
  CONFORMANCE_CASES
    small_without_occupancy patch_radius=1 occupancy_patch=false)

if(QPLAN_BUILD_TESTS)
  add_subdirectory(test)
endif()
