# The allocation interposer (qplan_alloc_counter) is in the allocation checker,
# never in the shipped qplan binary: `nm -D --defined-only` of qplan lists no
# malloc family, and (unless a sanitizer owns malloc) the checker's does, so
# that this test can tell the two apart.
# cmake -DNM=nm -DQPLAN=<qplan> -DCHECKER=<qplan_check_allocations>
#       -DCHECKER_INTERPOSES=ON|OFF -P no_interposer.cmake
set(symbols malloc calloc realloc free)
function(defined_allocators binary out)
  execute_process(COMMAND ${NM} -D --defined-only ${binary} OUTPUT_VARIABLE listing
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} -D --defined-only ${binary} failed (${rc})")
  endif()
  set(found "")
  foreach(symbol ${symbols})
    if(listing MATCHES "[ \t][TtWi] ${symbol}\n")
      list(APPEND found ${symbol})
    endif()
  endforeach()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

defined_allocators(${QPLAN} in_qplan)
if(in_qplan)
  message(FATAL_ERROR "${QPLAN} defines ${in_qplan}: the allocation interposer is linked into qplan")
endif()
defined_allocators(${CHECKER} in_checker)
if(CHECKER_INTERPOSES AND NOT in_checker STREQUAL "malloc;calloc;realloc;free")
  message(FATAL_ERROR "${CHECKER} defines only '${in_checker}' of ${symbols}: it does not interpose malloc")
endif()
message(STATUS "qplan defines none of ${symbols}; the allocation checker defines '${in_checker}'")
