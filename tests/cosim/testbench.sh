#!/usr/bin/env bash
# `gapps testbench` under Icarus Verilog, a simulator independent of Verilator:
# the self-checking bench passes for every example in rules/ with both
# selectors, and fails (with the mismatch printed) on a corrupted design.
# Usage: tests/cosim/testbench.sh GAPPS
source "$(dirname "$0")/lib.sh"
gapps=$1
need iverilog vvp
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# run_tb DIR MODULE: compiles and runs DIR/MODULE_tb.v with DIR/MODULE.v; output in DIR/run.log.
run_tb() {
  local dir=$1 m=$2
  (cd "$dir" && iverilog -g2005 -o "${m}_tb.vvp" "${m}_tb.v" "$m.v" && vvp -n "${m}_tb.vvp") >"$dir/run.log" 2>&1
}

n=2000
# Programs with state are left out until the state-register backend exists (circuit_rules, tests/lib/tools.sh).
for f in $(circuit_rules "$root"); do
  name=$(basename "$f" .gapps)
  for sel in linear log; do
    dir="$tmp/$name-$sel"
    if ! "$gapps" testbench "$f" -o "$dir" --vectors $n --selector $sel >/dev/null 2>"$tmp/err"; then
      fail "$name ($sel): gapps testbench failed: $(cat "$tmp/err")"
      continue
    fi
    m=$(ls "$dir" | sed -n 's/_tb\.v$//p')
    run_tb "$dir" "$m" || true
    if ! grep -qx "$n vectors, 0 mismatches" "$dir/run.log" || ! grep -qx "PASS" "$dir/run.log"; then
      fail "$name ($sel): the Icarus test bench did not pass:"
      head -40 "$dir/run.log" >&2
    fi
  done
done

# The bench can fail: diff_drive with pairs 0 and 1 (different wheel speeds) swapped.
dir="$tmp/diff_drive-log"
v="$dir/diff_drive.v"
# The condition wires are p<k>_<goal>_cond (verilog.cpp).
c0=$(sed -n 's/^ *wire p0_[A-Za-z0-9_]*_cond = \(.*\);.*/\1/p' "$v")
c1=$(sed -n 's/^ *wire p1_[A-Za-z0-9_]*_cond = \(.*\);.*/\1/p' "$v")
if [ -z "$c0" ] || [ -z "$c1" ] || [ "$c0" = "$c1" ]; then
  fail "cannot find the condition wires of pairs 0 and 1 in $v"
else
  sed -i "s/^\( *wire p0_[A-Za-z0-9_]*_cond = \).*;/\1$c1;/; s/^\( *wire p1_[A-Za-z0-9_]*_cond = \).*;/\1$c0;/" "$v"
  run_tb "$dir" diff_drive || true
  if ! grep -qx "FAIL" "$dir/run.log" || ! grep -qE "^$n vectors, [1-9][0-9]* mismatches$" "$dir/run.log"; then
    fail "the test bench passed a corrupted design:"
    tail -20 "$dir/run.log" >&2
  elif ! grep -q "the first true condition in the circuit" "$dir/run.log"; then
    fail "the test bench's mismatch report lacks the circuit's pair"
    head -20 "$dir/run.log" >&2
  fi
fi

# A factored design (diff_drive's product of driving and speech): with the
# product's speech wire stuck at the default, the report names the pair chosen
# in each part.
dir="$tmp/diff_drive-linear"
v="$dir/diff_drive.v"
sed -i -E "s/^(    wire \[2:0\] sel_x0_speech = ).*;(.*)\$/\13'd0;\2/" "$v"
if ! grep -q "sel_x0_speech = 3'd0;" "$v"; then
  fail "cannot find the product's speech wire in $v"
else
  run_tb "$dir" diff_drive || true
  if ! grep -qx "FAIL" "$dir/run.log"; then
    fail "the test bench passed a corrupted factored design"
    tail -20 "$dir/run.log" >&2
  elif ! grep -qE "^ +pair [0-9]+$" "$dir/run.log" || ! grep -qE "^ +and pair [0-9]+$" "$dir/run.log"; then
    fail "the test bench's report does not name each part's pair"
    head -20 "$dir/run.log" >&2
  fi
fi
finish
