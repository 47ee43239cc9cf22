# The pinned interface hashes (cmake/interface_hashes.txt) against the headers.
#
#   cmake -P cmake/CheckInterfaceHashes.cmake                 # check (ctest interface_hash.pinned)
#   cmake -DMODE=update -P cmake/CheckInterfaceHashes.cmake   # rewrite the file after an ABI bump
#
# The file records kPluginAbiVersion with the core, grid and crowd interface hashes
# (QplanInterfaceHash.cmake). A hash that differs from the file while
# kPluginAbiVersion is still the file's fails, and `update` refuses it: a
# boundary change needs an ABI bump, so that it is caught in review and not at
# a user's dlopen. Comments and layout do not count (docs/plugins.md).
# Optional: -DINCLUDE_DIRS=<dir;...> (default: core/include;libs/grid/include;
# libs/crowd/include of this tree) and -DHASHES_FILE=<file> (default: cmake/interface_hashes.txt), for
# tests on scratch copies.
cmake_minimum_required(VERSION 3.22)
include(${CMAKE_CURRENT_LIST_DIR}/QplanInterfaceHash.cmake)

get_filename_component(source_dir "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
if(NOT DEFINED MODE)
  set(MODE check)
endif()
if(NOT DEFINED INCLUDE_DIRS)
  set(INCLUDE_DIRS "${source_dir}/core/include" "${source_dir}/libs/grid/include"
                   "${source_dir}/libs/crowd/include")
endif()
if(NOT DEFINED HASHES_FILE)
  set(HASHES_FILE "${source_dir}/cmake/interface_hashes.txt")
endif()
set(update_command "cmake -DMODE=update -P cmake/CheckInterfaceHashes.cmake")

# kPluginAbiVersion from the qplan/plugin.hpp the include folders give.
set(plugin_hpp "")
foreach(dir IN LISTS INCLUDE_DIRS)
  if(NOT plugin_hpp AND EXISTS "${dir}/qplan/plugin.hpp")
    set(plugin_hpp "${dir}/qplan/plugin.hpp")
  endif()
endforeach()
if(NOT plugin_hpp)
  message(FATAL_ERROR "qplan/plugin.hpp is in none of ${INCLUDE_DIRS}")
endif()
file(STRINGS "${plugin_hpp}" abi_line REGEX "kPluginAbiVersion = [0-9]+;")
if(NOT abi_line MATCHES "kPluginAbiVersion = ([0-9]+)")
  message(FATAL_ERROR "${plugin_hpp} does not define kPluginAbiVersion = <number>;")
endif()
set(abi "${CMAKE_MATCH_1}")

qplan_interface_hash(core CORE INCLUDE_DIRS ${INCLUDE_DIRS})
qplan_interface_hash(grid GRID INCLUDE_DIRS ${INCLUDE_DIRS})
qplan_interface_hash(crowd CROWD INCLUDE_DIRS ${INCLUDE_DIRS})

set(pinned_abi "")
set(pinned_core "")
set(pinned_grid "")
set(pinned_crowd "")
if(EXISTS "${HASHES_FILE}")
  file(STRINGS "${HASHES_FILE}" lines REGEX "^[a-z_]+ [0-9a-f]+$")
  foreach(line IN LISTS lines)
    if(line MATCHES "^plugin_abi ([0-9]+)$")
      set(pinned_abi "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^core ([0-9a-f]+)$")
      set(pinned_core "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^grid ([0-9a-f]+)$")
      set(pinned_grid "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^crowd ([0-9a-f]+)$")
      set(pinned_crowd "${CMAKE_MATCH_1}")
    endif()
  endforeach()
endif()

set(changed "")
if(NOT core STREQUAL pinned_core)
  string(APPEND changed "  core interface hash ${core}, pinned ${pinned_core}\n")
endif()
if(NOT grid STREQUAL pinned_grid)
  string(APPEND changed "  grid interface hash ${grid}, pinned ${pinned_grid}\n")
endif()
if(NOT crowd STREQUAL pinned_crowd)
  string(APPEND changed "  crowd interface hash ${crowd}, pinned ${pinned_crowd}\n")
endif()
qplan_boundary_headers(core_headers within CORE)
qplan_boundary_headers(grid_headers within GRID)
qplan_boundary_headers(crowd_headers within CROWD)
set(headers "${core_headers};${grid_headers};${crowd_headers}")
string(REPLACE ";" ", " headers "${headers}")
if(changed AND abi STREQUAL pinned_abi)
  math(EXPR next "${abi} + 1")
  message(FATAL_ERROR
    "The plugin boundary changed without a plugin ABI bump:\n${changed}"
    "while kPluginAbiVersion is still ${abi}, the ABI ${HASHES_FILE} pins them at. "
    "Comments and layout do not count, so this is a change plugins see: a plugin built "
    "before it would be refused at load with \"built against other qplan interface "
    "headers\" although both say ABI ${abi}. The hashed headers are ${headers} and every "
    "qplan/ header they include.\n"
    "Either undo the change, or bump kPluginAbiVersion in core/include/qplan/plugin.hpp to "
    "${next} (and the places that state the ABI number: git grep -n 'ABI ${abi}'), then "
    "regenerate the pins with:\n  ${update_command}\n")
endif()

if(MODE STREQUAL "update")
  file(WRITE "${HASHES_FILE}"
"# The plugin boundary's interface hashes at the plugin ABI below (cmake/QplanInterfaceHash.cmake,
# docs/plugins.md \"Interface hash\"). Checked by the ctest interface_hash.pinned; after a
# boundary change, bump kPluginAbiVersion (core/include/qplan/plugin.hpp) and run
#   ${update_command}
plugin_abi ${abi}
core ${core}
grid ${grid}
crowd ${crowd}
")
  message(STATUS "${HASHES_FILE}: plugin_abi ${abi}, core ${core}, grid ${grid}, crowd ${crowd}")
elseif(MODE STREQUAL "check")
  if(NOT abi STREQUAL pinned_abi)
    message(FATAL_ERROR
      "kPluginAbiVersion is ${abi} but ${HASHES_FILE} pins plugin ABI '${pinned_abi}':\n"
      "${changed}regenerate the pins with:\n  ${update_command}\n")
  endif()
  message(STATUS
    "interface hashes as pinned: plugin ABI ${abi}, core ${core}, grid ${grid}, crowd ${crowd}")
else()
  message(FATAL_ERROR "MODE is check or update, not '${MODE}'")
endif()
