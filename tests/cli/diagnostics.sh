#!/usr/bin/env bash
# Diagnostics a user can act on (issue 23), at the command line: "did you mean"
# for `gapps eval` inputs (assignments and CSV headers) and for the options of
# every command and the commands themselves; an `and` emptied by its
# mergeability counted by `check` among the goals that reduced to nothing; a
# program of no pairs warned of by reduce, emit and check and an error under
# --strict (nothing written); unused rules failing `check --strict`; `reduce`
# printing the fields a pair sets, and every field with --all-fields.
# Usage: tests/cli/diagnostics.sh PATH/TO/gapps
set -u
gapps=$(realpath "$1")
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
pass=0
# check DESCRIPTION EXPECTED-EXIT TEXT-EXPECTED -- COMMAND...: the command's
# exit code and a line of its stdout+stderr containing the text.
check() {
  local what=$1 code=$2 want=$3
  shift 4
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  if [ "$rc" -ne "$code" ]; then
    echo "FAIL $what: exit $rc, expected $code"; printf '%s\n' "$out" | head -12 | sed 's/^/    /'; fail=$((fail + 1))
  elif ! grep -qF -- "$want" <<<"$out"; then
    echo "FAIL $what: no line with: $want"; printf '%s\n' "$out" | head -20 | sed 's/^/    /'; fail=$((fail + 1))
  else
    pass=$((pass + 1))
  fi
}

cat > "$tmp/line.gapps" <<'EOF'
(declare-inputs (refl-left (uint 8)) (refl-right (uint 8)))
(declare-action-vector (left-speed int) (right-speed int))
(top-goal (if (< refl-left refl-right) (do left-speed 10) (do right-speed 10)))
EOF

# ---- eval: an input that is not one ------------------------------------------
check "eval near-miss input" 2 "gapps eval: 'refl-lef' is not an input of 'line'; did you mean 'refl-left'?" \
  -- "$gapps" eval "$tmp/line.gapps" refl-lef=3
check "eval field as input" 2 "'left-speed' is not an input of 'line': it is an action field, an output of the program" \
  -- "$gapps" eval "$tmp/line.gapps" left-speed=3
check "eval far input lists the inputs" 2 "'zzz' is not an input of 'line' (inputs: refl-left, refl-right)" \
  -- "$gapps" eval "$tmp/line.gapps" zzz=3
printf 'refl-rigth\n3\n' > "$tmp/in.csv"
check "eval csv header near miss" 1 "$tmp/in.csv:1:1: error: 'refl-rigth' is not an input of 'line'; did you mean 'refl-right'?" \
  -- "$gapps" eval "$tmp/line.gapps" --csv "$tmp/in.csv"

# ---- every command's options, and the commands --------------------------------
for cmd in reduce eval emit check cosim testbench synth equiv; do
  check "$cmd --max-pair" 2 "gapps $cmd: unknown option '--max-pair'; did you mean '--max-pairs'?" \
    -- "$gapps" $cmd "$tmp/line.gapps" --max-pair 3
done
check "reduce --all-field" 2 "gapps reduce: unknown option '--all-field'; did you mean '--all-fields'?" \
  -- "$gapps" reduce --all-field "$tmp/line.gapps"
check "emit --selectr=log" 2 "gapps emit: unknown option '--selectr'; did you mean '--selector'?" \
  -- "$gapps" emit "$tmp/line.gapps" --selectr=log
check "cosim --vectros" 2 "gapps cosim: unknown option '--vectros'; did you mean '--vectors'?" \
  -- "$gapps" cosim "$tmp/line.gapps" --vectros 5
check "unknown command" 2 "gapps: unknown command 'redcue'; did you mean 'reduce'?" -- "$gapps" redcue "$tmp/line.gapps"
check "top-level option" 2 "gapps: unknown option '--verison'; did you mean '--version'?" -- "$gapps" --verison
# Nothing near: CLI11's own message.
check "far option" 2 "The following argument was not expected: --frobnicate" \
  -- "$gapps" reduce "$tmp/line.gapps" --frobnicate

# ---- an emptied and, a program of no pairs ------------------------------------
empty=tests/golden/errors/empty_and_unmergeable.gapps
check "reduce warns of the emptied and" 0 "$empty:11:11: warning: this 'and' reduces to nothing: every combination of its goals is unmergeable on the field 'power-mw' (30 and 5)" \
  -- "$gapps" reduce "$empty"
check "reduce warns of no pairs" 0 "$empty:11:1: warning: the program reduces to no pairs: 'error' is always 1" \
  -- "$gapps" reduce "$empty"
check "check counts the emptied and" 0 "$empty:11:11: warning: the goal '(and (ach (heater)) (ach (fan)))' reduced to nothing: every combination of its goals is unmergeable on the field 'power-mw' (30 and 5)" \
  -- "$gapps" check "$empty"
check "check: one empty goal" 0 "incomplete: 0 dead pairs, 1 empty goal, 0 unknown" -- "$gapps" check "$empty"
check "check warns of no pairs" 0 "warning: the program reduces to no pairs" -- "$gapps" check "$empty"
check "check --strict fails" 1 "1 empty goal" -- "$gapps" check --strict "$empty"
check "emit warns of no pairs" 0 "warning: the program reduces to no pairs: 'error' is always 1" \
  -- "$gapps" emit "$empty" -o "$tmp/out"
[ -f "$tmp/out/power.v" ] && pass=$((pass + 1)) || { echo "FAIL emit: no power.v"; fail=$((fail + 1)); }
check "emit --strict fails" 1 "error: the program reduces to no pairs" -- "$gapps" emit --strict "$empty" -o "$tmp/strict"
[ -e "$tmp/strict" ] && { echo "FAIL emit --strict wrote $tmp/strict"; fail=$((fail + 1)); } || pass=$((pass + 1))

# ---- unused rules fail check --strict -----------------------------------------
unused=tests/golden/errors/unused_rules.gapps
check "check: unused rule warned of" 0 "$unused:13:1: warning: the rule for '(ach (wander))' is never used" \
  -- "$gapps" check "$unused"
check "check --strict: unused rule fails" 1 "the rule for '(ach (wander))' is never used" -- "$gapps" check --strict "$unused"
check "reduce --strict: unused rule is an error" 1 "$unused:13:1: error: the rule for '(ach (wander))' is never used" \
  -- "$gapps" reduce --strict "$unused"

# ---- reduce: the fields a pair sets -------------------------------------------
check "reduce: set fields only" 0 "[0] (< refl-left refl-right) -> left-speed=10  ;" -- "$gapps" reduce "$tmp/line.gapps"
check "reduce --all-fields" 0 "[0] (< refl-left refl-right) -> left-speed=10 right-speed=_  ;" \
  -- "$gapps" reduce --all-fields "$tmp/line.gapps"

echo "diagnostics: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
