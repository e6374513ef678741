# The compiler, one library per phase, in pipeline order (docs/architecture.md):
#
#   support   files, locations, diagnostics and near-miss suggestions, exact integers, atomic writes
#   ir        the data the phases hand on: compile-time terms, goals, the checked Module,
#             the expression DAG, the reduced Program, the reference evaluator
#   frontend  source text -> Module                     (support, ir)
#   reduce    Module -> Program: goal reduction, Rex lowering  (ir)
#   analysis  Program -> findings, -O: Z3 on the DAG    (ir; the only user of Z3)
#   verilog   Program -> Verilog and its manifest       (ir)
#   eda       yosys, nextpnr, icepack, Verilator runs: synthesis, equivalence, boards
#   pipeline  file + options -> Program -> circuit: the one path every command takes
#
# Each library names only what it includes and links; no directory globbing.
set(GAPPS_COMPILER_DIR ${CMAKE_CURRENT_SOURCE_DIR})
function(gapps_library name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${name} STATIC ${L_SOURCES})
  gapps_target_warnings(${name})
  target_include_directories(${name} PUBLIC ${GAPPS_COMPILER_DIR})
  if(L_PUBLIC)
    target_link_libraries(${name} PUBLIC ${L_PUBLIC})
  endif()
  if(L_PRIVATE)
    target_link_libraries(${name} PRIVATE ${L_PRIVATE})
  endif()
endfunction()

gapps_library(gapps_support
  SOURCES support/source.cpp support/int128.cpp support/output.cpp support/suggest.cpp
  PUBLIC fmt::fmt)
gapps_library(gapps_ir
  SOURCES ir/term.cpp ir/goal.cpp ir/module.cpp ir/names.cpp ir/ops.cpp ir/expr.cpp ir/program.cpp ir/flatten.cpp ir/eval.cpp
  PUBLIC gapps_support absl::flat_hash_map absl::flat_hash_set absl::hash absl::inlined_vector)
gapps_library(gapps_frontend
  SOURCES frontend/reader.cpp frontend/frontend.cpp frontend/declarations.cpp frontend/syntax.cpp frontend/state.cpp
  PUBLIC gapps_ir)
gapps_library(gapps_reduce
  SOURCES reduce/lower_rex.cpp reduce/rule_index.cpp reduce/conditions.cpp reduce/pairs.cpp reduce/reduce.cpp
          reduce/goals.cpp reduce/merge.cpp reduce/product.cpp reduce/goal_text.cpp reduce/finish.cpp
  PUBLIC gapps_ir)
gapps_library(gapps_analysis
  SOURCES analysis/smt.cpp analysis/outputs.cpp analysis/check.cpp analysis/reach.cpp analysis/equivalent.cpp analysis/optimize.cpp
  PUBLIC gapps_ir ${Z3_LIB})
target_include_directories(gapps_analysis PUBLIC ${Z3_INCLUDE_DIR})
gapps_library(gapps_verilog
  SOURCES verilog/verilog_names.cpp verilog/text.cpp verilog/lowering.cpp verilog/selector.cpp verilog/arrival.cpp
    verilog/module_writer.cpp verilog/manifest.cpp verilog/verilog.cpp verilog/uart.cpp
  PUBLIC gapps_ir
  PRIVATE nlohmann_json::nlohmann_json)
gapps_library(gapps_eda
  SOURCES eda/eda.cpp eda/board.cpp eda/synth.cpp eda/synth_wrapper.cpp eda/synth_report.cpp eda/longest_path.cpp eda/equiv.cpp
  PUBLIC gapps_support gapps_verilog
  PRIVATE nlohmann_json::nlohmann_json)
gapps_library(gapps_pipeline
  SOURCES pipeline/compile.cpp pipeline/pipeline.cpp
  PUBLIC gapps_frontend gapps_reduce gapps_analysis gapps_verilog)
