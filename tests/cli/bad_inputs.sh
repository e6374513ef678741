#!/usr/bin/env bash
# Bad input of every kind: each case must give exit code exactly 1 and a first
# error at the expected place (`file:line:col: error: ...`, or `gapps: error:`
# where there is no place, as for a missing file), never a crash, a hang, a
# sanitizer report or a stack overflow. Cases: truncated files, unbalanced and
# mismatched brackets, wrong arities, unknown names, type errors, widths out of
# range, huge literals, deep nesting (100,000 nested lists, a 100,000-goal
# `and`), terms that grow without end, reduction without end (depth limit and
# cycles, with the chain of goals), exponential growth past --max-pairs (time and
# peak memory measured with /usr/bin/time and bounded), binary garbage, NUL
# bytes, a directory, a missing file, an endless device, bad includes.
# Usage: tests/cli/bad_inputs.sh PATH/TO/gapps
set -u
gapps=$(realpath "$1")
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'chmod -R u+rwx "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
cd "$tmp"
if [ ! -x /usr/bin/time ]; then
  echo "FAIL bad_inputs: /usr/bin/time is needed to measure memory (Debian package 'time')"
  exit 1
fi
# Sanitizer builds are slower and use more memory: their bounds are scaled.
scale=1
if ldd "$gapps" 2>/dev/null | grep -q libasan || grep -qa __asan_init "$gapps"; then scale=4; fi
fail=0
pass=0
problem() {
  echo "FAIL $1"
  [ -n "${2:-}" ] && printf '%s\n' "$2" | head -12 | sed 's/^/    /'
  fail=$((fail + 1))
}
rep() {  # STRING COUNT: STRING repeated
  local s="" i
  for ((i = 0; i < $2; i++)); do s+="$1"; done
  printf '%s' "$s"
}

