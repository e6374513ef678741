#!/usr/bin/env bash
# Independent conjunctions, factored against flat and against their goals
# compiled alone (bench/factor_bench.py says what is measured).
# Usage: bench/factor.bench.sh BUILD_DIR OUT.md
set -euo pipefail
exec python3 "$(dirname "$0")/factor_bench.py" "$1" "$2"
