# A two-planner bench run through qplan::bench, built against an installed qplan:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<qplan prefix> && cmake --build build
#   build/two_planner_bench bench.yaml
# needs a qplan built with OMPL (the default; not -DQPLAN_WITH_OMPL=OFF).
cmake_minimum_required(VERSION 3.22)
project(qplan_bench_two_planners VERSION 1.0.0 LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(qplan 0.1 REQUIRED COMPONENTS bench)

add_executable(two_planner_bench two_planner_bench.cpp)
target_link_libraries(two_planner_bench PRIVATE qplan::bench)
target_compile_options(two_planner_bench PRIVATE -Wall -Wextra -Wpedantic)
