# qplan_add_plugin(NAME <name> SOURCES <file>... [LIBS <lib>...]
#                  [CONFORMANCE_CASES <case> <key=value>... [<case> <key=value>...]...]
#                  [CONFORMANCE_SETS <key=value>...]
#                  [OUTPUT_DIRECTORY <dir>] [INSTALL_DESTINATION <dir>] [NO_INSTALL])
#
# Builds the plugin qplan_<name>.so: a MODULE library linked against
# qplan::core (plus LIBS), with hidden symbol visibility so that only
# QPLAN_REGISTER_PLUGIN's entry point is exported. Its descriptor carries the
# interface hashes of the boundary headers it really compiles against, computed
# at build time over its include folders (qplan_plugin_interface_hash in
# QplanInterfaceHash.cmake): a plugin built on edited copies of the headers is
# refused at load, naming the hash that differs, instead of crashing. When the
# plugin uses grid types, link qplan::grid to it (LIBS qplan::grid, or PUBLIC
# through a library of yours) so that it carries the grid hash too; the same
# for crowd types and qplan::crowd.
#
# Conformance ctests (docs/plugins.md, "Checking a plugin"): check_plugin.<name>
# runs `qplan check-plugin` on the built .so with its default parameters, and
# each CONFORMANCE_CASES case check_plugin.<name>_<case> with its overrides
# (a word without "=" names a case, the key=value words after it are its
# `--set`s; case names use letters, digits and _). CONFORMANCE_SETS are
# `--set`s of every case, the default one included: a policy that reads its
# environment names it there (environment.plugin=crowd_env). They are added where
# testing is enabled: in qplan's tree with QPLAN_BUILD_TESTS (the cases also
# run as GoogleTests of tests/runtime/test_conformance), out of tree after
# enable_testing() or include(CTest), with the installed qplan
# (qplan_EXECUTABLE, set by find_package(qplan)) and QPLAN_PLUGIN_PATH set to
# the plugin's output folder, so that the project's other plugins are found.
#
# In qplan's own tree the .so goes to the build's plugin folder
# (lib/qplan/plugins, where libqplan_core looks without any environment
# variable) and is installed into the prefix's lib/qplan/plugins. The
# implementation itself lives in ordinary libraries so that unit tests can
# link it without going through dlopen.
#
# Out of tree (after find_package(qplan), which includes this file) the .so
# goes to the current binary folder: point QPLAN_PLUGIN_PATH at it, or install
# it (default destination ${CMAKE_INSTALL_LIBDIR}/qplan/plugins of your prefix;
# into qplan's own prefix it is found without QPLAN_PLUGIN_PATH).
include_guard(GLOBAL)
include(GNUInstallDirs)
include(${CMAKE_CURRENT_LIST_DIR}/QplanInterfaceHash.cmake)

function(qplan_add_plugin)
  cmake_parse_arguments(ARG "NO_INSTALL" "NAME;OUTPUT_DIRECTORY;INSTALL_DESTINATION"
                        "SOURCES;LIBS;CONFORMANCE_CASES;CONFORMANCE_SETS" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SOURCES)
    message(FATAL_ERROR "qplan_add_plugin: NAME and SOURCES are required")
  endif()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "qplan_add_plugin: unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT ARG_NAME MATCHES "^[A-Za-z0-9_-]+$")
    message(FATAL_ERROR "qplan_add_plugin: NAME '${ARG_NAME}' may use only letters, digits, _ and -")
  endif()
  if(NOT TARGET qplan::core)
    message(FATAL_ERROR "qplan_add_plugin: qplan::core is not defined; call find_package(qplan) first")
  endif()
  set(output_dir ${ARG_OUTPUT_DIRECTORY})
  if(NOT output_dir)
    if(DEFINED QPLAN_BUILD_PLUGIN_DIR)  # qplan's own tree
      set(output_dir ${QPLAN_BUILD_PLUGIN_DIR})
    else()
      set(output_dir ${CMAKE_CURRENT_BINARY_DIR})
    endif()
  endif()
  set(destination ${ARG_INSTALL_DESTINATION})
  if(NOT destination)
    set(destination ${CMAKE_INSTALL_LIBDIR}/qplan/plugins)
  endif()

  set(target qplan_${ARG_NAME})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE qplan::core ${ARG_LIBS})
  if(TARGET qplan_warnings)
    target_link_libraries(${target} PRIVATE qplan_warnings)
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME qplan_${ARG_NAME}
    SUFFIX ".so"
    LIBRARY_OUTPUT_DIRECTORY ${output_dir}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  qplan_plugin_interface_hash(${target})
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION ${destination})
  endif()
  set_property(GLOBAL APPEND PROPERTY QPLAN_PLUGIN_TARGETS ${target})
  _qplan_add_conformance_cases(${ARG_NAME} ${target} "${output_dir}" ${ARG_CONFORMANCE_CASES})
