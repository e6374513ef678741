#!/usr/bin/env bash
# selector.bench.sh BUILD_DIR OUT.md: the selector scaling study of `make bench`.
#
#  1. For n in $SEL_N (2 .. 1024, powers of two and a few others): the selector
#     alone (bench/gen_selector.py n 16), `gapps synth --selector both` on the
#     generic target and on iCE40 without place and route: cells and depth.
#  2. For n in $FMAX_N: the whole synchronous module placed and routed on the
#     HX8K (scan wrapper), Fmax median of 3 seeds.
#  3. Each rules/ example's core beside its selector alone (same pairs, same
#     action bits), both targets.
# Then bench/selector_report.py writes the section (OUT.md) and the plot
# bench/selector_depth.svg. The gapps synth reports stay in bench/results/selector/.
# Cost: about 10 minutes on 2 cores, most of it synth_ice40 at n >= 512.
set -euo pipefail
build=${1:?usage: selector.bench.sh BUILD_DIR OUT.md}
out=${2:?usage: selector.bench.sh BUILD_DIR OUT.md}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
gapps=$(cd "$build" && pwd)/gapps
[ -x "$gapps" ] || { echo "selector.bench: $gapps not built" >&2; exit 2; }
command -v python3 >/dev/null || { echo "selector.bench: python3 is needed for the report" >&2; exit 2; }
SEL_N=${SEL_N:-"2 3 4 5 8 12 16 32 64 100 128 256 300 512 1024"}
FMAX_N=${FMAX_N:-"16 64"}
data=$here/results/selector
rm -rf "$data"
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

echo "selector.bench: whole cores of rules/*.gapps and their selectors alone" >&2
for f in "$root"/rules/*.gapps; do
  name=$(basename "$f" .gapps)
  synth "ex_${name}_generic" "$f" --target generic
  synth "ex_${name}_ice40" "$f" --target ice40 --no-pnr
  # the example's field widths, from its manifest
  "$gapps" emit "$f" -o "$tmp/ex_$name" >/dev/null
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
