#!/usr/bin/env bash
# Independent conjunctions: the factored circuit of programs with products
# (gapps-gen --kind factor, a mix that includes coupled fields and shared
# bindings, and bench-factor) co-simulates against the evaluator of the FLAT
# program (--flat-reference) with both selectors and 0 mismatches; and yosys
# proves the factored core equal to the flat one (gapps equiv --flat) on every
# example and on generated programs, and refutes a mutated copy. Among them:
# merger units (a difference merge in a nested product), selectors shaped by
# arrival (verilog/selector.cpp), and chains whose coupled goals are not
# neighbours, grouped by the reducer (a ?n bound first and read last, or
# `clash` set by the first and the last goal).
# Usage: tests/cosim/factor.sh GAPPS CACHE_DIR GAPPS_GEN
source "$(dirname "$0")/lib.sh"
gapps=$1
cache=$2
gen=$3
need verilator
need yosys
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$cache/programs"
progs=()
# The first three have merger units (defmerge fields set by several parts;
# the first a difference merge in a nested product) and small flat circuits,
# for the proofs below; the fifth and sixth are regrouped chains; the last has selectors
# shaped by arrival.
for spec in factor:45:2 factor:8:2 factor:105:1 bench-merge:2:2 factor:84:4 factor:84:1 bench-factor:6:6 factor:6:4; do
  IFS=: read -r kind seed size <<<"$spec"
  prog="$cache/programs/${kind}_${seed}_$size.gapps"
  "$gen" --kind "$kind" --seed "$seed" --size "$size" -o "$prog"
  if ! "$gapps" reduce "$prog" 2>/dev/null | tail -1 | grep -q product; then
    fail "$spec: expected a factored program"
    continue
  fi
  progs+=("$prog")
  rc=0
  "$gapps" cosim "$prog" --flat-reference --selector both --vectors 20000 --seed "$seed" --cache-dir "$cache" \
    --no-progress >"$tmp/cosim.log" 2>&1 || rc=$?
  if [ "$rc" != 0 ]; then
    fail "$spec: gapps cosim --flat-reference exited $rc"
    tail -30 "$tmp/cosim.log" >&2
    continue
  fi
  expect_clean "$tmp/cosim.log" 20000 2
done
# The last has selectors shaped by arrival (a product's late data nearer the
# root), so the proof below covers that shape on a generated program too.
"$gapps" emit "${progs[-1]}" -o "$tmp/shaped" >/dev/null 2>&1
grep -q "Shaped by arrival" "$tmp/shaped/"*.v || fail "$(basename "${progs[-1]}"): no selector shaped by arrival"
# Formal: factored = flat (the combinational core; the registered module is the
# same registers around it) for every example and the generated programs whose
# flat circuit is small.
# Programs with state are left out until the state-register backend exists (circuit_rules, tests/lib/tools.sh).
for prog in $(circuit_rules "$root") "${progs[0]}" "${progs[1]}" "${progs[2]}" "${progs[4]}" "${progs[5]}" "${progs[-1]}"; do
  rc=0
  "$gapps" equiv --flat --core-only "$prog" >"$tmp/equiv.log" 2>&1 || rc=$?
  if [ "$rc" != 0 ] || ! grep -q "core (combinational): proved equivalent" "$tmp/equiv.log"; then
    fail "$(basename "$prog"): gapps equiv --flat did not prove it (exit $rc)"
    tail -20 "$tmp/equiv.log" >&2
  fi
done
# expect_refuted FLAT.v ORIG.v MUT.v WHAT: the mutation applied (MUT differs
# from ORIG) and yosys refutes MUT against the flat circuit.
expect_refuted() {
  if cmp -s "$3" "$2"; then
    fail "the mutation of $4 did not apply"
    return
  fi
  local rc=0
  "$gapps" equiv --core-only --verilog "$1" "$3" >"$tmp/mut.log" 2>&1 || rc=$?
  if [ "$rc" != 1 ] || ! grep -q "NOT equivalent" "$tmp/mut.log"; then
    fail "a mutated $4 was not refuted (exit $rc)"
    tail -20 "$tmp/mut.log" >&2
  fi
}
# The proof can fail: a mutated factored circuit (one merged field's source
# swapped for the default) is refuted against the flat one.
"$gapps" emit "$root/rules/diff_drive.gapps" -o "$tmp/fa" >/dev/null 2>&1
"$gapps" emit --no-factor "$root/rules/diff_drive.gapps" -o "$tmp/fl" >/dev/null 2>&1
sed -E 's/^(    wire \[2:0\] sel_x0_speech = ).*;(.*)$/\13'"'"'d0;\2/' "$tmp/fa/diff_drive.v" >"$tmp/mut.v"
expect_refuted "$tmp/fl/diff_drive.v" "$tmp/fa/diff_drive.v" "$tmp/mut.v" "factored circuit (diff_drive's sel_x0_speech)"
# And a mutated merger unit (the operands of factor:45:2's difference merge
# swapped, b - a for a - b) is refuted too.
"$gapps" emit "${progs[0]}" -o "$tmp/ma" >/dev/null 2>&1
"$gapps" emit --no-factor "${progs[0]}" -o "$tmp/ml" >/dev/null 2>&1
v=$(sed -nE 's/^\(module ([a-z_0-9]+)\).*/\1/p' "${progs[0]}")
merged=$(sed -nE 's/^    wire signed \[7:0\] sel_x0_dif = (t[0-9]+);.*/\1/p' "$tmp/ma/$v.v")
[ -n "$merged" ] || fail "${progs[0]}: no merged dif wire to mutate"
sed -E "s/^(    wire signed \[[0-9]+:0\] ${merged:-none} = )(\{[^}]*\}|[^ ;]+) - (\{[^}]*\}|[^ ;]+);/\1\3 - \2;/" \
  "$tmp/ma/$v.v" >"$tmp/mm.v"
expect_refuted "$tmp/ml/$v.v" "$tmp/ma/$v.v" "$tmp/mm.v" "merger unit (${merged:-none}, a difference)"
finish
