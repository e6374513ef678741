// `gapps emit FILE [-o DIR] [--selector linear|log]`: the Verilog backend.
// Writes DIR/<module>.v and DIR/<module>.json (the manifest) together, all or
// nothing (output.h); a name that cannot be Verilog is a compile error (exit 1).
#include <fmt/format.h>

#include <iostream>

#include "support/output.h"
#include "verilog/verilog.h"
#include "driver/commands.h"
#include "driver/interface_opt.h"

namespace gapps::driver {

namespace {

struct EmitCmdOptions {
  CommonOptions common;
  std::string outDir = "out";
  std::string selector = "log";
  bool optimize = false;
  InterfaceOptions iface;
};

}  // namespace

void registerEmit(CLI::App& app, int& exitCode) {
  // Shared with the callback, which the App owns: freed when the App is.
  auto o = std::make_shared<EmitCmdOptions>();
  CLI::App* sub = app.add_subcommand("emit", "write the program as synchronous Verilog and its JSON manifest");
  addCommonOptions(sub, o->common);
  sub->add_option("-o,--out-dir", o->outDir, "directory for <module>.v and <module>.json (default out/)");
  sub->add_option("--selector", o->selector,
                  "the first-true-pair selector: 'log' (a tree, depth ceil(log2(2n))) or 'linear' (a priority "
                  "chain, depth n); default log")
      ->check(CLI::IsMember({"linear", "log"}));
  sub->add_flag("-O,--optimize", o->optimize,
                "drop the pairs `gapps check` proves dead and the conjuncts (prio guards) it proves implied");
  addInterfaceOptions(sub, o->iface);
  sub->callback([o, &exitCode] {
    CompiledProgram c = compileOrReport(o->common, o->optimize);
    if (!c.ok()) {
      exitCode = 1;
      return;
    }
    EmitResult r = lowerCircuit(c, o->selector == "linear" ? SelectorKind::Linear : SelectorKind::Log, kVersion);
    if (!r.notes.empty()) {
      // A source name that Verilog spells otherwise (a keyword, `error`): said once, here.
      DiagEngine notes(c.sources());
      for (auto& d : r.notes) notes.report(std::move(d));
      std::cerr << notes.render();
    }
    if (!r.ok()) {
      std::cerr << renderFailure(c.sources(), std::move(r.errors));
      exitCode = 1;
      return;
    }
    std::string dir = o->outDir.empty() ? "." : o->outDir;
    std::string v = dir + "/" + r.moduleName + ".v", j = dir + "/" + r.moduleName + ".json";
    std::vector<OutputFile> files = {{v, r.verilog}, {j, r.manifest}};
    UartEmitResult u;  // --interface uart: the serial top and the host header, written with the rest
    if (o->iface.uart()) {
      if (!emitUartFor(c.design(), c.sources(), o->iface, "emit", u)) {
        exitCode = 1;
        return;
      }
      files.push_back({dir + "/" + u.topModule + ".v", u.verilog});
      files.push_back({dir + "/" + u.headerName, u.header});
    }
    std::string err = writeFilesAtomically(files);
    if (!err.empty()) {
      std::cerr << "gapps emit: " << err << "\n";
      exitCode = 1;
      return;
    }
    std::cout << fmt::format("wrote {} and {} ({} pairs, {} selector)\n", v, j, c.design().pairs.size(),
                             o->selector);
    if (o->iface.uart())
      std::cout << fmt::format("wrote {}/{}.v (top {}: ports clk, rx, tx, error; {} baud) and {}/{} ({} input and {} "
                               "output registers)\n",
                               dir, u.topModule, u.topModule, o->iface.baud, dir, u.headerName, u.map.inputs.size(),
                               u.map.outputs.size());
    exitCode = 0;
  });
}

}  // namespace gapps::driver
