qplan_test(test_sector_sensor SOURCES test_sector_sensor.cpp LIBS qplan_sector3_impl qplan::grid)
