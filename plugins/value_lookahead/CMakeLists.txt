# value_lookahead: a state-value network with CADRL/SARL's one-step look-ahead
# over a crowd world's predicted step (README.md).
add_library(qplan_value_lookahead_impl STATIC value_lookahead.cpp)
target_include_directories(qplan_value_lookahead_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qplan_value_lookahead_impl PUBLIC qplan_core qplan::crowd qplan_nn
  PRIVATE qplan_warnings)
qplan_add_plugin(NAME value_lookahead SOURCES register.cpp LIBS qplan_value_lookahead_impl
  CONFORMANCE_SETS environment.plugin=crowd_env environment.sensor.plugin=agent_states
  "hidden=[16]" environment.humans.count=2)

if(QPLAN_BUILD_TESTS)
  add_subdirectory(test)
endif()
