# libqplan_core: the plugin ABI (interfaces, value types, the plugin loader,
# configs, Rng, errors, weights files). Nothing grid specific: that is
# libs/grid. Shared, so that interface type_info is unique across plugins.
add_library(qplan_core SHARED
  src/config.cpp
  src/data_files.cpp
  src/errors.cpp
  src/file_io.cpp
  src/interfaces.cpp
  src/params.cpp
  src/params_inspect.cpp
  src/plugin_loader.cpp
  src/rng.cpp
  src/state_file.cpp
  src/types.cpp
  src/weights_file.cpp)
add_library(qplan::core ALIAS qplan_core)
# qplan/interface_hash.hpp: the hashes of the plugin boundary headers (core's,
# libs/grid's GridMap and GridEpisode, libs/crowd's crowd world), which the loader compares with every
# plugin's descriptor (cmake/QplanInterfaceHash.cmake, pinned in
# cmake/interface_hashes.txt).
qplan_write_interface_hash_header(${CMAKE_CURRENT_BINARY_DIR}/include/qplan/interface_hash.hpp
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/libs/grid/include
               ${PROJECT_SOURCE_DIR}/libs/crowd/include)
# qplan/version.hpp, generated from project(qplan VERSION ...).
configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/include/qplan/version.hpp @ONLY)
target_include_directories(qplan_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(qplan_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp ${CMAKE_DL_LIBS} qplan_warnings)
# Plugins and data are found relative to the loaded library (data_files.hpp):
# only a relative path is compiled in, so the build tree and any installed
# prefix can be moved.
target_compile_definitions(qplan_core PRIVATE QPLAN_LIB_TO_DATA_DIR="${QPLAN_LIB_TO_DATA_DIR}")
add_dependencies(qplan_core qplan_data)
qplan_install_library(qplan_core EXPORT_NAME core)
install(DIRECTORY include/qplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/qplan/interface_hash.hpp
              ${PROJECT_BINARY_DIR}/include/qplan/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/qplan)
