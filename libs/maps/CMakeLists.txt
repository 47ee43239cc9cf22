# libqplan_maps: map-file loaders (MovingAI .map/.scen, ROS map_server,
# OMPL PPM mazes and text grids) producing GridMaps.
add_library(qplan_maps SHARED src/map_file_common.cpp src/drawn_tasks.cpp src/map_files.cpp src/moving_ai.cpp
                              src/netpbm.cpp src/ompl_maps.cpp src/ros_map_server.cpp)
add_library(qplan::maps ALIAS qplan_maps)
target_include_directories(qplan_maps PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(qplan_maps PUBLIC qplan::grid PRIVATE yaml-cpp qplan_warnings)
qplan_install_library(qplan_maps EXPORT_NAME maps)
install(DIRECTORY include/qplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
