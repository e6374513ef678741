#!/usr/bin/env bash
# tests/synth/synth.sh GAPPS: `gapps synth` end to end, with yosys and nextpnr-ice40.
#   1. generic, both selectors (rules/sequencing.gapps): the text report's
#      table, tools, commands and script; the JSON's structure and arithmetic
#      (cells = sum of the types, ratio = log/linear); the Markdown table.
#   1b. -O (rules/block_pushing.gapps, 13 dead pairs, log selector): the report
#      says 9 pairs after -O of 22, the JSON both counts; no more cells than without
#      -O (the depth is printed, not checked: abc's mapping need not shrink it).
#   2. ice40 without place and route, the log selector alone (rules/diff_drive.gapps):
#      one column, no ratio; LUT4/carry counts and LUT depth <= all-cell levels.
#   3. a program of 64 pairs (bench/gen_selector.py 64 16): log depth below
#      linear depth, within ceil(log2(2*64)) + 1, with no more cells.
#   4. the board flow (rules/sequencing.gapps on constraints/ice40-hx8k-breakout.pcf):
#      pins for every port bit, a bitstream, Fmax the median of 3 seeds.
#   5. errors: a module with more port bits than the board has pins (exit 1,
#      with the counts), a malformed board file (file:line), usage (exit 2),
#      yosys missing from PATH (exit 1).
# Runtime: about a minute. Exit 0 when every check passes, 1 on a failure, 77
# when a tool is missing.
set -u
GAPPS=${1:?usage: synth.sh GAPPS}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
source "$ROOT/tests/lib/tools.sh"
need yosys nextpnr-ice40 icepack python3
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
FAILS=0
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }
ok() { echo "ok: $*"; }

# jsoncheck FILE PYTHON-EXPRESSIONS...: each expression, with `r` the parsed
# report, must be true; prints the first that is not.
jsoncheck() {
  local f=$1
  shift
  python3 - "$f" "$@" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
for e in sys.argv[2:]:
    try:
        v = eval(e)
    except Exception as x:
        print(f"  {e}: {type(x).__name__}: {x}")
        sys.exit(1)
    if not v:
        print(f"  not true: {e}")
        sys.exit(1)
EOF
}

# ---- 1. generic, both selectors
out=$("$GAPPS" synth "$ROOT/rules/sequencing.gapps" --json "$TMP/seq.json" --md "$TMP/seq.md" 2>"$TMP/err")
rc=$?
if [ $rc -ne 0 ]; then
  fail "generic synth exit $rc"; cat "$TMP/err"
else
  echo "$out" | grep -q '^gapps synth: .*sequencing.gapps (module sequencing, 5 pairs), target generic$' \
    || fail "generic: report header"
  echo "$out" | grep -Eq '^ +linear +log +log/linear$' || fail "generic: column heads linear, log, log/linear"
  echo "$out" | grep -q '^generic: synth -flatten -top sequencing_core$' || fail "generic: flow heading"
  row_cells=$(echo "$out" | grep -E '^  cells ' | head -1)
  row_depth=$(echo "$out" | grep -E '^  depth \(ltp -noff\) ')
  [[ $row_cells =~ ^\ +cells\ +[0-9]+\ +[0-9]+\ +[0-9]+\.[0-9]{2}$ ]] || fail "generic: cells row '$row_cells'"
  [[ $row_depth =~ ^\ +depth\ \(ltp\ -noff\)\ +[0-9]+\ +[0-9]+\ +[0-9]+\.[0-9]{2}$ ]] || fail "generic: depth row '$row_depth'"
  echo "$out" | grep -Eq '^    \$_[A-Z]+_ +[0-9]+ +[0-9]+ ' || fail "generic: cells by type"
  echo "$out" | grep -q '^  yosys: Yosys [0-9]' || fail "generic: yosys version"
  echo "$out" | grep -q '^  yosys -q -l generic.log -s generic.ys' || fail "generic: command line"
  for l in 'read_verilog sequencing.v' 'synth -flatten -top sequencing_core' \
           'tee -q -o generic_stat.json stat -json' 'tee -q -o generic_ltp.txt ltp -noff'; do
    echo "$out" | grep -qxF "  $l" || fail "generic: script line '$l'"
  done
  echo "$out" | grep -q 'abc -g' && fail "generic: the flow must not map a second time (abc -g)"
  jsoncheck "$TMP/seq.json" \
    'r["module"] == "sequencing" and r["pairs"] == 5 and r["target"] == "generic"' \
    'r["tools"]["yosys"].startswith("Yosys ")' \
    '"synth -flatten -top sequencing_core" in r["scripts"]["generic.ys"]' \
    'r["workDir"] is None' \
    'set(r["selectors"]) == {"linear", "log"}' \
    'all(s["generic"]["cells"]["total"] == sum(s["generic"]["cells"]["byType"].values()) for s in r["selectors"].values())' \
    'all(s["generic"]["depth"] > 0 and s["generic"]["longestPath"]["from"] for s in r["selectors"].values())' \
    'abs(r["ratioLogOverLinear"]["generic.depth"] - r["selectors"]["log"]["generic"]["depth"] / r["selectors"]["linear"]["generic"]["depth"]) < 1e-9' \
    'abs(r["ratioLogOverLinear"]["generic.cells"] - r["selectors"]["log"]["generic"]["cells"]["total"] / r["selectors"]["linear"]["generic"]["cells"]["total"]) < 1e-9' \
    || fail "generic: JSON report"
  grep -q '^| | linear | log | log/linear |$' "$TMP/seq.md" && grep -q '^| depth (ltp -noff) | [0-9]* | [0-9]* | [0-9.]* |$' "$TMP/seq.md" \
    || fail "generic: Markdown table"
  [ $FAILS -eq 0 ] && ok "generic report (text, JSON, Markdown)"
