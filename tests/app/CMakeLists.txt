# Tests of apps/qplan's own build: the malloc interposer is linked into the
# allocation checker (qplan_check_allocations), not into the shipped qplan.
set(checker_interposes ON)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[a-z,]*(address|thread)")
  set(checker_interposes OFF)
endif()
add_test(NAME check_plugin.allocation_interposer_only_in_the_checker
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DQPLAN=$<TARGET_FILE:qplan>
                 -DCHECKER=$<TARGET_FILE:qplan_check_allocations>
                 -DCHECKER_INTERPOSES=${checker_interposes}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/no_interposer.cmake)
