add_library(qplan_replay_per_impl STATIC prioritized_replay.cpp checkpoint.cpp)
target_include_directories(qplan_replay_per_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qplan_replay_per_impl PUBLIC qplan_core qplan::replay PRIVATE qplan_warnings)
qplan_add_plugin(NAME replay_per SOURCES register.cpp LIBS qplan_replay_per_impl
  CONFORMANCE_CASES rank variant=rank)

if(QPLAN_BUILD_TESTS)
  add_subdirectory(test)
endif()
