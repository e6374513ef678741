#!/usr/bin/env bash
# Random programs of the generator (tests/gen) co-simulate with both selectors
# and 0 mismatches.
# Usage: tests/cosim/random.sh GAPPS CACHE_DIR GAPPS_GEN
source "$(dirname "$0")/lib.sh"
gapps=$1
cache=$2
gen=$3
need verilator
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The programs live beside the cache: their path is part of the emitted Verilog
# (its header comment), so a stable path keeps the cached models valid.
mkdir -p "$cache/programs"
# seed:size pairs: 17, 9, 0 (no pair ever applies), 17 and 27 pairs.
for spec in 1:3 2:3 4:3 4:5 4:6; do
  seed=${spec%%:*}
  size=${spec##*:}
  prog="$cache/programs/random_${seed}_$size.gapps"
  "$gen" --seed "$seed" --size "$size" --kind random -o "$prog"
  rc=0
  "$gapps" cosim "$prog" --selector both --vectors 20000 --seed "$seed" --cache-dir "$cache" --no-progress \
    >"$tmp/$spec.log" 2>&1 || rc=$?
  if [ "$rc" != 0 ]; then
    fail "generated program (seed $seed, size $size): gapps cosim exited $rc"
    tail -30 "$tmp/$spec.log" >&2
    continue
  fi
  expect_clean "$tmp/$spec.log" 20000 2
done
finish
