# qplan::nn: the small fully connected networks and first-order optimisers of
# the learned policies (double_bp_q, value_lookahead), in float64 and float32,
# with the batch and one-sample kernels that compute the same bits
# (dense_kernels.hpp). Static and compiled into each policy plugin that uses
# it; it crosses no plugin boundary and is not installed.
add_library(qplan_nn STATIC src/mlp.cpp src/optimizer.cpp)
target_include_directories(qplan_nn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(qplan_nn PUBLIC qplan_core PRIVATE qplan_warnings)
# sqrt without the errno branch, so the optimiser loops vectorise (values
# unchanged); no fused multiply-add contraction (GCC contracts C++ by default
# where FMA exists, e.g. -march=native), so the one-sample and batch kernels
# round alike (dense_kernels.hpp).
target_compile_options(qplan_nn PRIVATE -fno-math-errno -ffp-contract=off)
