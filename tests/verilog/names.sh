#!/usr/bin/env bash
# names.sh: no source name is refused because of Verilog or of the compiler's
# own names (LANGUAGE.md, "The circuit"; docs/language.md, "Verilog names").
# tests/verilog/names/hostile.gapps names its inputs and fields dist, reg,
# output, wire, t0, t1, p0_top_cond, sel_any, clk, error, cond, core_x and
# unused_bits. With both selectors it must:
#   - emit, with a note per renamed port (dist -> dist_, clk -> clk_, ...);
#   - lint clean in Verilator -Wall, Icarus and yosys;
#   - co-simulate against the evaluator with 0 mismatches (and build a test
#     bench that Icarus runs clean);
#   - synthesize with yosys.
# Usage: tests/verilog/names.sh GAPPS CACHE_DIR
# Exit: 0 passed, 1 a failure, 2 bad usage, 77 a tool missing (ctest: skipped).
source "$(dirname "$0")/../cosim/lib.sh"
gapps=${1:?usage: names.sh GAPPS CACHE_DIR}
cache=${2:?usage: names.sh GAPPS CACHE_DIR}
need verilator iverilog yosys
src="$root/tests/verilog/names/hostile.gapps"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for sel in linear log; do
  out="$tmp/$sel"
  if ! "$gapps" emit "$src" --selector "$sel" -o "$out" 2>"$tmp/notes.txt" >/dev/null; then
    fail "emit --selector $sel"; cat "$tmp/notes.txt" >&2; continue
  fi
  for n in "input 'dist' is port 'dist_'" "input 'reg' is port 'reg_'" "input 'clk' is port 'clk_'" \
           "field 'output' is port 'output_'" "field 'error' is port 'error_'" "field 'wire' is port 'wire_'"; do
    grep -qF "note: $n" "$tmp/notes.txt" || fail "emit --selector $sel: no note \"$n\""
  done
  [ "$(grep -c ': note: ' "$tmp/notes.txt")" = 6 ] || fail "emit --selector $sel: expected 6 notes"
  v="$out/hostile.v"
  # The user's names are ports as written; the generated wires moved aside.
  for port in "dist_," "t0," "t1," "p0_top_cond," "sel_any," "clk_," "core_x," "unused_bits," "cond," "error_,"; do
    grep -qE "^\s+(input|output)\s+(wire|reg)\s.*\s$port" "$v" || fail "$sel: no port $port"
  done
  grep -qE "wire .*\bt_[0-9]+ = " "$v" || fail "$sel: expression wires are not t_<N>"
  grep -qE "wire p_0_[a-z_]+_cond_ = " "$v" || fail "$sel: the first condition wire is not p_0_..._cond_"
  out=$(verilator --lint-only -Wall --top-module hostile "$v" 2>&1) && [ -z "$out" ] \
    || { fail "verilator -Wall $sel"; echo "$out" | head -8 >&2; }
  out=$(iverilog -g2005 -Wall -s hostile -o "$tmp/lint.vvp" "$v" 2>&1) && [ -z "$out" ] \
    || { fail "iverilog $sel"; echo "$out" | head -8 >&2; }
  yosys -q -l "$tmp/yosys.log" -p "read_verilog $v; hierarchy -check -top hostile; proc" >/dev/null 2>&1 \
    && ! grep -qi 'warning' "$tmp/yosys.log" || { fail "yosys read $sel"; grep -i 'warning\|error' "$tmp/yosys.log" >&2; }
done

rc=0
"$gapps" cosim "$src" --selector both --vectors 20000 --cache-dir "$cache" --no-progress >"$tmp/cosim.log" 2>&1 || rc=$?
[ "$rc" = 0 ] || fail "gapps cosim exited $rc"
expect_clean "$tmp/cosim.log" 20000 2

rc=0
"$gapps" testbench "$src" -o "$tmp/tb" --vectors 500 >"$tmp/tb.log" 2>&1 || rc=$?
[ "$rc" = 0 ] || { fail "gapps testbench exited $rc"; cat "$tmp/tb.log" >&2; }
if [ "$rc" = 0 ]; then
  (cd "$tmp/tb" && iverilog -g2005 -o tb.vvp hostile_tb.v hostile.v && vvp -n tb.vvp) >"$tmp/tbrun.log" 2>&1 \
    && grep -qx "500 vectors, 0 mismatches" "$tmp/tbrun.log" && grep -qx "PASS" "$tmp/tbrun.log" \
    || { fail "the test bench does not pass under Icarus"; tail -5 "$tmp/tbrun.log" >&2; }
fi

rc=0
"$gapps" synth "$src" --selector both --json "$tmp/synth.json" >"$tmp/synth.log" 2>&1 || rc=$?
[ "$rc" = 0 ] || { fail "gapps synth exited $rc"; tail -5 "$tmp/synth.log" >&2; }
grep -q '"cells"' "$tmp/synth.json" 2>/dev/null || fail "gapps synth wrote no cell counts"
# The report records the options that made it (issue 12).
grep -qF '"command": "gapps synth '"$src"' --selector both --target generic"' "$tmp/synth.json" \
  || fail "the synthesis report does not record its command"
finish
