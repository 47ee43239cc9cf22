# Tests of libs/nn (qplan_nn): the networks' gradients against finite
# differences, one-sample against batch passes, the optimisers.
qplan_test(test_mlp SOURCES test_mlp.cpp LIBS qplan_nn)
