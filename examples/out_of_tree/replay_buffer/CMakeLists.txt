# An out-of-tree qplan replay-buffer plugin, replay_fifo, built against an
# installed qplan:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<qplan prefix> && cmake --build build
# gives build/qplan_replay_fifo.so.
cmake_minimum_required(VERSION 3.22)
project(qplan_replay_fifo VERSION 1.0.0 LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# A plugin needs qplan::core only (here also qplan::replay, the header-only
# transition ring): no OMPL or Boost is looked for.
find_package(qplan 0.1 REQUIRED COMPONENTS core replay)
# Written for plugin ABI 4; a qplan with another ABI refuses the built plugin
# at load ("rebuild the plugin"), so rebuild it against the qplan that loads it.
message(STATUS "qplan ${qplan_VERSION}, plugin ABI ${qplan_PLUGIN_ABI}")

# qplan_replay_fifo.so: linked against qplan::core, hidden visibility.
qplan_add_plugin(NAME replay_fifo SOURCES fifo_replay.cpp register.cpp LIBS qplan::replay)
target_compile_options(qplan_replay_fifo PRIVATE -Wall -Wextra -Wpedantic)
