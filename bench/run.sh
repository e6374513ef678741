#!/usr/bin/env bash
# `make bench`: runs every bench/*.bench.sh in name order; each writes one
# section to bench/results/<name>.md, and the sections are joined into
# bench/results.md. Usage: bench/run.sh BUILD_DIR
set -euo pipefail
build=${1:-build}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$here/results"
# JOIN_ONLY=1: only join the sections already in bench/results/ (after running
# one benchmark by hand: bash bench/NAME.bench.sh BUILD bench/results/NAME.md).
for b in "$here"/*.bench.sh; do
  [ -e "$b" ] || continue
  [ "${JOIN_ONLY:-0}" = 1 ] && break
  name=$(basename "$b" .bench.sh)
  echo "bench: $name" >&2
  bash "$b" "$build" "$here/results/$name.md"
done
{
  echo "# gapps benchmark results"
  echo
  echo "Written by \`make bench\` on $(date -u +%Y-%m-%d) ($(nproc) cores; $(uname -m)). Timings are medians of repeated runs on a shared machine; ratios measured side by side, and instruction counts, are the figures to trust."
  for s in "$here"/results/*.md; do
    echo
    cat "$s"
  done
} > "$here/results.md"
echo "bench: wrote bench/results.md" >&2
