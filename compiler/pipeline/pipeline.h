// The one path from a .gapps file to a circuit, which every command, the
// co-simulation harness and the tests take:
//
//   compileProgram   read, check, reduce (compile.h)  ->  the reduced Program
//                    and with -O, optimizeProgram      ->  the design Program
//   lowerCircuit     the design Program  ->  Verilog, manifest, typed ports
//
// -O is applied here and nowhere else; the failure epilogue ("N errors,
// nothing written") is written here for every command.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "analysis/optimize.h"
#include "pipeline/compile.h"
#include "verilog/verilog.h"

namespace gapps {

struct PipelineOptions {
  CompileOptions compile;
  bool optimize = false;  // -O: drop the pairs proved dead and the conjuncts proved implied
  CheckOptions optimizeWith;  // the solver's budget for -O
};

struct CompiledProgram {
  std::unique_ptr<Compilation> compilation;  // the reduced program and what it points into
  std::optional<Program> optimized;          // with -O: the design
  OptimizeReport optimizeReport;             // with -O: what it dropped
  bool factored = true;                      // reduced with products kept (not --no-factor)

  bool ok() const { return compilation && compilation->ok(); }
  const Program& reduced() const { return *compilation->program; }
  // The program the circuit is made of: the optimised one with -O, else the reduced one.
  const Program& design() const { return optimized ? *optimized : reduced(); }
  bool isOptimized() const { return optimized.has_value(); }
  const SourceManager& sources() const { return compilation->sources; }
};

// Compiles `path` and, when asked and the compile succeeded, optimises it. The
// diagnostics are in compilation->diags. Cost of -O: one solver query per pair
// and prio conjunct (optimize.h).
CompiledProgram compileProgram(const std::string& path, const PipelineOptions& o);

// The design's circuit with selector `k`: emitVerilog with the options that the
// files record (the selector, -O). A program with state is an error (located
// at its first state) until the state-register backend exists.
EmitResult lowerCircuit(const CompiledProgram& c, SelectorKind k, const std::string& toolVersion);

// "gapps: N error(s), nothing written": the last line of every failed command.
std::string failureEpilogue(int errors);
// The diagnostics and then the epilogue, as one text for stderr.
std::string renderFailure(const SourceManager& sm, std::vector<Diagnostic> errors);

}  // namespace gapps
