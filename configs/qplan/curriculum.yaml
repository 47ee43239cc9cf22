# The paper's transfer curriculum (paper §4.4, Figure 5; docs/paper-mapping.md
# §11), for Double BP Q and for its tabular Double Q baseline (§7 there), with
# the qplan-recommended stage configs. Run: qplan curriculum configs/qplan/curriculum.yaml --out DIR
name: qplan
seed: 1

stages:
  empty: {config: empty.yaml}
  sparse: {config: sparse.yaml, parent: empty}
  dense: {config: dense.yaml, parent: sparse}
  special: {config: special.yaml, parent: empty}

algorithms:
  double_bp_q: {}
  double_q_tabular:
    # A table cannot index ego_patch's and the memory patch's 150 features, so
    # the baseline keeps the paper's 5-value state; everything else (masks,
    # reward, budgets) is the qplan stage config.
    policy:
      plugin: double_q_tabular
      lr: 0.1
      gamma: 0.95
      bins: [4, 4, 4, 8, 9]   # an odd bearing count centres a "goal ahead" bin
    replay: none
    set:
      - environment.sensor.plugin=sector3
      - environment.sensor.patch_radius=~
      - environment.sensor.occupancy_patch=~
      - environment.memory_patch_radius=~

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
