#!/usr/bin/env bash
# tests/synth/uart.sh GAPPS: the serial top of the demo robot on the real board
# (issue 15): `gapps synth rules/diff_drive.gapps --target ice40 --interface uart
# --pcf constraints/ice40-hx8k-breakout.pcf` places and routes diff_drive_uart
# with its four ports on the board's pins (clk J3, rx B10 and tx B12 to the
# FT2232H channel B, error B5 on a LED), writes a bitstream with icepack, and
# meets the board's 12 MHz clock. One selector and one seed: about 20 s.
set -u
GAPPS=${1:?usage: uart.sh GAPPS}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
for t in yosys nextpnr-ice40 icepack python3; do
  command -v "$t" >/dev/null || { echo "SKIP: $t is not installed (scripts/install-deps.sh)"; exit 77; }
done
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
FAILS=0
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }

if ! "$GAPPS" synth "$ROOT/rules/diff_drive.gapps" --target ice40 --interface uart --selector log --seeds 1 \
    --pcf "$ROOT/constraints/ice40-hx8k-breakout.pcf" -o "$TMP/out" --json "$TMP/r.json" >"$TMP/log" 2>&1; then
  fail "gapps synth --interface uart failed"
  tail -20 "$TMP/log"
  exit 1
fi
d="$TMP/out/log"
[ -s "$d/diff_drive_uart.bin" ] || fail "no bitstream $d/diff_drive_uart.bin"
[ -s "$d/diff_drive_uart.v" ] && [ -s "$d/diff_drive_regs.h" ] || fail "the serial top or its header is missing"
pins=$(grep '^set_io' "$d/diff_drive_uart.pcf" | awk '{print $2"="$3}' | sort | tr '\n' ' ')
[ "$pins" = "clk=J3 error=B5 rx=B10 tx=B12 " ] || fail "pins: '$pins'"
grep -q "ice40 module diff_drive_uart in its direct wrapper" "$TMP/log" || fail "the report does not name the placed top"
python3 - "$TMP/r.json" <<'P' || fail "the JSON report: top, cells, Fmax"
import json, sys
m = json.load(open(sys.argv[1]))["selectors"]["log"]["ice40"]["module"]
assert m["top"] == "diff_drive_uart", m["top"]
assert m["lut4"] > 0 and m["dff"] > 0, m
assert m["fmaxMHz"] >= 12, m["fmaxMHz"]  # the board's clock
assert m["bitstream"].endswith("diff_drive_uart.bin")
P
[ "$FAILS" = 0 ] && echo ok || { echo "$FAILS failure(s)"; exit 1; }
