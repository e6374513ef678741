// `gapps equiv FILE`: proves with yosys that the linear and the log Verilog of
// a program are equivalent, the combinational core for every input and the
// registered module in every cycle after reset (compiler/equiv.h); prints a
// counterexample and exits 1 when they are not. `--verilog A.v B.v` compares
// two given files instead (e.g. an emitted file and a hand-edited copy).
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <regex>

#include "eda/eda.h"
#include "eda/equiv.h"
#include "driver/commands.h"
#include "driver/emit_both.h"

namespace gapps::driver {

namespace {

struct EquivCmdOptions {
  CommonOptions common;
  std::vector<std::string> verilog;
  std::string top;
  std::string outDir;
  bool coreOnly = false;
  bool flat = false;
};

// The module M of a file that defines both M and M_core; "" if none.
std::string findTop(const std::string& text) {
  static const std::regex re(R"(\bmodule\s+([A-Za-z_][A-Za-z0-9_$]*)_core\b)");
  for (std::sregex_iterator it(text.begin(), text.end(), re), end; it != end; ++it) {
    std::string m = (*it)[1];
    if (std::regex_search(text, std::regex("\\bmodule\\s+" + m + "\\s*[(#;]"))) return m;
  }
  return "";
}

int runEquiv(const EquivCmdOptions& o) {
  namespace fs = std::filesystem;
  if (o.common.file.empty() == o.verilog.empty()) {
    std::cerr << "gapps equiv: give either FILE (a .gapps program) or --verilog A.v B.v\n";
    return 2;
  }
  if (!eda::onPath("yosys")) {
    std::cerr << "gapps equiv: yosys not found on PATH (scripts/install-deps.sh installs it)\n";
    return 1;
  }
  // Everything that can fail on the inputs is checked before the work
  // directory exists, so that a failed run leaves no temporary directory.
  equiv::Side a, b;
  std::string module, what;
  CompiledProgram c;  // empty when two Verilog files are given
  if (!o.verilog.empty()) {
    for (const auto& f : o.verilog)
      if (!fs::exists(f)) {
        std::cerr << "gapps equiv: " << f << ": no such file\n";
        return 1;
      }
    a = {fs::path(o.verilog[0]).filename().string(), fs::absolute(o.verilog[0]).string()};
    b = {fs::path(o.verilog[1]).filename().string(), fs::absolute(o.verilog[1]).string()};
    if (a.label == b.label) {
      a.label = "A";
      b.label = "B";
    }
    module = o.top.empty() ? findTop(eda::readFile(o.verilog[0])) : o.top;
    if (module.empty()) {
      std::cerr << "gapps equiv: " << o.verilog[0] << " defines no pair of modules M and M_core; name M with --top\n";
      return 1;
    }
    what = fmt::format("{} vs {} (module {})", o.verilog[0], o.verilog[1], module);
  } else {
    c = compileOrReport(o.common);
    if (!c.ok()) return 1;
  }
  // --flat: the program's circuit against the flat program's (every `and` a
  // cross product, --no-factor), both with the log selector.
  CompiledProgram flat;
  if (o.flat) {
    if (!o.verilog.empty() || o.common.noFactor) {
      std::cerr << "gapps equiv: --flat compares FILE's factored circuit with its flat one: give FILE, without "
                   "--verilog or --no-factor\n";
      return 2;
    }
    CommonOptions f = o.common;
    f.noFactor = true;
    flat = compileOrReport(f);
    if (!flat.ok()) return 1;
  }

  bool keep = !o.outDir.empty();
  std::string work = keep ? o.outDir : eda::makeTempDir("gapps-equiv-");
  std::error_code ec;
  if (keep) fs::create_directories(work, ec);
  if (work.empty() || ec) {
    std::cerr << "gapps equiv: cannot create the work directory " << work << "\n";
    return 1;
  }
  work = fs::absolute(work, ec).lexically_normal().string();
  if (!work.empty() && work.back() == '/') work.pop_back();

  std::vector<HdlPort> emittedPorts;
  if (c.compilation && o.flat) {
    EmittedDesign fl, fa;
    if (!emitInto(flat, SelectorKind::Log, work + "/flat", fl) || !emitInto(c, SelectorKind::Log, work + "/factored", fa)) {
      if (!keep) fs::remove_all(work, ec);
      return 1;
    }
    module = fa.module;
    a = {"flat", fl.verilog};
    b = {"factored", fa.verilog};
    what = fmt::format("{} (module {}): the flat program's circuit ({} pairs) vs the factored one ({} pairs in {} "
                       "products), log selector",
                       o.common.file, module, flat.design().pairs.size(), c.design().pairs.size(),
                       c.design().products.size());
    emittedPorts = fa.ports;
  } else if (c.compilation) {
    EmittedDesign lin, log;
    if (!emitInto(c, SelectorKind::Linear, work + "/linear", lin) ||
        !emitInto(c, SelectorKind::Log, work + "/log", log)) {
      if (!keep) fs::remove_all(work, ec);
      return 1;
    }
    module = lin.module;
    a = {"linear", lin.verilog};
    b = {"log", log.verilog};
    what = fmt::format("{} (module {}, {} pairs): linear vs log selector", o.common.file, module,
                       c.design().pairs.size());
    emittedPorts = lin.ports;
  }

  // Port signedness for the counterexample: the backend's port list for a
  // program, the manifest beside the first of two given files (gapps emit
  // writes <module>.json next to <module>.v).
  std::map<std::string, equiv::PortInfo> portInfo;
  {
    std::vector<HdlPort> ports = emittedPorts;
    if (!c.compilation) {
      std::string manifest = eda::readFile((fs::path(a.verilog).parent_path() / (module + ".json")).string());
      if (manifest.empty() || !portsFromManifest(manifest, ports).empty()) ports.clear();
    }
    for (const HdlPort& p : ports) portInfo[p.name] = {p.width, p.isSigned};
  }
  std::cout << "gapps equiv: " << what << "\n";
  bool allProved = true, toolError = false;
  std::vector<equiv::Kind> kinds{equiv::Kind::Core};
  if (!o.coreOnly) kinds.push_back(equiv::Kind::Registered);
  for (equiv::Kind k : kinds) {
    equiv::Check ch = equiv::prove(a, b, module, k, work);
    const char* name = k == equiv::Kind::Core ? "core (combinational)" : "registered module";
    if (ch.proved) {
      std::cout << fmt::format("  {}: proved equivalent {}, {:.1f} s)\n", name,
                               k == equiv::Kind::Core ? "for every input (sat -prove-asserts"
                                                      : "in every cycle after reset (sat -tempinduct",
                               ch.seconds);
    } else if (ch.refuted) {
      allProved = false;
      std::cout << fmt::format("  {}: NOT equivalent; counterexample:\n", name);
      std::cout << equiv::formatCounterexample(ch, a, b, portInfo.empty() ? nullptr : &portInfo);
    } else {
      allProved = false;
      toolError = true;
      std::cout << fmt::format("  {}: no verdict: {}\n", name, ch.error);
    }
  }
  if (allProved) {
    if (keep)
      std::cout << "  scripts and logs: " << work << "\n";
    else
      fs::remove_all(work, ec);
    return 0;
  }
  std::cout << fmt::format("gapps equiv: {}; scripts and logs kept in {}\n",
                           toolError ? "yosys could not decide" : "the two circuits differ", work);
  return 1;
}

}  // namespace

void registerEquiv(CLI::App& app, int& exitCode) {
  // Shared with the callback, which the App owns: freed when the App is.
  auto o = std::make_shared<EquivCmdOptions>();
  CLI::App* sub = app.add_subcommand(
      "equiv", "prove with yosys (miter + SAT) that the linear and log selector circuits are equivalent");
  addCommonOptions(sub, o->common);
  sub->get_option("FILE")->required(false)->description("the .gapps program (or give --verilog)");
  sub->add_option("--verilog", o->verilog, "compare these two Verilog files instead of emitting FILE")
      ->expected(2)
      ->type_name("A.v B.v");
  sub->add_option("--top", o->top, "with --verilog: the module M (the files define M and M_core); default: found");
  sub->add_option("-o,--out-dir", o->outDir,
                  "keep the Verilog, yosys scripts and logs here (default: a temporary directory, removed when "
                  "everything is proved)");
  sub->add_flag("--flat", o->flat,
                "prove the factored circuit (LANGUAGE.md, \"Independent conjunctions\") equal to the flat "
                "program's (--no-factor), where the flat one is small enough to build");
  sub->add_flag("--core-only", o->coreOnly, "prove the combinational core only, not the registered module");
  sub->callback([o, &exitCode] { exitCode = runEquiv(*o); });
}

}  // namespace gapps::driver
