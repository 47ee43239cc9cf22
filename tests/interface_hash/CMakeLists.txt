# The interface hashes as CMake scripts (cmake/QplanInterfaceHash.cmake): the
# committed pins, what counts in a header, and issue #21's three copies of the
# tree. The load-time side is tests/core/test_interface_hash.cpp.
add_test(NAME interface_hash.pinned
         COMMAND ${CMAKE_COMMAND} -P ${PROJECT_SOURCE_DIR}/cmake/CheckInterfaceHashes.cmake)
add_test(NAME interface_hash.normalize
         COMMAND ${CMAKE_COMMAND} -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/normalize
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/normalize.cmake)
add_test(NAME interface_hash.three_trees
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/three_trees
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/three_trees.cmake)
# A plugin's descriptor (QPLAN_REGISTER_PLUGIN with build-time hashes) is
# initialised statically: no guard variable, no code that writes it at the
# first call (docs/reliability.md, "Sanitizer presets": ThreadSanitizer
# reported such a write as a race after a library was unloaded and loaded
# again at the same address). Checked on a plugin of each library kind.
if(NOT CMAKE_NM)
  message(SEND_ERROR "interface_hash.static_descriptor needs nm (binutils), which CMake did not find")
endif()
foreach(plugin replay_uniform grid_env crowd_env)
  add_test(NAME interface_hash.static_descriptor.${plugin}
           COMMAND sh -c "! '${CMAKE_NM}' -C \"$1\" | grep -F 'guard variable for qplan_plugin_descriptor' \
                          && '${CMAKE_NM}' -C \"$1\" | grep -q 'qplan_plugin_descriptor::descriptor'"
                   sh $<TARGET_FILE:qplan_${plugin}>)
endforeach()
