#!/usr/bin/env bash
# Every example in rules/ co-simulates with both selectors, 100,000 vectors
# each (the default count), with 0 mismatches.
# Usage: tests/cosim/rules.sh GAPPS CACHE_DIR
source "$(dirname "$0")/lib.sh"
gapps=$1
cache=$2
need verilator
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for f in "$root"/rules/*.gapps; do
  name=$(basename "$f" .gapps)
  rc=0
  "$gapps" cosim "$f" --selector both --vectors 100000 --cache-dir "$cache" --no-progress >"$tmp/$name.log" 2>&1 || rc=$?
  [ "$rc" = 0 ] || fail "$name: gapps cosim exited $rc"
  expect_clean "$tmp/$name.log" 100000 2
done
finish