fi

# ---- 1b. -O: the circuit without the dead pairs is no larger
f0=$FAILS
bp=$ROOT/rules/block_pushing.gapps
if ! "$GAPPS" synth "$bp" --selector log --json "$TMP/bp.json" >/dev/null 2>"$TMP/err"; then
  fail "block_pushing: gapps synth failed"; cat "$TMP/err"
elif ! out=$("$GAPPS" synth -O "$bp" --selector log --json "$TMP/bp_opt.json" 2>"$TMP/err"); then
  fail "block_pushing: gapps synth -O failed"; cat "$TMP/err"
else
  echo "$out" | grep -q '^gapps synth: .*block_pushing.gapps (module block_pushing, 9 pairs after -O, of 22), target generic$' \
    || fail "-O: report header"
  python3 - "$TMP/bp.json" "$TMP/bp_opt.json" <<'EOF2' || fail "-O: JSON reports (pairs, cells)"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
assert a["optimized"] is False and "pairsBeforeOptimize" not in a and a["pairs"] == 22, a["pairs"]
assert b["optimized"] is True and b["pairs"] == 9 and b["pairsBeforeOptimize"] == 22, (b["pairs"], b.get("pairsBeforeOptimize"))
ga, gb = a["selectors"]["log"]["generic"], b["selectors"]["log"]["generic"]
assert gb["cells"]["total"] <= ga["cells"]["total"], (gb["cells"]["total"], ga["cells"]["total"])
print(f'  cells {ga["cells"]["total"]} -> {gb["cells"]["total"]}, depth {ga["depth"]} -> {gb["depth"]}')
EOF2
  [ $FAILS -eq $f0 ] && ok "-O: no more cells"
fi

# ---- 2. ice40 synthesis only, one selector
f0=$FAILS
out=$("$GAPPS" synth "$ROOT/rules/diff_drive.gapps" --selector log --target ice40 --no-pnr --json "$TMP/dd.json" 2>"$TMP/err")
rc=$?
if [ $rc -ne 0 ]; then
  fail "ice40 --no-pnr exit $rc"; cat "$TMP/err"
else
  echo "$out" | grep -Eq '^ +log$' || fail "ice40: a single column"
  echo "$out" | grep -q 'log/linear' && fail "ice40: no ratio with one selector"
  echo "$out" | grep -Eq '^  LUT depth \(SB_LUT4 on the longest path\) +[0-9]+$' || fail "ice40: LUT depth row"
  echo "$out" | grep -q 'nextpnr' && fail "ice40 --no-pnr: nextpnr must not run"
  jsoncheck "$TMP/dd.json" \
    'list(r["selectors"]) == ["log"] and "ratioLogOverLinear" not in r' \
    'r["selectors"]["log"]["ice40"]["core"]["lut4"] > 0 and r["selectors"]["log"]["ice40"]["core"]["carry"] > 0' \
    '0 < r["selectors"]["log"]["ice40"]["core"]["lutDepth"] <= r["selectors"]["log"]["ice40"]["core"]["levels"]' \
    '"module" not in r["selectors"]["log"]["ice40"]' \
    || fail "ice40: JSON report"
  [ $FAILS -eq $f0 ] && ok "ice40 synthesis report, one selector"
