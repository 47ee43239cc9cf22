#!/usr/bin/env bash
# The full test suite: install, build, run every test through ctest.
# Usage: scripts/test.sh [PRESET]   (release, debug, asan or tsan)
# With the default preset (release) two more follow: release-no-ompl, the
# build without OMPL (-DQPLAN_WITH_OMPL=OFF: its share of the suite, in a
# build folder of its own), and fuzz: every
# libFuzzer target of fuzz/ runs for a short fixed time (docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
./scripts/build.sh "$preset"
ctest --preset "$preset" -j2
if [ "$preset" = release ]; then
  ./scripts/build.sh release-no-ompl
  ctest --preset release-no-ompl -j2
  ./scripts/build.sh fuzz
  ctest --preset fuzz -j2
fi
