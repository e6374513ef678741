#!/usr/bin/env bash
# `make demo`: the main job, end to end, on the bundled example, the
# differential-drive robot of rules/diff_drive.gapps: reduce it to its
# condition-action program, check it, run the reference evaluator on the
# situations of its header, emit its Verilog (with the serial register
# interface), co-simulate it (Verilator against the evaluator, directly and over
# the serial line), synthesize both selectors for the iCE40, place and route the
# serial top on the iCE40-HX8K breakout board with its bitstream, and drive the
# robot to its target in a simulated room. Each stage prints a line or two;
# everything it writes goes under out/demo/ (OUT=DIR to change).
# Usage: scripts/demo.sh [PATH/TO/gapps]. Takes about two minutes on 2 cores
# after the build (the first run also builds three Verilator models).
set -euo pipefail
gapps=${1:-build/gapps}
src=rules/diff_drive.gapps
out=${OUT:-out/demo}
mkdir -p "$out"
t0=$(date +%s)
step() { printf '\n== %s\n' "$*"; }
# json FILE EXPR: a value from a JSON report (python3 is a dependency of the tests already).
json() { python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print($2)" "$1"; }

step "reduce: the goals and rules of $src, compiled to condition-action pairs"
"$gapps" reduce "$src" >"$out/reduce.txt"
echo "$(tail -1 "$out/reduce.txt" | awk '{print $1}') condition-action pairs; the circuit takes the first whose condition is true (listing: $out/reduce.txt)"

step "check: can the circuit ever find no applicable pair (Z3 on the exact bit-vector conditions)?"
"$gapps" check "$src" >"$out/check.txt" 2>&1 || true
grep -E '^(complete|incomplete)' "$out/check.txt" | head -1
grep -q '^complete' "$out/check.txt" && echo "so the 'error' LED can never light (details: $out/check.txt)"

step "eval: the reference evaluator on the situations listed in the program's header"
run() { printf '  %-48s ' "${*:-(nothing else)}"; "$gapps" eval "$src" range-front=500 range-left=500 range-right=500 target-bearing=90 target-dist=300 "$@" | tr '\n' ' ' | sed 's/ $//'; echo; }
run
run heading=80
run heading=80 range-left=40
run heading=80 range-left=40 battery-low=true
run target-dist=10
run bumper-left=true
run range-front=20 range-left=100 range-right=50

step "emit: synchronous Verilog, its manifest, and the serial register interface"
"$gapps" emit "$src" --interface uart -o "$out/verilog" | sed 's/^/  /'
echo "  ports of diff_drive: clk, rst, $(json "$out/verilog/diff_drive.json" "', '.join(p['name'] for p in r['ports'] if p['name'] not in ('clk','rst'))")"

step "cosim: the Verilated circuit against the reference evaluator, every clock"
"$gapps" cosim "$src" --vectors 50000 --no-progress 2>"$out/cosim.err" | grep -E 'vectors, [0-9]+ mismatches' | sed 's/^/  /'
"$gapps" cosim "$src" --interface uart --vectors 200 2>>"$out/cosim.err" | grep -E 'vectors, [0-9]+ mismatches' | sed 's/^/  /'
echo "  (the serial run writes each vector as a 'U' frame bit by bit on rx, reads the outputs back on tx, with malformed frames in between)"

step "synth: both selectors on the iCE40 (yosys synth_ice40, nextpnr-ice40, median of 3 seeds)"
"$gapps" synth "$src" --target ice40 --json "$out/synth.json" -o "$out/synth" >"$out/synth.txt" 2>&1
for sel in linear log; do
  json "$out/synth.json" "'  {:<6}  core: {} cells, {} SB_LUT4, LUT depth {}; placed: Fmax {:.1f} MHz'.format('$sel', r['selectors']['$sel']['ice40']['core']['cells']['total'], r['selectors']['$sel']['ice40']['core']['cells']['byType'].get('SB_LUT4', 0), r['selectors']['$sel']['ice40']['core']['lutDepth'], r['selectors']['$sel']['ice40']['module']['fmaxMHz'])"
done
echo "  (the full report: $out/synth.txt)"

step "board: the serial top placed and routed on the iCE40-HX8K breakout, with its bitstream"
"$gapps" synth "$src" --target ice40 --interface uart --selector log --pcf constraints/ice40-hx8k-breakout.pcf \
  -o "$out/board" --json "$out/board.json" >"$out/board.txt" 2>&1
json "$out/board.json" "'  {}: {} SB_LUT4, {} flip-flops, Fmax {:.1f} MHz (the board clock is 12 MHz)'.format(r['selectors']['log']['ice40']['module']['top'], r['selectors']['log']['ice40']['module']['lut4'], r['selectors']['log']['ice40']['module']['dff'], r['selectors']['log']['ice40']['module']['fmaxMHz'])"
echo "  bitstream $out/board/log/diff_drive_uart.bin, pins $(grep '^set_io' "$out/board/log/diff_drive_uart.pcf" | awk '{printf "%s %s, ", $2, $3}' | sed 's/, $//'); host header $out/board/log/diff_drive_regs.h"
echo "  (program it with: iceprog $out/board/log/diff_drive_uart.bin; the serial port is the board's second one, 115200 8N1)"

step "closed loop: the circuit drives the robot in a simulated room (sim/plants/diff_drive_room.cpp)"
"$gapps" cosim "$src" --plant sim/plants/diff_drive_room.cpp --trace "$out/path.csv" --svg "$out/path.svg" 2>>"$out/cosim.err" \
  | grep -v '^  wrote'
echo "  picture: $out/path.svg (trajectory: $out/path.csv)"

printf '\ndemo done in %d s; everything is in %s/\n' $(($(date +%s) - t0)) "$out"
