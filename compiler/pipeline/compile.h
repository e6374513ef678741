// The compiler pipeline as a library: a .gapps file to its reduced program.
//
//   read + include  -> s-expressions         (reader.cpp)
//   check, convert  -> Module                (frontend.cpp)
//   reduce          -> Program of pairs      (reduce.cpp, lower_rex.cpp, expr.cpp)
// Later phases (the evaluator, the Verilog backend, co-simulation, `check`) take
// the Program. A Compilation owns everything the program points into.
#pragma once

#include <memory>
#include <string>

#include "ir/program.h"
#include "reduce/reduce.h"

namespace gapps {

struct CompileOptions {
  ReduceOptions reduce;
  bool strict = false;  // warnings are errors
};

class Compilation {
public:
  Compilation() : diags(sources) {}
  SourceManager sources;
  DiagEngine diags;
  TermArena terms;
  std::shared_ptr<const Module> module;
  std::unique_ptr<Program> program;

  bool ok() const { return program && !diags.hasErrors(); }
};

// Compiles a file (or, with `text`, the given text named `path`). Never throws on
// bad input: the diagnostics say what went wrong.
std::unique_ptr<Compilation> compileFile(const std::string& path, const CompileOptions& opts);
std::unique_ptr<Compilation> compileText(const std::string& path, const std::string& text, const CompileOptions& opts);

}  // namespace gapps
