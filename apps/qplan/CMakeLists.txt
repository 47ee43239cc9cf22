# The runtime (trainer, evaluator, config -> plugins) as a library so tests
# can drive it, and the `qplan` command on top.
add_library(qplan_runtime STATIC components.cpp evaluation.cpp training.cpp)
target_include_directories(qplan_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qplan_runtime PUBLIC qplan_core PRIVATE nlohmann_json::nlohmann_json
                                                               qplan_warnings)

add_executable(qplan main.cpp)
target_link_libraries(qplan PRIVATE qplan_runtime CLI11::CLI11 qplan_warnings)
set_target_properties(qplan PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS qplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
