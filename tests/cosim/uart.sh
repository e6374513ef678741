#!/usr/bin/env bash
# The serial register interface (issue 15): `--interface uart` on emit,
# cosim and testbench.
#   1. emit: the top <module>_uart has exactly the ports clk, rx, tx, error;
#      it lints clean (verilator -Wall, iverilog -Wall, yosys) for every example
#      in rules/ and two more (bools only, a 64-bit input); the host header
#      compiles as C99 and C++ with -Wall -Wextra -Werror and its tables agree
#      with the manifest's ports;
#   2. cosim: Verilator drives the line bit by bit, random and corner inputs,
#      malformed frames in between (unknown command, bad stop bit, short frame,
#      break), outputs compared with the evaluator: at 115200 baud (the board's
#      rate) and at 1 Mbaud for more vectors, for four programs (one with more
#      than 255 input bytes: 'W' frames and a 'C');
#   3. the test can fail: a planted fault in a copy of hdl/ (GAPPS_HDL_DIR) in
#      the transmitter (a data bit flipped) and in the receiver (the stop bit
#      not checked, so a frame with a bad stop bit is taken) must each be caught;
#   4. Icarus runs the bench of `gapps testbench --interface uart`;
#   5. usage: an unknown interface, a clock too slow for the baud rate, synth on
#      the generic target.
# Usage: tests/cosim/uart.sh GAPPS CACHE_DIR. Runtime: about a minute (model builds).
source "$(dirname "$0")/lib.sh"
gapps=$1
cache=${2:-}
for t in verilator iverilog vvp yosys gcc g++ python3; do need "$t"; done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cacheopt=()
[ -n "$cache" ] && cacheopt=(--cache-dir "$cache")

# 1. emit and lint
cat >"$tmp/wide.gapps" <<'G'
(module wide)
(declare-inputs (big (int 64)) (flag bool) (few (uint 3)))
(declare-action-vector (out (int 64)) (tag string))
(top-goal (if flag (and (do out (bitnot big)) (do tag "flag")) (do out few)))
G
cat >"$tmp/bools.gapps" <<'G'
(module bools)
(declare-inputs (a bool) (b bool))
(declare-action-vector (y bool))
(top-goal (prio (if (and a b) (do y true)) (if a (do y false))))
G
# Programs with state are left out until the state-register backend exists (circuit_rules, tests/lib/tools.sh).
for src in $(circuit_rules "$root") "$tmp/wide.gapps" "$tmp/bools.gapps"; do
  name=$(basename "$src" .gapps)
  d="$tmp/emit-$name"
  if ! "$gapps" emit "$src" --interface uart -o "$d" >"$tmp/out" 2>&1; then
    fail "$name: emit --interface uart failed: $(cat "$tmp/out")"
    continue
  fi
  m=$(sed -n 's/^  "module": "\(.*\)",$/\1/p' "$d/$name.json")
  top="${m}_uart"
  for f in "$d/$m.v" "$d/$top.v" "$d/${m}_regs.h"; do [ -s "$f" ] || fail "$name: $f missing"; done
  ports=$(sed -n "/^module $top /,/^);/p" "$d/$top.v" | grep -oE '(input|output) +wire +[a-z]+' | awk '{print $3}' | tr '\n' ' ')
  [ "$ports" = "clk rx tx error " ] || fail "$name: the ports of $top are '$ports'"
  out=$(verilator --lint-only -Wall --top-module "$top" "$d/$m.v" "$d/$top.v" 2>&1) && [ -z "$out" ] \
    || { fail "$name: verilator -Wall"; echo "$out" | head -8 >&2; }
  out=$(iverilog -g2005 -Wall -s "$top" -o "$tmp/x.vvp" "$d/$m.v" "$d/$top.v" 2>&1) && [ -z "$out" ] \
    || { fail "$name: iverilog -Wall"; echo "$out" | head -8 >&2; }
  yosys -q -l "$tmp/y.log" -p "read_verilog $d/$m.v $d/$top.v; hierarchy -check -top $top; proc" >/dev/null 2>&1 \
    && ! grep -qi warning "$tmp/y.log" || { fail "$name: yosys"; grep -iE 'warning|error' "$tmp/y.log" | head -5 >&2; }
  # The header: C99 and C++, and its tables against the manifest (names and widths in order).
  up=$(echo "$m" | tr a-z A-Z)
  cat >"$tmp/host.c" <<C
