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