fi

# ---- 3. 64 pairs: the log selector is shallower
f0=$FAILS
python3 "$ROOT/bench/gen_selector.py" 64 16 >"$TMP/sel64.gapps"
if ! "$GAPPS" synth "$TMP/sel64.gapps" --json "$TMP/sel64.json" >"$TMP/sel64.txt" 2>"$TMP/err"; then
  fail "64 pairs: gapps synth failed"; cat "$TMP/err"
else
  jsoncheck "$TMP/sel64.json" \
    'r["pairs"] == 64' \
    'r["selectors"]["log"]["generic"]["depth"] < r["selectors"]["linear"]["generic"]["depth"]' \
    'r["selectors"]["log"]["generic"]["depth"] <= 7 + 1' \
    'r["selectors"]["linear"]["generic"]["depth"] >= 64' \
    'r["selectors"]["log"]["generic"]["cells"]["total"] <= r["selectors"]["linear"]["generic"]["cells"]["total"]' \
    || fail "64 pairs: log depth below linear depth, within ceil(log2(128))+1, cells no more"
  [ $FAILS -eq $f0 ] && ok "64 pairs: $(grep -E '^  depth' "$TMP/sel64.txt" | tr -s ' ')"
fi

# ---- 4. the board flow: pins, bitstream, Fmax
f0=$FAILS
BOARD=$ROOT/constraints/ice40-hx8k-breakout.pcf
if ! "$GAPPS" synth "$ROOT/rules/sequencing.gapps" --selector log --target ice40 --pcf "$BOARD" -o "$TMP/board" \
     --json "$TMP/board.json" >"$TMP/board.txt" 2>"$TMP/err"; then
  fail "board flow failed"; cat "$TMP/err"
else
  d=$TMP/board/log
  [ -s "$d/sequencing.bin" ] || fail "board: no bitstream"
  # every port bit of the manifest has exactly one set_io, and no pin is used twice
  python3 - "$d/sequencing.json" "$d/sequencing.pcf" <<'EOF' || fail "board: the pin file does not cover the ports"
import json, sys
m = json.load(open(sys.argv[1]))
want = {p["name"] if p["width"] == 1 else f'{p["name"]}[{k}]' for p in m["ports"] for k in range(p["width"])}
lines = [l.split("#")[0].split() for l in open(sys.argv[2])]
got = [l[1:] for l in lines if l and l[0] == "set_io"]
names, pins = [g[0] for g in got], [g[1] for g in got]
assert set(names) == want and len(names) == len(want), (sorted(want - set(names)), sorted(set(names) - want))
assert len(set(pins)) == len(pins)
assert dict(got)["clk"] == "J3"
EOF
  grep -q -- "--pcf sequencing.pcf" "$TMP/board.txt" || fail "board: nextpnr not run with the pin file"
  grep -q '^  icepack sequencing_seed[0-9].asc sequencing.bin' "$TMP/board.txt" || fail "board: icepack command"
  grep -q '^  nextpnr-ice40: nextpnr-ice40 .*Version' "$TMP/board.txt" || fail "board: nextpnr version"
  [ -s "$d/nextpnr_seed3.log" ] || fail "board: nextpnr logs"
  jsoncheck "$TMP/board.json" \
    'r["pnr"]["device"] == "hx8k" and r["pnr"]["package"] == "ct256" and r["pnr"]["seeds"] == [1, 2, 3]' \
    'r["pnr"]["board"].startswith("iCE40-HX8K Breakout Board")' \
    'r["selectors"]["log"]["ice40"]["module"]["wrapper"] == "direct"' \
    'len(r["selectors"]["log"]["ice40"]["module"]["seeds"]) == 3' \
    'r["selectors"]["log"]["ice40"]["module"]["fmaxMHz"] == sorted(s["fmaxMHz"] for s in r["selectors"]["log"]["ice40"]["module"]["seeds"])[1]' \
    'r["selectors"]["log"]["ice40"]["module"]["fmaxMHz"] > 12' \
    'r["selectors"]["log"]["ice40"]["module"]["dff"] > 0' \
    'r["selectors"]["log"]["ice40"]["module"]["bitstream"].endswith("/log/sequencing.bin")' \
    || fail "board: JSON report"
  [ $FAILS -eq $f0 ] && ok "board flow: pins, bitstream, $(grep 'median' "$TMP/board.txt" | tr -s ' ')"
