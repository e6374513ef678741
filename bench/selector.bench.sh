#!/usr/bin/env bash
# selector.bench.sh BUILD_DIR OUT.md: the selector scaling study of `make bench`.
#
#  1. For n in $SEL_N (2 .. 1024, powers of two and a few others): the selector
#     alone (bench/gen_selector.py n 16), `gapps synth --selector both` on the
#     generic target and on iCE40 without place and route: cells and depth.
#  2. For n in $FMAX_N: the whole synchronous module placed and routed on the
#     HX8K (scan wrapper), Fmax median of 3 seeds.
#  3. Each rules/ example's core beside its selector alone (same pairs, same
#     action bits), both targets; and, generic only, where the rest of the core
#     comes from: the core with its selector cut off (the "front": the logic of
#     the pair wires p<k>_<goal>_cond, p<k>_<goal>_<field>), the front with every expression
#     wire t<N> cut (each node synthesized alone, for cells by operation), and
#     yosys's `synth -flatten` spelled out pass by pass with and without
#     opt_share (the one pass that, in the data so far, moved logic across the
#     selector boundary). Netlists and emitted Verilog are kept for the report.
# Then bench/selector_report.py writes the section (OUT.md) and the plot
# bench/selector_depth.svg. The gapps synth reports stay in bench/results/selector/.
# Cost: about 10 minutes on 2 cores, most of it synth_ice40 at n >= 512; the
# section 3 extras add about a minute.
# Env: SEL_N and FMAX_N (space-separated n; empty runs none of that part), and
# SEL_KEEP=1 to keep the data already in bench/results/selector/ instead of
# starting afresh (to rerun a part: the report reads whatever is there).
set -euo pipefail
build=${1:?usage: selector.bench.sh BUILD_DIR OUT.md}
out=${2:?usage: selector.bench.sh BUILD_DIR OUT.md}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
gapps=$(cd "$build" && pwd)/gapps
[ -x "$gapps" ] || { echo "selector.bench: $gapps not built" >&2; exit 2; }
command -v python3 >/dev/null || { echo "selector.bench: python3 is needed for the report" >&2; exit 2; }
SEL_N=${SEL_N-"2 3 4 5 6 7 8 12 16 32 64 100 128 256 300 512 1024"}
FMAX_N=${FMAX_N-"16 64"}
data=$here/results/selector
[ "${SEL_KEEP:-0}" = 1 ] || rm -rf "$data"
mkdir -p "$data"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# synth NAME FILE ARGS...: one gapps synth run, its report to $data/NAME.json,
# its text to $data/NAME.txt; a failure is reported and fails the bench.
synth() {
  local name=$1 file=$2
  shift 2
  local t0=$SECONDS
  if ! "$gapps" synth "$file" --selector both --json "$data/$name.json" "$@" >"$data/$name.txt" 2>"$data/$name.err"; then
    echo "selector.bench: gapps synth $file $* failed:" >&2
    cat "$data/$name.err" >&2
    exit 1
  fi
  echo "  $name: $((SECONDS - t0)) s" >&2
}

echo "selector.bench: the selector alone, n in {$SEL_N}" >&2
for n in $SEL_N; do
  python3 "$here/gen_selector.py" "$n" 16 >"$tmp/sel_$n.gapps"
  synth "sel_${n}_generic" "$tmp/sel_$n.gapps" --target generic
  synth "sel_${n}_ice40" "$tmp/sel_$n.gapps" --target ice40 --no-pnr
done
for n in $FMAX_N; do
  [ -e "$tmp/sel_$n.gapps" ] || python3 "$here/gen_selector.py" "$n" 16 >"$tmp/sel_$n.gapps"
  synth "sel_${n}_fmax" "$tmp/sel_$n.gapps" --target ice40
done

# yosys_run NAME DIR SCRIPT: yosys -q in DIR, its log to $data/NAME.log; a failure
# fails the bench.
yosys_run() {
  local name=$1 dir=$2 script=$3 t0=$SECONDS
  if ! (cd "$dir" && yosys -q -l "$data/$name.log" -p "$script" >/dev/null 2>&1); then
    echo "selector.bench: yosys ($name) failed; see $data/$name.log" >&2
    exit 1
  fi
  echo "  $name: $((SECONDS - t0)) s" >&2
}

