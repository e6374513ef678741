#!/usr/bin/env bash
# Golden tests: `gapps reduce` on every example in rules/ against its reduced
# program (tests/golden/rules/NAME.out), and on every bad program in
# tests/golden/errors/ against its diagnostics and exit code (NAME.err).
# Files named *_strict* are compiled with --strict.
# GAPPS_UPDATE_GOLDEN=1 rewrites the golden files instead of comparing.
# Usage: tests/golden/run.sh PATH/TO/gapps
set -u
gapps=$(realpath "$1")
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"   # paths in the output are relative to the repository root
fail=0; pass=0
check() {  # name golden-file actual-text
  local golden=$2 actual=$3
  if [ "${GAPPS_UPDATE_GOLDEN:-0}" = 1 ]; then
    printf '%s' "$actual" > "$golden"; return
  fi
  if [ ! -f "$golden" ]; then
    echo "FAIL $1: no golden file $golden (run with GAPPS_UPDATE_GOLDEN=1)"; fail=$((fail+1)); return
  fi
  if diff -u "$golden" <(printf '%s' "$actual") > /tmp/gapps-golden-diff.$$; then
    pass=$((pass+1))
  else
    echo "FAIL $1"; head -40 /tmp/gapps-golden-diff.$$; fail=$((fail+1))
  fi
  rm -f /tmp/gapps-golden-diff.$$
}
for f in rules/*.gapps; do
  name=$(basename "$f" .gapps)
  out=$("$gapps" reduce "$f" 2>&1; echo "exit $?")
  check "rules/$name" "tests/golden/rules/$name.out" "$out"$'\n'
done
for f in tests/golden/errors/*.gapps; do
  name=$(basename "$f" .gapps)
  flags=""
  case "$name" in *_strict*) flags="--strict" ;; esac
  out=$("$gapps" reduce $flags "$f" 2>&1 >/dev/null; echo "exit $?")
  check "errors/$name" "tests/golden/errors/$name.err" "$out"$'\n'
done
echo "golden: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