# bad NAME WHERE MESSAGE FILE [ARGS...]: `gapps reduce ARGS FILE` must exit 1 with
# a first error line beginning `WHERE: error: ` (a glob) and containing MESSAGE.
bad_cmd() {
  local cmd=$1 name=$2 where=$3 msg=$4 file=$5
  shift 5
  local err rc first
  err=$(timeout 120 "$gapps" "$cmd" "$@" "$file" 2>&1 >/dev/null)
  rc=$?
  first=$(printf '%s\n' "$err" | grep -m1 -a ': error: ')
  if [ $rc -ne 1 ]; then
    problem "$name: exit $rc, expected 1" "$err"
  elif grep -qa -E 'Sanitizer|runtime error|stack-overflow' <<<"$err"; then
    problem "$name: a sanitizer report" "$err"
  elif [[ "$first" != $where": error: "* ]]; then
    problem "$name: first error not at $where" "$err"
  elif [[ "$first" != *"$msg"* ]]; then
    problem "$name: first error does not say '$msg'" "$err"
  else
    pass=$((pass + 1))
  fi
}
bad() { bad_cmd reduce "$@"; }
# ok NAME FILE: a program that is deep or large but valid compiles (exit 0).
ok() {
  local err rc
  err=$(timeout 120 "$gapps" reduce "$2" 2>&1 >/dev/null)
  rc=$?
  if [ $rc -ne 0 ]; then problem "$1: exit $rc, expected 0" "$err"; else pass=$((pass + 1)); fi
}
# bounded NAME SECONDS MEGABYTES WHERE MESSAGE FILE [ARGS...]: as bad, and the run
# takes at most SECONDS and MEGABYTES of peak resident memory (times $scale).
bounded() {
  local name=$1 secs=$2 mb=$3 where=$4 msg=$5 file=$6
  shift 6
  local rc err first wall kb
  timeout 300 /usr/bin/time -v -o "$tmp/time.txt" "$gapps" reduce "$@" "$file" >/dev/null 2>"$tmp/err.txt"
  rc=$?
  err=$(cat "$tmp/err.txt")
  first=$(grep -m1 -a ': error: ' "$tmp/err.txt")
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ { n = split($2, p, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + p[i]; print s }' "$tmp/time.txt")
  kb=$(awk -F': ' '/Maximum resident set size/ { print $2 }' "$tmp/time.txt")
  echo "    $name: ${wall:-?} s, $(( ${kb:-0} / 1024 )) MB peak"
  if [ $rc -ne 1 ]; then
    problem "$name: exit $rc, expected 1" "$err"
  elif [[ "$first" != $where": error: "* || "$first" != *"$msg"* ]]; then
    problem "$name: first error not at $where saying '$msg'" "$err"
  elif awk -v w="$wall" -v lim="$((secs * scale))" 'BEGIN { exit !(w > lim) }'; then
    problem "$name: took $wall s, more than $((secs * scale)) s"
  elif [ "${kb:-0}" -gt $((mb * scale * 1024)) ]; then
    problem "$name: peak memory $((kb / 1024)) MB, more than $((mb * scale)) MB"
  else
    pass=$((pass + 1))
  fi
}

D='(declare-inputs (x (int 8)) (p bool))
(declare-action-vector (a int) (s string))'
w() { printf '%s\n' "$2" > "$1"; }  # FILE TEXT

# ---- truncated files: every example cut at seven places ---------------------
for f in "$root"/rules/*.gapps; do
  size=$(wc -c < "$f")
  for k in 1 2 3 4 5 6 7; do
    t="trunc_$(basename "$f" .gapps)_$k.gapps"
    head -c $((size * k / 8)) "$f" > "$t"
    bad "truncated $(basename "$f") at $k/8" "$t:[0-9]*:[0-9]*" "" "$t"
  done
done

# ---- brackets and strings ---------------------------------------------------
w unclosed.gapps "$D
(top-goal (do a 1)"
bad "unclosed list" unclosed.gapps:3:1 "unterminated list: the '(' of 'top-goal' opened here is never closed" unclosed.gapps
w extra_close.gapps "$D
(top-goal (do a 1)))"
bad "extra close" extra_close.gapps:3:20 "unexpected ')' with no open list" extra_close.gapps
w mismatch.gapps "$D
(top-goal (do a 1]"
bad "mismatched bracket" mismatch.gapps:3:18 "']' closes a list opened with '('" mismatch.gapps
w mismatch2.gapps "$D
(top-goal (ach (at x) [1 2)))"
bad "mismatched square bracket" mismatch2.gapps:3:27 "')' closes a list opened with '['" mismatch2.gapps
w unclosed_string.gapps "$D
(top-goal (do s \"abc))"
bad "unterminated string" unclosed_string.gapps:3:17 "unterminated string" unclosed_string.gapps
w lone_bang.gapps "$D
(top-goal (do a !))"
bad "a lone !" lone_bang.gapps:3:17 "unknown name '!'" lone_bang.gapps

# ---- wrong arities ----------------------------------------------------------
w ar_do.gapps "$D
(top-goal (do a))"
bad "do without a value" ar_do.gapps:3:11 "malformed 'do'" ar_do.gapps
w ar_abs.gapps "$D
(top-goal (do a (abs 1 2)))"
bad "abs of two" ar_abs.gapps:3:17 "'abs' takes 1 operand, given 2" ar_abs.gapps
w ar_if.gapps "$D
(top-goal (if p))"
bad "if without a goal" ar_if.gapps:3:11 "malformed 'if'" ar_if.gapps
w ar_rule.gapps "$D
(defgoalr (ach g))
(top-goal (ach g))"
bad "defgoalr without a body" ar_rule.gapps:3:1 "'defgoalr' takes a head and a body" ar_rule.gapps
w ar_top.gapps "$D
(top-goal)"
bad "empty top-goal" ar_top.gapps:3:1 "'top-goal' takes one goal" ar_top.gapps
w ar_cmp.gapps "$D
(top-goal (if (< x) (do a 1)))"
bad "< of one" ar_cmp.gapps:3:15 "'<' takes 2 operands, given 1" ar_cmp.gapps

# ---- unknown names ----------------------------------------------------------
w un_input.gapps "$D
(top-goal (do a (+ y 1)))"
bad "unknown input" un_input.gapps:3:20 "unknown name 'y'" un_input.gapps
w un_fn.gapps "$D
(top-goal (do a (frob x)))"
bad "unknown function" un_fn.gapps:3:18 "unknown function 'frob'" un_fn.gapps
w un_field.gapps "$D
(top-goal (do b 1))"
bad "unknown field" un_field.gapps:3:15 "unknown action field 'b'" un_field.gapps
w un_form.gapps "$D
(top-goal (dance a 1))"
bad "unknown goal form" un_form.gapps:3:12 "unknown goal form 'dance'" un_form.gapps
w un_top.gapps "$D
(defwidget w)
(top-goal (do a 1))"
bad "unknown top-level form" un_top.gapps:3:1 "unknown top-level form 'defwidget'" un_top.gapps
w un_rex.gapps "$D
(defrex (bearing door1) x)
(top-goal (do a (bearing kitchen)))"
bad "no defrex head matches" un_rex.gapps:4:17 "no definition of 'bearing' matches" un_rex.gapps

# ---- type errors ------------------------------------------------------------
w ty_add.gapps "$D
(top-goal (do a (+ p 1)))"
bad "bool in +" ty_add.gapps:3:20 "an operand of '+' must be an integer" ty_add.gapps
w ty_cmp.gapps "$D
(top-goal (if (< p x) (do a 1)))"
bad "bool < int" ty_cmp.gapps:3:15 "'<' compares bool with int" ty_cmp.gapps
w ty_field.gapps "$D
(top-goal (do s 5))"
bad "int to a string field" ty_field.gapps:3:17 "field 's' of type string takes a string" ty_field.gapps
w ty_str.gapps "$D
(top-goal (if (= \"a\" x) (do a 1)))"
bad "string = int" ty_str.gapps:3:15 "'=' compares string with int" ty_str.gapps
w ty_wide.gapps "$D
(top-goal (do a (* x x x x x x x x x x)))"
bad "more than 64 bits" ty_wide.gapps:3:17 "more than 64" ty_wide.gapps

# ---- widths and literals ----------------------------------------------------
F='(declare-action-vector (a int))
(top-goal (do a 1))'
for c in "int 0:25:width 0 out of range" "uint 65:26:width 65 out of range" "int -3:25:width -3 out of range" \
         "int n:25:the width of an integer type must be an integer literal" \
         "int 99999999999999999999999999999999999999999:25:does not fit in 64 bits"; do
  ty=${c%%:*}; rest=${c#*:}; col=${rest%%:*}; msg=${rest#*:}
  w width.gapps "(declare-inputs (x ($ty)))
$F"
  bad "type ($ty)" "width.gapps:1:$col" "$msg" width.gapps
done
L='(declare-inputs (x (int 8)))
(declare-action-vector (a (int 64)) (u (uint 64)))'
for lit in 18446744073709551616 -9223372036854775809 '#x1FFFFFFFFFFFFFFFF' "#b$(rep 1 70)" "$(rep 9 100000)"; do
  w lit.gapps "$L
(top-goal (do u $lit))"
  bad "literal ${lit:0:24}" lit.gapps:3:17 "does not fit in 64 bits" lit.gapps
done
w lit_ok.gapps "$L
(top-goal (and (do u 18446744073709551615) (do a -9223372036854775808)))"
ok "the 64-bit extremes" lit_ok.gapps

# ---- deep nesting -----------------------------------------------------------
w deep_lists.gapps "$(rep '(' 100000)$(rep ')' 100000)"
bad "100,000 nested lists" deep_lists.gapps:1:1001 "lists nested deeper than 1000 levels" deep_lists.gapps
w deep_square.gapps "$D
(top-goal (do a $(rep '[' 100000)))"
bad "100,000 nested [" deep_square.gapps:3:1015 "nested deeper than 1000" deep_square.gapps
w deep_rex.gapps "$D
(top-goal (do a $(rep '(+ 1 ' 100000)x$(rep ')' 100000)))"
bad "100,000 nested Rex operators" deep_rex.gapps:3:5007 "nested deeper than 1000" deep_rex.gapps
w deep_ok_rex.gapps "$D
(top-goal (do a $(rep '(max 1 ' 990)x$(rep ')' 990)))"
ok "Rex nested 990 deep" deep_ok_rex.gapps
w deep_ok_goal.gapps "$D
(top-goal $(rep '(not ' 990)(do a 1)$(rep ')' 990))"
ok "goals nested 990 deep" deep_ok_goal.gapps
w deep_ok_if.gapps "$D
(top-goal $(rep '(if (< x 5) ' 990)(do a 1)$(rep ')' 990))"
ok "990 nested ifs" deep_ok_if.gapps
w wide_and.gapps "$D
(top-goal (and $(rep '(do a 1) ' 100000)))"
bad "and of 100,000 goals" wide_and.gapps:3:11 "'and' of 100000 goals: at most 5000" wide_and.gapps
w wide_and_ok.gapps "$D
(top-goal (and $(rep '(do a 1) ' 5000)))"
ok "and of 5000 goals" wide_and_ok.gapps
# A rule that wraps its variable 900 levels deeper at each application.
w grow.gapps "$D
(defgoalr (ach (count ?n)) (if p (do a 1) (ach (count $(rep '(s ' 900)?n$(rep ')' 900)))))
(top-goal (ach (count z)))"
bounded "a goal that grows 900 levels a step" 10 300 grow.gapps:3:43 "a term grows past 10000 levels" grow.gapps
# A goal that doubles at each step (a shared subterm used twice): 2^40 as a tree.
w double.gapps "$D
(defgoalr (ach (p ?t (s ?n))) (ach (p (f ?t ?t) ?n)))
(defgoalr (ach (p ?t z)) (do a 1))
(top-goal (ach (p leaf $(rep '(s ' 40)z$(rep ')' 40))))"
bounded "a goal that doubles at each step" 10 300 double.gapps:3:31 "1000000 nodes" double.gapps
# A merge that uses both its operands twice: the merged value doubles per conjunct.
w merge.gapps "(declare-inputs (x (int 8)))
(declare-action-vector (a (int 8)))
(defmergeability a (u v) !1)
(defmerge a (u v) (if (< u v) u v))
(top-goal (and $(for i in $(seq 40); do printf '(do a (+ x %d)) ' "$i"; done)))"
bounded "a merge that doubles per conjunct" 10 300 merge.gapps:4:1 "nodes in a merge" merge.gapps
# A defrex that calls itself, wrapping its argument 900 levels deeper each time.
w rexgrow.gapps "$D
(defrex (f ?n) (f $(rep '(s ' 900)?n$(rep ')' 900)))
(top-goal (do a (f z)))"
bounded "a defrex whose argument grows" 10 300 rexgrow.gapps:3:* "grows past 10000 levels" rexgrow.gapps

# ---- reduction without end --------------------------------------------------
w rec.gapps "$D
(defgoalr (ach (count ?n)) (if p (do a 1) (ach (count (s ?n)))))
(top-goal (ach (count z)))"
bad "recursion: the depth limit" rec.gapps:3:43 "reduction deeper than 256 nested rule applications (--max-depth)" rec.gapps
notes=$("$gapps" reduce rec.gapps 2>&1 | grep -c "note: while reducing")
[ "$notes" -ge 16 ] && pass=$((pass + 1)) || problem "recursion: the chain of goals is not printed ($notes notes)"
bounded "recursion with --max-depth 1000000" 30 500 rec.gapps:3:* "" rec.gapps --max-depth 1000000
w cycle.gapps "$D
(defgoalr (ach ping) (if p (ach pong) (do a 1)))
(defgoalr (ach pong) (if (< x 0) (ach ping) (do a 2)))
(top-goal (ach ping))"
bad "a cycle" cycle.gapps:4:34 "the goal '(ach ping)' recurs in its own reduction" cycle.gapps
chain=$("$gapps" reduce cycle.gapps 2>&1 | grep "note: while reducing" | sed 's/.*while reducing //' | tr '\n' ' ')
[ "$chain" = "'(ach pong)' '(ach ping)' " ] && pass=$((pass + 1)) || problem "a cycle: chain of goals is '$chain'"
w cycle_var.gapps "$D
(defgoalr (ach (loop ?x)) (or (do a 1) (ach (loop ?y))))
(top-goal (ach (loop here)))"
bad "a cycle up to renaming" cycle_var.gapps:3:40 "recurs in its own reduction" cycle_var.gapps
w rexrec.gapps "$D
(defrex (f ?n) (+ 1 (f (s ?n))))
(top-goal (do a (f z)))"
bad "a defrex without end" rexrec.gapps:3:21 "defrex expansion deeper than 256 calls" rexrec.gapps

# ---- exponential growth past --max-pairs ------------------------------------
# (ach (many n)) has 2^n pairs: 2^30 if nothing stopped it.
w blow.gapps "$D
(defgoalr (ach two) (or (if (< x 0) (do a x)) (if (> x 0) (do s \"pos\"))))
(defgoalr (ach (many z)) (ach two))
(defgoalr (ach (many (s ?n))) (and (ach (many ?n)) (ach (many ?n))))
(top-goal (ach (many $(rep '(s ' 30)z$(rep ')' 30))))"
bounded "2^30 pairs, --max-pairs 1000" 2 60 blow.gapps:5:31 "grows past 1000 pairs (--max-pairs)" blow.gapps --max-pairs 1000
bounded "2^30 pairs, default --max-pairs" 20 600 blow.gapps:5:31 "grows past 1000000 pairs (--max-pairs)" blow.gapps
w blow_or.gapps "$D
(defgoalr (ach w1) (or $(for i in $(seq 1100); do printf '(if (< x %d) (do a %d)) ' $((i % 100)) "$i"; done)))
(defgoalr (ach w2) (or $(for i in $(seq 1100); do printf '(if (> x %d) (do s \"v%d\")) ' $((i % 100)) "$i"; done)))
(top-goal (and (ach w1) (ach w2)))"
# the flat program (--no-factor); factored, its sides set different fields and it is 2,200 pairs
bounded "a 1100 x 1100 cross product" 20 600 blow_or.gapps:5:11 "grows past 1000000 pairs" blow_or.gapps --no-factor

# ---- garbage, devices, directories, missing files ---------------------------
head -c 1000000 "$gapps" > garbage.gapps  # (a sanitizer build is past the 64 MiB input limit)
bad "binary garbage (an ELF file)" garbage.gapps:1:1 "unexpected byte 0x7f" garbage.gapps
printf '\0\0\0\0(top-goal\0)' > nul.gapps
bad "NUL bytes" nul.gapps:1:1 "unexpected byte 0x00" nul.gapps
printf '\xef\xbb\xbf(top-goal (do 0 1))\n' > bom.gapps
bad "a byte order mark" bom.gapps:1:1 "unexpected byte 0xef" bom.gapps
: > empty.gapps
bad "an empty file" empty.gapps:1:1 "the program has no 'top-goal'" empty.gapps
bad "/dev/null" /dev/null:1:1 "the program has no 'top-goal'" /dev/null
bad "/dev/zero (endless)" gapps "'/dev/zero' is larger than 64 MiB" /dev/zero
mkdir adir
bad "a directory" gapps "'adir' is a directory" adir
bad "a missing file" gapps "cannot open 'missing.gapps': No such file or directory" missing.gapps
if [ "$(id -u)" -ne 0 ]; then
  w unreadable.gapps "$D"
  chmod 000 unreadable.gapps
  bad "an unreadable file" gapps "cannot open 'unreadable.gapps'" unreadable.gapps
fi
w inc_dir.gapps '(include "adir")'
bad "include of a directory" inc_dir.gapps:1:10 "'adir' is a directory" inc_dir.gapps
w inc_missing.gapps '(include "nope.gapps")'
bad "include of a missing file" inc_missing.gapps:1:10 "cannot open 'nope.gapps'" inc_missing.gapps
w inc_self.gapps '(include "inc_self.gapps")'
bad "include of itself" inc_self.gapps:1:10 "include cycle" inc_self.gapps
w inc_zero.gapps '(include "/dev/zero")'
bad "include of /dev/zero" inc_zero.gapps:1:10 "larger than 64 MiB" inc_zero.gapps
w inc_bad.gapps '(include 42)'
bad "include of a number" inc_bad.gapps:1:1 "'include' takes one string" inc_bad.gapps

# ---- the other commands fail the same way, and write nothing -----------------
bad_cmd eval "eval: a type error" ty_add.gapps:3:20 "must be an integer" ty_add.gapps
bad_cmd eval "eval: a missing file" gapps "cannot open" missing.gapps
bad_cmd emit "emit: a truncated file" unclosed.gapps:3:1 "unterminated list" unclosed.gapps -o "$tmp/emit-out"
bad_cmd emit "emit: 2^30 pairs" blow.gapps:5:31 "--max-pairs" blow.gapps --max-pairs 1000 -o "$tmp/emit-out"
[ ! -e "$tmp/emit-out" ] && pass=$((pass + 1)) || problem "emit wrote $tmp/emit-out after an error"

echo "bad_inputs: $pass passed, $fail failed"
[ $fail -eq 0 ]
