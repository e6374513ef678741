#!/usr/bin/env bash
# Every example in rules/ co-simulates with both selectors, 100,000 vectors
# each (the default count), with 0 mismatches. Then, on one example each:
#   - -O: the circuit without block_pushing's 13 dead pairs, against the
#     evaluator of the unoptimised program, has 0 mismatches;
#   - --vcd: the waveform file is written, with its header and the clock;
#   - the model cache: a run builds the model, a second identical run reuses it
#     (no build, the same cache entry, the same executable).
#   - the Verilator flags: -O3 --x-assign fast --x-initial fast --noassert, and
#     --trace only with --vcd;
#   - progress: a long run prints progress lines on stderr.
# Usage: tests/cosim/rules.sh GAPPS CACHE_DIR
source "$(dirname "$0")/lib.sh"
gapps=$1
cache=$2
need verilator
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Programs with state are left out until the state-register backend exists (circuit_rules, tests/lib/tools.sh).
for f in $(circuit_rules "$root"); do
  name=$(basename "$f" .gapps)
  rc=0
  "$gapps" cosim "$f" --selector both --vectors 100000 --cache-dir "$cache" --no-progress >"$tmp/$name.log" 2>&1 || rc=$?
  [ "$rc" = 0 ] || fail "$name: gapps cosim exited $rc"
  expect_clean "$tmp/$name.log" 100000 2
done

# -O on an example with dead pairs; a short run (one model build when not cached).
bp="$root/rules/block_pushing.gapps"
rc=0
"$gapps" cosim -O "$bp" --selector log --vectors 5000 --cache-dir "$cache" --no-progress >"$tmp/opt.log" 2>&1 || rc=$?
[ "$rc" = 0 ] || fail "block_pushing -O: gapps cosim exited $rc"
grep -q "^-O: 13 of 22 pairs dropped" "$tmp/opt.log" || fail "block_pushing -O: no '-O: 13 of 22 pairs dropped' line"
grep -qF "cosim block_pushing (log, -O): 5000 vectors" "$tmp/opt.log" || fail "block_pushing -O: the harness did not run the -O model"
expect_clean "$tmp/opt.log" 5000 1
rc=0
"$gapps" cosim -O "$bp" --verilog "$tmp/none.v" >/dev/null 2>&1 || rc=$?
[ "$rc" = 2 ] || fail "-O with --verilog: exit $rc, want 2 (usage)"

# --vcd and the cache, in a cache directory of their own: its model entries are
# removed first, so that the first run must build (Verilator's runtime objects
# stay, so the build is the model's alone after the first test run).
dd="$root/rules/diff_drive.gapps"
vcache="$cache/vcd-test"
mkdir -p "$vcache"
rm -rf "$vcache"/model-*
vcd_run() {
  rc=0
  "$gapps" cosim "$dd" --selector log --vectors 200 --vcd "$tmp/wave.vcd" --cache-dir "$vcache" --no-progress \
    >"$tmp/vcd$1.log" 2>"$tmp/vcd$1.err" || rc=$?
  [ "$rc" = 0 ] || { fail "--vcd run $1: gapps cosim exited $rc"; cat "$tmp/vcd$1.err" >&2; }
  expect_clean "$tmp/vcd$1.log" 200 1
  # A VCD file: non-empty, its header closed, the clock among the signals.
  if [ ! -s "$tmp/wave.vcd" ]; then
    fail "--vcd run $1: no waveform file, or an empty one"
  else
    grep -q '^\$enddefinitions \$end' "$tmp/wave.vcd" || fail "--vcd run $1: no \$enddefinitions in the waveform"
    grep -qE '^ *\$var wire +1 .* clk \$end' "$tmp/wave.vcd" || fail "--vcd run $1: no clk signal in the waveform"
  fi
}
vcd_run 1
grep -q "building the Verilator model of 'diff_drive'" "$tmp/vcd1.err" || fail "cache: the first run did not build the model"
entries1=$(cd "$vcache" && ls -d model-* 2>/dev/null | tr '\n' ' ')
stamp1=$(stat -c '%i %Y' "$vcache"/model-*/harness 2>/dev/null || true)
rm -f "$tmp/wave.vcd"
vcd_run 2
if grep -q "building" "$tmp/vcd2.err"; then
  fail "cache: the second identical run built the model again:"
  cat "$tmp/vcd2.err" >&2
fi
entries2=$(cd "$vcache" && ls -d model-* 2>/dev/null | tr '\n' ' ')
stamp2=$(stat -c '%i %Y' "$vcache"/model-*/harness 2>/dev/null || true)
[ -n "$entries1" ] && [ "$(echo "$entries1" | wc -w)" = 1 ] || fail "cache: expected one model entry, got '$entries1'"
[ "$entries1" = "$entries2" ] || fail "cache: the entries changed from '$entries1' to '$entries2'"
[ -n "$stamp1" ] && [ "$stamp1" = "$stamp2" ] || fail "cache: the model executable changed ('$stamp1' -> '$stamp2')"

# The Verilator flags: the speed flags always, --trace only when a waveform is
# asked for (the first line of a model's build.log is its Verilator command).
flags='-O3 --x-assign fast --x-initial fast --noassert'
head -1 "$vcache"/model-*/build.log | grep -q -- "$flags" || fail "flags: the --vcd model was not built with '$flags'"
head -1 "$vcache"/model-*/build.log | grep -q -- ' --trace' || fail "flags: the --vcd model was built without --trace"
before=$(cd "$vcache" && ls -d model-*)
rc=0
"$gapps" cosim "$dd" --selector log --vectors 200 --cache-dir "$vcache" --no-progress >"$tmp/notrace.log" 2>&1 || rc=$?
[ "$rc" = 0 ] || fail "flags: gapps cosim without --vcd exited $rc"
for m in $(cd "$vcache" && ls -d model-*); do
  [ "$m" = "$before" ] && continue
  head -1 "$vcache/$m/build.log" | grep -q -- "$flags" || fail "flags: the model without --vcd was not built with '$flags'"
  head -1 "$vcache/$m/build.log" | grep -q -- ' --trace' && fail "flags: the model without --vcd was built with --trace"
done
[ "$(cd "$vcache" && ls -d model-* | wc -l)" = 2 ] || fail "flags: a run without --vcd should have built a second model"

# Progress on a long run: a line every 2 s on stderr (one per line when stderr is
# not a terminal). 60 million vectors take about 12 s here (the model is cached
# by the loop above), and still more than 2 s on a machine several times faster.
rc=0
"$gapps" cosim "$dd" --selector log --vectors 60000000 --cache-dir "$cache" >"$tmp/long.log" 2>"$tmp/long.err" || rc=$?
[ "$rc" = 0 ] || { fail "long run: gapps cosim exited $rc"; tail -5 "$tmp/long.err" >&2; }
expect_clean "$tmp/long.log" 60000000 1
grep -qE '[0-9]+% \([0-9]+/60000000 vectors\), 0 mismatches, [0-9]+ vectors/s' "$tmp/long.err" \
  || { fail "long run: no progress line on stderr"; tail -5 "$tmp/long.err" >&2; }
finish
