// `gapps cosim FILE [--selector linear|log|both] [--vectors N] [--seed S] [--vcd F] [-O]`:
// co-simulation of the emitted Verilog against the reference evaluator.
//
// For each selector: emit the Verilog, find or build the Verilator model with
// the harness (sim/model_cache.h), and run it; the harness (sim/harness.cpp) prints
// `N vectors, M mismatches` and the first mismatches in full. `--verilog F.v`
// co-simulates a given file instead of the emitted one (a hand-edited or
// corrupted design; its ports must be the program's). `-O` co-simulates the
// circuit of the optimised program (optimize.h) against the evaluator of the
// unoptimised one, so every vector checks -O against the original semantics.
// Exit status: 0 when every
// run had no mismatch, 1 on a mismatch, a compile error or a failed build, 2 on
// bad usage.
#include <fmt/format.h>

#include <iostream>

#include "sim/glue.h"
#include "sim/hash.h"
#include "eda/eda.h"
#include "analysis/optimize.h"
#include "verilog/verilog.h"
#include "verilog/verilog_names.h"
#include "driver/commands.h"
#include "driver/cosim_loop.h"
#include "sim/model_cache.h"

namespace gapps::driver {

namespace {

struct CosimOptions {
  CommonOptions common;
  std::string selector = "both";
  uint64_t vectors = 100000;
  uint64_t seed = 1;
  std::string vcd;
  std::string verilog;
  std::string cacheDir;
  int show = 5;
  int jobs = 2;
  bool rebuild = false;
  bool noProgress = false;
  bool optimize = false;
  bool flatReference = false;
  std::string only;
  LoopOptions loop;       // --plant: the closed loop (cosim_loop.h)
  InterfaceOptions iface;  // --interface uart: the serial top, bit by bit
};

int runHarness(const std::vector<std::string>& argv) { return runHarnessProcess(argv); }

// wave.vcd -> wave.log.vcd when both selectors run.
std::string vcdFor(const std::string& vcd, const std::string& selector, bool both) {
  if (!both) return vcd;
  size_t slash = vcd.rfind('/'), dot = vcd.rfind('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return vcd + "." + selector;
  return vcd.substr(0, dot) + "." + selector + vcd.substr(dot);
}

int runCosim(const CosimOptions& o, bool selectorGiven) {
  if (!o.loop.plant.empty() || o.iface.uart()) {
    // One selector (log unless given), one model; --verilog, --vcd, --only and -O are the vector harness's.
    if (!o.verilog.empty() || !o.vcd.empty() || !o.only.empty() || o.optimize || (o.selector == "both" && selectorGiven)) {
      std::cerr << "gapps cosim: --plant and --interface uart take one --selector and no --verilog, --vcd, --only or -O\n";
      return 2;
    }
    if (!o.loop.plant.empty() && o.iface.uart()) {
      std::cerr << "gapps cosim: --plant runs the circuit itself, not through --interface uart: give one of them\n";
      return 2;
    }
    ModelBuildOptions b;
    b.selector = selectorGiven ? o.selector : "log";
    b.cacheDir = o.cacheDir;
    b.jobs = o.jobs;
    b.rebuild = o.rebuild;
    b.noProgress = o.noProgress;
    b.vectors = o.vectors;
    b.seed = o.seed;
    b.show = o.show;
    return o.iface.uart() ? runUartCosim(o.common, o.iface, b) : runClosedLoop(o.common, o.loop, b);
  }
  if (!o.verilog.empty() && selectorGiven) {
    std::cerr << "gapps cosim: --verilog co-simulates the given file; --selector does not apply\n";
    return 2;
  }
  if (!o.vcd.empty() && !o.only.empty()) {
    std::cerr << "gapps cosim: --vcd and --only do not go together\n";
    return 2;
  }
  if (o.optimize && !o.verilog.empty()) {
    std::cerr << "gapps cosim: --verilog co-simulates the given file; -O does not apply\n";
    return 2;
  }
  // The design: the reduced program, or with -O the optimised one (pipeline.h).
  // Only the circuit is optimised: the harness compiles FILE itself and its
  // evaluator runs the unoptimised program (harness.cpp, --optimize), so the
  // expected values are the original semantics. Cost of -O here: one solver
  // query per pair and conjunct (optimize.h), paid again by the harness for its check.
  CompiledProgram c = compileOrReport(o.common, o.optimize);
  if (!c.ok()) return 1;
  if (c.isOptimized()) {
    std::string text = formatOptimizeReport(c.reduced(), c.optimizeReport);
    // The summary line alone (the last): which pairs went is `gapps check -O`'s report.
    size_t last = text.rfind('\n', text.size() - 2);
    std::cout << (last == std::string::npos ? text : text.substr(last + 1));
  }
  const Program& design = c.design();
  std::vector<Diagnostic> nameErrors;
  VerilogNames names = assignVerilogNames(design, c.sources(), &nameErrors);
  if (!nameErrors.empty()) {
    DiagEngine diags(c.sources());
    for (auto& d : nameErrors) diags.report(std::move(d));
    std::cerr << diags.render();
    return 1;
  }
  std::vector<std::string> selectors;
  if (!o.verilog.empty()) selectors = {"given"};
  else if (o.selector == "both") selectors = {"linear", "log"};
  else selectors = {o.selector};

  int worst = 0;
  for (const std::string& sel : selectors) {
    std::string verilog;
    if (sel == "given") {
      bool ok = false;
      verilog = eda::readFile(o.verilog, &ok);
      if (!ok) {
        std::cerr << fmt::format("gapps cosim: cannot read '{}'\n", o.verilog);
        return 1;
      }
    } else {
      EmitResult r = lowerCircuit(c, sel == "linear" ? SelectorKind::Linear : SelectorKind::Log, kVersion);
      if (!r.ok()) {
        DiagEngine diags(c.sources());
        for (auto& d : r.errors) diags.report(std::move(d));
        std::cerr << diags.render();
        return 1;
      }
      verilog = std::move(r.verilog);
    }
    sim::GlueOptions go;
    go.selector = sel;
    go.verilogHash = sim::hashText(verilog);
    go.emitted = sel != "given";
    go.toolVersion = kVersion;
    sim::ModelSources src = sim::generateModelSources(design, names, go);

    sim::ModelRequest req = sim::requestFor(names.module, sel == "given" ? o.verilog : sel + " selector", verilog, src);
    req.trace = !o.vcd.empty();
    req.givenVerilog = sel == "given";
    std::string harness = buildModel(req, o.cacheDir, o.jobs, o.rebuild);
    if (harness.empty()) return 1;
    std::vector<std::string> argv = compileArgs(harness, o.common);
    argv.insert(argv.end(), {"--vectors", std::to_string(o.vectors), "--seed", std::to_string(o.seed), "--show",
                             std::to_string(o.show)});
    if (o.optimize) argv.push_back("--optimize");
    if (o.flatReference) argv.push_back("--flat-reference");
    if (!o.vcd.empty()) {
      argv.push_back("--vcd");
      argv.push_back(vcdFor(o.vcd, sel, selectors.size() > 1));
    }
    if (!o.only.empty()) {
      argv.push_back("--only");
      argv.push_back(o.only);
    }
    if (o.noProgress) argv.push_back("--no-progress");
    std::cout << std::flush;
    int rc = runHarness(argv);
    worst = std::max(worst, rc);
  }
  return worst;
}

}  // namespace

void registerCosim(CLI::App& app, int& exitCode) {
  // Shared with the callback, which the App owns: freed when the App is.
  auto o = std::make_shared<CosimOptions>();
  CLI::App* sub = app.add_subcommand(
      "cosim", "co-simulate the emitted Verilog (Verilator) against the reference evaluator");
  addCommonOptions(sub, o->common);
  CLI::Option* selOpt =
      sub->add_option("--selector", o->selector, "the selector(s) to emit and check: linear, log or both (default both)")
          ->check(CLI::IsMember({"linear", "log", "both"}));
  sub->add_option("--vectors", o->vectors,
                  "input vectors per selector: corners first, then random (default 100000; with --interface uart "
                  "1000)")
      ->check(CLI::Range(static_cast<uint64_t>(1), static_cast<uint64_t>(1) << 40));
  sub->add_option("--seed", o->seed, "seed of the random vectors (default 1)");
  sub->add_option("--vcd", o->vcd,
                  "write a waveform to F (a model built with --trace, cached apart); with both selectors, "
                  "F.linear and F.log are inserted before the extension");
  sub->add_option("--verilog", o->verilog,
                  "co-simulate this Verilog file instead of the emitted design (same module and ports)");
  sub->add_option("--cache-dir", o->cacheDir,
                  "where built models are kept (default $GAPPS_CACHE_DIR, else ~/.cache/gapps/cosim)");
  sub->add_option("--show", o->show, "mismatches printed in full (default 5)")->check(CLI::Range(0, 1000000));
  sub->add_option("--jobs", o->jobs, "parallel compile jobs of a model build (default 2)")->check(CLI::Range(1, 64));
  sub->add_flag("--rebuild", o->rebuild, "build the model again even if it is cached");
  sub->add_flag("--no-progress", o->noProgress, "no progress lines on stderr");
  sub->add_flag("-O,--optimize", o->optimize,
                "co-simulate the circuit of `gapps emit -O` (dead pairs and implied conjuncts dropped) against the "
                "evaluator of the unoptimised program");
  sub->add_flag("--flat-reference", o->flatReference,
                "check the factored circuit against the evaluator of the flat program (every `and` a cross "
                "product, as --no-factor reduces it): the meaning, where the default checks the tree");
  sub->add_option("--only", o->only,
                  "benchmarking: run only the model or only the evaluator over the vectors and report the speed")
      ->check(CLI::IsMember({"model", "evaluator"}));
  sub->add_option("--plant", o->loop.plant,
                  "closed loop: a plant source (sim/plant.h; e.g. sim/plants/diff_drive_room.cpp) compiled with the "
                  "circuit; each step feeds its sensors to the circuit and the evaluator (which must agree) and its "
                  "outputs to the plant; exit 1 when the plant's goal does not hold");
  sub->add_option("--steps", o->loop.steps, "--plant: control steps per start pose before giving up (default 3000)")
      ->check(CLI::Range(static_cast<uint64_t>(1), static_cast<uint64_t>(100000000)));
  sub->add_option("--start", o->loop.start, "--plant: run only this start pose (default all)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--trace", o->loop.trace, "--plant: write the trajectory as CSV to this file");
  sub->add_option("--svg", o->loop.svg, "--plant: write the trajectory as an SVG picture to this file");
  addInterfaceOptions(sub, o->iface);
  sub->callback([o, selOpt, sub, &exitCode] {
    // Over the serial line a vector costs about 30 bytes of 10 bits: 1,000 by default, not 100,000.
    if (o->iface.uart() && sub->count("--vectors") == 0) o->vectors = 1000;
    bool loopOnly = o->loop.plant.empty() && (!o->loop.trace.empty() || !o->loop.svg.empty() || o->loop.start >= 0);
    if (loopOnly) {
      std::cerr << "gapps cosim: --trace, --svg and --start go with --plant\n";
      exitCode = 2;
      return;
    }
    exitCode = runCosim(*o, selOpt->count() > 0);
  });
}

}  // namespace gapps::driver
