# Tests of libs/grid (libqplan_grid): the motion model and its searches, the
# octile search, local features, the sector sampler, GridEpisodeSource across
# dlopen, and the observation model and sensors on a GridWorld from several
# threads.
qplan_test(test_motion SOURCES test_motion.cpp LIBS qplan::grid)
qplan_test(test_motion_search_big SOURCES test_motion_search_big.cpp LIBS qplan::grid)
qplan_test(test_local_features SOURCES test_local_features.cpp LIBS qplan::grid)
qplan_test(test_sector_sampler SOURCES test_sector_sampler.cpp LIBS qplan::grid)
qplan_test(test_octile_search SOURCES test_octile_search.cpp LIBS qplan::grid)

qplan_test(test_grid_episode_source SOURCES test_grid_episode_source.cpp LIBS qplan::grid)
add_dependencies(test_grid_episode_source qplan_grid_env qplan_sector3)

# The APIs documented as thread safe, from several threads (run under tsan too).
find_package(Threads REQUIRED)
qplan_test(test_thread_safety SOURCES test_thread_safety.cpp LIBS qplan::grid Threads::Threads)
add_dependencies(test_thread_safety qplan_sector3 qplan_ego_patch qplan_heading_one_hot)
