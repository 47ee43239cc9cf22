# heading_one_hot: a feature augmenter (README.md). It links qplan::grid, where
# the FeatureAugmenter interface and its key function live.
add_library(qplan_heading_one_hot_impl STATIC heading_one_hot.cpp)
target_include_directories(qplan_heading_one_hot_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qplan_heading_one_hot_impl PUBLIC qplan_core qplan::grid
                                                 PRIVATE qplan_warnings)
qplan_add_plugin(NAME heading_one_hot SOURCES register.cpp LIBS qplan_heading_one_hot_impl)

if(QPLAN_BUILD_TESTS)
  add_subdirectory(test)
endif()
