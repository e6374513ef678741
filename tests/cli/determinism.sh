#!/usr/bin/env bash
# Same input, byte-identical outputs: `gapps reduce`, `gapps eval --csv` and
# `gapps emit` (both selectors: the .v and the .json manifest) are run three
# times on every example, a few fuzz seeds, a generated program of 400 rules and
# a program with many errors, and every run must give the same bytes (stdout,
# stderr, exit code, files). The runs differ in what must not matter: the
# second has an emptied environment, the third runs with address-space layout
# randomisation off (setarch -R), so an order that depends on pointer values or
# on the environment shows up as a difference.
# Usage: tests/cli/determinism.sh PATH/TO/gapps
set -u
gapps=$(realpath "$1")
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$root"   # relative paths, as a user gives them
fail=0
pass=0
problem() {
  echo "FAIL $1"
  fail=$((fail + 1))
}
runner() {  # RUN: the command prefix of run RUN
  case $1 in
    1) echo "" ;;
    2) echo "env -i PATH=$PATH" ;;
    3) if setarch "$(uname -m)" -R true 2>/dev/null; then echo "setarch $(uname -m) -R"; else echo ""; fi ;;
  esac
}

n=400
gen=$tmp/generated.gapps
{
  echo '(declare-inputs (x (int 8)) (y (uint 6)) (p bool))'
  echo '(declare-action-vector (a (int 16)) (b (int 16)) (say string))'
  echo '(defmergeability a (u v) !1)'
  echo '(defmerge a (u v) (max u v))'
  for ((i = 0; i < n; i++)); do
    echo "(defgoalr (ach (leaf $i)) (if (< x $((i % 200 - 100))) (and (do a (+ y $i)) (do say \"s$((i % 7))\")) (do b (- x $i))))"
  done
  printf '(top-goal (prio (and (ach (leaf 0)) (ach (leaf 1))) (or'
  for ((i = 2; i < n; i++)); do printf ' (ach (leaf %d))' "$i"; done
  echo ')))'
} > "$gen"

# Programs with state are left out until the state-register backend exists (circuit_rules, tests/lib/tools.sh).
source tests/lib/tools.sh
mapfile -t stateless < <(circuit_rules . | sed "s|^\./||")
progs=("${stateless[@]}" fuzz/corpus/conj_merge.gapps fuzz/corpus/prio_and.gapps fuzz/corpus/defrex_dispatch.gapps
       fuzz/corpus/deep_rex.gapps "$gen")
for f in "${progs[@]}"; do
  name=$(basename "$f" .gapps)
  d=$tmp/$name
  mkdir -p "$d"
  # Input vectors from the manifest: 40 per program, pseudo-random in each type.
  "$gapps" emit -o "$d/m" "$f" >/dev/null 2>&1 || { problem "$name: emit fails"; continue; }
  manifest=$(ls "$d"/m/*.json | head -1)
  awk -v seed=7 '
    BEGIN { n = 0 }
    /"kind": "input"/ { want = 1 }
    want && /"source_name"/ { gsub(/.*: "|",?$/, ""); names[n] = $0 }
    want && /"type"/ { gsub(/.*: "|",?$/, ""); types[n++] = $0; want = 0 }
    END {
      srand(seed)
      for (i = 0; i < n; i++) printf "%s%s", (i ? "," : ""), names[i]
      print ""
      for (r = 0; r < 40; r++) {
        for (i = 0; i < n; i++) {
          t = types[i]; v = ""
          if (t == "bool") v = (rand() < 0.5) ? "true" : "false"
          else if (match(t, /[0-9]+/)) {
            w = substr(t, RSTART, RLENGTH) + 0; if (w > 20) w = 20
            if (t ~ /uint/) v = int(rand() * (2 ^ w))
            else v = int(rand() * (2 ^ w)) - 2 ^ (w - 1)
          }
          printf "%s%s", (i ? "," : ""), v
        }
        print ""
      }
    }' "$manifest" > "$d/in.csv"
  for run in 1 2 3; do
    pre=$(runner $run)
    { $pre "$gapps" reduce "$f"; echo "exit $?"; } > "$d/reduce.$run" 2>&1
    { $pre "$gapps" eval "$f" --csv "$d/in.csv"; echo "exit $?"; } > "$d/eval.$run" 2>&1
    for sel in log linear; do
      { $pre "$gapps" emit -o "$d/emit.$sel.$run" --selector $sel "$f"; echo "exit $?"; } > "$d/emitlog.$sel.$run" 2>&1
    done
  done
  grep -q '^exit 0$' "$d/eval.1" || problem "$name: eval failed: $(head -3 "$d/eval.1")"
  for run in 2 3; do
    for what in reduce eval; do
      cmp -s "$d/$what.1" "$d/$what.$run" && pass=$((pass + 1)) || problem "$name: $what differs between runs 1 and $run"
    done
    for sel in log linear; do
      # The command's message names its output directory, which differs by run.
      if diff -r "$d/emit.$sel.1" "$d/emit.$sel.$run" >/dev/null &&
         diff <(sed "s|emit\.$sel\.1|DIR|g" "$d/emitlog.$sel.1") <(sed "s|emit\.$sel\.$run|DIR|g" "$d/emitlog.$sel.$run") >/dev/null; then
        pass=$((pass + 1))
      else
        problem "$name: emit --selector $sel differs between runs 1 and $run"
      fi
    done
  done
done

# Diagnostics too: the same errors, in the same order, every time.
for f in tests/golden/errors/multiple_independent_errors.gapps tests/golden/errors/reduce_depth.gapps; do
  [ -f "$f" ] || continue
  for run in 1 2 3; do
    { $(runner $run) "$gapps" reduce "$f"; echo "exit $?"; } > "$tmp/err.$run" 2>&1
  done
  for run in 2 3; do
    cmp -s "$tmp/err.1" "$tmp/err.$run" && pass=$((pass + 1)) || problem "$(basename "$f"): diagnostics differ between runs 1 and $run"
  done
done

echo "determinism: $pass passed, $fail failed"
[ $fail -eq 0 ]
