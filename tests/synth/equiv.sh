#!/usr/bin/env bash
# tests/synth/equiv.sh GAPPS: `gapps equiv`, the yosys miter + SAT proof that the
# linear and log circuits of a program are the same.
#   1. every rules/*.gapps: core and registered module proved (exit 0);
#   2. a broken circuit: the log Verilog of diff_drive with the actions of its
#      pairs 0 and 1 swapped must be rejected (exit 1) for the core and for the
#      registered module, and the counterexample must be real: `gapps eval` on
#      its inputs gives the linear side's value, not the broken side's;
#   3. a circuit broken only in its registers (a reset value changed): the core
#      is still proved, the registered module is rejected;
#   4. a harmless edit (comments and an internal wire renamed) is still proved;
#   5. usage: neither or both of FILE and --verilog (exit 2), a missing file (1).
# Runtime: about a minute (diff_drive's arithmetic is most of it). Exit 0 when
# every check passes, 1 on a failure, 77 when yosys is missing.
set -u
GAPPS=${1:?usage: equiv.sh GAPPS}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
source "$ROOT/tests/lib/tools.sh"
need yosys
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
FAILS=0
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }
ok() { echo "ok: $*"; }

# ---- 1. every example
f0=$FAILS
# Programs with state are left out until the state-register backend exists (circuit_rules, tests/lib/tools.sh).
for f in $(circuit_rules "$ROOT"); do
  name=$(basename "$f" .gapps)
  out=$("$GAPPS" equiv "$f" 2>&1)
  rc=$?
  if [ $rc -ne 0 ] \
     || ! echo "$out" | grep -q '^  core (combinational): proved equivalent for every input' \
     || ! echo "$out" | grep -q '^  registered module: proved equivalent in every cycle after reset'; then
    fail "$name: exit $rc"; echo "$out" | head -20
  fi
done
[ $FAILS -eq $f0 ] && ok "every rules/ example: linear and log proved equivalent (core and registered)"

# ---- 2. pairs 0 and 1 of diff_drive with their actions swapped
f0=$FAILS
"$GAPPS" equiv "$ROOT/rules/diff_drive.gapps" -o "$TMP/dd" >/dev/null 2>&1 || fail "diff_drive: equiv -o"
LIN=$TMP/dd/linear/diff_drive.v
LOG=$TMP/dd/log/diff_drive.v
mkdir -p "$TMP/broken"
# swap the right-hand sides of pair 0's and pair 1's action wires (not the
# conditions): pair k's wires are <stem>_cond and <stem>_<field>, the stem
# p<k>_<goal> (verilog.cpp); the first pass reads the stems and the values.
awk '
  FNR == NR {
    if (match($0, /wire p[01]_[A-Za-z0-9_]+_cond = /)) { n = substr($0, RSTART + 5, RLENGTH - 8); stem[substr(n, 1, 2)] = substr(n, 1, length(n) - 5) }
    if (match($0, / p[01]_[A-Za-z0-9_]+ = /)) v[substr($0, RSTART + 1, RLENGTH - 4)] = substr($0, RSTART + RLENGTH)
    next
  }
  match($0, / p[01]_[A-Za-z0-9_]+ = /) {
    k = substr($0, RSTART + 1, RLENGTH - 4); o = ""
    if (k !~ /_cond$/) {
      if (index(k, stem["p0"] "_") == 1) o = stem["p1"] substr(k, length(stem["p0"]) + 1)
      else if (index(k, stem["p1"] "_") == 1) o = stem["p0"] substr(k, length(stem["p1"]) + 1)
      if (o in v) $0 = substr($0, 1, RSTART + RLENGTH - 1) v[o]
    }
  }
  { print }' "$LOG" "$LOG" >"$TMP/broken/diff_drive.v"
cp "$TMP/dd/log/diff_drive.json" "$TMP/broken/"
if cmp -s "$LOG" "$TMP/broken/diff_drive.v"; then
  fail "broken: the mutation did not apply"
