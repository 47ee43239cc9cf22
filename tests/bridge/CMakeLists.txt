if(TARGET qplan_fcl_world)
  qplan_test(test_fcl_world SOURCES test_fcl_world.cpp LIBS qplan_fcl_world qplan_sector3_impl)
endif()
