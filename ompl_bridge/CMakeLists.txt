# The OMPL bridge (issue #4). So far: the FCL world (qplan_fcl_world). The
# PolicyPlanner / LocalPolicyStepper wrappers over OMPL are still to come.
if(QPLAN_HAVE_OMPL)
  message(STATUS "qplan: OMPL found (${OMPL_VERSION}); PolicyPlanner sources arrive with issue #4")
endif()

# qplan_fcl_world: a continuous 2D collision world over FCL. Its header does
# not include FCL (pimpl), and core does not depend on it.
if(TARGET fcl)
  add_library(qplan_fcl_world STATIC src/fcl_world.cpp)
  target_include_directories(qplan_fcl_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(qplan_fcl_world PUBLIC qplan_core PRIVATE fcl qplan_warnings)
else()
  message(STATUS "qplan: FCL not found; qplan_fcl_world and its tests are skipped")
endif()
