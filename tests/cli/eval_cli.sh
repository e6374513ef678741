#!/usr/bin/env bash
# The CLI contract of `gapps eval` and `gapps reduce`: output format, CSV mode,
# exit codes (0 ok, 1 compile error or bad data, 2 bad usage), --help, --version.
# Usage: tests/cli/eval_cli.sh PATH/TO/gapps
set -u
gapps=$(realpath "$1")
cd "$(dirname "$0")/../.."
fail=0
expect() {  # description, expected, actual
  if [ "$2" != "$3" ]; then
    echo "FAIL $1"; echo "  expected: $2"; echo "  actual:   $3"; fail=$((fail+1))
  fi
}
src=rules/diff_drive.gapps
out=$("$gapps" eval $src range-front=500 range-left=500 range-right=500 target-bearing=90 target-dist=300 heading=80 | tr '\n' ' ')
# diff_drive is factored (one product of 4 x 3 pairs after 5 pairs): pair= is the
# index in `gapps reduce --flat`'s list, 5 + 3*3 + 2, and chosen= the tree's pairs.
expect "eval one vector" 'left-wheel=320 right-wheel=280 speech="" pair=16 chosen=8 11 error=false ' "$out"
out=$("$gapps" eval --no-factor $src range-front=500 range-left=500 range-right=500 target-bearing=90 target-dist=300 heading=80 | tr '\n' ' ')
expect "eval one vector, flat" 'left-wheel=320 right-wheel=280 speech="" pair=12 error=false ' "$out"
out=$("$gapps" reduce --flat $src | grep '^\[16\]' | sed 's/ ->.*//')
expect "reduce --flat: the combination eval names" "[16] (and (< 20 target-dist) t57 (not battery-low))" "$out"
out=$("$gapps" eval $src bumper-left=true | tr '\n' ' ')
expect "eval bool input, others 0" 'left-wheel=-50 right-wheel=-150 speech="ouch" pair=1 chosen=1 error=false ' "$out"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
printf 'bumper-left,target-dist,range-front,range-left,range-right,target-bearing\ntrue,0,0,0,0,0\nfalse,300,500,500,500,90\n' > "$tmp/in.csv"
out=$("$gapps" eval $src --csv "$tmp/in.csv")
expect "eval --csv" $'left-wheel,right-wheel,speech,pair,error\n-50,-150,"ouch",1,false\n180,-180,"",10,false' "$out"
# A program with a gap: error=true and pair=-
printf '(declare-inputs (p bool)) (declare-action-vector (a int :default 7)) (top-goal (if p (do a 1)))\n' > "$tmp/gap.gapps"
out=$("$gapps" eval "$tmp/gap.gapps" | tr '\n' ' ')
expect "eval: no pair" 'a=7 pair=- error=true ' "$out"
# Exit codes
"$gapps" eval $src heading=99999 >/dev/null 2>&1; expect "out-of-range input is bad usage" 2 $?
"$gapps" eval $src nosuch=1 >/dev/null 2>&1; expect "unknown input is bad usage" 2 $?
"$gapps" eval $src --csv "$tmp/in.csv" heading=1 >/dev/null 2>&1; expect "csv and assignments" 2 $?
printf 'heading\nabc\n' > "$tmp/bad.csv"
msg=$("$gapps" eval $src --csv "$tmp/bad.csv" 2>&1 >/dev/null); code=$?
expect "bad csv cell exit" 1 $code
expect "bad csv cell location" "$tmp/bad.csv:2:1: error: input 'heading': 'abc' is not an integer" "$msg"
"$gapps" reduce tests/golden/errors/type_field.gapps >/dev/null 2>&1; expect "compile error exit" 1 $?
"$gapps" bogus >/dev/null 2>&1; expect "unknown command" 2 $?
"$gapps" >/dev/null 2>&1; expect "no command" 2 $?
"$gapps" reduce >/dev/null 2>&1; expect "missing FILE" 2 $?
for c in reduce eval; do
  "$gapps" $c --help | grep -q "Usage:" || { echo "FAIL $c --help"; fail=$((fail+1)); }
done
expect "--version" "gapps 0.1.0" "$("$gapps" --version)"
# reduce ends with the pair count
expect "reduce last line" "12 pairs in 1 product (17 flat pairs)" "$("$gapps" reduce $src | tail -1)"
expect "reduce --no-factor last line" "13 pairs" "$("$gapps" reduce --no-factor $src | tail -1)"
echo "eval_cli: $fail failed"
[ $fail -eq 0 ]
