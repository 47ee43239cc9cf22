# interface_hash.three_trees (issue #21's "done when"): copies of the tree's
# header folders, one unchanged, one with a comment and blank lines added to
# qplan/sensor.hpp, one with a data member added to SensorSpec. The first two
# hash the same, the third differently, and that change fails the pinned-hash
# check (cmake/CheckInterfaceHashes.cmake) until kPluginAbiVersion is bumped and
# the pins are regenerated. Also: a GridEpisode member changes the grid hash
# only, an Agent member the crowd hash only; an edit of a header no boundary
# header includes changes nothing; a
# header a boundary header starts to include becomes part of the boundary.
#   cmake -DSOURCE_DIR=<tree> -DSCRATCH=<folder> -P three_trees.cmake
cmake_minimum_required(VERSION 3.22)
include(${SOURCE_DIR}/cmake/QplanInterfaceHash.cmake)
if(NOT SOURCE_DIR OR NOT SCRATCH)
  message(FATAL_ERROR "usage: cmake -DSOURCE_DIR=<tree> -DSCRATCH=<folder> -P three_trees.cmake")
endif()
set(check_script "${SOURCE_DIR}/cmake/CheckInterfaceHashes.cmake")
file(REMOVE_RECURSE "${SCRATCH}")

# copy(<name>): SCRATCH/<name>/{core,grid,crowd}/qplan, the tree's header folders.
function(copy name)
  file(COPY "${SOURCE_DIR}/core/include/qplan" DESTINATION "${SCRATCH}/${name}/core")
  file(COPY "${SOURCE_DIR}/libs/grid/include/qplan" DESTINATION "${SCRATCH}/${name}/grid")
  file(COPY "${SOURCE_DIR}/libs/crowd/include/qplan" DESTINATION "${SCRATCH}/${name}/crowd")
endfunction()
# edit(<name> <header> <after> <text>): puts <text> after the first <after> in
# <header>, failing when <after> is not there (the test must not pass vacuously).
function(edit name header after text)
  set(file "${SCRATCH}/${name}/${header}")
  file(READ "${file}" contents)
  string(FIND "${contents}" "${after}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${header} has no '${after}': update this test")
  endif()
  string(REPLACE "${after}" "${after}${text}" contents "${contents}")
  file(WRITE "${file}" "${contents}")
endfunction()
function(hashes core_var grid_var name)
  set(dirs "${SCRATCH}/${name}/core" "${SCRATCH}/${name}/grid")
  qplan_interface_hash(core CORE INCLUDE_DIRS ${dirs})
  qplan_interface_hash(grid GRID INCLUDE_DIRS ${dirs})
  set(${core_var} "${core}" PARENT_SCOPE)
  set(${grid_var} "${grid}" PARENT_SCOPE)
