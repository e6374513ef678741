// The closed-loop and serial-interface co-simulations: see cosim_loop.h.
#include "driver/cosim_loop.h"

#include <fmt/format.h>
#include <iostream>

#include "sim/glue.h"
#include "sim/hash.h"
#include "sim/uart_glue.h"
#include "eda/eda.h"
#include "verilog/verilog.h"
#include "verilog/verilog_names.h"
#include "sim/data_dir.h"
#include "sim/model_cache.h"

namespace gapps::driver {

int runHarnessProcess(const std::vector<std::string>& argv) {
  // Inherits stdin, stdout and stderr (eda::run without a log).
  eda::RunResult r = eda::run(argv, eda::RunOptions{});
  if (!r.started) {
    std::cerr << "gapps cosim: " << r.error << "\n";
    return 1;
  }
  if (r.signal != 0) {
    std::cerr << fmt::format("gapps cosim: the harness was killed by signal {}\n", r.signal);
    return 1;
  }
  return r.exitCode;
}

namespace {

// The headers a model compiles against: installed, or in the source tree (data_dir.h).
std::string simDir() { return sim::installedPath("sim"); }

// Compiles the program and names its ports; the emitted Verilog with `selector`.
bool compileAndEmit(const CommonOptions& co, const std::string& selector, CompiledProgram& c,
                    VerilogNames& names, std::string& verilog) {
  c = compileOrReport(co);
  if (!c.ok()) return false;
  std::vector<Diagnostic> nameErrors;
  names = assignVerilogNames(c.design(), c.sources(), &nameErrors);
  EmitResult r = lowerCircuit(c, selector == "linear" ? SelectorKind::Linear : SelectorKind::Log, kVersion);
  for (auto& d : r.errors) nameErrors.push_back(std::move(d));
  if (!nameErrors.empty()) {
    DiagEngine diags(c.sources());
    for (auto& d : nameErrors) diags.report(std::move(d));
    std::cerr << diags.render();
    return false;
  }
  verilog = std::move(r.verilog);
  return true;
}

}  // namespace

std::vector<std::string> compileArgs(const std::string& harness, const CommonOptions& co) {
  std::vector<std::string> argv = {harness, co.file, "--max-depth", std::to_string(co.maxDepth), "--max-pairs",
                                   std::to_string(co.maxPairs)};
  if (co.noFactor) argv.push_back("--no-factor");
  if (co.strict) argv.push_back("--strict");
  return argv;
}

std::string buildModel(sim::ModelRequest req, const std::string& cacheDir, int jobs, bool rebuild) {
  req.cacheDir = cacheDir;
  req.jobs = jobs;
  req.rebuild = rebuild;
  std::string err;
  std::string harness = sim::ensureModel(req, &err);
  if (harness.empty()) std::cerr << "gapps cosim: error: " << err << "\n";
  return harness;
}

int runClosedLoop(const CommonOptions& co, const LoopOptions& l, const ModelBuildOptions& b) {
  bool ok = false;
  std::string plantText = eda::readFile(l.plant, &ok);
  if (!ok) {
    std::cerr << fmt::format("gapps cosim: cannot read the plant '{}'\n", l.plant);
    return 2;
  }
  CompiledProgram c;
  VerilogNames names;
  std::string verilog;
  if (!compileAndEmit(co, b.selector, c, names, verilog)) return 1;
  sim::GlueOptions go;
  go.selector = b.selector;
  go.verilogHash = sim::hashText(verilog);
  go.toolVersion = kVersion;
  go.plant = true;
  sim::ModelSources src = sim::generateModelSources(c.design(), names, go);
  sim::ModelRequest req = sim::requestFor(names.module, b.selector + " selector, plant " + l.plant, verilog, src);
  // The plant is compiled into the model: its text is part of the key, and so
  // are the headers it and the glue include.
  req.extraSources = {{"plant.cpp", plantText}};
  req.keyFiles = {simDir() + "/plant.h", simDir() + "/plant_harness.h"};
  std::string harness = buildModel(req, b.cacheDir, b.jobs, b.rebuild);
  if (harness.empty()) return 1;
  std::vector<std::string> argv = compileArgs(harness, co);
  argv.insert(argv.end(), {"--steps", std::to_string(l.steps)});
  if (l.start >= 0) argv.insert(argv.end(), {"--start", std::to_string(l.start)});
  if (!l.trace.empty()) argv.insert(argv.end(), {"--trace", l.trace});
  if (!l.svg.empty()) argv.insert(argv.end(), {"--svg", l.svg});
  std::cout << std::flush;
  return runHarnessProcess(argv);
}

int runUartCosim(const CommonOptions& co, const InterfaceOptions& i, const ModelBuildOptions& b) {
  CompiledProgram c;
  VerilogNames names;
  std::string verilog;
  if (!compileAndEmit(co, b.selector, c, names, verilog)) return 1;
  UartEmitResult u;
  if (!emitUartFor(c.design(), c.sources(), i, "cosim", u)) return 1;
  std::string design = verilog + "\n" + u.verilog;
  sim::UartGlueOptions go;
  go.topModule = u.topModule;
  go.clockHz = i.clockHz;
  go.baud = i.baud;
  go.timeoutBits = i.timeoutBits;
  go.verilogHash = sim::hashText(design);
  go.selector = b.selector;
  sim::ModelSources src = sim::generateUartModelSources(names, go);
  sim::ModelRequest req = sim::requestFor(u.topModule, b.selector + " selector, serial interface", design, src);
  req.keyFiles = {simDir() + "/uart_model.h"};
  std::string harness = buildModel(req, b.cacheDir, b.jobs, b.rebuild);
  if (harness.empty()) return 1;
  std::vector<std::string> argv = compileArgs(harness, co);
  argv.insert(argv.end(), {"--vectors", std::to_string(b.vectors), "--seed", std::to_string(b.seed), "--show",
                           std::to_string(b.show), "--baud", std::to_string(i.baud), "--clock-hz",
                           std::to_string(i.clockHz), "--uart-timeout", std::to_string(i.timeoutBits)});
  std::cout << std::flush;
  return runHarnessProcess(argv);
}

}  // namespace gapps::driver
