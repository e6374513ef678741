#!/usr/bin/env bash
# golden.sh: the emitted Verilog and manifest of two small examples, byte for byte.
#   rules/navigation.gapps      --selector log     (strings, defrex dispatch, signed angles)
#   rules/velocity_merge.gapps  --selector linear  (defmerge, shr, clamps)
# Each is emitted twice (the output must be byte-identical) and compared with
# tests/verilog/golden/<stem>.<selector>.{v,json}. The sources are given as paths
# relative to the repository, as the header comments record them.
# Usage: tests/verilog/golden.sh GAPPS
# Env:   GAPPS_UPDATE_GOLDEN=1 rewrites the golden files instead of comparing.
# Exit:  0 all match, 1 a difference, 2 bad usage.
set -u
GAPPS=${1:-}
[ -x "$GAPPS" ] || { echo "usage: $0 GAPPS"; exit 2; }
GAPPS=$(cd "$(dirname "$GAPPS")" && pwd)/$(basename "$GAPPS")
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
GOLD=$HERE/golden
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
FAILS=0
cd "$ROOT" || exit 2

for case in navigation:log velocity_merge:linear; do
  stem=${case%:*} sel=${case#*:}
  for run in a b; do
    "$GAPPS" emit "rules/$stem.gapps" --selector "$sel" -o "$TMP/$run" >/dev/null \
      || { echo "FAIL: emit rules/$stem.gapps --selector $sel"; FAILS=$((FAILS + 1)); continue 2; }
  done
  for ext in v json; do
    out="$TMP/a/$stem.$ext" gold="$GOLD/$stem.$sel.$ext"
    cmp -s "$out" "$TMP/b/$stem.$ext" || { echo "FAIL: $stem.$ext differs between two runs"; FAILS=$((FAILS + 1)); }
    if [ "${GAPPS_UPDATE_GOLDEN:-0}" = 1 ]; then
      mkdir -p "$GOLD" && cp "$out" "$gold" && echo "updated $gold"
    elif ! diff -u "$gold" "$out" >"$TMP/diff" 2>&1; then
      echo "FAIL: $stem --selector $sel: $ext differs from $gold (GAPPS_UPDATE_GOLDEN=1 to accept)"
      head -40 "$TMP/diff"
      FAILS=$((FAILS + 1))
    fi
  done
done

if [ $FAILS -ne 0 ]; then echo "golden: $FAILS failure(s)"; exit 1; fi
echo "golden: all match"
