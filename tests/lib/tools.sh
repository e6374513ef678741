# The one missing-tool policy of the test scripts (sourced): `need TOOL...` ends
# the script with exit 77, which tests/CMakeLists.txt declares as every such
# test's SKIP_RETURN_CODE, so ctest reports the test skipped, not failed or
# passed. Costs a `command -v` per tool.
need() {
  local t
  for t in "$@"; do
    if ! command -v "$t" >/dev/null 2>&1; then
      echo "SKIP: $t is not installed (scripts/install-deps.sh installs it)"
      exit 77
    fi
  done
}

# The examples that the Verilog, co-simulation and synthesis tests take:
# rules/*.gapps but the programs with state, which the backend refuses until
# the state-register backend exists (issue 21's circuit side; lift this with
# it). `circuit_rules ROOT` prints their paths, one a line.
circuit_rules() {
  local f
  for f in "$1"/rules/*.gapps; do
    grep -q '(declare-state' "$f" || echo "$f"
  done
}
