# value_lookahead over agent_states in CrowdNav's 5-human circle crossing
# (configs/crowd/circle5-value_lookahead.yaml), over three training seeds
# (docs/crowd.md, "Learned policies"). Each seed draws its own training tasks;
# the 500 test episodes come from the test stream, disjoint from training and
# from the tuning seed (99). On one machine:
#   qplan sweep configs/sweeps/crowd-circle5-value_lookahead-3seeds.yaml --list |
#     parallel -j 2 qplan sweep configs/sweeps/crowd-circle5-value_lookahead-3seeds.yaml --job {}
#   qplan merge runs/sweeps/crowd-circle5-value_lookahead-3seeds
name: crowd-circle5-value_lookahead-3seeds
command: train
configs:
  circle5: ../crowd/circle5-value_lookahead.yaml
seeds: [1, 2, 3]
