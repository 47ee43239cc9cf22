# The OMPL bridge (PolicyPlanner, LocalPolicyStepper, FCL world) is issue #4.
# Until it lands this folder only checks that the OMPL target resolves, so the
# dependency traps (lowercase config, missing Boost libs) are caught early.
if(QPLAN_HAVE_OMPL)
  message(STATUS "qplan: OMPL found (${OMPL_VERSION}); bridge sources arrive with issue #4")
endif()
