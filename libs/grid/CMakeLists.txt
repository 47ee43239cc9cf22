# libqplan_grid: GridMap and friends, the three-action motion model, its
# shortest paths, the octile search, local grid features, the paper's sector sampler and the
# GridEpisodeSource side interface. Shared, so that GridEpisodeSource's
# type_info is unique across plugins (grid_env implements it, the runtime
# dynamic_casts to it).
add_library(qplan_grid SHARED src/action_masks.cpp src/feature_augmenter.cpp src/grid_episode.cpp
                              src/grid_map.cpp src/motion.cpp src/observation_model.cpp
                              src/octile_search.cpp src/sector_sampler.cpp src/shortest_path.cpp)
add_library(qplan::grid ALIAS qplan_grid)
target_include_directories(qplan_grid PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(qplan_grid PUBLIC qplan::core PRIVATE qplan_warnings)
# Tells a plugin's descriptor to carry the grid interface hash (plugin.hpp).
target_compile_definitions(qplan_grid INTERFACE QPLAN_LINKS_GRID)
qplan_install_library(qplan_grid EXPORT_NAME grid)
install(DIRECTORY include/qplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