else
  out=$("$GAPPS" equiv --verilog "$LIN" "$TMP/broken/diff_drive.v" -o "$TMP/w-broken" 2>&1)
  rc=$?
  [ $rc -eq 1 ] || fail "broken: exit $rc, want 1"
  echo "$out" | grep -q '^  core (combinational): NOT equivalent; counterexample:' || fail "broken: core not rejected"
  echo "$out" | grep -q '^  registered module: NOT equivalent; counterexample:' || fail "broken: registered not rejected"
  echo "$out" | grep -q "the two circuits differ; scripts and logs kept in $TMP/w-broken" || fail "broken: verdict line"
  [ -s "$TMP/w-broken/equiv_core.ys" ] && grep -q 'miter -equiv -flatten -make_assert' "$TMP/w-broken/equiv_core.ys" \
    && grep -q 'sat -verify -prove-asserts -tempinduct' "$TMP/w-broken/equiv_registered.ys" || fail "broken: scripts kept"
  inputs=$(echo "$out" | sed -n 's/^  inputs: //p' | head -1)
  differs=$(echo "$out" | sed -n 's/^  differs: //p' | head -1)
  # e.g. "left_wheel: diff_drive.v -150, diff_drive.v -50" -> field, linear value, broken value
  field=$(echo "$differs" | sed -n 's/^\([a-z_]*\): .*/\1/p')
  vlin=$(echo "$differs" | sed -n 's/^[a-z_]*: [^ ]* \(-\{0,1\}[0-9]*\), [^ ]* \(-\{0,1\}[0-9]*\).*/\1/p')
  vbad=$(echo "$differs" | sed -n 's/^[a-z_]*: [^ ]* \(-\{0,1\}[0-9]*\), [^ ]* \(-\{0,1\}[0-9]*\).*/\2/p')
  if [ -z "$field" ] || [ -z "$vlin" ] || [ -z "$vbad" ] || [ -z "$inputs" ]; then
    fail "broken: counterexample not printed as inputs and differing outputs"; echo "$out" | head -12
  else
    # the reference evaluator names inputs and fields as the source does (- for _)
    # shellcheck disable=SC2046
    ev=$("$GAPPS" eval "$ROOT/rules/diff_drive.gapps" $(echo "$inputs" | tr '_' '-') 2>&1)
    fsrc=$(echo "$field" | tr '_' '-')
    echo "$ev" | grep -Eq "(^|[^a-z-])$fsrc *[=:] *$vlin([^0-9]|$)" \
      || fail "broken: gapps eval on the counterexample does not give $fsrc = $vlin (the linear side): $ev"
    echo "$ev" | grep -Eq "(^|[^a-z-])$fsrc *[=:] *$vbad([^0-9]|$)" && fail "broken: gapps eval agrees with the broken side"
  fi
  [ $FAILS -eq $f0 ] && ok "swapped actions rejected; counterexample checked with gapps eval ($field: $vlin vs $vbad)"
fi

# ---- 3. broken in the registers only: error's reset value
f0=$FAILS
mkdir -p "$TMP/reset"
sed "s/error <= 1'b0;/error <= 1'b1;/" "$LOG" >"$TMP/reset/diff_drive.v"
if cmp -s "$LOG" "$TMP/reset/diff_drive.v"; then
  fail "reset mutant: the mutation did not apply"
else
  out=$("$GAPPS" equiv --verilog "$LIN" "$TMP/reset/diff_drive.v" -o "$TMP/w-reset" 2>&1)
  rc=$?
  [ $rc -eq 1 ] || fail "reset mutant: exit $rc, want 1"
  echo "$out" | grep -q '^  core (combinational): proved equivalent' || fail "reset mutant: the core is unchanged and must be proved"
  echo "$out" | grep -q '^  registered module: NOT equivalent' || fail "reset mutant: registered module not rejected"
  echo "$out" | grep -Eq '^  cycle [0-9]+: .*rst=1' || fail "reset mutant: the counterexample shows no reset"
  echo "$out" | grep -q 'differs: error: ' || fail "reset mutant: error should differ"
  [ $FAILS -eq $f0 ] && ok "changed reset value: core proved, registered module rejected"
fi

# ---- 4. a harmless edit is still proved
f0=$FAILS
mkdir -p "$TMP/same"
sed -e 's,//.*$,,' -e 's/\bsel_any\b/sel_any_renamed/g' "$LOG" >"$TMP/same/diff_drive.v"
cmp -s "$LOG" "$TMP/same/diff_drive.v" && fail "harmless edit did not apply"
"$GAPPS" equiv --verilog "$LOG" "$TMP/same/diff_drive.v" >"$TMP/same.out" 2>&1 \
  || { fail "harmless edit: not proved"; cat "$TMP/same.out"; }
[ $FAILS -eq $f0 ] && ok "a harmless edit is proved equivalent"

# ---- 5. usage
f0=$FAILS
"$GAPPS" equiv >/dev/null 2>&1; rc=$?; [ $rc -eq 2 ] || fail "no input: exit $rc, want 2"
"$GAPPS" equiv "$ROOT/rules/navigation.gapps" --verilog "$LIN" "$LOG" >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "FILE and --verilog: exit $rc, want 2"
"$GAPPS" equiv --verilog "$LIN" "$TMP/nonexistent.v" >/dev/null 2>&1; rc=$?
[ $rc -eq 1 ] || fail "missing file: exit $rc, want 1"
"$GAPPS" equiv --help | grep -q -- '--verilog' || fail "equiv --help"
[ $FAILS -eq $f0 ] && ok "usage"

if [ $FAILS -ne 0 ]; then echo "equiv.sh: $FAILS failure(s)"; exit 1; fi
echo "equiv.sh: all passed"
