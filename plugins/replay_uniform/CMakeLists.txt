add_library(qplan_replay_uniform_impl STATIC uniform_replay.cpp)
target_include_directories(qplan_replay_uniform_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qplan_replay_uniform_impl PUBLIC qplan_core qplan::replay PRIVATE qplan_warnings)
qplan_add_plugin(NAME replay_uniform SOURCES register.cpp LIBS qplan_replay_uniform_impl)

if(QPLAN_BUILD_TESTS)
  add_subdirectory(test)
endif()
