# qplan_add_plugin(NAME <name> SOURCES <file>... [LIBS <lib>...]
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
# through a library of yours) so that it carries the grid hash too.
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
                        "SOURCES;LIBS" ${ARGN})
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
endfunction()
