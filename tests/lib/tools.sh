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
