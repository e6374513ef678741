#!/usr/bin/env bash
# check_selectors.sh: checks the hand-written selectors hdl/gapps_sel_linear.v and
# hdl/gapps_sel_log.v.
#   (a) lint: verilator --lint-only -Wall, iverilog -g2005 -Wall and yosys
#       (read_verilog; hierarchy -check; proc) must report nothing, for several N/W;
#   (b) equivalence: a yosys SAT miter proves linear == log, and an Icarus random
#       test bench (sel_tb.v) compares both against a behavioural reference;
#   (c) depth/size: yosys `synth -flatten; ltp -noff; stat` at W=16; fails if the
#       log depth exceeds ceil(log2(2N)) + 1 or its cells exceed linear's by > 1%.
# Then a self-test: deliberately broken copies of the log tree must make (b) fail.
# Usage: tests/hdl/check_selectors.sh [--no-self-test]
# Env:   GAPPS_HDL_DIR  directory holding the two modules (default: <repo>/hdl)
# Exit:  0 when everything passes, 1 on any failure, 77 when a tool is missing.
set -u
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
HDL=${GAPPS_HDL_DIR:-$ROOT/hdl}
TB=$HERE/sel_tb.v
SELF_TEST=1
[ "${1:-}" = "--no-self-test" ] && SELF_TEST=0

source "$HERE/../lib/tools.sh"
need verilator iverilog vvp yosys
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
FAILS=0
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }

LINT_N="1 2 3 5 16 64"
LINT_W="1 8 16"
EQUIV_NW="1:1 1:8 2:1 2:8 3:8 4:4 5:8 7:3 8:16 13:5 16:16 33:8 64:16 100:4"
SIM_N="1 3 16"
SIM_W="1 8"
SYNTH_N="16 64 256"
SYNTH_W=16

# lint_one DIR MODULE N W: silent on success
lint_one() {
  local d=$1 m=$2 n=$3 w=$4 out
  out=$(verilator --lint-only -Wall --top-module "$m" -GN="$n" -GW="$w" "$d/$m.v" 2>&1) \
    && [ -z "$out" ] || { fail "verilator $m N=$n W=$w"; echo "$out" | head -5; }
  out=$(iverilog -g2005 -Wall -s "$m" -P"$m.N=$n" -P"$m.W=$w" -o "$TMP/lint.vvp" "$d/$m.v" 2>&1) \
    && [ -z "$out" ] || { fail "iverilog $m N=$n W=$w"; echo "$out" | head -5; }
  yosys -q -l "$TMP/lint.log" -p "read_verilog $d/$m.v; chparam -set N $n -set W $w $m;
        hierarchy -check -top $m; proc" >/dev/null 2>&1 \
    && ! grep -q '^Warning' "$TMP/lint.log" \
    || { fail "yosys $m N=$n W=$w"; grep -E '^(Warning|ERROR)' "$TMP/lint.log" | head -5; }
}

# equiv_one DIR N W: SAT miter linear vs log; returns nonzero on a counterexample
equiv_one() {
  local d=$1 n=$2 w=$3
  yosys -q -l "$TMP/miter.log" -p "read_verilog $d/gapps_sel_linear.v $d/gapps_sel_log.v;
        chparam -set N $n -set W $w gapps_sel_linear gapps_sel_log; proc; opt_clean;
        miter -equiv -flatten -make_assert gapps_sel_linear gapps_sel_log miter;
        hierarchy -top miter; sat -verify -prove-asserts -show-ports miter" >/dev/null 2>&1 \
    && grep -q 'SUCCESS' "$TMP/miter.log"
}

# sim_one DIR N W: Icarus random test bench; returns nonzero on a mismatch
sim_one() {
  local d=$1 n=$2 w=$3 out
  iverilog -g2005 -Wall -s sel_tb -Psel_tb.N="$n" -Psel_tb.W="$w" -Psel_tb.ITER=8000 \
    -o "$TMP/tb.vvp" "$TB" "$d/gapps_sel_linear.v" "$d/gapps_sel_log.v" >"$TMP/tb.err" 2>&1 \
    && [ ! -s "$TMP/tb.err" ] || { cat "$TMP/tb.err"; return 1; }
  out=$(vvp -n "$TMP/tb.vvp" 2>&1)
  echo "$out" | grep -q '^PASS' && ! echo "$out" | grep -q 'FAIL' || { echo "$out" | head -6; return 1; }
}

# synth_one DIR MODULE N W -> prints "cells depth"
synth_one() {
  local d=$1 m=$2 n=$3 w=$4
  yosys -q -l "$TMP/synth.log" -p "read_verilog $d/$m.v; chparam -set N $n -set W $w $m;
        synth -flatten -top $m; ltp -noff; stat" >/dev/null 2>&1 || { echo "- -"; return; }
  local depth cells
  depth=$(sed -n 's/.*Longest topological path.*(length=\([0-9]*\)).*/\1/p' "$TMP/synth.log" | tail -1)
  cells=$(sed -n 's/^ *Number of cells: *\([0-9]*\).*/\1/p' "$TMP/synth.log" | tail -1)
  echo "${cells:--} ${depth:--}"
}

