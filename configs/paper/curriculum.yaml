# The paper's transfer curriculum (paper §4.4, Figure 5; docs/paper-mapping.md
# §11), for Double BP Q and for its tabular Double Q baseline (§7 there), with
# the paper-faithful stage configs. Run: qplan curriculum configs/paper/curriculum.yaml --out DIR
name: paper
seed: 1

stages:
  empty: {config: empty.yaml}
  sparse: {config: sparse.yaml, parent: empty}
  dense: {config: dense.yaml, parent: sparse}
  special: {config: special.yaml, parent: empty}

algorithms:
  double_bp_q: {}
  double_q_tabular:
    # Trained on the same tasks with the same epsilon schedule (each stage's
    # own), one online update per env step. Its bins and step size are open.
    policy:
      plugin: double_q_tabular
      lr: 0.1
      gamma: 0.95
      bins: [4, 4, 4, 8, 8]   # d1 d2 d3 exact; goal distance and bearing in 8 bins
    replay: none

paper:                        # docs/paper-mapping.md §12
  empty:
    double_bp_q: {success: 0.90, text: "> 90% late in training; path length 20"}
    double_q_tabular: {success: null, text: "unstable after ~40 rounds"}
  sparse:
    double_bp_q: {success: 0.76, text: "76% on varied maps; path length 21"}
    double_q_tabular: {success: 0.65, text: "65%"}
  dense:
    double_bp_q: {success: 0.89, text: "89% on varied maps; path length 21"}
    double_q_tabular: {success: 0.82, text: "82%"}
  special:
    double_bp_q: {success: 0.90, text: "> 90% after 50 rounds, no deadlock"}
    double_q_tabular: {success: null, text: "converges faster early"}
