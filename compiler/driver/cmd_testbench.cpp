// `gapps testbench FILE [-o DIR] [--vectors N] [--seed S] [--selector linear|log]`:
// a self-checking Verilog test bench with golden vectors from the reference
// evaluator (sim/testbench.h), written next to the design it checks:
// DIR/<module>.v and .json (as `gapps emit` writes them), DIR/<module>_tb.v and
// DIR/<module>_vectors.hex, all or nothing (output.h).
#include <fmt/format.h>

#include <iostream>

#include "sim/testbench.h"
#include "sim/testbench_uart.h"
#include "support/output.h"
#include "verilog/verilog.h"
#include "verilog/verilog_names.h"
#include "driver/commands.h"
#include "driver/interface_opt.h"

namespace gapps::driver {

namespace {

struct TestbenchCmdOptions {
  CommonOptions common;
  std::string outDir = "out";
  std::string selector = "log";
  uint64_t vectors = 1000;
  uint64_t seed = 1;
  uint64_t resetEvery = 250;
  InterfaceOptions iface;
};

int runTestbench(const TestbenchCmdOptions& o) {
  CompiledProgram c = compileOrReport(o.common);
  if (!c.ok()) return 1;
  EmitResult r = lowerCircuit(c, o.selector == "linear" ? SelectorKind::Linear : SelectorKind::Log, kVersion);
  if (!r.ok()) {
    std::cerr << renderFailure(c.sources(), std::move(r.errors));
    return 1;
  }
  std::vector<Diagnostic> nameErrors;
  VerilogNames names = assignVerilogNames(c.design(), c.sources(), &nameErrors);
  if (o.iface.uart()) {
    // The serial top and its own bench (sim/testbench_uart.h), written with the design.
    UartEmitResult u;
    if (!emitUartFor(c.design(), c.sources(), o.iface, "testbench", u)) return 1;
    sim::UartTestbenchOptions uo;
    uo.vectors = o.vectors;
    uo.seed = o.seed;
    uo.baud = o.iface.baud;
    uo.clockHz = o.iface.clockHz;
    uo.timeoutBits = o.iface.timeoutBits;
    uo.toolVersion = kVersion;
    sim::UartTestbench tb = sim::generateUartTestbench(c.design(), names, u, uo);
    std::string dir = o.outDir.empty() ? "." : o.outDir;
    std::string err = writeFilesAtomically({{dir + "/" + r.moduleName + ".v", r.verilog},
                                            {dir + "/" + r.moduleName + ".json", r.manifest},
                                            {dir + "/" + u.topModule + ".v", u.verilog},
                                            {dir + "/" + u.headerName, u.header},
                                            {dir + "/" + tb.tbFile, tb.tb},
                                            {dir + "/" + tb.vectorFile, tb.hex}});
    if (!err.empty()) {
      std::cerr << "gapps testbench: " << err << "\n";
      return 1;
    }
    std::cout << fmt::format("wrote {0}/{1}.v, {0}/{2}.v, {0}/{3}, {0}/{4} and {0}/{5} ({6} vectors over the serial "
                             "line, {7} baud)\n",
                             dir, r.moduleName, u.topModule, u.headerName, tb.tbFile, tb.vectorFile, o.vectors,
                             o.iface.baud);
    std::cout << fmt::format("run it with: cd {} && iverilog -g2005 -o {}.vvp {} {}.v {}.v && vvp -n {}.vvp\n", dir,
                             tb.module, tb.tbFile, r.moduleName, u.topModule, tb.module);
    return 0;
  }
  sim::TestbenchOptions to;
  to.vectors = o.vectors;
  to.seed = o.seed;
  to.resetEvery = o.resetEvery;
  to.toolVersion = kVersion;
  to.selector = o.selector;
  to.noFactor = o.common.noFactor;
  sim::Testbench tb = sim::generateTestbench(c.design(), names, to);
  std::string dir = o.outDir.empty() ? "." : o.outDir;
  std::string err = writeFilesAtomically({{dir + "/" + r.moduleName + ".v", r.verilog},
                                          {dir + "/" + r.moduleName + ".json", r.manifest},
                                          {dir + "/" + tb.tbFile, tb.tb},
                                          {dir + "/" + tb.vectorFile, tb.hex}});
  if (!err.empty()) {
    std::cerr << "gapps testbench: " << err << "\n";
    return 1;
  }
  std::cout << fmt::format("wrote {0}/{1}.v, {0}/{1}.json, {0}/{2} and {0}/{3} ({4} rows: {5} vectors and {6} "
                           "reset cycles; {7} selector)\n",
                           dir, r.moduleName, tb.tbFile, tb.vectorFile, tb.rows, o.vectors, tb.rows - o.vectors,
                           o.selector);
  std::cout << fmt::format("run it with: cd {} && iverilog -g2005 -o {} {} {}.v && vvp {}\n", dir, tb.module,
                           tb.tbFile, r.moduleName, tb.module);
  return 0;
}

}  // namespace

void registerTestbench(CLI::App& app, int& exitCode) {
  // Shared with the callback, which the App owns: freed when the App is.
  auto o = std::make_shared<TestbenchCmdOptions>();
  CLI::App* sub = app.add_subcommand(
      "testbench", "write the design and a self-checking Verilog test bench with golden vectors from the evaluator");
  addCommonOptions(sub, o->common);
  sub->add_option("-o,--out-dir", o->outDir, "directory for the design, the bench and the vectors (default out/)");
  sub->add_option("--vectors", o->vectors,
                  "input vectors: corners first, then random (default 1000; with --interface uart 100)")
      ->check(CLI::Range(static_cast<uint64_t>(1), static_cast<uint64_t>(100000000)));
  sub->add_option("--seed", o->seed, "seed of the random vectors (default 1)");
  sub->add_option("--reset-every", o->resetEvery, "a reset cycle every R vectors; 0: only at the start (default 250)");
  sub->add_option("--selector", o->selector, "the design's selector: log (default) or linear")
      ->check(CLI::IsMember({"linear", "log"}));
  addInterfaceOptions(sub, o->iface);
  sub->callback([o, sub, &exitCode] {
    // Over the serial line a vector is about 30 bytes of 10 bits in the simulator: 100 by default.
    if (o->iface.uart() && sub->count("--vectors") == 0) o->vectors = 100;
    exitCode = runTestbench(*o);
  });
}

}  // namespace gapps::driver
