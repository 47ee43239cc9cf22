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
option(QPLAN_BUILD_PERF "Build the Google Benchmark micro-benchmarks (perf/)" ON)
option(QPLAN_WERROR "Treat warnings as errors" OFF)
# The fuzz preset (clang + libFuzzer): builds only the parsers' libraries
# (core, libs/grid, libs/maps) and the targets in fuzz/; see docs/reliability.md.
option(QPLAN_FUZZ "Build only the libFuzzer targets of fuzz/ and the libraries they need" OFF)
if(QPLAN_FUZZ)
  set(QPLAN_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(QPLAN_BUILD_PERF OFF CACHE BOOL "" FORCE)
  set(QPLAN_WITH_OMPL OFF CACHE BOOL "" FORCE)
endif()

include(GNUInstallDirs)
# The build tree has the installed layout: libqplan_core finds plugins in
# <its folder>/qplan/plugins and data in <its folder>/${QPLAN_LIB_TO_DATA_DIR}
# (qplan/data_files.hpp), with no absolute path compiled in.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(QPLAN_BUILD_PLUGIN_DIR ${CMAKE_LIBRARY_OUTPUT_DIRECTORY}/qplan/plugins)
file(RELATIVE_PATH QPLAN_LIB_TO_DATA_DIR ${CMAKE_INSTALL_FULL_LIBDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/qplan)
cmake_path(SET QPLAN_BUILD_DATA_DIR NORMALIZE
           "${CMAKE_LIBRARY_OUTPUT_DIRECTORY}/${QPLAN_LIB_TO_DATA_DIR}")
string(REGEX REPLACE "/$" "" QPLAN_BUILD_DATA_DIR "${QPLAN_BUILD_DATA_DIR}")

# __FILE__ (assert messages, OMPL's log macros) relative to the source tree, so
# that no built file names the folder it was built in (tests/install).
add_compile_options("-fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=")

add_library(qplan_warnings INTERFACE)
target_compile_options(qplan_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                $<$<BOOL:${QPLAN_WERROR}>:-Werror>)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(QplanDependencies)
include(QplanPlugin)
include(QplanInterfaceHash)
if(QPLAN_BUILD_TESTS)
  enable_testing()
  include(QplanTesting)
endif()
include(QplanInstall)
include(QplanData)
include(QplanBuildInfo)
include(QplanStarterKit)

# Data found through qplan::findDataFile: copied into the build tree's data
# folder at build time and installed into ${CMAKE_INSTALL_DATADIR}/qplan.
qplan_data_file(configs/rules/table1.csv rules/table1.csv)
qplan_data_file(scripts/report/make_report.py report/make_report.py PROGRAM)
qplan_data_file(scripts/report/sweep_report.py report/sweep_report.py PROGRAM)
qplan_data_file(scripts/slurm/sweep.sbatch slurm/sweep.sbatch PROGRAM)
qplan_data_file(scripts/slurm/merge.sbatch slurm/merge.sbatch PROGRAM)
# OMPL's statistics script, when scripts/fetch-ompl-tools.sh has fetched it.
if(NOT QPLAN_HAVE_OMPL)
  # No qplan bench to convert logs with it.
elseif(EXISTS "${QPLAN_OMPL_BENCHMARK_STATISTICS}")
  qplan_data_file(${QPLAN_OMPL_BENCHMARK_STATISTICS} tools/ompl_benchmark_statistics.py PROGRAM)
else()
  message(STATUS "qplan: ${QPLAN_OMPL_BENCHMARK_STATISTICS} not found (scripts/fetch-ompl-tools.sh); "
                 "qplan bench will skip its Planner Arena database")
endif()
qplan_add_data_target()

add_subdirectory(core)
add_subdirectory(libs)
if(QPLAN_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
  return()
endif()
add_subdirectory(runtime/check)
add_subdirectory(plugins)
if(QPLAN_HAVE_OMPL)
  add_subdirectory(ompl_bridge)
endif()
add_subdirectory(runtime)
if(QPLAN_HAVE_OMPL)
  add_subdirectory(bench)
endif()
add_subdirectory(apps)
add_subdirectory(examples)
if(QPLAN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(QPLAN_BUILD_PERF)
  add_subdirectory(perf)
endif()
qplan_install_package()
qplan_install_starter_kit()
