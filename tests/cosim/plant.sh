#!/usr/bin/env bash
# Closed-loop co-simulation (issue 15): `gapps cosim FILE --plant PLANT.cpp`.
#   1. the demo robot (rules/diff_drive.gapps in sim/plants/diff_drive_room.cpp)
#      reaches the target from every shipped start pose without a bump, with no
#      mismatch between the circuit and the evaluator; the CSV has a row per
#      step and the SVG draws the room, the box, the target and the paths;
#   2. the same program with its wheel signs swapped (made here with sed) does
#      not reach the goal: exit 1, every start "goal NOT reached";
#   3. the second example: rules/velocity_merge.gapps in sim/plants/velocity_field.cpp;
#   4. a plant that throws, one that gives a sensor value outside its input's
#      type and one that leaves an input out: exit 1, an error that names the
#      step, and no CSV or SVG written;
#   5. the model cache keys on the plant: a changed plant source is rebuilt;
#   6. usage: --svg without --plant, --plant with --interface uart (exit 2).
# Usage: tests/cosim/plant.sh GAPPS CACHE_DIR. Runtime: about half a minute.
source "$(dirname "$0")/lib.sh"
gapps=$1
cache=${2:-}
need verilator
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cacheopt=()
[ -n "$cache" ] && cacheopt=(--cache-dir "$cache")
dd="$root/rules/diff_drive.gapps"
room="$root/sim/plants/diff_drive_room.cpp"

loop() {  # LABEL EXPECTED_RC ARGS...
  local label=$1 want=$2
  shift 2
  local rc=0
  "$gapps" cosim "$@" "${cacheopt[@]}" >"$tmp/$label.log" 2>"$tmp/$label.err" || rc=$?
  if [ "$rc" != "$want" ]; then
    fail "$label: exit $rc, expected $want"
    tail -12 "$tmp/$label.log" "$tmp/$label.err" >&2
  fi
}

# 1. the demo robot
loop demo 0 "$dd" --plant "$room" --trace "$tmp/demo.csv" --svg "$tmp/demo.svg"
starts=$(grep -c "^  start [0-9]* (.*): goal reached at step [0-9]*" "$tmp/demo.log" || true)
[ "$starts" -ge 3 ] || fail "demo: $starts start poses reached the target, expected every one (3 or more)"
grep -q "NOT reached" "$tmp/demo.log" && fail "demo: a start pose did not reach the target"
grep -qE "^closed loop diff_drive with plant 'diff_drive_room' .*: $starts of $starts start poses reached the goal; [0-9]+ steps, 0 mismatches" \
  "$tmp/demo.log" || fail "demo: no summary line with 0 mismatches"
steps=$(sed -n 's/.*reached the goal; \([0-9]*\) steps.*/\1/p' "$tmp/demo.log")
rows=$(($(wc -l <"$tmp/demo.csv") - 1))
[ "$rows" = $((steps + starts)) ] || fail "demo: the CSV has $rows rows, expected $steps steps + $starts start rows"
head -1 "$tmp/demo.csv" | grep -q "^start,step,pose_x,pose_y,pose_heading,pair,bumper-left," || fail "demo: CSV header"
for want in "<svg" "fill=\"#888\"" "target" "stroke-dasharray" "active pair"; do
  grep -q "$want" "$tmp/demo.svg" || fail "demo: the SVG lacks '$want'"
done
[ "$(grep -c '<line' "$tmp/demo.svg")" -gt "$steps" ] || fail "demo: the SVG draws fewer segments than steps"

# 2. wheel signs swapped: the goal must not hold (quickly: 400 steps a start)
sed -e 's/(do left-wheel l)/(do left-wheel (- l))/' -e 's/(do right-wheel r)/(do right-wheel (- r))/' "$dd" >"$tmp/swapped.gapps"
grep -q "(do left-wheel (- l))" "$tmp/swapped.gapps" || fail "the swapped fixture was not made"
loop swapped 1 "$tmp/swapped.gapps" --plant "$room" --steps 400
grep -q "goal reached" "$tmp/swapped.log" && fail "swapped: a start pose reached the target with the wheels reversed"
grep -q "of .* start poses reached the goal; .* 0 mismatches" "$tmp/swapped.log" || fail "swapped: no summary line"

# 3. the second example
loop velocity 0 "$root/rules/velocity_merge.gapps" --plant "$root/sim/plants/velocity_field.cpp"
grep -q "NOT reached" "$tmp/velocity.log" && fail "velocity_merge: a start pose did not reach the destination"

# 4. faulty plants: an error naming the step, nothing written
for fault in 1:throws:"the plant's step() threw: the wheels fell off" \
             2:range:"gave input 'range-front' the value 5000, outside its type (uint 12)" \
             3:missing:"gave no value for input 'target-dist'"; do
  n=${fault%%:*}; rest=${fault#*:}; label=${rest%%:*}; msg=${rest#*:}
  { echo "#define FAULT $n"; cat "$here/plants/faulty.cpp"; } >"$tmp/faulty$n.cpp"
  loop "fault-$label" 1 "$dd" --plant "$tmp/faulty$n.cpp" --trace "$tmp/f$n.csv" --svg "$tmp/f$n.svg"
  grep -qF "step 5" "$tmp/fault-$label.err" && grep -qF "$msg" "$tmp/fault-$label.err" && grep -q "nothing written" "$tmp/fault-$label.err" \
    || { fail "fault $label: the error does not name the step and the fault"; cat "$tmp/fault-$label.err" >&2; }
  [ -e "$tmp/f$n.csv" ] || [ -e "$tmp/f$n.svg" ] && fail "fault $label: a CSV or SVG was written"
done

# 5. a changed plant is a new model (a change no earlier run made: the cache
# outlives this test)
{ cat "$room"; echo "// changed $(date +%s%N) $$"; } >"$tmp/room2.cpp"
loop rebuilt 0 "$dd" --plant "$tmp/room2.cpp" --start 0
grep -q "building the Verilator model" "$tmp/rebuilt.err" || fail "a changed plant did not rebuild the model"
grep -q "0 mismatches" "$tmp/rebuilt.log" || fail "rebuilt: no clean run"

# 6. usage
rc=0; "$gapps" cosim "$dd" --svg "$tmp/x.svg" >/dev/null 2>&1 || rc=$?
[ "$rc" = 2 ] || fail "--svg without --plant: exit $rc, expected 2"
rc=0; "$gapps" cosim "$dd" --plant "$room" --interface uart >/dev/null 2>&1 || rc=$?
[ "$rc" = 2 ] || fail "--plant with --interface uart: exit $rc, expected 2"
rc=0; "$gapps" cosim "$dd" --plant "$tmp/none.cpp" >/dev/null 2>&1 || rc=$?
[ "$rc" = 2 ] || fail "a missing plant file: exit $rc, expected 2"
finish
