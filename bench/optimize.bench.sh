#!/usr/bin/env bash
# optimize.bench.sh BUILD_DIR OUT.md: what -O saves (issue 5), in `make bench`.
#
# For every rules/*.gapps: `gapps synth` on the generic target with the log
# selector, without and with -O (the pairs `gapps check` proves dead and the
# conjuncts it proves implied dropped, compiler/analysis/optimize.h); the core's pairs,
# cells and logic depth before and after, from the JSON reports. The figures
# are yosys's counts, not timings, so they do not depend on the machine's load.
# The JSON reports stay in bench/results/optimize/. Cost: about 2 s per example.
set -euo pipefail
build=${1:?usage: optimize.bench.sh BUILD_DIR OUT.md}
out=${2:?usage: optimize.bench.sh BUILD_DIR OUT.md}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
gapps=$(cd "$build" && pwd)/gapps
[ -x "$gapps" ] || { echo "optimize.bench: $gapps not built" >&2; exit 2; }
command -v python3 >/dev/null || { echo "optimize.bench: python3 is needed for the report" >&2; exit 2; }
command -v yosys >/dev/null || { echo "optimize.bench: yosys is needed (scripts/install-deps.sh)" >&2; exit 2; }
data=$here/results/optimize
rm -rf "$data"
mkdir -p "$data"

# Programs with state are left out until the state-register backend exists (circuit_rules, tests/lib/tools.sh).
source "$root/tests/lib/tools.sh"
for f in $(circuit_rules "$root"); do
  name=$(basename "$f" .gapps)
  for variant in plain O; do
    flag=()
    [ "$variant" = O ] && flag=(-O)
    if ! "$gapps" synth "${flag[@]}" "$f" --selector log --target generic --json "$data/${name}_$variant.json" \
         >"$data/${name}_$variant.txt" 2>"$data/${name}_$variant.err"; then
      echo "optimize.bench: gapps synth ${flag[*]} $f failed:" >&2
      cat "$data/${name}_$variant.err" >&2
      exit 1
    fi
    rm -f "$data/${name}_$variant.txt" "$data/${name}_$variant.err"  # the JSON holds the figures
  done
  echo "  $name" >&2
done

python3 - "$data" "$out" "$(yosys -V | head -1)" <<'EOF'
import glob, json, os, sys
data, out, yosys = sys.argv[1:4]
rows = []
tot = [0, 0, 0, 0]
for plain in sorted(glob.glob(os.path.join(data, "*_plain.json"))):
    name = os.path.basename(plain)[: -len("_plain.json")]
    a = json.load(open(plain))
    b = json.load(open(os.path.join(data, name + "_O.json")))
    assert b["optimized"] and b["pairsBeforeOptimize"] == a["pairs"], name
    ga, gb = a["selectors"]["log"]["generic"], b["selectors"]["log"]["generic"]
    ca, cb = ga["cells"]["total"], gb["cells"]["total"]
    saved = ca - cb
    pct = f" ({100 * saved / ca:.0f}%)" if ca else ""
    rows.append(f'| {name} | {a["pairs"]} | {b["pairs"]} | {ca} | {cb} | {saved}{pct} | {ga["depth"]} | {gb["depth"]} |')
    for i, v in enumerate((a["pairs"], b["pairs"], ca, cb)):
        tot[i] += v
saved = tot[2] - tot[3]
with open(out, "w") as o:
    o.write("## What `-O` saves (`gapps synth -O`)\n\n")
    o.write("The combinational core of each example (bench/optimize.bench.sh): `gapps synth --selector log "
            "--target generic` without and with `-O`, which drops the pairs `gapps check` proves dead and the "
            "conjuncts (prio guards above all) it proves implied. Cells are yosys's generic gates and 2:1 muxes; "
            f"depth is `ltp -noff` in cells. {yosys}.\n\n")
    o.write("| example | pairs | pairs, -O | cells | cells, -O | saved | depth | depth, -O |\n")
    o.write("|---|---:|---:|---:|---:|---:|---:|---:|\n")
    o.write("\n".join(rows) + "\n")
    o.write(f"| all | {tot[0]} | {tot[1]} | {tot[2]} | {tot[3]} | {saved} ({100 * saved / tot[2]:.0f}%) | | |\n")
EOF
echo "optimize.bench: wrote $out" >&2
