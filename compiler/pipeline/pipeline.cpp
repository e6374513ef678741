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
  if (c.design().hasState()) {
    // The state registers, `step` and the next-state logic are the circuit
    // side of LANGUAGE.md's "State", not built yet: refused here, before any
    // backend sees an Op::State or Op::Field.
    EmitResult r;
    const StateDecl& s = c.design().states()[0];
    r.errors.push_back({Severity::Error, s.loc,
                        "programs with state need the state-register backend, which is not built yet: 'reduce', "
                        "'eval' and 'check' take them, 'emit', 'testbench', 'cosim', 'synth' and 'equiv' do not",
                        {}});
    return r;
  }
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
