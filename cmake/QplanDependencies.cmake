# One place that finds every third-party dependency and names its target.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)          # target: yaml-cpp (0.7 has no namespace)
find_package(CLI11 REQUIRED)             # target: CLI11::CLI11
find_package(nlohmann_json 3 REQUIRED)   # target: nlohmann_json::nlohmann_json
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)              # target: ZLIB::ZLIB (gzip episode dumps)

# QPLAN_WITH_OMPL (default ON): the OMPL bridge, libqplan_bench, `qplan
# bench` and `qplan plan`, which need OMPL, Boost and FCL. OFF builds core,
# libs, runtime, the plugins and the rest of the CLI (train, eval, curriculum,
# report, plugins, check-plugin, sweep, merge) without looking for them.
option(QPLAN_WITH_OMPL "Build the OMPL bridge, qplan::bench, qplan bench and qplan plan (needs OMPL, Boost, FCL)" ON)
set(QPLAN_HAVE_OMPL OFF)
if(QPLAN_WITH_OMPL)
  # OMPL 1.5 on Debian ships a lowercase config that only sets variables;
  # QplanOmplTarget.cmake wraps it in the imported target qplan::ompl (the
  # installed qplanConfig.cmake recreates it the same way).
  find_package(ompl QUIET)
  if(NOT (ompl_FOUND OR OMPL_FOUND))
    message(FATAL_ERROR "qplan: OMPL not found (libompl-dev; scripts/install-deps.sh). "
                        "Install it, or configure with -DQPLAN_WITH_OMPL=OFF (the release-no-ompl "
                        "preset) for a build without the OMPL bridge, qplan bench and qplan plan")
  endif()
  find_package(Boost REQUIRED COMPONENTS serialization filesystem system)
  include(QplanOmplTarget)
  find_package(fcl REQUIRED)             # target: fcl (with libccd); the bridge's collision world
  set(QPLAN_HAVE_OMPL ON)
else()
  message(STATUS "qplan: QPLAN_WITH_OMPL=OFF: no OMPL bridge, qplan::bench, qplan bench or qplan plan")
endif()

# OMPL's ompl_benchmark_statistics.py, fetched (not installed) from Debian's
# ompl-demos by scripts/fetch-ompl-tools.sh, which scripts/install-deps.sh
# calls. `qplan bench` converts its logs with it; test_benchmark_log needs it.
if(DEFINED ENV{QPLAN_TOOLS_DIR})
  set(_qplan_tools_dir "$ENV{QPLAN_TOOLS_DIR}")
else()
  set(_qplan_tools_dir "$ENV{HOME}/.cache/qplan/tools")
endif()
set(QPLAN_OMPL_BENCHMARK_STATISTICS "${_qplan_tools_dir}/ompl_benchmark_statistics.py"
    CACHE FILEPATH "OMPL's ompl_benchmark_statistics.py (scripts/fetch-ompl-tools.sh)")
