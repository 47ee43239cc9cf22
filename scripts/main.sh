#!/usr/bin/env bash
# The main job: install, build, train the recommended Double BP Q config on
# obstacle-free 21x21 maps and print the test success rate.
# Usage: scripts/main.sh [CONFIG] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
config=${1:-configs/qplan/empty.yaml}
out=${2:-runs/$(basename "$(dirname "$config")")-$(basename "$config" .yaml)}
./scripts/build.sh release
./build/release/bin/qplan train "$config" --out "$out"
echo "outputs in $out (weights.qpw, config.yaml, metrics.csv, summary.json)"
