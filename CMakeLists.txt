cmake_minimum_required(VERSION 3.22)
project(qplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(QPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(QPLAN_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(QPLAN_WERROR "Treat warnings as errors" OFF)

include(GNUInstallDirs)
# Every binary and plugin lands in one tree so the loader finds the build's plugins
# without any environment variable.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(QPLAN_BUILD_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/qplan/plugins)
set(QPLAN_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_FULL_LIBDIR}/qplan/plugins)

add_library(qplan_warnings INTERFACE)
target_compile_options(qplan_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                $<$<BOOL:${QPLAN_WERROR}>:-Werror>)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(QplanDependencies)
include(QplanPlugin)
if(QPLAN_BUILD_TESTS)
  enable_testing()
  include(QplanTesting)
endif()

add_subdirectory(core)
add_subdirectory(runtime/check)
add_subdirectory(plugins)
add_subdirectory(ompl_bridge)
add_subdirectory(apps)
add_subdirectory(examples)
if(QPLAN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(QPLAN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
