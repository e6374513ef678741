#!/usr/bin/env bash
# Runs every CLI test script in tests/cli/ (each *.sh but this one) with the
# gapps binary, and fails if any of them fails. Each script takes the binary as
# its argument and exits 0 only when all its checks pass.
# Usage: tests/cli/run.sh PATH/TO/gapps
set -u
if [ $# -ne 1 ] || [ ! -x "$1" ]; then
  echo "usage: tests/cli/run.sh PATH/TO/gapps" >&2
  exit 2
fi
gapps=$(realpath "$1")
dir=$(cd "$(dirname "$0")" && pwd)
failed=()
n=0
for t in "$dir"/*.sh; do
  [ "$(basename "$t")" = run.sh ] && continue
  n=$((n + 1))
  if bash "$t" "$gapps"; then
    echo "cli: PASS $(basename "$t")"
  else
    echo "cli: FAIL $(basename "$t") (exit $?)"
    failed+=("$(basename "$t")")
  fi
done
if [ $n -eq 0 ]; then
  echo "cli: no test scripts in $dir"
  exit 1
fi
if [ ${#failed[@]} -gt 0 ]; then
  echo "cli: ${#failed[@]} of $n scripts failed: ${failed[*]}"
  exit 1
fi
echo "cli: all $n scripts passed"