#define ${up}_REGS_TABLES
#include "${m}_regs.h"
#include <stdio.h>
int main(void) {
  unsigned i;
  uint8_t buf[8];
  for (i = 0; i < ${up}_INPUT_COUNT; ++i)
    printf("input %s %u %u\n", ${m}_inputs[i].name, (unsigned)${m}_inputs[i].width, (unsigned)${m}_inputs[i].is_signed);
  for (i = 0; i < ${up}_OUTPUT_COUNT; ++i)
    printf("output %s %u %u\n", ${m}_outputs[i].name, (unsigned)${m}_outputs[i].width, (unsigned)${m}_outputs[i].is_signed);
  gapps_uart_put(buf, -2, 2);
  printf("le %02x %02x %lld\n", buf[0], buf[1], (long long)gapps_uart_get(buf, 2, 1));
  return gapps_uart_read_frame(buf, ${up}_OUTPUT_BASE, ${up}_OUTPUT_BYTES) == 4 ? 0 : 1;
}
C
  for cc in "gcc -std=c99 -pedantic -x c" "g++ -std=c++17 -x c++"; do
    if ! $cc -Wall -Wextra -Werror -I"$d" "$tmp/host.c" -o "$tmp/host" 2>"$tmp/cc.err"; then
      fail "$name: the header does not compile with $cc: $(head -5 "$tmp/cc.err")"
      continue
    fi
    "$tmp/host" >"$tmp/host.out" || fail "$name: the host program failed"
  done
  python3 - "$d/$name.json" "$tmp/host.out" <<'P' || fail "$name: the header's tables disagree with the manifest"
import json, sys
man = json.load(open(sys.argv[1]))
lines = [l.split() for l in open(sys.argv[2])]
want = [("input", p["source_name"] if "source_name" in p else p["name"], p["width"], 1 if p.get("signed") else 0)
        for p in man["ports"] if p["direction"] == "input" and p["name"] not in ("clk", "rst")]
want += [("output", p["source_name"] if "source_name" in p else p["name"], p["width"], 1 if p.get("signed") else 0)
         for p in man["ports"] if p["direction"] == "output"]
got = [(l[0], l[1], int(l[2]), int(l[3])) for l in lines if l[0] in ("input", "output")]
if [(a, c, d) for a, b, c, d in got] != [(a, c, d) for a, b, c, d in want]:
    print("header:", got, "\nmanifest:", want); sys.exit(1)
if lines[-1] != ["le", "fe", "ff", "-2"]:
    print(lines[-1]); sys.exit(1)
P
done

# 2. co-simulation over the line
run_uart() {  # LABEL EXPECTED_RC ARGS...
  local label=$1 want=$2
  shift 2
  local rc=0
  "$gapps" cosim "$@" --interface uart "${cacheopt[@]}" >"$tmp/$label.log" 2>&1 || rc=$?
  if [ "$rc" != "$want" ]; then
    fail "$label: exit $rc, expected $want"
    tail -15 "$tmp/$label.log" >&2
  fi
}
run_uart dd115200 0 "$root/rules/diff_drive.gapps" --vectors 150
expect_clean "$tmp/dd115200.log" 150 1
grep -q "malformed frames" "$tmp/dd115200.log" || fail "dd115200: no malformed frames reported"
run_uart dd1M 0 "$root/rules/diff_drive.gapps" --vectors 600 --baud 1000000 --selector linear
expect_clean "$tmp/dd1M.log" 600 1
run_uart seq 0 "$root/rules/sequencing.gapps" --vectors 400 --baud 1000000
expect_clean "$tmp/seq.log" 400 1
run_uart wide 0 "$tmp/wide.gapps" --vectors 300 --baud 1000000
expect_clean "$tmp/wide.log" 300 1
# More than 255 input bytes: 'W' frames and a 'C' instead of one 'U' (33 inputs of 64 bits).
{
  echo "(module many)"
  printf '(declare-inputs'; for i in $(seq 0 32); do printf ' (i%d (int 64))' "$i"; done; echo ')'
  echo "(declare-action-vector (y (int 64)))"
  echo "(top-goal (if (< i0 i32) (do y (bitand i1 i31)) (do y (bitxor i0 i32))))"
} >"$tmp/many.gapps"
run_uart many 0 "$tmp/many.gapps" --vectors 60 --baud 1000000
expect_clean "$tmp/many.log" 60 1

