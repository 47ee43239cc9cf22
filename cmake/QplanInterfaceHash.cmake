# The plugin boundary's interface hashes (docs/plugins.md, "Interface hash").
#
# Three hashes, each the SHA-256 (first 16 hex digits) of a set of headers:
#  - core: the headers whose types cross the plugin boundary (qplan_boundary_headers)
#    plus every qplan/*.hpp they include (a header a boundary header includes is
#    part of the boundary);
#  - grid: libs/grid's boundary types (GridMap, GridEpisode, GridEpisodeSource, FeatureAugmenter),
#    qplan/grid/grid_episode.hpp, grid_map.hpp and feature_augmenter.hpp plus every
#    qplan/grid/*.hpp they include. Only
#    plugins that link qplan::grid (which defines QPLAN_LINKS_GRID for its users)
#    carry it, and only they are checked against it;
#  - crowd: libs/crowd's boundary headers (Agent, Crowd, CrowdWorldSource,
#    CrowdWorldQuery, WallIndex: what a crowd plugin and libqplan_crowd share),
#    qplan/crowd/crowd_world.hpp and wall_index.hpp plus every qplan/crowd/*.hpp
#    they include; carried by, and checked for, the plugins that link
#    qplan::crowd (QPLAN_LINKS_CROWD), as for grid.
# Each header counts as its include path and its text without comments and
# without layout: comments, blank lines, indentation and the spaces between an
# identifier and a punctuator change nothing; string and character literals
# (comment markers in them included) count byte for byte. The generated
# qplan/interface_hash.hpp is never hashed.
#
# Functions:
#   qplan_interface_hash(<out_var> CORE|GRID|CROWD INCLUDE_DIRS <dir>... [FILES_VAR <var>]
#                        [MISSING_VAR <var>])
#     The hash of the boundary headers as found in <dir>... (first folder wins, as
#     for the compiler's -I). GRID (CROWD) gives "" when the folders hold no grid
#     (crowd) headers.
#     A boundary header found nowhere is a fatal error, or with MISSING_VAR an
#     empty hash and the reason in <var>.
#   qplan_write_interface_hash_header(<output_header> INCLUDE_DIRS <dir>...)
#     Writes qplan/interface_hash.hpp (kInterfaceHash, kGridInterfaceHash,
#     kCrowdInterfaceHash).
#   qplan_plugin_interface_hash(<target>)
#     At build time, hashes the headers <target> really compiles against (the
#     include folders of its INCLUDE_DIRECTORIES, its own and those of what it
#     links, in that order) into a generated source that QPLAN_REGISTER_PLUGIN's
#     descriptor uses. qplan_add_plugin calls it.
# Run as a script (cmake -P) it is that build step.
include_guard(GLOBAL)
cmake_policy(VERSION 3.18...3.22)

# qplan_boundary_headers(<seeds_var> <within_var> CORE|GRID): the boundary
# headers of a scope, and the regex of the includes its closure follows.
# (Functions, not variables: include_guard(GLOBAL) would hide variables from
# directories that include this file after the first.)
function(qplan_boundary_headers seeds_var within_var scope)
  if(scope STREQUAL "CORE")
    set(${seeds_var}
        qplan/action_mask.hpp qplan/environment.hpp qplan/errors.hpp qplan/learner.hpp qplan/params.hpp
        qplan/plugin.hpp qplan/policy.hpp qplan/replay_buffer.hpp qplan/sensor.hpp
        qplan/state_file.hpp qplan/types.hpp qplan/weights_file.hpp qplan/world.hpp PARENT_SCOPE)
    set(${within_var} "^qplan/[^/]+\\.hpp$" PARENT_SCOPE)
  elseif(scope STREQUAL "GRID")
    set(${seeds_var} qplan/grid/grid_episode.hpp qplan/grid/grid_map.hpp
        qplan/grid/feature_augmenter.hpp PARENT_SCOPE)
    set(${within_var} "^qplan/grid/[^/]+\\.hpp$" PARENT_SCOPE)
  elseif(scope STREQUAL "CROWD")
    set(${seeds_var} qplan/crowd/crowd_world.hpp qplan/crowd/wall_index.hpp PARENT_SCOPE)
    set(${within_var} "^qplan/crowd/[^/]+\\.hpp$" PARENT_SCOPE)
  else()
    message(FATAL_ERROR "qplan_boundary_headers: scope '${scope}' is none of CORE, GRID, CROWD")
  endif()
endfunction()

