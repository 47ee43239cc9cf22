# qplan::replay: header-only helpers for replay-buffer plugins, the transition
# ring (TransitionRing) and its cache-line allocator. Installed and exported,
# so that out-of-tree replay buffers can store in it too; it is compiled into
# each plugin and is not part of the plugin boundary's interface hash.
add_library(qplan_replay INTERFACE)
target_include_directories(qplan_replay INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(qplan_replay INTERFACE qplan::core)
qplan_install_library(qplan_replay EXPORT_NAME replay)
install(DIRECTORY include/qplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
