# qplan_add_plugin(NAME <name> SOURCES <registration.cpp> LIBS <impl libs>)
#
# Builds MODULE qplan_<name>.so into the build's plugin folder and installs it
# into the install prefix's plugin folder: the two places the loader searches
# besides QPLAN_PLUGIN_PATH. The implementation itself lives in ordinary
# libraries so that unit tests can link it without going through dlopen.
function(qplan_add_plugin)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  set(target qplan_${ARG_NAME})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE qplan_core qplan_warnings ${ARG_LIBS})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${QPLAN_BUILD_PLUGIN_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/qplan/plugins)
  set_property(GLOBAL APPEND PROPERTY QPLAN_PLUGIN_TARGETS ${target})
endfunction()
