#!/usr/bin/env bash
# lint.sh: the emitted Verilog is clean Verilog-2005 (issue 3).
#   (a) every rules/*.gapps and generated benchmark programs (gapps-gen, when
#       given, and the selector study's bench/gen_selector.py), both selectors: `verilator --lint-only -Wall`, `iverilog -g2005
#       -Wall` and yosys `read_verilog; hierarchy -check; proc` print nothing;
#   (b) for every rules/*.gapps, a yosys SAT miter proves the linear and the log
#       cores equivalent (the two selectors are generated logic);
#   (c) self-test: a planted out-of-range select must be reported by each tool,
#       so that a silent tool cannot pass (a).
# Usage: tests/verilog/lint.sh GAPPS [GAPPS_GEN]
# Exit:  0 all passed, 1 a failure, 2 bad usage, 77 a tool missing.
set -u
GAPPS=${1:-}
GEN=${2:-}
[ -x "$GAPPS" ] || { echo "usage: $0 GAPPS [GAPPS_GEN]"; exit 2; }
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
source "$HERE/../lib/tools.sh"
need verilator iverilog yosys
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
FAILS=0
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }

# module_of MANIFEST: the top module's name
module_of() { sed -n 's/^  "module": "\(.*\)",$/\1/p' "$1"; }

# lint_file FILE.v MODULE LABEL: silent on success
lint_file() {
  local v=$1 m=$2 label=$3 out
  out=$(verilator --lint-only -Wall --top-module "$m" "$v" 2>&1) && [ -z "$out" ] \
    || { fail "verilator $label"; echo "$out" | head -8; }
  out=$(iverilog -g2005 -Wall -s "$m" -o "$TMP/lint.vvp" "$v" 2>&1) && [ -z "$out" ] \
    || { fail "iverilog $label"; echo "$out" | head -8; }
  yosys -q -l "$TMP/yosys.log" -p "read_verilog $v; hierarchy -check -top $m; proc" >/dev/null 2>&1 \
    && ! grep -qi 'warning' "$TMP/yosys.log" \
    || { fail "yosys $label"; grep -iE 'warning|error' "$TMP/yosys.log" | head -8; }
}

# emit_one SRC SELECTOR DIR: emits; prints the module name (empty on failure)
emit_one() {
  local src=$1 sel=$2 dir=$3
  mkdir -p "$dir"
  "$GAPPS" emit "$src" --selector "$sel" -o "$dir" >/dev/null 2>"$TMP/emit.err" || { cat "$TMP/emit.err" | head -5; return 1; }
  local j
  j=$(ls "$dir"/*.json)
  module_of "$j"
}

# Programs with state are left out until the state-register backend exists (circuit_rules, tests/lib/tools.sh).
mapfile -t programs < <(circuit_rules "$ROOT")
if [ -n "$GEN" ]; then
  [ -x "$GEN" ] || { echo "lint: $GEN is not executable"; exit 2; }
  # Benchmark programs of every kind and two sizes, and a few random programs.
  for kind in bench-rules bench-deep bench-wide; do
    for size in 16 200; do
      "$GEN" --kind "$kind" --size "$size" --seed 7 -o "$TMP/gen/$kind-$size.gapps" || fail "gapps-gen $kind $size"
      programs+=("$TMP/gen/$kind-$size.gapps")
    done
  done
  for seed in 1 2 3 4 5 6; do
    "$GEN" --kind random --size 4 --seed "$seed" -o "$TMP/gen/random-$seed.gapps" || fail "gapps-gen random $seed"
    programs+=("$TMP/gen/random-$seed.gapps")
  done
fi
# The selector study's programs (bench/gen_selector.py: the selector alone),
# small and not a power of two, and the wide-field case.
if command -v python3 >/dev/null; then
  mkdir -p "$TMP/gen"
  for spec in "5 16" "100 16" "12 1 64"; do
    f="$TMP/gen/selector-${spec// /-}.gapps"
    python3 "$ROOT/bench/gen_selector.py" $spec >"$f" || fail "gen_selector.py $spec"
    programs+=("$f")
  done
fi

echo "== (a) lint: ${#programs[@]} programs x {linear, log}, verilator / iverilog / yosys"
f0=$FAILS
n=0
for src in "${programs[@]}"; do
  name=$(basename "$src" .gapps)
  for sel in linear log; do
    dir="$TMP/out/$name.$sel"
    m=$(emit_one "$src" "$sel" "$dir") && [ -n "$m" ] || { fail "emit $name --selector $sel"; continue; }
    lint_file "$dir/$m.v" "$m" "$name --selector $sel"
    n=$((n + 1))
  done
done
[ $FAILS -eq $f0 ] && echo "ok ($n files)"

echo "== (b) equivalence of the two selectors: yosys SAT miter on the cores of rules/*.gapps"
f0=$FAILS
for src in $(circuit_rules "$ROOT"); do
  name=$(basename "$src" .gapps)
  lin="$TMP/out/$name.linear" log="$TMP/out/$name.log"
  m=$(module_of "$(ls "$lin"/*.json)")
  yosys -q -l "$TMP/miter.log" -p "read_verilog $lin/$m.v; rename ${m}_core lin_core; rename $m lin_top;
        read_verilog $log/$m.v; rename ${m}_core log_core; rename $m log_top;
        proc; opt_clean; miter -equiv -flatten -make_assert lin_core log_core miter;
        hierarchy -top miter; sat -verify -prove-asserts miter" >/dev/null 2>&1 \
    && grep -q 'SUCCESS' "$TMP/miter.log" \
    || { fail "miter linear vs log: $name"; grep -E 'ERROR|FAIL' "$TMP/miter.log" | head -5; }
done
[ $FAILS -eq $f0 ] && echo "ok"

echo "== (c) self-test: a planted out-of-range select must be reported by every tool"
f0=$FAILS
src="$ROOT/rules/diff_drive.gapps"
m=$(emit_one "$src" log "$TMP/probe") || fail "emit for the self-test"
v="$TMP/probe/$m.v"
# Insert the probe before the last `endmodule` (the core's).
last=$(grep -n '^endmodule' "$v" | tail -1 | cut -d: -f1)
sed -i "${last}i\\    wire [3:0] lint_probe_src = 4'd0;\\n    wire lint_probe = lint_probe_src[7];" "$v"
grep -q 'lint_probe_src\[7\]' "$v" || fail "self-test: the probe was not planted"
out=$(verilator --lint-only -Wall --top-module "$m" "$v" 2>&1); [ -n "$out" ] || fail "self-test: verilator is silent"
out=$(iverilog -g2005 -Wall -s "$m" -o "$TMP/lint.vvp" "$v" 2>&1); [ -n "$out" ] || fail "self-test: iverilog is silent"
yosys -q -l "$TMP/yosys.log" -p "read_verilog $v; hierarchy -check -top $m; proc" >/dev/null 2>&1
grep -qi 'warning' "$TMP/yosys.log" || fail "self-test: yosys is silent"
[ $FAILS -eq $f0 ] && echo "ok"

if [ $FAILS -ne 0 ]; then echo "lint: $FAILS failure(s)"; exit 1; fi
echo "lint: all passed"