endfunction()

# _qplan_add_conformance_cases(<name> <target> <output_dir> [<case> <key=value>...]...):
# the check_plugin.* ctests of qplan_add_plugin. In qplan's tree each case is
# also recorded for test_conformance: the global property QPLAN_CONFORMANCE_CASES
# lists the labels (<name> for the defaults, <name>_<case>), and
# QPLAN_CONFORMANCE_PLUGIN_<label> and QPLAN_CONFORMANCE_OVERRIDES_<label> hold
# each one's plugin and key=value list.
function(_qplan_add_conformance_cases name target output_dir)
  set(labels ${name})
  set(overrides_${name} "")
  set(label "")
  foreach(word IN LISTS ARGN)
    if("${word}" MATCHES "=")
      if(label STREQUAL "")
        message(FATAL_ERROR "qplan_add_plugin(${name}): CONFORMANCE_CASES begins with '${word}'; "
                            "name the case first (CONFORMANCE_CASES <case> <key=value>...)")
      endif()
      list(APPEND overrides_${label} "${word}")
    elseif(NOT "${word}" MATCHES "^[A-Za-z0-9_]+$")
      message(FATAL_ERROR "qplan_add_plugin(${name}): conformance case '${word}' may use only "
                          "letters, digits and _ (a key=value needs its '=')")
    else()
      set(label ${name}_${word})
      if(label IN_LIST labels)
        message(FATAL_ERROR "qplan_add_plugin(${name}): conformance case '${word}' is given twice")
      endif()
      list(APPEND labels ${label})
      set(overrides_${label} "")
    endif()
  endforeach()
  foreach(label IN LISTS labels)
    if(NOT label STREQUAL name AND "${overrides_${label}}" STREQUAL "")
      message(FATAL_ERROR "qplan_add_plugin(${name}): conformance case ${label} sets nothing "
                          "(check_plugin.${name} checks the defaults already)")
    endif()
    # CONFORMANCE_SETS (qplan_add_plugin's, seen here as ARG_CONFORMANCE_SETS)
    # come first in every case.
    set(overrides_${label} ${ARG_CONFORMANCE_SETS} ${overrides_${label}})
  endforeach()

  if(DEFINED QPLAN_BUILD_PLUGIN_DIR)  # qplan's own tree
    if(NOT QPLAN_BUILD_TESTS)
      return()
    endif()
    set(qplan_command $<TARGET_FILE:qplan>)
    set(environment "")
    qplan_test_timeout(timeout 300)
    get_property(known GLOBAL PROPERTY QPLAN_CONFORMANCE_CASES)
    foreach(label IN LISTS labels)
      if(label IN_LIST known)
        message(FATAL_ERROR "qplan_add_plugin(${name}): conformance label '${label}' is taken "
                            "by another plugin's case")
      endif()
      set_property(GLOBAL APPEND PROPERTY QPLAN_CONFORMANCE_CASES ${label})
      set_property(GLOBAL PROPERTY QPLAN_CONFORMANCE_PLUGIN_${label} ${name})
      set_property(GLOBAL PROPERTY QPLAN_CONFORMANCE_OVERRIDES_${label} "${overrides_${label}}")
    endforeach()
  else()
    if(NOT qplan_EXECUTABLE)
      return()
    endif()
    set(qplan_command ${qplan_EXECUTABLE})
    set(environment ENVIRONMENT "QPLAN_PLUGIN_PATH=${output_dir}")
    set(timeout 300)
  endif()
  foreach(label IN LISTS labels)
    set(args "")
    foreach(assignment IN LISTS overrides_${label})
      list(APPEND args --set "${assignment}")
    endforeach()
    add_test(NAME check_plugin.${label}
             COMMAND ${qplan_command} check-plugin $<TARGET_FILE:${target}> ${args})
    set_tests_properties(check_plugin.${label} PROPERTIES TIMEOUT ${timeout} ${environment})
  endforeach()
endfunction()
