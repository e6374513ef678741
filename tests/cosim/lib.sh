# Shared helpers of the co-simulation tests (sourced). Each test is a script
# that ctest runs with the gapps binary and a model cache directory; it exits 0
# on success, 1 on a failure, 77 (ctest: skipped) when a simulator is missing
# (`need`, tests/lib/tools.sh).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/../lib/tools.sh"
root=$(cd "$here/../.." && pwd)
failures=0

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# expect_clean LOG N: every "X vectors, M mismatches" line of LOG says N vectors
# and 0 mismatches, and there are $3 such lines.
expect_clean() {
  local log=$1 n=$2 runs=$3
  local lines
  lines=$(grep -cE ": $n vectors, 0 mismatches$" "$log" || true)
  if [ "$lines" != "$runs" ]; then
    fail "$log: expected $runs runs of $n vectors with 0 mismatches, got:"
    grep -E "vectors, [0-9]+ mismatches|error" "$log" >&2 || tail -20 "$log" >&2
  fi
}

finish() {
  if [ "$failures" -ne 0 ]; then
    echo "$failures failure(s)" >&2
    exit 1
  fi
  echo "ok"
}
