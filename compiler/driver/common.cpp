// Shared options of the gapps commands: see commands.h.
#include <iostream>

#include "driver/commands.h"

namespace gapps::driver {

// The project's VERSION (CMakeLists.txt): what `gapps --version` prints and
// every generated file records.
const char* const kVersion = GAPPS_VERSION;

void addCommonOptions(CLI::App* sub, CommonOptions& o) {
  sub->add_option("FILE", o.file, "the .gapps program")->required();
  sub->add_option("--max-depth", o.maxDepth, "nested rule applications allowed (default 256)")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--max-pairs", o.maxPairs, "pairs allowed in any intermediate program (default 1000000)")
      ->check(CLI::Range(static_cast<size_t>(1), static_cast<size_t>(1) << 40));
  sub->add_flag("--no-factor", o.noFactor,
                "build every `and` as its cross product, the flat program, even where its sides are independent "
                "(LANGUAGE.md, \"Independent conjunctions\")");
  sub->add_flag("--strict", o.strict,
                "treat warnings (a goal no rule matches, a value that wraps, an `and` or a program that reduces to "
                "nothing, a rule, defrex head or constant never used) as errors");
}

CompiledProgram compileOrReport(const CommonOptions& o, bool optimize, const CheckOptions& optimizeWith) {
  PipelineOptions po;
  po.compile.reduce.maxDepth = o.maxDepth;
  po.compile.reduce.maxPairs = o.maxPairs;
  po.compile.reduce.factor = !o.noFactor;
  po.compile.strict = o.strict;
  po.optimize = optimize;
  po.optimizeWith = optimizeWith;
  CompiledProgram c = compileProgram(o.file, po);
  std::cerr << c.compilation->diags.render();
  if (!c.ok()) std::cerr << failureEpilogue(c.compilation->diags.errorCount());
  return c;
}

}  // namespace gapps::driver
