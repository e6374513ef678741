#!/usr/bin/env bash
# `make demo`: the main job on the bundled example, the differential-drive robot
# of rules/diff_drive.gapps: reduce it to its condition-action program, run the
# reference evaluator on a few situations, then (as each stage exists) emit its
# Verilog, co-simulate it and synthesize it. Usage: scripts/demo.sh PATH/TO/gapps
set -euo pipefail
gapps=${1:-build/gapps}
src=rules/diff_drive.gapps
step() { printf '\n== %s\n' "$*"; }

step "gapps reduce $src"
"$gapps" reduce "$src"

step "gapps eval: the situations listed in the program's header"
run() { printf '%-60s ' "$*"; "$gapps" eval "$src" range-front=500 range-left=500 range-right=500 target-bearing=90 target-dist=300 "$@" | tr '\n' ' '; echo; }
run
run heading=80
run heading=80 range-left=40
run heading=80 range-left=40 battery-low=true
run target-dist=10
run bumper-left=true
run range-front=20 range-left=100 range-right=50