# 3. planted faults in a copy of hdl/
mkdir -p "$tmp/hdl-tx" "$tmp/hdl-rx"
cp "$root"/hdl/gapps_uart_*.v "$tmp/hdl-tx/"
cp "$root"/hdl/gapps_uart_*.v "$tmp/hdl-rx/"
sed -i "s/shift <= {data, 1'b0};/shift <= {data ^ 8'h10, 1'b0};/" "$tmp/hdl-tx/gapps_uart_tx.v"
sed -i 's/                            if (sync1) begin/                            if (1'"'"'b1) begin/' "$tmp/hdl-rx/gapps_uart_rx.v"
cmp -s "$root/hdl/gapps_uart_tx.v" "$tmp/hdl-tx/gapps_uart_tx.v" && fail "the tx fault was not planted"
cmp -s "$root/hdl/gapps_uart_rx.v" "$tmp/hdl-rx/gapps_uart_rx.v" && fail "the rx fault was not planted"
GAPPS_HDL_DIR="$tmp/hdl-tx" run_uart fault-tx 1 "$root/rules/diff_drive.gapps" --vectors 50 --baud 1000000
GAPPS_HDL_DIR="$tmp/hdl-rx" run_uart fault-rx 1 "$root/rules/diff_drive.gapps" --vectors 50 --baud 1000000
grep -q "after a bad stop bit" "$tmp/fault-rx.log" || { fail "fault-rx: not reported as a bad stop bit taken"; tail -8 "$tmp/fault-rx.log" >&2; }

# 4. the Icarus bench
d="$tmp/tb"
if "$gapps" testbench "$root/rules/diff_drive.gapps" --interface uart --vectors 60 --baud 1000000 -o "$d" >/dev/null 2>"$tmp/tb.err"; then
  (cd "$d" && iverilog -g2005 -o tb.vvp diff_drive_uart_tb.v diff_drive.v diff_drive_uart.v && vvp -n tb.vvp) >"$tmp/tb.log" 2>&1 || true
  grep -qx "60 vectors, 0 mismatches" "$tmp/tb.log" && grep -qx PASS "$tmp/tb.log" \
    || { fail "the Icarus bench of the serial top did not pass"; tail -8 "$tmp/tb.log" >&2; }
  # It can fail: a wrong expected byte in the vectors.
  sed -i '3s/^\(.*\)\(..\)$/\1ff/' "$d/diff_drive_uart_vectors.hex"
  (cd "$d" && vvp -n tb.vvp) >"$tmp/tb2.log" 2>&1 || true
  grep -qx FAIL "$tmp/tb2.log" || fail "the Icarus bench passed a wrong vector"
else
  fail "testbench --interface uart: $(cat "$tmp/tb.err")"
fi

# 5. usage and bad parameters, nothing written
rc=0; "$gapps" emit "$root/rules/diff_drive.gapps" --interface spi -o "$tmp/u1" >/dev/null 2>&1 || rc=$?
[ "$rc" = 2 ] || fail "--interface spi: exit $rc, expected 2"
rc=0; "$gapps" emit "$root/rules/diff_drive.gapps" --interface uart --clock-hz 100000 --baud 115200 -o "$tmp/u2" >/dev/null 2>"$tmp/e" || rc=$?
[ "$rc" = 1 ] && grep -q "too slow" "$tmp/e" || fail "a clock too slow for the baud rate: exit $rc: $(cat "$tmp/e")"
[ -e "$tmp/u2" ] && fail "a failed emit wrote files"
rc=0; "$gapps" synth "$root/rules/diff_drive.gapps" --interface uart >/dev/null 2>&1 || rc=$?
[ "$rc" = 2 ] || fail "synth --interface uart on the generic target: exit $rc, expected 2"
finish
