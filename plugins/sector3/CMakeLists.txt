add_library(qplan_sector3_impl STATIC sector_sensor.cpp)
    target_include_directories(qplan_sector3_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
        target_link_libraries(qplan_sector3_impl PUBLIC qplan_core qplan::grid PRIVATE qplan_warnings)
            qplan_add_plugin(NAME sector3 SOURCES register.cpp LIBS qplan_sector3_impl)

if(QPLAN_BUILD_TESTS)
  add_subdirectory(test)
endif()
