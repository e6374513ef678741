// The one path from a .gapps file to a circuit: see pipeline.h.
#include "pipeline/pipeline.h"

#include <fmt/format.h>

namespace gapps {

CompiledProgram compileProgram(const std::string& path, const PipelineOptions& o) {
  CompiledProgram c;
  c.compilation = compileFile(path, o.compile);
  c.factored = o.compile.reduce.factor;
  if (o.optimize && c.ok()) c.optimized = optimizeProgram(c.reduced(), o.optimizeWith, &c.optimizeReport);
  return c;
}

EmitResult lowerCircuit(const CompiledProgram& c, SelectorKind k, const std::string& toolVersion) {
  EmitOptions eo;
  eo.selector = k;
  eo.toolVersion = toolVersion;
  eo.optimized = c.isOptimized();
  eo.noFactor = !c.factored;
  return emitVerilog(c.design(), c.sources(), eo);
}

std::string failureEpilogue(int errors) {
  return fmt::format("gapps: {} error{}, nothing written\n", errors, errors == 1 ? "" : "s");
}

std::string renderFailure(const SourceManager& sm, std::vector<Diagnostic> errors) {
  DiagEngine diags(sm);
  for (auto& d : errors) diags.report(std::move(d));
  return diags.render() + failureEpilogue(diags.errorCount());
}

}  // namespace gapps
