#!/usr/bin/env bash
# Reduction benchmark (issue 2, "Performance"): time and peak memory of the
# reduction against the number of pairs produced, for the three generated kinds
# of large rule sets (tests/gen: many rules, deep chains of rule applications,
# wide conjunctions), at sizes a 10x step apart up to and beyond 100,000 pairs.
#
#   bench/reduce.bench.sh BUILD_DIR OUTPUT_SECTION.md
#
# Times come from BUILD_DIR/gapps_reduce_bench: RUNS fresh processes, each
# timing the front end and the reduction apart (wall and CPU time), median
# taken; a fresh process pays the first touch of its memory, as a user's run
# does (a second run in the same process reuses freed memory and is faster).
# Peak memory from /usr/bin/time -v (one run). Instruction counts (Ir, the
# repeatable figure on a shared machine) of the reduction alone from callgrind
# at 1,000, 10,000 and 100,000 pairs, if valgrind is installed: their ratio is
# the growth free of timing noise. SIZES, IR_SIZES and RUNS may be set in the
# environment.
set -euo pipefail
build=${1:?usage: reduce.bench.sh BUILD_DIR OUTPUT.md}
out=${2:?usage: reduce.bench.sh BUILD_DIR OUTPUT.md}
gen=$build/gapps-gen
bench=$build/gapps_reduce_bench
for t in "$gen" "$bench"; do
  [ -x "$t" ] || { echo "reduce.bench.sh: $t is missing (build first)" >&2; exit 2; }
