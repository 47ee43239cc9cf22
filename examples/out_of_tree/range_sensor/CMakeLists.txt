# An out-of-tree qplan sensor plugin, range8, built against an installed qplan:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<qplan prefix> && cmake --build build
# gives build/qplan_range8.so (and build/plan_one_query when qplan has the
# OMPL bridge).
cmake_minimum_required(VERSION 3.22)
project(qplan_range_sensor VERSION 1.0.0 LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(qplan 0.1 REQUIRED)
# Written for plugin ABI 4; a qplan with another ABI refuses the built plugin
# at load ("rebuild the plugin"), so rebuild it against the qplan that loads it.
message(STATUS "qplan ${qplan_VERSION}, plugin ABI ${qplan_PLUGIN_ABI}")

# `ctest` runs qplan check-plugin on the built plugin (check_plugin.range8)
# and on each conformance case (check_plugin.range8_short_rays).
enable_testing()
# qplan_range8.so: linked against qplan::core, hidden visibility.
qplan_add_plugin(NAME range8 SOURCES range_sensor.cpp register.cpp
                 CONFORMANCE_CASES short_rays range=1)
target_compile_options(qplan_range8 PRIVATE -Wall -Wextra -Wpedantic)

# One PolicyPlanner query with weights trained on range8.
if(TARGET qplan::ompl_bridge)
  add_executable(plan_one_query plan_one_query.cpp)
  target_link_libraries(plan_one_query PRIVATE qplan::ompl_bridge)
  target_compile_options(plan_one_query PRIVATE -Wall -Wextra -Wpedantic)
endif()
