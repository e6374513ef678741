#!/usr/bin/env bash
# The harness can fail: corrupted copies of emitted circuits must be reported
# with mismatches (exit 1), each by the check meant to catch it:
#   - two pairs with different actions swapped (their condition wires);
#   - one node of the log selector's tree altered (its mux select inverted);
#   - one node of the linear selector's chain altered (it skips a pair);
#   - a wrong reset value (seen only in reset cycles);
#   - combinational outputs (no register: caught before the clock edge).
# The uncorrupted file passes through the same path (--verilog), so a failure
# is the corruption's and not the path's.
# Usage: tests/cosim/corrupt.sh GAPPS CACHE_DIR
source "$(dirname "$0")/lib.sh"
gapps=$1
cache=$2
need verilator
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# corrupt NAME SRC.v SED_SCRIPT: writes $tmp/NAME.v, failing if nothing changed.
corrupt() {
  sed -e "$3" "$2" >"$tmp/$1.v"
  if cmp -s "$2" "$tmp/$1.v"; then
    fail "$1: the corruption did not apply (has the emitted Verilog changed?)"
    return 1
  fi
}

# expect_caught NAME PROGRAM PATTERN: co-simulating $tmp/NAME.v reports
# mismatches, exits 1, and prints PATTERN.
expect_caught() {
  local name=$1 prog=$2 pattern=$3 rc=0
  "$gapps" cosim "$prog" --verilog "$tmp/$name.v" --vectors 20000 --cache-dir "$cache" --no-progress \
    >"$tmp/$name.log" 2>&1 || rc=$?
  if [ "$rc" != 1 ]; then
    fail "$name: expected exit 1 (mismatches), got $rc"
    tail -20 "$tmp/$name.log" >&2
    return
  fi
  if ! grep -qE ": 20000 vectors, [1-9][0-9]* mismatches$" "$tmp/$name.log"; then
    fail "$name: no mismatch count"
    tail -20 "$tmp/$name.log" >&2
  fi
  if ! grep -qE -- "$pattern" "$tmp/$name.log"; then
    fail "$name: the report lacks /$pattern/"
    head -30 "$tmp/$name.log" >&2
  fi
}

nav="$root/rules/navigation.gapps"
dd="$root/rules/diff_drive.gapps"
"$gapps" emit "$nav" --selector log -o "$tmp/nav_log" >/dev/null
"$gapps" emit "$dd" --selector log -o "$tmp/dd_log" >/dev/null
"$gapps" emit "$dd" --selector linear -o "$tmp/dd_linear" >/dev/null
navv="$tmp/nav_log/navigation.v"

# The path itself: the emitted file, unchanged, through --verilog.
cp "$navv" "$tmp/nav_clean.v"
rc=0
"$gapps" cosim "$nav" --verilog "$tmp/nav_clean.v" --vectors 20000 --cache-dir "$cache" --no-progress \
  >"$tmp/nav_clean.log" 2>&1 || rc=$?
[ "$rc" = 0 ] || fail "the uncorrupted file: gapps cosim exited $rc"
expect_clean "$tmp/nav_clean.log" 20000 1

# Pairs 0 and 1 of navigation turn opposite ways: swap their condition wires.
# The condition wires are p<k>_<goal>_cond, named after the goal (verilog.cpp):
# the report names the wire.
c0=$(sed -n 's/^ *wire p0_[A-Za-z0-9_]*_cond = \(.*\);.*/\1/p' "$navv")
c1=$(sed -n 's/^ *wire p1_[A-Za-z0-9_]*_cond = \(.*\);.*/\1/p' "$navv")
w0=$(sed -n 's/^ *wire \(p0_[A-Za-z0-9_]*_cond\) = .*/\1/p' "$navv")
if [ -n "$c0" ] && [ -n "$c1" ] && [ "$c0" != "$c1" ] && [ "$w0" = p0_ach_facing_cond ]; then
  corrupt nav_swap "$navv" "s/^\( *wire p0_[A-Za-z0-9_]*_cond = \).*;/\1$c1;/; s/^\( *wire p1_[A-Za-z0-9_]*_cond = \).*;/\1$c0;/" &&
    expect_caught nav_swap "$nav" "the first true condition in the circuit is p0_ach_facing_cond; the outputs are the action of pair 0"
else
  fail "nav_swap: cannot find the condition wires of pairs 0 and 1"
fi

# diff_drive, log selector: invert the select of the first tree node (pairs 0..1).
corrupt dd_tree "$tmp/dd_log/diff_drive.v" "0,/_d = \(p0_[A-Za-z0-9_]*_cond\)/s//_d = !\1/" &&
  expect_caught dd_tree "$dd" "after the clock edge"

# diff_drive, linear selector: the chain of the product's second part (its
# speech: "battery low", "arrived", "") skips pair 10 ("arrived").
corrupt dd_chain "$tmp/dd_linear/diff_drive.v" "/sel_x0_2_chain_0 = /,/;/s/: sel_x0_2_chain_1;/: sel_x0_2_chain_2;/" &&
  expect_caught dd_chain "$dd" "speech=\"arrived\""

# A wrong reset value: only reset cycles mismatch.
corrupt nav_reset "$navv" "0,/\(left_wheel_velocity <= \)16'd0;/s//\116'd1;/" &&
  expect_caught nav_reset "$nav" "in reset"

# No output register: results appear before the clock edge.
corrupt nav_comb "$navv" "s/always @(posedge clk) begin/always @* begin/" &&
  expect_caught nav_comb "$nav" "before the clock edge: the outputs changed without a clock edge"

finish
