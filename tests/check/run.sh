#!/usr/bin/env bash
# The `gapps check` command line: its report lines, exit codes (0 clean or not
# strict, 1 a finding under --strict or a compile error, 2 bad usage), the time
# budget, and -O (here and on reduce/emit). Usage: run.sh path/to/gapps
set -u
GAPPS=$(realpath "${1:?usage: run.sh path/to/gapps}")
cd "$(dirname "$0")/../.." || exit 2
T=tests/check
fails=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# expect CODE "TEXT..." -- CMD...: CMD exits with CODE and its stdout has each TEXT.
expect() {
  local code=$1
  shift
  local wants=()
  while [ "$1" != "--" ]; do
    wants+=("$1")
    shift
  done
  shift
  "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ "$rc" != "$code" ]; then
    echo "FAIL: '$*' exited $rc, expected $code"
    cat "$tmp/out" "$tmp/err"
    fails=$((fails + 1))
    return
  fi
  for w in "${wants[@]}"; do
    if ! grep -qF -- "$w" "$tmp/out"; then
      echo "FAIL: '$*': no line with: $w"
      cat "$tmp/out"
      fails=$((fails + 1))
    fi
  done
}

# Full coverage: clean, also under --strict.
expect 0 "note: complete: some condition holds for every input" "complete: 0 dead pairs, 0 empty goals, 0 unknown" \
  -- "$GAPPS" check --strict $T/full.gapps

# A known gap: a counterexample, replayed; exit 1 only under --strict.
expect 0 "$T/gap.gapps:19:1: warning: incomplete" "(the evaluator agrees)" "incomplete: 0 dead pairs" \
  -- "$GAPPS" check $T/gap.gapps
expect 1 "incomplete" -- "$GAPPS" check --strict $T/gap.gapps

# Dead pairs and empty goals, each at its place.
expect 1 \
  "$T/dead.gapps:27:23: warning: pair [1] can never be chosen: wherever its condition holds, that of earlier pair [0] holds too" \
  "$T/dead.gapps:28:63: warning: pair [2] can never be chosen: its condition is unsatisfiable" \
  "$T/dead.gapps:32:7: warning: pair [4] can never be chosen: wherever its condition holds, that of one of the earlier pairs [0], [3] holds too" \
  "$T/dead.gapps:23:3: warning: the goal '(and (do valve 1) (do valve 2))' reduced to nothing: every combination of its goals is unmergeable on the field 'valve' (1 and 2)" \
  "$T/dead.gapps:30:7: warning: the goal '(ach (lights-off))' reduced to nothing: no rule matches it" \
  "$T/dead.gapps:31:7: warning: the goal '(ach conflicted)' reduced to nothing: its rules gave no pair" \
  "complete: 3 dead pairs, 3 empty goals, 0 unknown" \
  -- "$GAPPS" check --strict $T/dead.gapps
expect 0 "3 dead pairs" -- "$GAPPS" check $T/dead.gapps

# The examples: block_pushing's repeated levels are dead; navigation is clean.
expect 0 "rules/block_pushing.gapps:105:3: warning: pair [8] can never be chosen: pair [0] has the same condition" \
  "complete: 13 dead pairs" -- "$GAPPS" check rules/block_pushing.gapps
expect 0 "complete: 0 dead pairs, 0 empty goals, 0 unknown" -- "$GAPPS" check --strict rules/navigation.gapps

# The time budget: a factoring problem degrades to unknown, quickly.
start=$(date +%s)
expect 0 "warning: pair [0]: unknown whether it can be chosen" "1 unknown" \
  -- "$GAPPS" check --timeout-ms 200 $T/hard.gapps
expect 1 "1 unknown" -- "$GAPPS" check --strict --timeout-ms 200 $T/hard.gapps
if [ $(($(date +%s) - start)) -gt 30 ]; then
  echo "FAIL: the time budget was not kept"
  fails=$((fails + 1))
fi

