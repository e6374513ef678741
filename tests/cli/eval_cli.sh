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
# A program with state: NAME=VALUE names states too (an unnamed one is its
# :init), the next states follow error=; --csv runs the rows as steps from
# reset, each row with the state during its step.
lf=rules/line_follower.gapps
out=$("$gapps" eval $lf line-left=true | tr '\n' ' ')
expect "eval with state" 'left-wheel=60 right-wheel=200 speech="" pair=3 error=false next.side=-1 next.backing=0 ' "$out"
out=$("$gapps" eval $lf side=1 backing=3 line-right=true | tr '\n' ' ')
expect "eval with states named" 'left-wheel=-150 right-wheel=-150 speech="" pair=1 error=false next.side=1 next.backing=2 ' "$out"
out=$("$gapps" eval rules/door.gapps | tr '\n' ' ')
expect "eval: a state at its :init" 'motor=0 lamp=false pair=0 error=false next.phase=0 next.hold=8 ' "$out"
printf 'line-left,line-right,bumper\n1,0,0\n0,0,0\n0,0,1\n0,0,0\n0,0,0\n' > "$tmp/lf.csv"
out=$("$gapps" eval $lf --csv "$tmp/lf.csv")
expect "eval --csv with state: steps from reset" $'left-wheel,right-wheel,speech,pair,error,side,backing\n60,200,"",3,false,0,0\n-160,160,"",5,false,-1,0\n-150,-150,"ouch",0,false,-1,0\n-150,-150,"",1,false,-1,5\n-150,-150,"",1,false,-1,4' "$out"
printf 'side\n1\n' > "$tmp/state.csv"
msg=$("$gapps" eval $lf --csv "$tmp/state.csv" 2>&1 >/dev/null); code=$?
expect "csv naming a state exit" 1 $code
expect "csv naming a state" "$tmp/state.csv:1:1: error: 'side' is a state of 'line_follower': the rows are the inputs of successive steps from reset, and each step's state comes from the steps before it" "$msg"
"$gapps" eval $lf side=2 >/dev/null 2>&1; expect "out-of-range state is bad usage" 2 $?
msg=$("$gapps" eval $lf nosuch=1 2>&1); expect "unknown name, with state" "gapps eval: 'nosuch' is not an input or a state of 'line_follower' (inputs and states: line-left, line-right, bumper, side, backing)" "$msg"
msg=$("$gapps" emit -o "$tmp/e" $lf 2>&1 | head -1); code=$?
expect "emit refuses a program with state" "rules/line_follower.gapps:36:4: error: programs with state need the state-register backend, which is not built yet: 'reduce', 'eval' and 'check' take them, 'emit', 'testbench', 'cosim', 'synth' and 'equiv' do not" "$msg"
[ ! -e "$tmp/e" ] || { echo "FAIL emit of a program with state wrote $tmp/e"; fail=$((fail+1)); }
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
