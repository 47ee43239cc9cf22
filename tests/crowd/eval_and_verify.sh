#!/usr/bin/env bash
# Every crowd baseline config runs under `qplan eval` without weights, and
# the independent verifier replays every episode of its dump (claimed
# successes and collisions, kinematics, metrics).
# Usage: eval_and_verify.sh QPLAN SOURCE_DIR
set -euo pipefail
qplan=$1
src=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
for config in "$src"/configs/crowd/circle5-*.yaml "$src"/configs/crowd/circle20-*.yaml \
              "$src"/configs/crowd/map-*.yaml "$src"/configs/crowd/fidelity-*.yaml; do
  name=$(basename "$config" .yaml)
  case "$name" in *-value_lookahead) continue ;; esac  # learned: trained below
  "$qplan" eval "$config" --episodes 30 --seed 7 --json --dump-episodes "$scratch/$name.jsonl.gz" \
    > "$scratch/$name.json"
  /usr/bin/python3 - "$scratch/$name.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["episodes"] == 30, j["episodes"]
m = j["metrics"]
for key in ("navigation_time", "path_length", "min_separation", "discomfort_rate", "time_ratio",
            "collision_human", "collision_wall"):
    assert key in m, key
total = j["success_rate"] + j["collision_rate"] + j["truncation_rate"]
assert abs(total - 1.0) < 1e-9, total
assert abs(m["collision_human"]["mean"] + m["collision_wall"]["mean"] - j["collision_rate"]) < 1e-9
PY
  /usr/bin/python3 "$src/scripts/verify_crowd_episodes.py" "$scratch/$name.jsonl.gz"
done
# Double BP Q over agent_states trains end to end on both crowd configs, and
# value_lookahead on its circle5 config (a small budget: the learning targets
# are not this test's), and the trained weights evaluate with a dump the
# verifier accepts.
for name in circle5 circle20 circle5-value_lookahead; do
  "$qplan" train "$src/configs/crowd/$name.yaml" --out "$scratch/train-$name" --quiet \
    --set training.episodes=20 --set training.roaming_steps=200 \
    --set training.learn_calls_per_round=20 --set training.eval_episodes=5 \
    --set training.test_episodes=10 > "$scratch/train-$name.txt" 2>&1
  "$qplan" eval "$src/configs/crowd/$name.yaml" --weights "$scratch/train-$name/weights.qpw" \
    --episodes 10 --seed 3 --dump-episodes "$scratch/train-$name.jsonl" > /dev/null
  /usr/bin/python3 "$src/scripts/verify_crowd_episodes.py" "$scratch/train-$name.jsonl"
done
