# gapps: a thin wrapper over CMake. `make demo` and `make test` install the
# Debian packages that are missing first (scripts/install-deps.sh, idempotent).
JOBS ?= $(shell nproc)
BUILD ?= build
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 300

.PHONY: all deps build demo test test-asan test-fuzz fuzz bench clean

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/Makefile: CMakeLists.txt
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DGAPPS_WERROR=ON >/dev/null

build: deps $(BUILD)/Makefile
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	@bash scripts/demo.sh $(BUILD)/gapps

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	$(MAKE) test-asan
	$(MAKE) test-fuzz

# The suite again under AddressSanitizer and UndefinedBehaviorSanitizer: every
# test of the compiler's own code. The tests whose work is Verilator, yosys,
# nextpnr or Icarus building and running circuits (ASAN_SKIP) run once, in the
# Release suite above: under ASan they would only re-check those tools, at
# several times the cost. `install` is a Release build and install of the tool
# (tests/install/run.sh): nothing of it runs under the sanitizers.
ASAN_SKIP ?= cosim_|synth_|verilog_lint|verilog_names|VerilogSim|hdl_selectors|^demo$$|^install$$
test-asan: deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DGAPPS_SANITIZE=ON -DGAPPS_WERROR=ON >/dev/null
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j $(JOBS) -E '$(ASAN_SKIP)'

# libFuzzer over compileText (clang, ASan+UBSan): `make fuzz FUZZ_SECONDS=N` keeps its
# corpus in $(FUZZ_BUILD)/corpus; `make test-fuzz` runs 60 s from the seeds only.
$(FUZZ_BUILD)/Makefile: CMakeLists.txt
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGAPPS_FUZZ=ON -DGAPPS_WERROR=ON >/dev/null

fuzz: deps $(FUZZ_BUILD)/Makefile
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_compile
	bash tests/fuzz/run.sh $(FUZZ_BUILD)/fuzz_compile $(FUZZ_SECONDS) $(FUZZ_BUILD)/corpus

test-fuzz: deps $(FUZZ_BUILD)/Makefile
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_compile
	bash tests/fuzz/run.sh $(FUZZ_BUILD)/fuzz_compile 60

bench: build
	@bash bench/run.sh $(BUILD)

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)
