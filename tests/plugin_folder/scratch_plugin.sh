#!/usr/bin/env bash
# plugin_folder.scratch_plugin: adding a plugin touches nothing outside its
# folder (docs/plugins.md, "Writing a plugin").
#
#   scratch_plugin.sh SOURCE_DIR WORK_DIR [CMAKE_ARG...]
#
# 1. copies SOURCE_DIR (without .git and build/) to WORK_DIR/src and adds one
#    folder, plugins/range8: the sources of the out-of-tree range8 example
#    (examples/out_of_tree/range_sensor) and a CMakeLists.txt that builds them
#    with qplan_add_plugin and one conformance case; `diff -r` confirms that
#    this folder is the only difference from SOURCE_DIR;
# 2. configures the copy (CMAKE_ARGs, without OMPL and perf) in WORK_DIR/build
#    and builds only what the checks need: the qplan CLI, grid_env (a sensor is
#    checked along grid_env episodes) and qplan_range8;
# 3. `qplan plugins` lists range8 from the build's own plugin folder;
# 4. the build registered check_plugin.range8 and check_plugin.range8_short_rays
#    (ctest) and test_conformance's case list names both; both ctests pass.
# WORK_DIR/build is kept between runs, and tar keeps the files' times, so a
# rerun on an unchanged tree builds nothing.
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: $0 SOURCE_DIR WORK_DIR [CMAKE_ARG...]" >&2
  exit 2
fi
src="$(cd "$1" && pwd -P)"
mkdir -p "$2"
work="$(cd "$2" && pwd -P)"
shift 2
example="$src/examples/out_of_tree/range_sensor"

fail() {
  echo "plugin_folder.scratch_plugin: FAIL: $*" >&2
  exit 1
}
step() { echo "== $*"; }

# 1. the copy, plus one plugin folder.
copy="$work/src"
step "copy $src to $copy"
rm -rf "$copy"
mkdir -p "$copy"
excludes=(--exclude=./.git --exclude=./build --exclude=__pycache__)
case "$work" in "$src"/*) excludes+=("--exclude=./${work#"$src"/}") ;; esac
tar -C "$src" "${excludes[@]}" -cf - . | tar -C "$copy" -xf -
folder="$copy/plugins/range8"
[ ! -e "$folder" ] || fail "the source tree already has plugins/range8"
mkdir "$folder"
cp -p "$example/range_sensor.hpp" "$example/range_sensor.cpp" "$example/register.cpp" "$folder/"
cat >"$folder/CMakeLists.txt" <<'EOF'
qplan_add_plugin(NAME range8 SOURCES range_sensor.cpp register.cpp
                 CONFORMANCE_CASES short_rays range=1)
EOF
# (__pycache__: the report tests may write one into the source tree meanwhile.)
differences="$(diff -rq --exclude=.git --exclude=build --exclude=__pycache__ "$src" "$copy" || true)"
[ "$differences" = "Only in $copy/plugins: range8" ] ||
  fail "the copy differs from the source tree by more than plugins/range8:"$'\n'"$differences"

# 2. configure and build what the checks need.
build="$work/build"
step "configure $copy in $build"
cmake -S "$copy" -B "$build" -DQPLAN_WITH_OMPL=OFF -DQPLAN_BUILD_PERF=OFF -DQPLAN_BUILD_TESTS=ON \
  "$@" >"$work/configure.log" 2>&1 || {
  cat "$work/configure.log" >&2
  fail "configuring the copy failed"
}
step "build qplan qplan_grid_env qplan_range8"
cmake --build "$build" --target qplan qplan_grid_env qplan_range8 >"$work/build.log" 2>&1 || {
  tail -50 "$work/build.log" >&2
  fail "building the copy failed"
}

# 3. listed by the copy's qplan, from its own plugin folder.
step "qplan plugins"
listed="$(env -u QPLAN_PLUGIN_PATH "$build/bin/qplan" plugins)"
echo "$listed"
grep -qE "^range8 +sensor .* $build/lib/qplan/plugins/qplan_range8\.so$" <<<"$listed" ||
  fail "qplan plugins does not list range8 from $build/lib/qplan/plugins"

# 4. its conformance ctests and GoogleTest cases.
step "ctest -N: the check_plugin ctests of range8"
registered="$(ctest --test-dir "$build" -N -R '^check_plugin\.range8')"
for t in check_plugin.range8 check_plugin.range8_short_rays; do
  grep -qE "Test +#[0-9]+: $t\$" <<<"$registered" || {
    echo "$registered" >&2
    fail "$t is not registered"
  }
done
cases="$build/tests/runtime/conformance_cases.inc"
grep -qF '{"range8", "range8", {}}' "$cases" || fail "$cases has no default case for range8"
grep -qF '{"range8_short_rays", "range8", {"range=1", }}' "$cases" ||
  fail "$cases has no range8_short_rays case"
step "ctest -R '^check_plugin\\.range8'"
ctest --test-dir "$build" -R '^check_plugin\.range8' --output-on-failure >"$work/ctest.log" 2>&1 || {
  cat "$work/ctest.log" >&2
  fail "range8's check_plugin ctests failed"
}
cat "$work/ctest.log"
grep -q "100% tests passed, 0 tests failed out of 2" "$work/ctest.log" ||
  fail "expected exactly 2 check_plugin.range8* ctests to pass"

echo "plugin_folder.scratch_plugin: OK"