# _qplan_strip_header(<text_var> <includes_var> <file>): the file's text without
# comments and layout, and the paths its #include directives name.
function(_qplan_strip_header text_var includes_var file)
  file(READ "${file}" text)
  string(REPLACE "\r" "" text "${text}")
  string(REPLACE "\\\n" "" text "${text}")  # line splices come before comments
  set(out "")
  set(includes "")
  while(NOT text STREQUAL "")
    string(REGEX MATCH "^[^/\"']+" run "${text}")
    string(LENGTH "${run}" n)
    if(n GREATER 0)
      string(APPEND out "${run}")
      string(SUBSTRING "${text}" ${n} -1 text)
      continue()
    endif()
    string(SUBSTRING "${text}" 0 2 two)
    string(LENGTH "${out}" out_length)
    set(tail "${out}")
    if(out_length GREATER 24)
      math(EXPR from "${out_length} - 24")
      string(SUBSTRING "${out}" ${from} -1 tail)
    endif()
    if(two STREQUAL "//")  # to the end of the line, which stays
      string(FIND "${text}" "\n" end)
      if(end EQUAL -1)
        set(text "")
      else()
        string(SUBSTRING "${text}" ${end} -1 text)
      endif()
      string(APPEND out " ")
      continue()
    elseif(two STREQUAL "/*")  # a block comment is one space
      string(FIND "${text}" "*/" end)
      if(end EQUAL -1)
        set(text "")
      else()
        math(EXPR end "${end} + 2")
        string(SUBSTRING "${text}" ${end} -1 text)
      endif()
      string(APPEND out " ")
      continue()
    endif()
    string(SUBSTRING "${text}" 0 1 first)
    set(literal "")
    if(first STREQUAL "/")
      string(APPEND out "/")
      string(SUBSTRING "${text}" 1 -1 text)
      continue()
    elseif(first STREQUAL "'" AND tail MATCHES "[A-Za-z0-9_]$"
           AND NOT tail MATCHES "(^|[^A-Za-z0-9_])(u8|u|U|L)$")
      string(APPEND out "'")  # a digit separator (1'000)
      string(SUBSTRING "${text}" 1 -1 text)
      continue()
    elseif(first STREQUAL "\"" AND tail MATCHES "(^|[^A-Za-z0-9_])(u8|u|U|L)?R$"
           AND text MATCHES "^\"([^()\\\\ \n]*)\\(")  # raw string R"d(...)d"
      string(FIND "${text}" ")${CMAKE_MATCH_1}\"" end)
      if(end EQUAL -1)
        set(literal "${text}")
      else()
        string(LENGTH ")${CMAKE_MATCH_1}\"" close)
        math(EXPR end "${end} + ${close}")
        string(SUBSTRING "${text}" 0 ${end} literal)
      endif()
    elseif(text MATCHES "^${first}([^${first}\\\\\n]|\\\\.)*${first}")
      set(literal "${CMAKE_MATCH_0}")
    else()  # unterminated: the rest of the line
      string(REGEX MATCH "^[^\n]*" literal "${text}")
    endif()
    string(LENGTH "${literal}" n)
    string(SUBSTRING "${text}" ${n} -1 text)
    if(first STREQUAL "\"" AND tail MATCHES "#[ \t]*include[ \t]*$" AND n GREATER 2)
      math(EXPR inner "${n} - 2")
      string(SUBSTRING "${literal}" 1 ${inner} path)
      list(APPEND includes "${path}")
    endif()
    # Hex, so that the layout rules below cannot touch a literal's bytes.
    string(HEX "${literal}" hex)
    string(APPEND out "${first}${hex}${first}")
  endwhile()

  # Layout: a directive keeps its own line; everything else is one line of
  # tokens separated by single spaces, none between a punctuator and an
  # identifier, number or literal (but "f (x)" stays apart from "f(x)", which
  # differ in a #define).
  string(ASCII 1 mark)
  string(REPLACE "\t" " " out "\n${out}\n")
  string(REGEX REPLACE "\n *#([^\n]*)" "${mark}#\\1${mark}" out "${out}")
  string(REPLACE "\n" " " out "${out}")
  string(REGEX REPLACE " *${mark}[ ${mark}]*" "\n" out "${out}")
  string(REGEX REPLACE " +" " " out "${out}")
  string(REGEX REPLACE "([A-Za-z0-9_\"']) ([^A-Za-z0-9_\"' \n(])" "\\1\\2" out "${out}")
  string(REGEX REPLACE "([^A-Za-z0-9_\"' \n]) ([A-Za-z0-9_\"'])" "\\1\\2" out "${out}")
  string(STRIP "${out}" out)
  string(REGEX MATCHALL "(^|\n)#include<[^>\n]*>" angled "${out}")
  foreach(line IN LISTS angled)
    string(REGEX REPLACE ".*#include<([^>\n]*)>" "\\1" path "${line}")
    list(APPEND includes "${path}")
  endforeach()
  set(${text_var} "${out}" PARENT_SCOPE)
  set(${includes_var} "${includes}" PARENT_SCOPE)
