# The OMPL bridge (docs/ompl-bridge.md): one shared library, libqplan_ompl_bridge
# (qplan::ompl_bridge, installed with its headers), holding
# - the FCL world (fcl_world.cpp): a continuous 2D collision world; its header
#   does not include FCL (pimpl), so FCL is a private dependency;
# - the OMPL adapters over it (ompl_adapters.cpp): StateValidityChecker /
#   MotionValidator and a SpaceInformation factory (SE2 and RealVector(2));
# - PolicyPlanner, an OMPL planner rolling out a learned qplan policy on the
#   grid motion model, LocalPolicyStepper and HybridPlanner,
#   sharing the greedy step (policy_step_core) and, when given one, a
#   LoadedPolicy (loaded_policy.cpp: plugins and weights loaded once);
# - what `qplan bench` needs around OMPL's benchmarking: GridAStarPlanner (the
#   octile A* yardstick as an OMPL planner), MergedBenchmarkLog (one OMPL
#   .log for an experiment over many tasks), BenchPlanner (one measured
#   planner) and PlannerRegistry (config entry -> a planner per task).
# Built only with QPLAN_WITH_OMPL (the default; cmake/QplanDependencies.cmake).
message(STATUS "qplan: OMPL found (${OMPL_VERSION}); building qplan_ompl_bridge")
add_library(qplan_ompl_bridge SHARED
  src/bench_planner.cpp
  src/benchmark_log.cpp
  src/fcl_world.cpp
  src/grid_astar_planner.cpp
  src/hybrid_planner.cpp
  src/known_map_planners.cpp
  src/loaded_policy.cpp
  src/local_policy_stepper.cpp
  src/ompl_adapters.cpp
  src/ompl_param_check.cpp
  src/planner_query.cpp
  src/planner_registry.cpp
  src/policy_planner.cpp
  src/policy_step_core.cpp
  src/unknown_obstacles.cpp)
target_include_directories(qplan_ompl_bridge PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(qplan_ompl_bridge PUBLIC qplan_core qplan::grid qplan::maps qplan::ompl
                      PRIVATE fcl qplan_warnings)
qplan_install_library(qplan_ompl_bridge EXPORT_NAME ompl_bridge EXPORT_SET qplanOmplTargets)
install(DIRECTORY include/qplan/bridge DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/qplan)
