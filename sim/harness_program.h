// The program a co-simulation harness runs: FILE and the compile options that
// `gapps cosim` passes it (driver/cosim_loop.cpp, compileArgs), compiled through
// the one pipeline (pipeline.h). Shared by the vector, closed-loop and serial
// harnesses, so that the three read the same options and compile the same way.
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "pipeline/pipeline.h"

namespace gapps::sim {

struct HarnessProgram {
  std::string file;
  int maxDepth = 256;
  size_t maxPairs = 1000000;
  bool noFactor = false;
  bool strict = false;
};

inline void addProgramOptions(CLI::App& app, HarnessProgram& o) {
  app.add_option("FILE", o.file, "the .gapps program the model was built from")->required();
  app.add_option("--max-depth", o.maxDepth, "as for gapps (default 256)");
  app.add_option("--max-pairs", o.maxPairs, "as for gapps (default 1000000)");
  app.add_flag("--no-factor", o.noFactor, "as for gapps");
  app.add_flag("--strict", o.strict, "as for gapps");
}

// Compiles o.file (and with `optimize` applies -O); on an error prints the
// diagnostics, and the result is !ok().
inline CompiledProgram compileHarnessProgram(const HarnessProgram& o, bool optimize = false, bool flat = false) {
  PipelineOptions po;
  po.compile.reduce.maxDepth = o.maxDepth;
  po.compile.reduce.maxPairs = o.maxPairs;
  po.compile.reduce.factor = !o.noFactor && !flat;
  po.compile.strict = o.strict;
  po.optimize = optimize;
  CompiledProgram c = compileProgram(o.file, po);
  if (!c.ok()) std::cerr << c.compilation->diags.render();
  return c;
}

}  // namespace gapps::sim
