#!/usr/bin/env bash
# Runs every CLI test script in tests/cli/ (each *.sh but this one) with the
# gapps binary, and fails if any of them fails. Each script takes the binary as
# its argument and exits 0 only when all its checks pass. The scripts are
# independent (each has its own temporary directory), so they run side by
# side: the test takes as long as its longest script, not their sum (under the
# sanitizers three of them take about 45 s each), and each one's output is
# printed whole, in order, when all are done.
# Usage: tests/cli/run.sh PATH/TO/gapps
set -u
if [ $# -ne 1 ] || [ ! -x "$1" ]; then
  echo "usage: tests/cli/run.sh PATH/TO/gapps" >&2
  exit 2
fi
gapps=$(realpath "$1")
dir=$(cd "$(dirname "$0")" && pwd)
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
scripts=()
pids=()
for t in "$dir"/*.sh; do
  [ "$(basename "$t")" = run.sh ] && continue
  scripts+=("$t")
  bash "$t" "$gapps" >"$logs/$(basename "$t").log" 2>&1 &
  pids+=($!)
done
if [ ${#scripts[@]} -eq 0 ]; then
  echo "cli: no test scripts in $dir"
  exit 1
fi
failed=()
for i in "${!scripts[@]}"; do
  name=$(basename "${scripts[$i]}")
  rc=0
  wait "${pids[$i]}" || rc=$?
  cat "$logs/$name.log"
  if [ "$rc" -eq 0 ]; then
    echo "cli: PASS $name"
  else
    echo "cli: FAIL $name (exit $rc)"
    failed+=("$name")
  fi
done
n=${#scripts[@]}
if [ ${#failed[@]} -gt 0 ]; then
  echo "cli: ${#failed[@]} of $n scripts failed: ${failed[*]}"
  exit 1
fi
echo "cli: all $n scripts passed"