clog2() { local v=1 k=0; while [ "$v" -lt "$1" ]; do v=$((v * 2)); k=$((k + 1)); done; echo $k; }

echo "== (a) lint: N in {$LINT_N}, W in {$LINT_W}, verilator / iverilog / yosys"
f0=$FAILS
for m in gapps_sel_linear gapps_sel_log; do
  for n in $LINT_N; do for w in $LINT_W; do lint_one "$HDL" $m "$n" "$w"; done; done
done
[ $FAILS -eq $f0 ] && echo "ok"

echo "== (b) equivalence: SAT miter (N:W $EQUIV_NW), Icarus vs reference (N in {$SIM_N}, W in {$SIM_W})"
f0=$FAILS
for nw in $EQUIV_NW; do
  equiv_one "$HDL" "${nw%:*}" "${nw#*:}" \
    || { fail "miter N=${nw%:*} W=${nw#*:}"; grep -E 'ERROR|\\(in|out)_' "$TMP/miter.log" | head -12; }
done
for n in $SIM_N; do for w in $SIM_W; do
  sim_one "$HDL" "$n" "$w" || fail "simulation N=$n W=$w"
done; done
[ $FAILS -eq $f0 ] && echo "ok"

echo "== (c) depth and size: synth -flatten; ltp -noff; stat (W=$SYNTH_W)"
printf '%6s | %14s | %14s | %5s\n' N "linear cells/d" "log cells/d" bound
for n in $SYNTH_N; do
  read -r lc ld <<<"$(synth_one "$HDL" gapps_sel_linear "$n" $SYNTH_W)"
  read -r gc gd <<<"$(synth_one "$HDL" gapps_sel_log "$n" $SYNTH_W)"
  bound=$(clog2 $((2 * n)))
  printf '%6s | %14s | %14s | %5s\n' "$n" "$lc / $ld" "$gc / $gd" "$bound"
  if ! [[ $lc =~ ^[0-9]+$ && $ld =~ ^[0-9]+$ && $gc =~ ^[0-9]+$ && $gd =~ ^[0-9]+$ ]]; then
    fail "synthesis N=$n did not report cells/depth"; continue
  fi
  [ "$gd" -le $((bound + 1)) ] || fail "log depth $gd > ceil(log2(2N))+1 = $((bound + 1)) at N=$n"
  [ $((gc * 100)) -le $((lc * 101)) ] || fail "log cells $gc > 1.01 x linear cells $lc at N=$n"
done

if [ $SELF_TEST -eq 1 ]; then
  echo "== self-test: broken log trees must fail (b)"
  # name | sed expression applied to gapps_sel_log.v
  mutants=(
    "right-child-priority|s/? lvl\[l-1\]\.node\[2\*j\]\.nd/? lvl[l-1].node[2*j+1].nd/"
    "and-for-or|s/node\[2\*j\]\.nv | lvl/node[2*j].nv \& lvl/"
    "pass-drops-valid|/begin : pass/,/end/s/assign nv = .*/assign nv = 1'b0;/"
    "default-ignored|s/: dflt;/: {W{1'b0}};/"
  )
  f0=$FAILS
  for mu in "${mutants[@]}"; do
    name=${mu%%|*}; expr=${mu#*|}
    mkdir -p "$TMP/$name"
    cp "$HDL/gapps_sel_linear.v" "$TMP/$name/"
    sed "$expr" "$HDL/gapps_sel_log.v" >"$TMP/$name/gapps_sel_log.v"
    if cmp -s "$HDL/gapps_sel_log.v" "$TMP/$name/gapps_sel_log.v"; then
      fail "self-test $name: mutation did not apply"; continue
    fi
    caught_m=0; caught_s=0
    for nw in 3:8 5:4 16:16; do equiv_one "$TMP/$name" "${nw%:*}" "${nw#*:}" || caught_m=1; done
    for n in 3 16; do sim_one "$TMP/$name" "$n" 8 >/dev/null 2>&1 || caught_s=1; done
    echo "  $name: miter $([ $caught_m = 1 ] && echo caught || echo MISSED), simulation $([ $caught_s = 1 ] && echo caught || echo MISSED)"
    [ $caught_m = 1 ] && [ $caught_s = 1 ] || fail "self-test $name not caught"
  done
  [ $FAILS -eq $f0 ] && echo "ok"
fi

if [ $FAILS -ne 0 ]; then echo "check_selectors: $FAILS failure(s)"; exit 1; fi
echo "check_selectors: all passed"
