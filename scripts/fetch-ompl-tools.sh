#!/usr/bin/env bash
# Provides OMPL's benchmark log reader, ompl_benchmark_statistics.py, without
# installing Debian's ompl-demos package (it depends on the full OMPL demo and
# app stack). The .deb is downloaded with `apt-get download` into a cache
# folder, unpacked there with `dpkg-deb -x`, and the script (shipped in
# Debian 12's ompl-demos as ./usr/bin/ompl_benchmark_statistics, no .py) is
# copied to a stable path:
#
#   ${QPLAN_TOOLS_DIR:-$HOME/.cache/qplan/tools}/ompl_benchmark_statistics.py
#
# It needs only python3's standard library (sqlite3) to turn .log files into a
# database; plotting (-p) needs matplotlib and numpy. Run it with Debian's
# /usr/bin/python3.
#
# Idempotent: when the stable file exists, nothing is done.
set -euo pipefail

tools_dir="${QPLAN_TOOLS_DIR:-$HOME/.cache/qplan/tools}"
target="$tools_dir/ompl_benchmark_statistics.py"
package=ompl-demos

if [ -f "$target" ]; then
  echo "fetch-ompl-tools: $target present"
  exit 0
fi

fail() {
  echo "fetch-ompl-tools: error: $*" >&2
  exit 1
}

command -v apt-get >/dev/null 2>&1 || fail "apt-get not found (a Debian 12 system is expected)"
command -v dpkg-deb >/dev/null 2>&1 || fail "dpkg-deb not found (a Debian 12 system is expected)"

mkdir -p "$tools_dir" || fail "cannot create $tools_dir"
work="$(mktemp -d "$tools_dir/.fetch.XXXXXX")"
trap 'rm -rf "$work"' EXIT

download() {
  (cd "$work" && apt-get download -qq "$package") >"$work/apt.log" 2>&1
}

if ! download; then
  # Usually empty package lists (a fresh container): refresh them once.
  echo "fetch-ompl-tools: apt-get download $package failed; running apt-get update and retrying"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  if ! "${sudo_cmd[@]}" apt-get update -qq; then
    fail "apt-get update failed; cannot download $package"
  fi
  if ! download; then
    cat "$work/apt.log" >&2
    fail "apt-get download $package failed (see above); is the Debian 12 archive reachable?"
  fi
fi

debs=("$work"/"$package"_*.deb)
[ -f "${debs[0]}" ] || fail "apt-get download $package produced no .deb in $work"

unpacked="$tools_dir/$package"
rm -rf "$unpacked"
dpkg-deb -x "${debs[0]}" "$unpacked" || fail "dpkg-deb -x ${debs[0]} failed"

# Debian 12 ships it as usr/bin/ompl_benchmark_statistics; other versions used
# a .py name or the demos folder, so search rather than hard-code the path.
found=""
for name in ompl_benchmark_statistics ompl_benchmark_statistics.py; do
  found="$(find "$unpacked" -type f -name "$name" -print -quit)"
  [ -n "$found" ] && break
done
[ -n "$found" ] || fail "no ompl_benchmark_statistics script inside $package's .deb (unpacked in $unpacked)"

# Copy to a temporary name, then rename, so an interrupted run never leaves a
# half-written stable file that would make the next run skip.
cp "$found" "$target.tmp"
chmod +x "$target.tmp"
mv "$target.tmp" "$target"
echo "fetch-ompl-tools: ${found#"$unpacked"/} from $(basename "${debs[0]}") -> $target"