endfunction()
# pinned(<name> <mode> <hashes file> <expect rc> <expect text>): runs the check.
function(pinned name mode hashes_file expect_rc expect_text)
  execute_process(
    COMMAND "${CMAKE_COMMAND}" "-DMODE=${mode}"
            "-DINCLUDE_DIRS=${SCRATCH}/${name}/core;${SCRATCH}/${name}/grid;${SCRATCH}/${name}/crowd"
            "-DHASHES_FILE=${hashes_file}" -P "${check_script}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(all "${out}${err}")
  string(REGEX REPLACE "[ \n]+" " " flat "${all}")
  if(expect_rc EQUAL 0 AND NOT rc EQUAL 0 OR NOT expect_rc EQUAL 0 AND rc EQUAL 0)
    message(FATAL_ERROR "pinned check (${mode}) on '${name}': exit ${rc}, expected "
                        "${expect_rc}:\n${all}")
  endif()
  if(NOT flat MATCHES "${expect_text}")
    message(FATAL_ERROR "pinned check (${mode}) on '${name}' does not say '${expect_text}':\n${all}")
  endif()
endfunction()

copy(unchanged)
copy(commented)
edit(commented core/qplan/sensor.hpp "struct SensorSpec {\n"
     "\n\n  // A comment added to the boundary.\n  /* And a block\n     comment. */\n\n")
edit(commented core/qplan/sensor.hpp "#pragma once\n" "\n// A file comment.\n\n")
copy(member)
edit(member core/qplan/sensor.hpp "struct SensorSpec {\n" "  int added_member = 0;\n")

hashes(core_unchanged grid_unchanged unchanged)
hashes(core_commented grid_commented commented)
hashes(core_member grid_member member)
message(STATUS "core hashes: unchanged ${core_unchanged}, commented ${core_commented}, "
               "member ${core_member}")
if(NOT core_unchanged STREQUAL core_commented)
  message(FATAL_ERROR "a comment and blank lines in sensor.hpp changed the interface hash")
endif()
if(core_unchanged STREQUAL core_member)
  message(FATAL_ERROR "a data member added to SensorSpec did not change the interface hash")
endif()
if(NOT grid_unchanged STREQUAL grid_member OR NOT grid_unchanged STREQUAL grid_commented)
  message(FATAL_ERROR "a core header changed the grid hash")
endif()

# The pins: the unchanged and commented copies pass, the member copy fails
# until the ABI is bumped, and `update` refuses it too.
set(pins "${SOURCE_DIR}/cmake/interface_hashes.txt")
pinned(unchanged check "${pins}" 0 "as pinned")
pinned(commented check "${pins}" 0 "as pinned")
pinned(member check "${pins}" 1 "changed without a plugin ABI bump.*bump kPluginAbiVersion.*-DMODE=update")
file(COPY "${pins}" DESTINATION "${SCRATCH}/pins")
set(scratch_pins "${SCRATCH}/pins/interface_hashes.txt")
pinned(member update "${scratch_pins}" 1 "changed without a plugin ABI bump")
file(READ "${scratch_pins}" after_refusal)
file(READ "${pins}" committed)
if(NOT after_refusal STREQUAL committed)
  message(FATAL_ERROR "a refused update rewrote the pins")
endif()
file(READ "${SCRATCH}/member/core/qplan/plugin.hpp" plugin_hpp)
if(NOT plugin_hpp MATCHES "kPluginAbiVersion = ([0-9]+);")
  message(FATAL_ERROR "plugin.hpp: no kPluginAbiVersion")
endif()
math(EXPR bumped "${CMAKE_MATCH_1} + 1")
string(REGEX REPLACE "kPluginAbiVersion = [0-9]+;" "kPluginAbiVersion = ${bumped};" plugin_hpp
       "${plugin_hpp}")
file(WRITE "${SCRATCH}/member/core/qplan/plugin.hpp" "${plugin_hpp}")
pinned(member check "${scratch_pins}" 1 "kPluginAbiVersion is ${bumped} but .* pins plugin ABI.*-DMODE=update")
pinned(member update "${scratch_pins}" 0 "plugin_abi ${bumped}")
pinned(member check "${scratch_pins}" 0 "as pinned: plugin ABI ${bumped}")

# Grid: a GridEpisode member changes the grid hash, not the core hash.
copy(grid_member)
edit(grid_member grid/qplan/grid/grid_episode.hpp "struct GridEpisode {\n" "  int added_member = 0;\n")
hashes(core_g grid_g grid_member)
if(grid_g STREQUAL grid_unchanged OR NOT core_g STREQUAL core_unchanged)
  message(FATAL_ERROR "a GridEpisode member: core ${core_g} (was ${core_unchanged}), "
                      "grid ${grid_g} (was ${grid_unchanged})")
endif()
# Crowd: an Agent member changes the crowd hash, not the core or grid hash.
function(crowd_hash var name)
  qplan_interface_hash(crowd CROWD INCLUDE_DIRS "${SCRATCH}/${name}/core" "${SCRATCH}/${name}/grid"
                       "${SCRATCH}/${name}/crowd")
  set(${var} "${crowd}" PARENT_SCOPE)
endfunction()
copy(crowd_member)
edit(crowd_member crowd/qplan/crowd/crowd.hpp "struct Agent {\n" "  int added_member = 0;\n")
crowd_hash(crowd_unchanged unchanged)
crowd_hash(crowd_m crowd_member)
hashes(core_m grid_m crowd_member)
if(NOT crowd_unchanged OR crowd_m STREQUAL crowd_unchanged OR NOT core_m STREQUAL core_unchanged
   OR NOT grid_m STREQUAL grid_unchanged)
  message(FATAL_ERROR "an Agent member: crowd ${crowd_m} (was ${crowd_unchanged}), core ${core_m}, "
                      "grid ${grid_m}")
endif()
pinned(crowd_member check "${pins}" 1 "crowd interface hash .* pinned")
# Host-only headers are not the boundary: a code edit of file_io.hpp or
# shortest_path.hpp changes neither hash.
copy(host_only)
file(APPEND "${SCRATCH}/host_only/core/qplan/file_io.hpp" "namespace qplan { int host_only_edit(); }\n")
file(APPEND "${SCRATCH}/host_only/grid/qplan/grid/shortest_path.hpp" "namespace qplan { int e(); }\n")
hashes(core_h grid_h host_only)
if(NOT core_h STREQUAL core_unchanged OR NOT grid_h STREQUAL grid_unchanged)
  message(FATAL_ERROR "an edit of file_io.hpp or shortest_path.hpp changed a hash")
endif()
# A header that a boundary header starts to include is part of the boundary.
copy(closure)
edit(closure core/qplan/world.hpp "#pragma once\n" "#include \"qplan/file_io.hpp\"\n")
hashes(core_c1 grid_c1 closure)
file(APPEND "${SCRATCH}/closure/core/qplan/file_io.hpp" "namespace qplan { int now_boundary(); }\n")
hashes(core_c2 grid_c2 closure)
if(core_c1 STREQUAL core_unchanged OR core_c1 STREQUAL core_c2)
  message(FATAL_ERROR "file_io.hpp, included by world.hpp, is not hashed")
endif()
message(STATUS "interface_hash.three_trees: OK")
