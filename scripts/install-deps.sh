#!/usr/bin/env bash
# Installs the Debian packages gapps needs, and only those that are missing.
# Idempotent: a second run does nothing but check. Called by `make demo`, `make test`.
set -euo pipefail
pkgs=(
  build-essential cmake pkg-config      # the build
  libcli11-dev nlohmann-json3-dev libfmt-dev   # CLI parsing, JSON manifests, formatting
  libgtest-dev googletest               # unit tests
  libz3-dev                             # gapps check (SMT)
  libabsl-dev                           # flat hash maps in the reduction's hot paths
  libjemalloc-dev                       # the allocator of the gapps tool (huge pages)
  clang libclang-rt-14-dev              # libFuzzer and sanitizers
  verilator iverilog yosys              # co-simulation, lint, synthesis
  nextpnr-ice40 fpga-icestorm           # iCE40 place and route, bitstream
  python3                               # bench/selector report and plot, JSON checks in tests/synth
  valgrind                              # instruction counts in benchmarks
  strace                                # tests/install: the installed tool touches neither tree
)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
