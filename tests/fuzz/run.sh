#!/usr/bin/env bash
# Runs the libFuzzer target fuzz_compile (fuzz/fuzz_compile.cpp) for a while:
# first every saved regression (tests/fuzz/regressions/*) once, then fuzzing
# from the seeds (fuzz/corpus/, rules/, the regressions, tests/golden/errors/)
# for SECONDS.
# Fails (exit 1) on a crash, a sanitizer report (ASan, UBSan, a leak), an input
# that runs past 10 s (-timeout), or one that needs more than 2 GB (-rss_limit_mb).
# A failing input is saved under ARTIFACTS (printed); copy it into
# tests/fuzz/regressions/ with a name saying what it found, fix the bug, and the
# unit test FuzzRegressions.* (and this script) replays it from then on.
# Usage: tests/fuzz/run.sh FUZZ_BINARY SECONDS [CORPUS_DIR]
#   CORPUS_DIR: kept between runs (`make fuzz`); default: a fresh temporary one.
set -u
if [ $# -lt 2 ] || [ ! -x "$1" ]; then
  echo "usage: tests/fuzz/run.sh FUZZ_BINARY SECONDS [CORPUS_DIR]" >&2
  exit 2
fi
fuzzer=$(realpath "$1")
seconds=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
artifacts=$(dirname "$fuzzer")/fuzz-artifacts
mkdir -p "$artifacts"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
corpus=${3:-$tmp/corpus}
mkdir -p "$corpus"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# 1. The regressions, each once.
regs=("$root"/tests/fuzz/regressions/*)
if [ -e "${regs[0]}" ]; then
  if ! "$fuzzer" -timeout=10 -rss_limit_mb=2048 "${regs[@]}" </dev/null >"$tmp/replay.log" 2>&1; then
    tail -40 "$tmp/replay.log"
    echo "fuzz: FAIL: a saved regression in tests/fuzz/regressions/ fails again"
    exit 1
  fi
  echo "fuzz: ${#regs[@]} regressions replayed"
fi

# 2. Fuzzing. stdin is /dev/null: nothing may wait on a terminal.
seeds=("$root/fuzz/corpus" "$root/rules" "$root/tests/fuzz/regressions")
[ -d "$root/tests/golden/errors" ] && seeds+=("$root/tests/golden/errors")
# The wall-clock guard is generous: libFuzzer itself stops at -max_total_time.
timeout --signal=KILL $((seconds + 120)) "$fuzzer" \
  -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
  -dict="$root/fuzz/gapps.dict" -artifact_prefix="$artifacts/" -print_final_stats=1 \
  "$corpus" "${seeds[@]}" </dev/null >"$tmp/fuzz.log" 2>&1
rc=$?
runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$tmp/fuzz.log" | grep -o '[0-9]*$')
if [ $rc -ne 0 ]; then
  grep -v -E '^#[0-9]+\s+(NEW|REDUCE|pulse)' "$tmp/fuzz.log" | tail -60
  echo "fuzz: FAIL (exit $rc) after ${runs:-?} runs; the input is in $artifacts/:"
  ls -t "$artifacts" | head -3 | sed "s|^|  $artifacts/|"
  exit 1
fi
echo "fuzz: ok, ${runs:-?} inputs in ${seconds} s, corpus $(ls "$corpus" | wc -l) files"
