// `gapps synth FILE`: gate counts, logic depth and (iCE40) Fmax of the emitted
// circuit with each selector, side by side, from yosys and nextpnr-ice40
// (compiler/synth.h). The tools run in a work directory: -o DIR keeps it (the
// Verilog, the scripts, every log, the bitstream); without -o it is a
// temporary directory, removed after a successful run and kept on failure.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "eda/eda.h"
#include "support/output.h"
#include "eda/synth.h"
#include "driver/commands.h"
#include "driver/emit_both.h"
#include "driver/interface_opt.h"

namespace gapps::driver {

namespace {

struct SynthCmdOptions {
  CommonOptions common;
  std::string selector = "both";
  std::string target = "generic";
  std::string json, md, pcf, outDir;
  std::string device, package;
  int seeds = 3;
  double freq = 12;
  bool noPnr = false;
  bool optimize = false;
  InterfaceOptions iface;
};

int runSynth(const SynthCmdOptions& o) {
  using namespace gapps::synth;
  Options opts;
  opts.target = o.target == "ice40" ? Target::Ice40 : Target::Generic;
  opts.pnr = !o.noPnr;
  opts.freqMHz = o.freq;
  opts.seeds.clear();
  for (int s = 1; s <= o.seeds; ++s) opts.seeds.push_back(s);
  if (opts.target == Target::Generic && (!o.pcf.empty() || !o.device.empty() || !o.package.empty() || o.noPnr)) {
    std::cerr << "gapps synth: --pcf, --device, --package and --no-pnr apply to --target ice40\n";
    return 2;
  }
  if (!o.pcf.empty()) {
    if (o.noPnr) {
      std::cerr << "gapps synth: --pcf places and routes for a bitstream; it cannot go with --no-pnr\n";
      return 2;
    }
    if (o.outDir.empty()) {
      std::cerr << "gapps synth: --pcf writes a bitstream: give -o DIR for it\n";
      return 2;
    }
    Board b;
    if (std::string e = loadBoard(o.pcf, b); !e.empty()) {
      std::cerr << e << "\n";
      return 1;
    }
    for (auto [given, board, what] : {std::tuple{o.device, b.device, "device"}, {o.package, b.package, "package"}}) {
      if (!given.empty() && !board.empty() && given != board) {
        std::cerr << fmt::format("gapps synth: board '{}' carries {} '{}', not '{}'\n", b.name, what, board, given);
        return 2;
      }
    }
    if (!b.device.empty()) opts.device = b.device;
    if (!b.package.empty()) opts.package = b.package;
    opts.board = b;
  }
  if (o.iface.uart() && (opts.target != Target::Ice40 || o.noPnr)) {
    std::cerr << "gapps synth: --interface uart places and routes the serial top: it needs --target ice40 and "
                 "place and route\n";
    return 2;
  }
  if (!o.device.empty()) opts.device = o.device;
  if (!o.package.empty()) opts.package = o.package;

  if (auto missing = missingTools(opts); !missing.empty()) {
    std::string list;
    for (const auto& t : missing) list += (list.empty() ? "" : ", ") + t;
    std::cerr << "gapps synth: not found on PATH: " << list << " (scripts/install-deps.sh installs them)\n";
    return 1;
  }

  // -O: the optimised program is the design, as in `gapps emit -O` (pipeline.h);
  // the report states both pair counts.
  CompiledProgram c = compileOrReport(o.common, o.optimize);
  if (!c.ok()) return 1;
  const size_t reducedPairs = c.reduced().pairs.size();

  bool keep = !o.outDir.empty();
  std::string work = keep ? o.outDir : eda::makeTempDir("gapps-synth-");
  if (work.empty()) {
    std::cerr << "gapps synth: cannot create a temporary directory\n";
    return 1;
  }
  std::error_code ec;
  work = std::filesystem::absolute(work, ec).lexically_normal().string();
  if (!work.empty() && work.back() == '/') work.pop_back();

  std::vector<SelectorKind> kinds;
  if (o.selector != "log") kinds.push_back(SelectorKind::Linear);
  if (o.selector != "linear") kinds.push_back(SelectorKind::Log);

  Report rep;
  rep.source = o.common.file;
  rep.pairs = c.design().pairs.size();
  rep.optimized = o.optimize;
  // The options that decide the report's figures, as a command that remakes it.
  rep.command = fmt::format("gapps synth {} --selector {} --target {}", o.common.file, o.selector, o.target);
  if (opts.target == Target::Ice40) {
    if (o.noPnr) rep.command += " --no-pnr";
    else rep.command += fmt::format(" --seeds {} --freq {}", o.seeds, o.freq);
    if (!o.pcf.empty()) rep.command += " --pcf " + o.pcf;
    rep.command += fmt::format(" --device {} --package {}", opts.device, opts.package);
  }
  if (o.optimize) rep.command += " -O";
  if (o.common.noFactor) rep.command += " --no-factor";
  rep.pairsBeforeOptimize = reducedPairs;
  rep.options = opts;
  rep.workDir = work;
  rep.workDirKept = keep;
  recordTools(opts, rep);
  auto fail = [&](const std::string& msg) {
    std::cerr << "gapps synth: " << msg << "\n";
    std::cerr << "gapps synth: the work directory is kept for its logs: " << work << "\n";
    return 1;
  };
  for (SelectorKind k : kinds) {
    EmittedDesign e;
    if (!emitInto(c, k, work + "/" + selectorName(k), e)) {
      if (!keep) std::filesystem::remove_all(work, ec);
      return 1;
    }
    rep.module = e.module;
    Design d{e.selector, e.dir, e.module, e.ports, "", {}, {}};
    if (o.iface.uart()) {
      // The serial top is placed and routed (its four ports on the board's pins); the core is measured as usual.
      UartEmitResult u;
      if (!emitUartFor(c.design(), c.sources(), o.iface, "synth", u)) return fail("the serial top could not be made");
      if (std::string err = writeFilesAtomically({{e.dir + "/" + u.topModule + ".v", u.verilog},
                                                  {e.dir + "/" + u.headerName, u.header}});
          !err.empty())
        return fail(err);
      d.pnrTop = u.topModule;
      d.pnrPorts = {{"clk", 1, true}, {"rx", 1, true}, {"tx", 1, false}, {"error", 1, false}};
      d.extraFiles = {u.topModule + ".v"};
    }
    SelectorResult sr;
    std::cerr << fmt::format("gapps synth: {} selector, target {}{}...\n", e.selector, o.target,
                             opts.target == Target::Ice40 && opts.pnr ? " (with place and route)" : "");
    if (std::string err = runDesign(d, opts, sr, rep); !err.empty()) return fail(e.selector + " selector: " + err);
    rep.selectors.push_back(sr);
  }

  std::vector<OutputFile> files;
  if (!o.json.empty()) files.push_back({o.json, toJson(rep).dump(2) + "\n"});
  if (!o.md.empty()) files.push_back({o.md, formatMarkdown(rep)});
  if (!files.empty()) {
    if (std::string err = writeFilesAtomically(files); !err.empty()) return fail(err);
  }
  std::cout << formatText(rep);
  if (!keep) std::filesystem::remove_all(work, ec);
  return 0;
}

}  // namespace

void registerSynth(CLI::App& app, int& exitCode) {
  // Shared with the callback, which the App owns: freed when the App is.
  auto o = std::make_shared<SynthCmdOptions>();
  CLI::App* sub = app.add_subcommand(
      "synth", "synthesise the emitted circuit with yosys (and nextpnr-ice40): cells, depth and Fmax per selector");
  addCommonOptions(sub, o->common);
  sub->add_option("--selector", o->selector, "linear, log, or both side by side with their ratio (default both)")
      ->check(CLI::IsMember({"linear", "log", "both"}));
  sub->add_option("--target", o->target,
                  "generic: yosys synth -flatten (simple gates and 2:1 muxes); ice40: synth_ice40 (LUT4, carry, DFF) "
                  "and nextpnr-ice40 place and route (default generic)")
      ->check(CLI::IsMember({"generic", "ice40"}));
  sub->add_option("--json", o->json, "also write the report as JSON to this file");
  sub->add_option("--md", o->md, "also write the report as Markdown to this file");
  sub->add_option("-o,--out-dir", o->outDir,
                  "keep the work directory here: Verilog, scripts, logs, bitstream (default: a temporary "
                  "directory, removed after a successful run)");
  sub->add_option("--pcf", o->pcf,
                  "ice40: a board file (constraints/*.pcf): map the module's ports to its pins and write a "
                  "bitstream with icepack (needs -o)");
  sub->add_option("--device", o->device, "ice40: nextpnr-ice40 device (default hx8k, or the board's)")
      ->check(CLI::IsMember({"lp384", "lp1k", "lp4k", "lp8k", "hx1k", "hx4k", "hx8k", "up3k", "up5k", "u1k", "u2k",
                             "u4k"}));
  sub->add_option("--package", o->package, "ice40: nextpnr-ice40 package (default ct256, or the board's)");
  sub->add_option("--seeds", o->seeds, "ice40: place and route with seeds 1..N; Fmax is their median (default 3)")
      ->check(CLI::Range(1, 25));
  sub->add_option("--freq", o->freq, "ice40: nextpnr's target frequency in MHz (default 12, the board clock)")
      ->check(CLI::Range(1.0, 1000.0));
  sub->add_flag("--no-pnr", o->noPnr, "ice40: synthesis only, no place and route (no Fmax)");
  sub->add_flag("-O,--optimize", o->optimize,
                "synthesise the circuit of `gapps emit -O`: the pairs `gapps check` proves dead and the conjuncts "
                "(prio guards) it proves implied dropped");
  addInterfaceOptions(sub, o->iface);
  sub->callback([o, &exitCode] { exitCode = runSynth(*o); });
}

}  // namespace gapps::driver