fi

# ---- 4b. no board: the scan-chain wrapper keeps the whole module (one seed)
f0=$FAILS
python3 "$ROOT/bench/gen_selector.py" 4 16 >"$TMP/sel4.gapps"
if ! "$GAPPS" synth "$TMP/sel4.gapps" --selector linear --target ice40 --seeds 1 --json "$TMP/scan.json" \
     >"$TMP/scan.txt" 2>"$TMP/err"; then
  fail "scan wrapper: gapps synth failed"; cat "$TMP/err"
else
  # 4 pairs x (1 + 16) input bits and 16 + 1 output bits: the input shift register,
  # the output registers and the output shift register must all survive synthesis
  jsoncheck "$TMP/scan.json" \
    'r["selectors"]["linear"]["ice40"]["module"]["wrapper"] == "scan"' \
    'r["selectors"]["linear"]["ice40"]["module"]["dff"] >= 68 + 17 + 17' \
    'r["selectors"]["linear"]["ice40"]["module"]["lut4"] >= r["selectors"]["linear"]["ice40"]["core"]["lut4"]' \
    'len(r["selectors"]["linear"]["ice40"]["module"]["seeds"]) == 1 and r["pnr"]["seeds"] == [1]' \
    'r["selectors"]["linear"]["ice40"]["module"]["fmaxMHz"] > 12' \
    || fail "scan wrapper: JSON report"
  [ $FAILS -eq $f0 ] && ok "scan wrapper without a board"
fi

# ---- 5. errors
f0=$FAILS
"$GAPPS" synth "$ROOT/rules/diff_drive.gapps" --target ice40 --pcf "$BOARD" -o "$TMP/dd" >/dev/null 2>"$TMP/err"
rc=$?
[ $rc -eq 1 ] || fail "too many port bits: exit $rc, want 1"
grep -q "module 'diff_drive' has 121 port bits, 119 of them to place on free pins, but board .* has 69 free pins: 50 too many" "$TMP/err" \
  || { fail "too many port bits: message"; cat "$TMP/err"; }
[ -e "$TMP/dd/linear/ice40_core.log" ] && fail "too many port bits: yosys ran before the pins were checked"
printf 'set_io clk J3\nset_io gpio[0] A1\nset_io gpio[1] A1\n' >"$TMP/dup.pcf"
"$GAPPS" synth "$ROOT/rules/sequencing.gapps" --target ice40 --pcf "$TMP/dup.pcf" -o "$TMP/dup" >/dev/null 2>"$TMP/err"
rc=$?
[ $rc -eq 1 ] && grep -q "dup.pcf:3: error: pin 'A1' is already assigned on line 2" "$TMP/err" \
  || { fail "bad board file: exit $rc"; cat "$TMP/err"; }
for args in "--pcf $BOARD --target ice40" "--pcf $BOARD -o $TMP/x" "--target ice40 --pcf $BOARD --no-pnr -o $TMP/x" \
            "--selector both3" "--target asic"; do
  # shellcheck disable=SC2086
  "$GAPPS" synth "$ROOT/rules/sequencing.gapps" $args >/dev/null 2>&1
  rc=$?
  [ $rc -eq 2 ] || fail "usage '$args': exit $rc, want 2"
done
PATH=/nonexistent "$GAPPS" synth "$ROOT/rules/sequencing.gapps" >/dev/null 2>"$TMP/err"
rc=$?
[ $rc -eq 1 ] && grep -q 'not found on PATH: yosys' "$TMP/err" || fail "yosys missing: exit $rc"
"$GAPPS" synth --help | grep -q -- '--pcf' || fail "synth --help"
[ $FAILS -eq $f0 ] && ok "errors and usage"

if [ $FAILS -ne 0 ]; then echo "synth.sh: $FAILS failure(s)"; exit 1; fi
echo "synth.sh: all passed"
