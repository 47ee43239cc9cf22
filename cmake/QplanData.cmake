# qplan_data_file(<source> <relative destination> [PROGRAM])
#   A file qplan finds at run time with qplan::findDataFile("<relative
#   destination>"): copied to ${QPLAN_BUILD_DATA_DIR}/<dest> when the build
#   runs (target qplan_data, a dependency of qplan_core) and installed to
#   ${CMAKE_INSTALL_DATADIR}/qplan/<dest>. A relative <source> is relative to
#   the top-level source folder.
# qplan_add_data_target()
#   Creates qplan_data from every qplan_data_file call before it.
include_guard(GLOBAL)
include(GNUInstallDirs)

function(qplan_data_file source dest)
  cmake_parse_arguments(ARG "PROGRAM" "" "" ${ARGN})
  if(NOT IS_ABSOLUTE "${source}")
    set(source ${PROJECT_SOURCE_DIR}/${source})
  endif()
  set(output ${QPLAN_BUILD_DATA_DIR}/${dest})
  add_custom_command(OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -E copy ${source} ${output}
    DEPENDS ${source}
    COMMENT "qplan data: ${dest}"
    VERBATIM)
  set_property(GLOBAL APPEND PROPERTY QPLAN_DATA_OUTPUTS ${output})
  get_filename_component(dest_dir ${dest} DIRECTORY)
  get_filename_component(dest_name ${dest} NAME)
  if(ARG_PROGRAM)
    set(kind PROGRAMS)
  else()
    set(kind FILES)
  endif()
  install(${kind} ${source} DESTINATION ${CMAKE_INSTALL_DATADIR}/qplan/${dest_dir}
          RENAME ${dest_name})
endfunction()

function(qplan_add_data_target)
  get_property(outputs GLOBAL PROPERTY QPLAN_DATA_OUTPUTS)
  add_custom_target(qplan_data ALL DEPENDS ${outputs})
endfunction()
