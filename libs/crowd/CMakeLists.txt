# libqplan_crowd: the crowd world's plane geometry and agent motion models
# (constant velocity, ORCA, social force) with their neighbour grids
# (docs/crowd.md, "Motion models"). Shared, like libqplan_grid, so that the
# crowd environment, its sensors and the classical robot policies share one copy.
add_library(qplan_crowd SHARED src/crowd.cpp src/crowd_world.cpp src/wall_index.cpp src/geometry.cpp src/neighbor_grid.cpp src/orca.cpp
                               src/social_force.cpp)
add_library(qplan::crowd ALIAS qplan_crowd)
target_include_directories(qplan_crowd PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(qplan_crowd PUBLIC qplan::core PRIVATE qplan_warnings)
# Plugins that link qplan::crowd carry and are checked against the crowd
# interface hash (cmake/QplanInterfaceHash.cmake).
target_compile_definitions(qplan_crowd INTERFACE QPLAN_LINKS_CROWD)
qplan_install_library(qplan_crowd EXPORT_NAME crowd)
install(DIRECTORY include/qplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
