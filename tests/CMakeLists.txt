# The test suite (`make test`; BUILD_TESTING): unit tests with GoogleTest, then the
# end-to-end scripts. A script whose tool (Verilator, Icarus, yosys, nextpnr) is
# missing exits 77 and says which (`need`, tests/lib/tools.sh): every test that
# needs a tool has SKIP_RETURN_CODE 77, so ctest reports it skipped.
find_package(GTest REQUIRED)
add_executable(gapps_tests
  unit/reduce_test.cpp unit/goal_test.cpp unit/rex_test.cpp unit/diagnostics_test.cpp unit/property_test.cpp
  unit/eval_fast_test.cpp unit/check_test.cpp unit/check_tree_test.cpp unit/verilog_test.cpp unit/sim_test.cpp
  unit/synth_test.cpp unit/output_test.cpp unit/fuzz_regressions_test.cpp unit/uart_test.cpp unit/run_test.cpp
  unit/factor_test.cpp unit/selector_test.cpp unit/actionable_test.cpp unit/state_test.cpp)
gapps_target_warnings(gapps_tests)
target_link_libraries(gapps_tests PRIVATE gapps_pipeline gapps_analysis gapps_verilog gapps_eda gapps_sim gapps_gen
  nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(gapps_tests PRIVATE GAPPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(gapps_tests DISCOVERY_TIMEOUT 60)

set(T ${CMAKE_CURRENT_SOURCE_DIR})
set(GAPPS $<TARGET_FILE:gapps>)
set(CACHE_DIR ${PROJECT_BINARY_DIR}/cosim-cache)
add_test(NAME hdl_selectors COMMAND ${T}/hdl/check_selectors.sh)
set_tests_properties(hdl_selectors PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME golden COMMAND ${T}/golden/run.sh ${GAPPS})
add_test(NAME cli COMMAND ${T}/cli/run.sh ${GAPPS})
add_test(NAME check_cli COMMAND ${T}/check/run.sh ${GAPPS})
# Co-simulation (tests/cosim): Verilator against the evaluator, Icarus test benches. Built
# models are cached in the build directory, so a second run skips the Verilator builds.
foreach(t rules corrupt random factor)
  add_test(NAME cosim_${t} COMMAND ${T}/cosim/${t}.sh ${GAPPS} ${CACHE_DIR} $<TARGET_FILE:gapps-gen>)
endforeach()
add_test(NAME cosim_testbench COMMAND ${T}/cosim/testbench.sh ${GAPPS})
set_tests_properties(cosim_rules cosim_corrupt cosim_random cosim_factor cosim_testbench PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1800)
# The serial register interface driven bit by bit, and the closed loop with plants (sim/plants).
foreach(t uart plant)
  add_test(NAME cosim_${t} COMMAND ${T}/cosim/${t}.sh ${GAPPS} ${CACHE_DIR})
  set_tests_properties(cosim_${t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endforeach()
# The Verilog backend: golden output of two examples; lint (3 tools x 2 selectors) of every example and generated programs.
add_test(NAME verilog_golden COMMAND ${T}/verilog/golden.sh ${GAPPS})
# Names a user may choose that are Verilog keywords or look like the compiler's own wires.
add_test(NAME verilog_names COMMAND ${T}/verilog/names.sh ${GAPPS} ${CACHE_DIR})
set_tests_properties(verilog_names PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME verilog_lint COMMAND ${T}/verilog/lint.sh ${GAPPS} $<TARGET_FILE:gapps-gen>)
set_tests_properties(verilog_lint PROPERTIES SKIP_RETURN_CODE 77)
# Synthesis and formal equivalence with yosys/nextpnr (tests/synth): about a minute each.
foreach(t synth equiv)
  add_test(NAME synth_${t} COMMAND ${T}/synth/${t}.sh ${GAPPS})
  set_tests_properties(synth_${t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()
# The serial top of the demo robot placed and routed on the board, with its bitstream.
add_test(NAME synth_uart COMMAND ${T}/synth/uart.sh ${GAPPS})
set_tests_properties(synth_uart PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# `make demo` end to end (scripts/demo.sh), into a temporary directory.
add_test(NAME demo COMMAND ${T}/demo/run.sh ${GAPPS})
set_tests_properties(demo PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
# The installed tool on its own (tests/install/run.sh): the build installed to a
# temporary prefix, then `P/bin/gapps cosim` under strace, touching neither tree.
# A full Release build of gapps: the slowest test, skipped by the ASan run (Makefile).
add_test(NAME install COMMAND ${T}/install/run.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(install PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1800)
