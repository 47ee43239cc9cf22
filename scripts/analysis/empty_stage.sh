#!/usr/bin/env bash
# Reproduces every number in docs/results/empty.md and docs/beyond-the-paper.md:
# both configs over 3 seeds, the paper config's open-choice variants, the paper
# budget x5, and one-at-a-time ablations of the qplan config. All on 1000 test
# tasks (test seed stream, seed 0). Runs take ~25 min on 2 cores.
# Usage: scripts/analysis/empty_stage.sh [QPLAN_BINARY] > empty_stage.log
set -euo pipefail
cd "$(dirname "$0")/../.."
qplan=${1:-build/release/bin/qplan}
out=runs/empty-stage

run() {  # run NAME CONFIG [--set k=v ...]
  local name=$1 config=$2
  shift 2
  for seed in 1 2 3; do
    echo "$name seed $seed: $("$qplan" train "$config" --out "$out/$name-$seed" --quiet \
      --set seed="$seed" "$@" | tail -n 1)"
  done
}

P=configs/paper/empty.yaml
Q=configs/qplan/empty.yaml
run paper "$P"
run qplan "$Q"

# Paper config: the open choices around the chosen ones.
run paper_tanh "$P" --set policy.activation=tanh
run paper_alpha0.4 "$P" --set replay.alpha=0.4
run paper_alpha0.8 "$P" --set replay.alpha=0.8
run paper_r_target10 "$P" --set environment.reward.r_target=10
run paper_r_target100 "$P" --set environment.reward.r_target=100
run paper_mu0.05 "$P" --set environment.reward.mu=0.05
run paper_mu0.2_eta_off "$P" --set environment.reward.mu=0.2 --set environment.reward.eta=1e9
run paper_mu1_eta_off "$P" --set environment.reward.mu=1 --set environment.reward.eta=1e9
run paper_max_steps84 "$P" --set environment.max_steps=84
run paper_uniform_replay "$P" --set replay.plugin=replay_uniform --set replay.alpha=~ \
  --set replay.beta_start=~
run paper_budget_x5 "$P" --set training.episodes=3000

# qplan config: remove one departure at a time.
patch_off=(--set environment.sensor.plugin=sector3 --set environment.sensor.patch_radius=~
           --set environment.sensor.occupancy_patch=~)
run qplan_paper_state "$Q" "${patch_off[@]}"
run qplan_paper_state_paper_net "$Q" "${patch_off[@]}" --set policy.hidden=[13] \
  --set policy.dueling=false
run qplan_paper_net "$Q" --set policy.hidden=[13] --set policy.dueling=false
run qplan_no_dueling "$Q" --set policy.dueling=false
run qplan_eq8_reward "$Q" --set environment.reward.length_cost=0 \
  --set environment.reward.eta=100 --set environment.reward.mu=0.1
run qplan_mask_none "$Q" --set environment.mask=none
run qplan_last_weights "$Q" --set training.keep_best=false
run qplan_budget600 "$Q" --set training.episodes=600
