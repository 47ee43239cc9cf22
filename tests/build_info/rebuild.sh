#!/usr/bin/env bash
# build_info.rebuild: the build information run.json records
# (cmake/QplanBuildInfo.cmake, qplan/runtime/build_info.hpp), in a scratch
# project that uses qplan_build_info() like libqplan_runtime does:
#   1. a git checkout records `git rev-parse HEAD`, not modified;
#   2. a rebuild with nothing changed compiles nothing;
#   3. after a new commit a rebuild records it, recompiling the generated
#      source only (not the project's other source);
#   4. an edited tracked file is recorded as modified;
#   5. a copy of the tree without .git, and a project in a sub-folder of
#      another repository, record "not a git checkout".
#
#   rebuild.sh SOURCE_DIR        (exit 77, skipped, without git or ninja)
set -euo pipefail
src="$(cd "$1" && pwd -P)"
command -v git >/dev/null || { echo "git not found: skipped"; exit 77; }
command -v ninja >/dev/null || { echo "ninja not found: skipped"; exit 77; }
fail() {
  echo "build_info.rebuild: FAIL: $*" >&2
  exit 1
}
work="$(mktemp -d "${TMPDIR:-/tmp}/qplan-build-info.XXXXXX")"
trap 'rm -rf "$work"' EXIT

# project DIR: writes the scratch project into DIR.
project() {
  mkdir -p "$1/include/qplan/runtime"
  cp "$src/core/include/qplan/instruction_set.hpp" "$1/include/qplan/"
  cp "$src/runtime/include/qplan/runtime/build_info.hpp" "$1/include/qplan/runtime/"
  cat >"$1/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.22)
project(build_info_check LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
include($src/cmake/QplanBuildInfo.cmake)
add_library(info STATIC other.cpp)
target_include_directories(info PUBLIC include)
qplan_build_info(info SOURCE_DIR \${CMAKE_CURRENT_SOURCE_DIR})
add_executable(show show.cpp)
target_link_libraries(show PRIVATE info)
CMAKE
  echo 'int other() { return 1; }' >"$1/other.cpp"
  cat >"$1/show.cpp" <<'CPP'
#include <cstdio>
#include "qplan/runtime/build_info.hpp"
int main() {
  const auto& b = qplan::runtime::buildInfo();
  std::printf("%s|%d|%s|%s\n", b.git_commit, b.git_modified ? 1 : 0, b.compiler, b.instruction_set);
}
CPP
}
# build DIR BUILD: configures (once) and builds; prints ninja's commands.
build() {
  [ -f "$2/build.ninja" ] || cmake -S "$1" -B "$2" -G Ninja >"$work/configure.log" 2>&1 ||
    { cat "$work/configure.log" >&2; fail "configuring $1 failed"; }
  ninja -C "$2" -v 2>&1 || fail "building $1 failed"
}
compiles() { grep -E ' -c [^ ]*'"$1"'' <<<"$2" >/dev/null; }
anything_compiled() { grep -E ' -c ' <<<"$1" >/dev/null; }

repo="$work/repo"
project "$repo"
git -C "$repo" init -q
git -C "$repo" -c user.email=t@example.org -c user.name=t add -A
git -C "$repo" -c user.email=t@example.org -c user.name=t commit -q -m one
out="$work/build"

echo "== 1. a git checkout"
build "$repo" "$out" >/dev/null
IFS="|" read -r commit modified compiler isa <<<"$("$out/show")"
[ "$commit" = "$(git -C "$repo" rev-parse HEAD)" ] || fail "recorded $commit, HEAD is $(git -C "$repo" rev-parse HEAD)"
[ "$modified" = 0 ] || fail "a clean checkout is recorded as modified"
[[ "$isa" =~ ^(sse2|avx|avx2|avx512f|scalar)$ ]] || fail "instruction set '$isa'"
[[ "$compiler" =~ ^[A-Za-z]+\ [0-9]+\. ]] || fail "compiler '$compiler'"
echo "$commit $modified $compiler $isa"

echo "== 2. a rebuild with nothing changed"
log="$(build "$repo" "$out")"
anything_compiled "$log" && { echo "$log"; fail "a rebuild with nothing changed compiled something"; }

echo "== 3. a new commit"
git -C "$repo" -c user.email=t@example.org -c user.name=t commit -q --allow-empty -m two
log="$(build "$repo" "$out")"
compiles info_build_info.cpp "$log" || { echo "$log"; fail "the new commit did not recompile the build info"; }
compiles other.cpp "$log" && { echo "$log"; fail "the new commit recompiled other.cpp"; }
IFS="|" read -r commit modified _ <<<"$("$out/show")"
[ "$commit" = "$(git -C "$repo" rev-parse HEAD)" ] || fail "after a commit: recorded $commit"

echo "== 4. an edited tracked file"
echo '// edited' >>"$repo/other.cpp"
build "$repo" "$out" >/dev/null
IFS="|" read -r commit modified _ <<<"$("$out/show")"
[ "$modified" = 1 ] || fail "an edited tracked file is not recorded as modified"

echo "== 5. not a git checkout"
plain="$work/plain"
project "$plain"
build "$plain" "$work/build-plain" >/dev/null
[ "$("$work/build-plain/show" | cut -d"|" -f1)" = "not a git checkout" ] ||
  fail "a tree without .git records '$("$work/build-plain/show")'"
project "$repo/nested"
build "$repo/nested" "$work/build-nested" >/dev/null
[ "$("$work/build-nested/show" | cut -d"|" -f1)" = "not a git checkout" ] ||
  fail "a project inside another repository records '$("$work/build-nested/show")'"
echo "build_info.rebuild: OK"