endfunction()

function(qplan_interface_hash out_var scope)
  cmake_parse_arguments(ARG "" "FILES_VAR;MISSING_VAR" "INCLUDE_DIRS" ${ARGN})
  qplan_boundary_headers(queue within ${scope})
  if(scope STREQUAL "GRID" OR scope STREQUAL "CROWD")  # no such headers at all: no hash
    set(any_seed FALSE)
    foreach(dir IN LISTS ARG_INCLUDE_DIRS)
      foreach(seed IN LISTS queue)
        if(EXISTS "${dir}/${seed}")
          set(any_seed TRUE)
        endif()
      endforeach()
    endforeach()
    if(NOT any_seed)
      set(${out_var} "" PARENT_SCOPE)
      if(ARG_FILES_VAR)
        set(${ARG_FILES_VAR} "" PARENT_SCOPE)
      endif()
      return()
    endif()
  endif()
  set(seen "")
  set(files "")
  set(entries "")
  while(queue)
    list(POP_FRONT queue header)
    if(header IN_LIST seen OR header STREQUAL "qplan/interface_hash.hpp")
      continue()
    endif()
    list(APPEND seen "${header}")
    set(found "")
    foreach(dir IN LISTS ARG_INCLUDE_DIRS)
      if(EXISTS "${dir}/${header}" AND NOT IS_DIRECTORY "${dir}/${header}")
        set(found "${dir}/${header}")
        break()
      endif()
    endforeach()
    if(NOT found)
      set(missing "${header} is in none of the include folders ${ARG_INCLUDE_DIRS}")
      if(NOT ARG_MISSING_VAR)
        message(FATAL_ERROR "qplan_interface_hash: ${missing}")
      endif()
      set(${ARG_MISSING_VAR} "${missing}" PARENT_SCOPE)
      set(${out_var} "" PARENT_SCOPE)
      return()
    endif()
    list(APPEND files "${found}")
    _qplan_strip_header(text includes "${found}")
    string(SHA256 digest "${header}\n${text}\n")
    list(APPEND entries "${header}=${digest}")
    foreach(included IN LISTS includes)
      if(included MATCHES "${within}")
        list(APPEND queue "${included}")
      endif()
    endforeach()
  endwhile()
  list(SORT entries)
  string(REPLACE ";" "\n" joined "${entries}")
  string(SHA256 digest "${joined}\n")
  string(SUBSTRING "${digest}" 0 16 digest)
  set(${out_var} "${digest}" PARENT_SCOPE)
  if(ARG_FILES_VAR)
    set(${ARG_FILES_VAR} "${files}" PARENT_SCOPE)
  endif()
endfunction()