# The pair wires: p<k>_... inside the core (never ports: gapps reserves the names);
# yosys patterns have no digit class, so the ports (a field named p..._...) are
# taken out of w:p*_*.
pair_wires() { echo "select -set pw $1/w:p*_* $1/x:* %d"; }
# front_script CORE: cuts the selector off. The pair wires become outputs, every cell
# outside their input cone (the selector, the error OR) is deleted, the field outputs
# left undriven are tied to 0 (no cells), then the generic flow as gapps synth runs it.
front_script() {
  echo "read_verilog core.v; hierarchy -top $1; proc; opt_clean; $(pair_wires "$1"); expose @pw;
        select -set front @pw %ci*; delete $1/c:* @front %d; setundef -undriven -zero; opt_clean"
}
# spelled_synth CORE SHARE: yosys 0.23's `synth -flatten -top CORE` as `help synth` lists
# it, with `opt -full` written out as `help opt` lists its passes (its fixed-point loop
# as three rounds), with opt_share (SHARE=1) or without (0). The report checks that
# SHARE=1 reproduces gapps synth's figures, so the one difference is opt_share.
spelled_synth() {
  local os="" round optfull
  [ "$2" = 1 ] && os="opt_share;"
  round="opt_muxtree; opt_reduce -full; opt_merge; $os opt_dff; opt_clean; opt_expr -full;"
  optfull="opt_expr -full; opt_merge -nomux; $round $round $round"
  echo "read_verilog core.v; hierarchy -check -top $1; proc; flatten; opt_expr; opt_clean; check;
        opt -nodffe -nosdff; fsm; opt; wreduce; peepopt; opt_clean; alumacc; share; opt; memory -nomap;
        opt_clean; opt -fast -full; memory_map; $optfull techmap; opt -fast; abc -fast; opt -fast;
        hierarchy -check; tee -q -o ltp.txt ltp -noff; tee -q -o stat.json stat -json"
}

echo "selector.bench: whole cores of rules/*.gapps and their selectors alone" >&2
# Programs with state are left out until the state-register backend exists (circuit_rules, tests/lib/tools.sh).
source "$root/tests/lib/tools.sh"
for f in $(circuit_rules "$root"); do
  name=$(basename "$f" .gapps)
  synth "ex_${name}_generic" "$f" --target generic
  synth "ex_${name}_ice40" "$f" --target ice40 --no-pnr
  # the example's field widths, from its manifest
  "$gapps" emit "$f" -o "$tmp/ex_$name" >/dev/null
  # Where the rest comes from (generic). The front is the same for both selectors
  # (they differ only below the pair wires), so it is cut from the log core.
  core=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["core_module"])' "$tmp/ex_$name"/*.json)
  w=$tmp/ex_${name}_work
  mkdir -p "$w"
  cp "$tmp/ex_$name"/*.v "$w/core.v"
  cp "$w/core.v" "$data/ex_$name.v"
  yosys_run "ex_${name}_front" "$w" "$(front_script "$core"); synth -flatten -top $core;
        tee -q -o front_ltp.txt ltp -noff; write_json front_net.json"
  cp "$w/front_ltp.txt" "$data/ex_${name}_front_ltp.txt"
  cp "$w/front_net.json" "$data/ex_${name}_front_net.json"
  # every expression wire cut as well: each DAG node synthesized alone (a t<N> that a
  # pair wire aliases hands its driver to the pair wire's output; the report follows that)
  yosys_run "ex_${name}_nodes" "$w" "$(front_script "$core"); expose -cut $core/w:t* $core/x:* %d; synth -flatten -top $core;
        write_json nodes_net.json"
  cp "$w/nodes_net.json" "$data/ex_${name}_nodes_net.json"
  for sel in linear log; do
    "$gapps" emit "$f" --selector "$sel" -o "$w/$sel" >/dev/null
    mv "$w/$sel"/*.v "$w/$sel/core.v"
    for share in 1 0; do
      yosys_run "ex_${name}_${sel}_share$share" "$w/$sel" "$(spelled_synth "$core" "$share")"
      cp "$w/$sel/ltp.txt" "$data/ex_${name}_${sel}_share${share}_ltp.txt"
      cp "$w/$sel/stat.json" "$data/ex_${name}_${sel}_share${share}_stat.json"
    done
  done
  python3 -c 'import json,sys; m=json.load(open(sys.argv[1])); print(" ".join(str(p["width"]) for p in m["ports"] if p["kind"]=="field"))' \
    "$tmp/ex_$name"/*.json >"$data/ex_$name.widths"
  pairs=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["pairs"])' "$data/ex_${name}_generic.json")
  # shellcheck disable=SC2046
  python3 "$here/gen_selector.py" "$pairs" $(cat "$data/ex_$name.widths") >"$tmp/exsel_$name.gapps"
  synth "exsel_${name}_generic" "$tmp/exsel_$name.gapps" --target generic
  synth "exsel_${name}_ice40" "$tmp/exsel_$name.gapps" --target ice40 --no-pnr
done

python3 "$here/selector_report.py" "$data" "$out" "$here/selector_depth.svg"
echo "selector.bench: wrote $out and bench/selector_depth.svg" >&2
