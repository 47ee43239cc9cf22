# Examples (docs/ompl-bridge.md): they need the OMPL bridge and the learned policy plugins.
if(TARGET qplan_ompl_bridge)
  add_executable(qplan_example_hybrid hybrid_mode.cpp)
  target_link_libraries(qplan_example_hybrid PRIVATE qplan_ompl_bridge qplan_core
                                                     qplan_warnings)
  # The weights and config live in the source tree (docs/results/curriculum).
  target_compile_definitions(qplan_example_hybrid PRIVATE
    QPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The stepper dlopens the sensor and policy plugins from the build tree.
  add_dependencies(qplan_example_hybrid qplan_ego_patch qplan_double_bp_q)
endif()
