#!/usr/bin/env bash
# cosim.bench.sh BUILD_DIR OUT.md: the speed of co-simulation (`gapps cosim`, issue 4).
#
# For the demo robot (rules/diff_drive.gapps) and a large generated program
# (gapps-gen --kind bench-rules --size 1000, about 1000 pairs), log selector:
#   - the whole loop: vectors generated, the Verilated model clocked and the
#     reference evaluator run, every output compared twice a cycle;
#   - the Verilator model alone (`--only model`): the same vectors and cycles,
#     no evaluator;
#   - the reference evaluator alone (`--only evaluator`): the same vectors, no model;
# each the median of 3 runs, in vectors per second of the harness's own timing
# (the loop only: no compile, no model start). Also the cost of a model build
# (Verilator's runtime already cached) and the start of a cached run.
# Writes the markdown section OUT.md. Cost: about 2 minutes on 2 cores.
set -euo pipefail
build=${1:?usage: cosim.bench.sh BUILD_DIR OUT.md}
out=${2:?usage: cosim.bench.sh BUILD_DIR OUT.md}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
bdir=$(cd "$build" && pwd)
gapps=$bdir/gapps
gen=$bdir/gapps-gen
cache=$bdir/cosim-cache
[ -x "$gapps" ] && [ -x "$gen" ] || { echo "cosim.bench: $gapps or $gen not built" >&2; exit 2; }
if ! command -v verilator >/dev/null; then
  printf '## Co-simulation speed\n\nNot measured: verilator is not installed.\n' >"$out"
  echo "cosim.bench: verilator missing, section says so" >&2
  exit 0
fi
mkdir -p "$cache/programs"
large=$cache/programs/bench_rules_1000.gapps
"$gen" --seed 1 --size 1000 --kind bench-rules -o "$large"

now() { date +%s.%N; }

# rate FILE ARGS...: vectors/s of one run.
rate() {
  local f=$1
  shift
  "$gapps" cosim "$f" --selector log --cache-dir "$cache" --no-progress "$@" 2>/dev/null |
    sed -n 's/.* \([0-9][0-9]*\) vectors\/s.*/\1/p' | head -1
}
median3() {
  local a b c
  a=$(rate "$@")
  b=$(rate "$@")
  c=$(rate "$@")
  printf '%s\n%s\n%s\n' "$a" "$b" "$c" | sort -n | sed -n 2p
}

rows=""
notes=""
for spec in "diff_drive|$root/rules/diff_drive.gapps|1000000" "bench-rules-1000|$large|100000"; do
  IFS='|' read -r name file n <<<"$spec"
  echo "cosim.bench: $name" >&2
  pairs=$("$gapps" reduce "$file" 2>/dev/null | tail -1 | sed 's/ pairs//')
  # A model build with the runtime cached (the first build of a cache also compiles
  # Verilator's runtime, once), then the start of a cached run.
  "$gapps" cosim "$file" --selector log --cache-dir "$cache" --vectors 1 --no-progress >/dev/null 2>&1
  t0=$(now)
  "$gapps" cosim "$file" --selector log --cache-dir "$cache" --vectors 1 --no-progress --rebuild >/dev/null 2>&1
  t1=$(now)
  "$gapps" cosim "$file" --selector log --cache-dir "$cache" --vectors 1 --no-progress >/dev/null 2>&1
  t2=$(now)
  loop=$(median3 "$file" --vectors "$n")
  model=$(median3 "$file" --vectors "$n" --only model)
  evalr=$(median3 "$file" --vectors "$n" --only evaluator)
  rows+=$(awk -v name="$name" -v pairs="$pairs" -v n="$n" -v loop="$loop" -v model="$model" \
    -v ev="$evalr" -v b="$(echo "$t1 - $t0" | bc)" -v s="$(echo "$t2 - $t1" | bc)" 'BEGIN {
      printf "| %s | %s | %d | %d (%.0f%%) | %d | %d (%.0f%%) | %.1f s | %.2f s |\n",
        name, pairs, n, loop, 100 * loop / model, model, ev, 100 * ev / model, b, s }')
  rows+=$'\n'
  notes+="$name $loop $model $evalr"$'\n'
done

{
  echo "## Co-simulation speed (\`gapps cosim\`)"
  echo
  echo "Vectors per second of the co-simulation loop (bench/cosim.bench.sh; log selector; median of 3 runs). The loop generates each vector, clocks the Verilated model (two evaluations a cycle), runs the reference evaluator and compares every output and \`error\` before and after each clock edge. *Model alone* and *evaluator alone* run the same vectors through one side only. Build: a model build with Verilator's runtime already cached; start: a cached run of one vector (compile, cache lookup, harness start)."
  echo
  echo "Measured with a load average of $(cut -d' ' -f1 /proc/loadavg) on $(nproc) cores: the machine is shared, so the ratios, measured side by side, are the figures to trust. Percentages are of the model alone."
  echo
  echo "| program | pairs | vectors | loop | model alone | evaluator alone | build | start |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|"
  printf '%s' "$rows"
  echo
  printf '%s' "$notes" | awk '{
      pct = 100 * $2 / $3
      verdict = pct >= 30 ? "meets" : "misses"
      printf "- %s: the loop keeps %.0f%% of the bare model'"'"'s speed and %s the 30%% goal; the evaluator alone runs at %.0f%% of the model.\n", $1, pct, verdict, 100 * $4 / $3 }'
  echo "- Where the time goes: the loop costs about the sum of the model and the evaluator, plus the vector generation both include. The reference evaluator (compiler/ir/eval.h) runs compiled steps, the common operations inline, and per vector computes only the conditions of the pairs in order up to the first true one and that pair's action, so its work depends on where the first true pair lies, not on the whole program; the *evaluator alone* column says whether it or the model bounds the loop. One thread does both: a second thread for the evaluator, tried before, cost about what it saved on two shared cores (bench/results/history.md)."
}  >"$out"
echo "cosim.bench: wrote $out" >&2
