# One folder, one plugin (docs/plugins.md, "Writing a plugin"): every folder
# here with a CMakeLists.txt is added, in sorted order so that the build does
# not depend on how the file system lists them. Each builds an ordinary static
# library with the implementation (linked by unit tests directly) plus the
# MODULE .so of qplan_add_plugin, which only registers it, and its tests in
# test/. Code shared by several plugins is a library in libs/, not a folder
# here: a folder with files but no CMakeLists.txt is an error, an empty one
# (left behind by a branch switch) is skipped.
file(GLOB plugin_folders LIST_DIRECTORIES true CONFIGURE_DEPENDS
     RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT plugin_folders)
foreach(folder IN LISTS plugin_folders)
  set(path ${CMAKE_CURRENT_SOURCE_DIR}/${folder})
  if(NOT IS_DIRECTORY ${path} OR folder MATCHES "^\\.")
    continue()
  endif()
  if(NOT EXISTS ${path}/CMakeLists.txt)
    file(GLOB contents ${path}/*)
    if(contents)
      message(FATAL_ERROR "plugins/${folder} has no CMakeLists.txt: every folder in plugins/ is one "
                          "plugin (docs/plugins.md, \"Writing a plugin\"); code shared by plugins "
                          "belongs in libs/")
    endif()
    message(STATUS "qplan: plugins/${folder} is empty, skipped")
    continue()
  endif()
  get_property(before GLOBAL PROPERTY QPLAN_PLUGIN_TARGETS)
  add_subdirectory(${folder})
  get_property(after GLOBAL PROPERTY QPLAN_PLUGIN_TARGETS)
  if(after STREQUAL before)
    message(FATAL_ERROR "plugins/${folder}/CMakeLists.txt adds no plugin: call qplan_add_plugin "
                        "(docs/plugins.md, \"Writing a plugin\")")
  endif()
endforeach()
