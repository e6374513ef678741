#!/usr/bin/env bash
# tests/demo/run.sh GAPPS: `make demo` (scripts/demo.sh) end to end, into a
# temporary directory: every stage prints its line and writes its files, and
# the figures that must hold do: the program is complete, no co-simulation
# mismatch (direct and over the serial line), both selectors synthesized with
# an Fmax, the serial top's bitstream with its four board pins, every start pose
# of the closed loop reaching the target. About a minute with the models cached.
set -u
GAPPS=${1:?usage: run.sh GAPPS}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
for t in verilator yosys nextpnr-ice40 icepack python3; do
  command -v "$t" >/dev/null || { echo "SKIP: $t is not installed (scripts/install-deps.sh)"; exit 77; }
done
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
FAILS=0
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }
out="$TMP/demo"
if ! (cd "$ROOT" && OUT="$out" bash scripts/demo.sh "$GAPPS") >"$TMP/log" 2>&1; then
  fail "scripts/demo.sh failed"
  tail -30 "$TMP/log"
  exit 1
fi
for stage in "reduce:" "check:" "eval:" "emit:" "cosim:" "synth:" "board:" "closed loop:"; do
  grep -q "^== $stage" "$TMP/log" || fail "no stage '$stage'"
done
grep -q "^12 condition-action pairs;" "$TMP/log" || fail "reduce: not 12 pairs (one product of 4 x 3 after 5)"
grep -q "^complete: 0 dead pairs" "$TMP/log" || fail "check: not complete"
[ "$(grep -cE 'vectors, 0 mismatches$' "$TMP/log")" = 3 ] || fail "cosim: not three clean runs (linear, log, serial)"
[ "$(grep -cE '^  (linear|log) +core: [0-9]+ cells, [0-9]+ SB_LUT4, LUT depth [0-9]+; placed: Fmax [0-9.]+ MHz$' "$TMP/log")" = 2 ] \
  || fail "synth: no line per selector"
grep -q "pins clk J3, rx B10, tx B12, error B5" "$TMP/log" || fail "board: the pins"
[ -s "$out/board/log/diff_drive_uart.bin" ] || fail "board: no bitstream"
grep -qE "^closed loop diff_drive .*: ([0-9]+) of \1 start poses reached the goal; [0-9]+ steps, 0 mismatches" "$TMP/log" \
  || fail "closed loop: not every start reached the goal"
for f in reduce.txt verilog/diff_drive.v verilog/diff_drive_uart.v verilog/diff_drive_regs.h synth.json path.csv path.svg; do
  [ -s "$out/$f" ] || fail "no $out/$f"
done
grep -q "demo done in [0-9]* s" "$TMP/log" && sed -n 's/^demo done in \([0-9]*\) s.*/demo: \1 s/p' "$TMP/log"
[ "$FAILS" = 0 ] && echo ok || { echo "$FAILS failure(s)"; exit 1; }
