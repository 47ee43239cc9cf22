# The OMPL bridge (issue #4). So far: the FCL world (qplan_fcl_world) and the
# OMPL adapters over it (qplan_ompl_bridge), and PolicyPlanner
# (qplan_policy_planner, which also holds LocalPolicyStepper, issue #4 §4).

# qplan_fcl_world: a continuous 2D collision world over FCL. Its header does
# not include FCL (pimpl), and core does not depend on it.
if(TARGET fcl)
  add_library(qplan_fcl_world STATIC src/fcl_world.cpp)
  target_include_directories(qplan_fcl_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(qplan_fcl_world PUBLIC qplan_core qplan::grid PRIVATE fcl qplan_warnings)
else()
  message(STATUS "qplan: FCL not found; qplan_fcl_world and its tests are skipped")
endif()

# qplan_ompl_bridge: OMPL StateValidityChecker / MotionValidator over the FCL
# world, and a SpaceInformation factory (SE2 and RealVector(2)).
if(QPLAN_HAVE_OMPL AND TARGET qplan_fcl_world)
  message(STATUS "qplan: OMPL found (${OMPL_VERSION}); building qplan_ompl_bridge")
  add_library(qplan_ompl_bridge STATIC src/ompl_adapters.cpp)
  target_include_directories(qplan_ompl_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(qplan_ompl_bridge PUBLIC qplan_fcl_world qplan::ompl PRIVATE qplan_warnings)
else()
  message(STATUS "qplan: OMPL or FCL not found; qplan_ompl_bridge and its tests are skipped")
endif()

# qplan_policy_planner: PolicyPlanner, an OMPL planner rolling out a learned
# qplan policy on the grid motion model (issue #4 §3), and LocalPolicyStepper
# (§4), sharing the greedy step (policy_step_core). Loads plugins at run time.
if(TARGET qplan_ompl_bridge)
  add_library(qplan_policy_planner STATIC src/policy_planner.cpp src/policy_step_core.cpp
                                       src/local_policy_stepper.cpp src/hybrid_planner.cpp)
  target_include_directories(qplan_policy_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(qplan_policy_planner PUBLIC qplan_ompl_bridge qplan_core qplan::grid qplan::ompl
                        PRIVATE qplan_warnings)
endif()

# qplan_bench_support: what `qplan bench` needs around OMPL's benchmarking:
# GridAStarPlanner (the octile A* yardstick as an OMPL planner) and
# MergedBenchmarkLog (one OMPL .log for an experiment over many tasks).
if(TARGET qplan_ompl_bridge)
  add_library(qplan_bench_support STATIC src/grid_astar_planner.cpp src/benchmark_log.cpp)
  target_include_directories(qplan_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(qplan_bench_support PUBLIC qplan_ompl_bridge qplan_core qplan::grid qplan::maps qplan::ompl
                        PRIVATE qplan_warnings)
endif()
