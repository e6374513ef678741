cmake_minimum_required(VERSION 3.18)
project(gapps CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON)  # __int128 for exact Rex values
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Werror)

option(GAPPS_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(GAPPS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# The libFuzzer target fuzz/fuzz_compile.cpp (clang only: CC=clang CXX=clang++);
# everything is instrumented for coverage and built with ASan and UBSan.
option(GAPPS_FUZZ "build the libFuzzer target fuzz_compile (needs clang)" OFF)
if(GAPPS_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
# Abseil's flat hash maps: the reduction's caches and memo hold millions of entries;
# std::unordered_map's node per entry was a malloc each and a cache miss per lookup.
find_package(absl REQUIRED)

# The compiler as a library: the driver, the tests and the co-simulation harness link it.
file(GLOB GAPPS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/compiler/*.cpp)
add_library(gapps_core STATIC ${GAPPS_CORE_SOURCES})
target_include_directories(gapps_core PUBLIC ${CMAKE_SOURCE_DIR}/compiler)
target_link_libraries(gapps_core PUBLIC fmt::fmt nlohmann_json::nlohmann_json absl::flat_hash_map absl::flat_hash_set absl::hash absl::inlined_vector)
# Z3 (Debian libz3-dev) decides `gapps check` and `-O`; only smt/check/optimize use its headers.
find_library(Z3_LIB z3 REQUIRED)
find_path(Z3_INCLUDE_DIR z3++.h REQUIRED)
target_include_directories(gapps_core PRIVATE ${Z3_INCLUDE_DIR})
target_link_libraries(gapps_core PRIVATE ${Z3_LIB})

# Co-simulation (sim/): vectors, model sources and test benches for the driver and the tests;
# and the harness, a shared library that every Verilator model `gapps cosim` builds links, so
# that a model always runs this build's evaluator and a change to it rebuilds no model.
file(GLOB GAPPS_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/sim/*.cpp)
# The harnesses that models link (vectors, closed loop, serial interface) go into the shared library.
set(GAPPS_HARNESS_SOURCES ${CMAKE_SOURCE_DIR}/sim/harness.cpp ${CMAKE_SOURCE_DIR}/sim/plant_harness.cpp
  ${CMAKE_SOURCE_DIR}/sim/uart_harness.cpp)
list(REMOVE_ITEM GAPPS_SIM_SOURCES ${GAPPS_HARNESS_SOURCES})
add_library(gapps_sim STATIC ${GAPPS_SIM_SOURCES})
target_include_directories(gapps_sim PUBLIC ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(gapps_sim PUBLIC gapps_core)
set_target_properties(gapps_core gapps_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(gapps_harness SHARED ${GAPPS_HARNESS_SOURCES})
target_link_libraries(gapps_harness PRIVATE gapps_sim gapps_core CLI11::CLI11)

file(GLOB GAPPS_DRIVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/compiler/driver/*.cpp)
add_executable(gapps ${GAPPS_DRIVER_SOURCES})
target_link_libraries(gapps PRIVATE gapps_core CLI11::CLI11)
target_compile_definitions(gapps PRIVATE GAPPS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# What `gapps cosim` links a model with (compiler/driver/cosim_model.cpp): this build's harness.
target_link_libraries(gapps PRIVATE gapps_sim)
add_dependencies(gapps gapps_harness)
set(GAPPS_SIM_SANITIZE "")
if(GAPPS_SANITIZE OR GAPPS_FUZZ)
  set(GAPPS_SIM_SANITIZE "-fsanitize=address,undefined")
endif()
target_compile_definitions(gapps PRIVATE GAPPS_HARNESS_LIB="$<TARGET_FILE:gapps_harness>"
  GAPPS_SIM_LINK_EXTRA="${GAPPS_SIM_SANITIZE}" GAPPS_SIM_CXX="${CMAKE_CXX_COMPILER}")

# The program generator (tests/gen): the property test, `gapps-gen` and the reduction benchmark.
add_library(gapps_gen STATIC ${CMAKE_SOURCE_DIR}/tests/gen/gen.cpp)
target_include_directories(gapps_gen PUBLIC ${CMAKE_SOURCE_DIR}/tests/gen)
add_executable(gapps-gen ${CMAKE_SOURCE_DIR}/tests/gen/gapps_gen_main.cpp)
target_link_libraries(gapps-gen PRIVATE gapps_gen gapps_core CLI11::CLI11)
add_executable(gapps_reduce_bench ${CMAKE_SOURCE_DIR}/bench/reduce_bench.cpp ${CMAKE_SOURCE_DIR}/compiler/driver/jemalloc_conf.cpp)
target_link_libraries(gapps_reduce_bench PRIVATE gapps_core)
# jemalloc (Debian libjemalloc-dev) for the tool and the benchmark, with transparent
# huge pages (compiler/driver/jemalloc_conf.cpp says why). Not in the sanitizer
# builds, whose runtimes bring their own allocator.
if(NOT GAPPS_SANITIZE AND NOT GAPPS_FUZZ)
  find_library(JEMALLOC_LIB jemalloc REQUIRED)
  target_link_libraries(gapps PRIVATE ${JEMALLOC_LIB})
  target_link_libraries(gapps_reduce_bench PRIVATE ${JEMALLOC_LIB})
endif()

enable_testing()
file(GLOB GAPPS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/unit/*.cpp)
add_executable(gapps_tests ${GAPPS_TEST_SOURCES})
target_link_libraries(gapps_tests PRIVATE gapps_core GTest::gtest GTest::gtest_main)
target_link_libraries(gapps_tests PRIVATE gapps_gen)
target_link_libraries(gapps_tests PRIVATE gapps_sim)
target_compile_definitions(gapps_tests PRIVATE GAPPS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(gapps_tests DISCOVERY_TIMEOUT 60)

add_test(NAME hdl_selectors COMMAND ${CMAKE_SOURCE_DIR}/tests/hdl/check_selectors.sh)
add_test(NAME golden COMMAND ${CMAKE_SOURCE_DIR}/tests/golden/run.sh $<TARGET_FILE:gapps>)
add_test(NAME cli COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/run.sh $<TARGET_FILE:gapps>)
add_test(NAME check_cli COMMAND ${CMAKE_SOURCE_DIR}/tests/check/run.sh $<TARGET_FILE:gapps>)
# Co-simulation (tests/cosim): Verilator against the evaluator, Icarus test benches. Built
# models are cached in the build directory, so a second run skips the Verilator builds.
foreach(t rules corrupt random)
  add_test(NAME cosim_${t} COMMAND ${CMAKE_SOURCE_DIR}/tests/cosim/${t}.sh $<TARGET_FILE:gapps>
    ${CMAKE_BINARY_DIR}/cosim-cache $<TARGET_FILE:gapps-gen>)
endforeach()
add_test(NAME cosim_testbench COMMAND ${CMAKE_SOURCE_DIR}/tests/cosim/testbench.sh $<TARGET_FILE:gapps>)
set_tests_properties(cosim_rules cosim_corrupt cosim_random cosim_testbench PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1800)
# Issue 15: the serial register interface driven bit by bit, and the closed loop with plants (sim/plants).
foreach(t uart plant)
  add_test(NAME cosim_${t} COMMAND ${CMAKE_SOURCE_DIR}/tests/cosim/${t}.sh $<TARGET_FILE:gapps> ${CMAKE_BINARY_DIR}/cosim-cache)
  set_tests_properties(cosim_${t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endforeach()
# The Verilog backend: golden output of two examples; lint (3 tools x 2 selectors) of every example and generated programs.
add_test(NAME verilog_golden COMMAND ${CMAKE_SOURCE_DIR}/tests/verilog/golden.sh $<TARGET_FILE:gapps>)
add_test(NAME verilog_lint COMMAND ${CMAKE_SOURCE_DIR}/tests/verilog/lint.sh $<TARGET_FILE:gapps> $<TARGET_FILE:gapps-gen>)
# Synthesis and formal equivalence with yosys/nextpnr (tests/synth): about a minute each.
foreach(t synth equiv)
  add_test(NAME synth_${t} COMMAND ${CMAKE_SOURCE_DIR}/tests/synth/${t}.sh $<TARGET_FILE:gapps>)
  set_tests_properties(synth_${t} PROPERTIES TIMEOUT 600)
endforeach()
# Issue 15: the serial top of the demo robot placed and routed on the board, with its bitstream.
add_test(NAME synth_uart COMMAND ${CMAKE_SOURCE_DIR}/tests/synth/uart.sh $<TARGET_FILE:gapps>)
set_tests_properties(synth_uart PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# `make demo` end to end (scripts/demo.sh), into a temporary directory.
add_test(NAME demo COMMAND ${CMAKE_SOURCE_DIR}/tests/demo/run.sh $<TARGET_FILE:gapps>)
set_tests_properties(demo PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
if(GAPPS_FUZZ)
  add_executable(fuzz_compile ${CMAKE_SOURCE_DIR}/fuzz/fuzz_compile.cpp)
  target_link_libraries(fuzz_compile PRIVATE gapps_core)
  target_link_options(fuzz_compile PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_compile PRIVATE GAPPS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
