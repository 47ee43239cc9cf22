#!/usr/bin/env bash
# The full test suite: install, build, run every test through ctest.
# Usage: scripts/test.sh [PRESET]   (release, debug or asan)
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
./scripts/build.sh "$preset"
ctest --preset "$preset" -j2
