# value_lookahead over agent_states in CrowdNav++'s 20-human setting
# (configs/crowd/circle20-value_lookahead.yaml), over three training seeds
# (docs/crowd.md, "Learned policies"). Each seed draws its own training tasks;
# the 500 test episodes come from the test stream, disjoint from training and
# from the tuning seed (99). On one machine:
#   qplan sweep configs/sweeps/crowd-circle20-value_lookahead-3seeds.yaml --list |
#     parallel -j 2 qplan sweep configs/sweeps/crowd-circle20-value_lookahead-3seeds.yaml --job {}
#   qplan merge runs/sweeps/crowd-circle20-value_lookahead-3seeds
name: crowd-circle20-value_lookahead-3seeds
command: train
configs:
  circle20: ../crowd/circle20-value_lookahead.yaml
seeds: [1, 2, 3]