done
SIZES=${SIZES:-"1000 10000 100000"}
IR_SIZES=${IR_SIZES:-"1000 10000 100000"}  # callgrind runs about 50x slower
RUNS=${RUNS:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

field() { sed -n "s/.*\b$1=\([^ ]*\).*/\1/p" <<<"$2"; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b / a }'; }  # b / a, one decimal

rows=""
declare -A red cpu pairs user sys mem
for kind in bench-rules bench-deep bench-wide; do
  for n in $SIZES; do
    f=$tmp/$kind-$n.gapps
    "$gen" --seed 1 --size "$n" --kind "$kind" -o "$f"
    # The run with the median reduction CPU time of RUNS fresh processes.
    line=$(for ((r = 0; r < RUNS; r++)); do "$bench" "$f" --runs 1; done |
      awk '{ for (i = 1; i <= NF; i++) if ($i ~ /^reduce_cpu_s=/) { split($i, kv, "="); print kv[2], $0 } }' |
      sort -g | awk -v m=$(((RUNS + 1) / 2)) 'NR == m { $1 = ""; sub(/^ /, ""); print }')
    rss=$(/usr/bin/time -v "$bench" "$f" --runs 1 2>&1 >/dev/null | sed -n 's/.*Maximum resident set size (kbytes): //p')
    p=$(field pairs "$line"); r=$(field reduce_s "$line"); c=$(field reduce_cpu_s "$line")
    fe=$(field frontend_s "$line"); tc=$(field total_cpu_s "$line"); rules=$(field rules "$line")
    red[$kind,$n]=$r; cpu[$kind,$n]=$c; pairs[$kind,$n]=$p; mem[$kind,$n]=$((rss / 1024))
    user[$kind,$n]=$(field reduce_user_s "$line"); sys[$kind,$n]=$(field reduce_sys_s "$line")
    us=$(awk -v c="$c" -v p="$p" 'BEGIN { printf "%.2f", c * 1e6 / p }')
    rows+="| $kind | $n | $rules | $p | $fe | $r | $c | ${user[$kind,$n]} | ${sys[$kind,$n]} | $us | $tc | ${mem[$kind,$n]} |"$'\n'
    echo "reduce.bench: $kind size $n: $line rss_kb=$rss" >&2
  done
done

# The ratio across each 10x step, on CPU time (less disturbed by other jobs).
ratios=""
verdict=""
set -- $SIZES
for kind in bench-rules bench-deep bench-wide; do
  prev=""
  for n in $SIZES; do
    if [ -n "$prev" ]; then
      ratios+="| $kind | ${pairs[$kind,$prev]} -> ${pairs[$kind,$n]} | $(ratio "${pairs[$kind,$prev]}" "${pairs[$kind,$n]}") | $(ratio "${cpu[$kind,$prev]}" "${cpu[$kind,$n]}") | $(ratio "${user[$kind,$prev]}" "${user[$kind,$n]}") |"$'\n'
    fi
    prev=$n
  done
  for n in $SIZES; do
    # The largest size of each kind (bench-deep's 100,000 makes 99,160 pairs).
    if [ "$n" = "${SIZES##* }" ]; then
      ok=$(awk -v c="${cpu[$kind,$n]}" 'BEGIN { print (c < 1.0) ? "yes" : "no" }')
      verdict+="- $kind, ${pairs[$kind,$n]} pairs: reduction ${cpu[$kind,$n]} s CPU (user ${user[$kind,$n]} s, system ${sys[$kind,$n]} s; ${red[$kind,$n]} s wall): under 1 s: **$ok**"$'\n'
    fi
  done
done

# The peak memory of the kinds at a size, as "lo-hi MiB".
memrange() {
  for kind in bench-rules bench-deep bench-wide; do echo "${mem[$kind,$1]}"; done |
    sort -n | awk 'NR == 1 { lo = $1 } { hi = $1 } END { printf "%d-%d MiB", lo, hi }'
}
set -- $SIZES
big=${!#}
mid=$big
[ $# -ge 2 ] && mid=${@:$#-1:1}

irrows=""
if command -v valgrind >/dev/null; then
  for kind in bench-rules bench-deep bench-wide; do
    prev=""
    for n in $IR_SIZES; do
      f=$tmp/cg-$kind-$n.gapps
      "$gen" --seed 1 --size "$n" --kind "$kind" -o "$f"
      irv=$(valgrind --tool=callgrind --toggle-collect='gapps::reduce(*' --callgrind-out-file="$tmp/cg.out" \
        "$bench" "$f" --runs 1 2>&1 | sed -n 's/.*I *refs: *//p' | tr -d ,)
      p=$("$bench" "$f" --runs 1 | sed -n 's/.*pairs=\([0-9]*\).*/\1/p')
      irratio=""
      [ -n "$prev" ] && irratio=$(ratio "$prev" "$irv")
      irrows+="| $kind | $n | $p | $irv | $(awk -v i="$irv" -v p="$p" 'BEGIN { printf "%.0f", i / p }') | $irratio |"$'\n'
      prev=$irv
    done
  done
fi
{
  echo "## Reduction (bench/reduce.bench.sh)"
  echo
  echo "Generated programs (\`gapps-gen --kind K --size N --seed 1\`): bench-rules has many rules (an \`or\` tree over N/2 leaf rules of two pairs, distinct functors, defrex dispatch, Rex parameters); bench-deep has chains of 100 nested rule applications, two pairs per level (a pair's condition has up to 100 conjuncts); bench-wide has conjunctions of 24 goals over 12 fields, four pairs each. Front end and reduction are timed by \`gapps_reduce_bench\`, in $RUNS fresh processes (the median by reduction CPU time); CPU time is the figure to compare, as the machine is shared; peak memory is the whole process's, from \`/usr/bin/time -v\`."
  echo
  echo "| kind | size | rules | pairs | front end (s, wall) | reduce (s, wall) | reduce (s, CPU) | of which user | of which system | reduce (µs CPU/pair) | front end + reduce (s, CPU) | peak RSS (MiB) |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
  printf "%s" "$rows"
  echo
  echo "Growth across each 10x step (reduction time; 10 is linear), of the CPU time and of its user part. The system part is the kernel's first touch of the memory (zeroing the huge pages the arenas ask for), 0.1 s to 1 s for the same 100,000-pair run on this shared machine, so the CPU ratio across 10,000 -> 100,000 moves with it (the kernel samples the split at its clock tick: it means little below 10,000 pairs). The instruction counts below grow linearly; the times can grow faster from 10,000 to 100,000 pairs, where the working set ($(memrange "$mid") to $(memrange "$big")) leaves the caches and each hash-table probe and arena access costs more. Times at 1,000 pairs are dominated by fixed costs:"
  echo
  echo "| kind | pairs | pairs ratio | CPU time ratio | user time ratio |"
  echo "|---|---|---|---|---|"
  printf "%s" "$ratios"
  echo
  echo "The largest programs (the goal: 100,000 pairs in under 1 s):"
  echo
  printf "%s" "$verdict"
  echo
  if [ -n "$irrows" ]; then
    echo "Instructions of the reduction alone (callgrind \`--toggle-collect='gapps::reduce(*'\`, one run; repeatable, unlike times):"
    echo
    echo "| kind | size | pairs | Ir | Ir per pair | Ir ratio to the 10x smaller size |"
    echo "|---|---|---|---|---|---|"
    printf "%s" "$irrows"
  fi
} > "$out"
echo "reduce.bench: wrote $out" >&2