# -O: what it drops, and the proof that nothing changed.
expect 0 "-O: pair [8] dropped: it can never be chosen" "-O: 13 of 22 pairs dropped, 16 conjuncts dropped" \
  "-O: the optimised program is equivalent (proved for every input)" -- "$GAPPS" check -O rules/block_pushing.gapps
expect 0 "[4] true -> vx=" "5 pairs" -- "$GAPPS" reduce -O rules/velocity_merge.gapps
expect 0 "9 pairs" -- "$GAPPS" reduce -O rules/block_pushing.gapps
expect 0 "(9 pairs" -- "$GAPPS" emit -O -o "$tmp/emit" rules/block_pushing.gapps
# cosim and synth take -O too (exercised in tests/cosim/rules.sh and tests/synth/synth.sh).
for cmd in emit cosim synth; do
  expect 0 "-O,--optimize" -- "$GAPPS" $cmd --help
done

# Programs with state: over the steps reachable from reset (k-induction), and
# with --any-state over any state.
expect 0 "complete over the reachable states: 'error' is never 1 in a step reachable from reset (k-induction closed at k=0)" \
  "note: over any state (--any-state): incomplete: no condition holds for" "phase=3" \
  "over 4 inputs and 2 states, over the steps reachable from reset (k-induction to k=20)" \
  "complete: 0 dead pairs, 0 empty goals, 0 unknown" -- "$GAPPS" check --strict rules/door.gapps
expect 0 "as free inputs (--any-state)" "warning: incomplete: the program does not strongly satisfy its goal" "phase=3" \
  -- "$GAPPS" check --any-state rules/door.gapps
expect 1 "incomplete" -- "$GAPPS" check --strict --any-state rules/door.gapps
expect 0 "complete over the reachable states" "over any state (--any-state): complete" -- "$GAPPS" check rules/line_follower.gapps
expect 0 "$T/state_refuted.gapps:9:1: warning: incomplete: 'error' is 1 at step 3 from reset of this input sequence (the evaluator agrees):" \
  "    step 0: bump=true; state n=0" "    step 2: bump=true; state n=2" "    step 3: bump=false; state n=3  -> error=1" \
  -- "$GAPPS" check $T/state_refuted.gapps
expect 1 "incomplete" -- "$GAPPS" check --strict $T/state_refuted.gapps
expect 0 "completeness over the reachable states unknown: no sequence of up to 6 steps from reset gives 'error' = 1, and the induction did not close up to k=5 (--depth 5)" \
  "note: over any state (--any-state): incomplete: no condition holds for tick=false n=250" \
  -- "$GAPPS" check --depth 5 $T/state_deep.gapps
expect 1 "completeness unknown" -- "$GAPPS" check --strict --depth 5 $T/state_deep.gapps
expect 0 "k-induction closed at k=49" -- "$GAPPS" check --depth 60 $T/state_deep.gapps
expect 0 "$T/state_unreached.gapps:7:32: warning: pair [0] can never be chosen in a step reachable from reset (a state no input sequence reaches chooses it; k-induction closed at k=0)" \
  "complete: 1 dead pair" -- "$GAPPS" check $T/state_unreached.gapps
expect 0 "complete: 0 dead pairs" -- "$GAPPS" check --any-state $T/state_unreached.gapps
# -O takes the states as free inputs: the unreachable pair stays.
expect 0 "-O: 0 of 3 pairs dropped" "-O: the optimised program is equivalent (proved for every input and state, the next states too)" \
  -- "$GAPPS" check -O $T/state_unreached.gapps
expect 0 "--depth" "--any-state" -- "$GAPPS" check --help
expect 2 -- "$GAPPS" check --depth -1 rules/door.gapps

# Usage and compile errors.
expect 0 "--timeout-ms" "--strict" -- "$GAPPS" check --help
expect 2 -- "$GAPPS" check --timeout-ms nope $T/full.gapps
expect 2 -- "$GAPPS" check
expect 1 -- "$GAPPS" check $T/no-such-file.gapps

if [ "$fails" -ne 0 ]; then
  echo "$fails check CLI test(s) failed"
  exit 1
fi
echo "check CLI tests passed"