function(qplan_write_interface_hash_header output_header)
  cmake_parse_arguments(ARG "" "" "INCLUDE_DIRS" ${ARGN})
  qplan_interface_hash(hash CORE INCLUDE_DIRS ${ARG_INCLUDE_DIRS} FILES_VAR core_files)
  qplan_interface_hash(grid_hash GRID INCLUDE_DIRS ${ARG_INCLUDE_DIRS} FILES_VAR grid_files)
  qplan_interface_hash(crowd_hash CROWD INCLUDE_DIRS ${ARG_INCLUDE_DIRS} FILES_VAR crowd_files)
  if(NOT grid_hash OR NOT crowd_hash)
    message(FATAL_ERROR
      "qplan_write_interface_hash_header: no grid or crowd headers in ${ARG_INCLUDE_DIRS}")
  endif()
  # Re-run CMake when a hashed header changes, so the hash is never stale.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${core_files} ${grid_files}
                                                                 ${crowd_files})
  file(CONFIGURE OUTPUT "${output_header}" CONTENT
"#pragma once
// Generated by CMake (cmake/QplanInterfaceHash.cmake) from qplan's plugin
// boundary headers. Do not edit.
namespace qplan {
/// Hash of the core boundary headers this code was compiled against.
inline constexpr const char* kInterfaceHash = \"@hash@\";
/// Hash of libs/grid's boundary headers (GridMap, GridEpisode, FeatureAugmenter), checked for
/// plugins that link qplan::grid.
inline constexpr const char* kGridInterfaceHash = \"@grid_hash@\";
/// Hash of libs/crowd's boundary headers (crowd_world.hpp, wall_index.hpp), checked for
/// plugins that link qplan::crowd.
inline constexpr const char* kCrowdInterfaceHash = \"@crowd_hash@\";
}  // namespace qplan
" @ONLY)
endfunction()

function(qplan_plugin_interface_hash target)
  set(module "${CMAKE_CURRENT_FUNCTION_LIST_FILE}")
  set(dir "${CMAKE_CURRENT_BINARY_DIR}/qplan_interface_hash/${target}")
  # Evaluated at generate time, so include folders added after this call count.
  file(GENERATE OUTPUT "${dir}/include_dirs.txt"
       CONTENT "$<JOIN:$<TARGET_PROPERTY:${target},INCLUDE_DIRECTORIES>,\n>\n" TARGET ${target})
  add_custom_command(
    OUTPUT "${dir}/interface_hash.cpp"
    COMMAND "${CMAKE_COMMAND}" "-DQPLAN_HASH_TARGET=${target}" "-DQPLAN_HASH_DIR=${dir}"
            -P "${module}"
    DEPENDS "${dir}/include_dirs.txt" "${module}"
    DEPFILE "${dir}/interface_hash.d"
    COMMENT "Hashing the qplan boundary headers ${target} compiles against"
    VERBATIM)
  target_sources(${target} PRIVATE "${dir}/interface_hash.cpp")
  target_compile_definitions(${target} PRIVATE QPLAN_PLUGIN_HASH_FROM_BUILD)
endfunction()

# The build step of qplan_plugin_interface_hash: QPLAN_HASH_DIR/include_dirs.txt
# -> QPLAN_HASH_DIR/interface_hash.cpp and its depfile.
if(CMAKE_SCRIPT_MODE_FILE STREQUAL CMAKE_CURRENT_LIST_FILE AND DEFINED QPLAN_HASH_DIR)
  file(STRINGS "${QPLAN_HASH_DIR}/include_dirs.txt" dirs)
  qplan_interface_hash(hash CORE INCLUDE_DIRS ${dirs} FILES_VAR core_files)
  # A library hash, or a value that stops the build of a plugin linking the
  # library whose headers are missing: <prefix>_value.
  foreach(lib grid crowd)
    string(TOUPPER ${lib} scope)
    set(${lib}_missing "")
    qplan_interface_hash(${lib}_hash ${scope} INCLUDE_DIRS ${dirs} FILES_VAR ${lib}_files
                         MISSING_VAR ${lib}_missing)
    if(${lib}_hash)
      set(${lib}_value "\"${${lib}_hash}\"")
    else()  # only an error when the plugin links the library
      if(NOT ${lib}_missing)
        set(${lib}_missing "no qplan/${lib} headers in its include folders ${dirs}")
      endif()
      string(REPLACE "\"" "'" ${lib}_missing "${${lib}_missing}")
      set(${lib}_value
          "\"\";\n#error \"${QPLAN_HASH_TARGET} links qplan::${lib}, but ${${lib}_missing}\"")
    endif()
  endforeach()
  set(listing "")
  foreach(f IN LISTS core_files grid_files crowd_files)
    string(APPEND listing "//   ${f}\n")
  endforeach()
  set(output "${QPLAN_HASH_DIR}/interface_hash.cpp")
  file(CONFIGURE OUTPUT "${output}" CONTENT
"// Generated by qplan_plugin_interface_hash (QplanInterfaceHash.cmake) for
// @QPLAN_HASH_TARGET@ from the boundary headers it compiles against:
@listing@namespace qplan {
namespace plugin_build {
// Arrays, not pointers: the descriptor that takes their addresses is then
// initialised statically (qplan/plugin.hpp).
extern const char kInterfaceHash[];
const char kInterfaceHash[] = \"@hash@\";
#ifdef QPLAN_LINKS_GRID
extern const char kGridInterfaceHash[];
const char kGridInterfaceHash[] = @grid_value@;
#endif
#ifdef QPLAN_LINKS_CROWD
extern const char kCrowdInterfaceHash[];
const char kCrowdInterfaceHash[] = @crowd_value@;
#endif
}  // namespace plugin_build
}  // namespace qplan
" @ONLY)
  # Rebuilt when a hashed header changes, or a file appears in or leaves a
  # searched qplan/ folder (an edited copy put ahead of the installed one).
  set(deps ${core_files} ${grid_files} ${crowd_files})
  foreach(d IN LISTS dirs)
    foreach(sub qplan qplan/grid qplan/crowd)
      if(IS_DIRECTORY "${d}/${sub}")
        list(APPEND deps "${d}/${sub}")
      endif()
    endforeach()
  endforeach()
  set(depfile "${output}:")
  foreach(f IN LISTS deps)
    string(REPLACE " " "\\ " f "${f}")
    string(APPEND depfile " \\\n  ${f}")
  endforeach()
  file(WRITE "${QPLAN_HASH_DIR}/interface_hash.d" "${depfile}\n")
endif()
