# A small qplan sweep for the engine tests (slurm.sweep, sweep.gnu_parallel):
# 2 seeds x 2 variants = 4 jobs of `qplan train` on the paper's empty stage,
# cut down to a few seconds each (short roaming, few episodes, small
# evaluation and test sets). The numbers mean nothing; what the tests check is
# that sharded and parallel runs merge into exactly the single-process table.
command: train
configs:
  empty: ../../configs/paper/empty.yaml
seeds: [1, 2]
variants:
  base: []
  lr: [policy.lr=0.002]
set:
  - training.episodes=60
  - training.start_step=300
  - training.eval_episodes=20
  - training.test_episodes=50
