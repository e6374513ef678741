// Synthesis reports with yosys and nextpnr-ice40: see synth.h.
//
// Each flow writes its yosys script into the selector's directory, runs it
// there (log to a file), and reads back what the script wrote with `tee -q -o`:
// stat -json (cells by type) and ltp -noff (the longest path). Nothing here
// scrapes yosys's console output, except nextpnr's "Max frequency" line as a
// fallback when its --report JSON is missing. The place-and-route wrapper is
// synth_wrapper.cpp, the three report formats synth_report.cpp.
#include "eda/synth.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

#include "eda/eda.h"
#include "support/output.h"

namespace gapps::synth {

namespace fs = std::filesystem;
using nlohmann::json;

long Cells::count(const std::string& type) const {
  auto it = byType.find(type);
  return it == byType.end() ? 0 : it->second;
}

long Cells::countPrefix(const std::string& prefix) const {
  long n = 0;
  for (const auto& [t, c] : byType)
    if (t.rfind(prefix, 0) == 0) n += c;
  return n;
}

namespace {

// Reads what `tee -q -o FILE stat -json` wrote: the cells of module `top`.
std::string readStat(const std::string& path, const std::string& top, Cells& out) {
  bool ok = false;
  std::string text = eda::readFile(path, &ok);
  if (!ok) return fmt::format("yosys wrote no statistics ('{}' is missing)", path);
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.contains("modules")) return fmt::format("cannot parse yosys statistics '{}'", path);
  const json* m = nullptr;
  for (const auto& key : {"\\" + top, top})
    if (j["modules"].contains(key)) m = &j["modules"][key];
  if (!m && j.contains("design")) m = &j["design"];
  if (!m || !m->contains("num_cells")) return fmt::format("'{}' has no statistics for module '{}'", path, top);
  out = Cells{};
  out.total = (*m)["num_cells"].get<long>();
  if (m->contains("num_cells_by_type"))
    for (const auto& [t, c] : (*m)["num_cells_by_type"].items()) out.byType[t] = c.get<long>();
  return "";
}

// Reads what `tee -q -o FILE ltp -noff` wrote: "... (length=N):", then one
// line per net of the path, "    K: NET" or "    K: NET (via CELL)".
std::string readLtp(const std::string& path, int& depth, PathEnds* ends) {
  bool ok = false;
  std::string text = eda::readFile(path, &ok);
  if (!ok) return fmt::format("yosys wrote no longest path ('{}' is missing)", path);
  std::smatch m;
  static const std::regex re(R"(Longest topological path in \S+ \(length=(\d+)\))");
  if (!std::regex_search(text, m, re)) return fmt::format("no longest path in '{}'", path);
  depth = std::stoi(m[1]);
  if (ends) {
    static const std::regex node(R"(^\s*\d+: \\?(.*?)(?: \(via .*\))?\s*$)");
    std::istringstream in(m.suffix().str());
    std::string line;
    std::vector<std::string> nets;
    while (std::getline(in, line))
      if (std::smatch n; std::regex_match(line, n, node)) nets.push_back(n[1]);
    if (!nets.empty()) *ends = {nets.front(), nets.back()};
  }
  return "";
}

// The last line of a log that starts with "ERROR", for a failure message.
std::string lastError(const std::string& logPath) {
  std::istringstream in(eda::readFile(logPath));
  std::string line, err;
  while (std::getline(in, line))
    if (line.rfind("ERROR", 0) == 0) err = line;
  return err;
}

std::string toolFailure(const std::string& tool, const eda::RunResult& r, const std::string& logPath) {
  if (!r.started) return r.error;
  std::string err = lastError(logPath);
  return fmt::format("{} failed (exit {}){}; log: {}", tool, r.exitCode, err.empty() ? "" : ": " + err, logPath);
}

std::string writeText(const std::string& path, const std::string& text) {
  std::string err = writeFilesAtomically({{path, text}});
  return err;
}

// Runs `yosys -q -l LOG -s SCRIPT` in `dir`; records the script. yosys writes
// its log itself (-l keeps it in order; its console output, buffered stdout
// and unbuffered stderr, would interleave), and -q leaves only warnings and
// errors for the console, which go to LOG's `.err` sibling.
std::string runYosys(const std::string& dir, const std::string& script, const std::string& text,
                     const std::string& log, Report& rep, bool record) {
  if (std::string e = writeText(dir + "/" + script, text); !e.empty()) return e;
  std::string err = fs::path(log).replace_extension(".err").string();
  std::error_code ec;
  fs::remove(dir + "/" + log, ec);
  fs::remove(dir + "/" + err, ec);
  if (record) {
    rep.scripts[script] = text;
    rep.commands.push_back(fmt::format("yosys -q -l {} -s {} > {} 2>&1", log, script, err));
  }
  eda::RunResult r = eda::run({"yosys", "-q", "-l", log, "-s", script}, dir, err);
  if (!r.ok()) return toolFailure("yosys", r, dir + "/" + log);
  return "";
}

// nextpnr's achieved frequency: from its --report JSON (the slowest clock),
// else from the last "Max frequency for clock" line of its log.
double readFmax(const std::string& reportPath, const std::string& logPath) {
  json j = json::parse(eda::readFile(reportPath), nullptr, false);
  if (!j.is_discarded() && j.contains("fmax") && j["fmax"].is_object() && !j["fmax"].empty()) {
    double f = INFINITY;
    for (const auto& [clk, v] : j["fmax"].items())
      if (v.contains("achieved")) f = std::min(f, v["achieved"].get<double>());
    if (std::isfinite(f)) return f;
  }
  std::istringstream in(eda::readFile(logPath));
  static const std::regex re(R"(Max frequency for clock '[^']*': ([0-9.]+) MHz)");
  std::string line;
  double f = 0;
  std::smatch m;
  while (std::getline(in, line))
    if (std::regex_search(line, m, re)) f = std::stod(m[1]);
  return f;
}


}  // namespace

std::vector<std::string> missingTools(const Options& opts) {
  std::vector<std::string> need{"yosys"};
  if (opts.target == Target::Ice40 && opts.pnr) need.push_back("nextpnr-ice40");
  if (opts.target == Target::Ice40 && opts.pnr && opts.board) need.push_back("icepack");
  std::vector<std::string> missing;
  for (const auto& t : need)
    if (!eda::onPath(t)) missing.push_back(t);
  return missing;
}

void recordTools(const Options& opts, Report& rep) {
  rep.tools["yosys"] = eda::versionLine({"yosys", "-V"});
  if (opts.target == Target::Ice40 && opts.pnr) rep.tools["nextpnr-ice40"] = eda::versionLine({"nextpnr-ice40", "--version"});
  // icepack has no version option: ask the package manager for the version of
  // the package that ships it (Debian's fpga-icestorm), if there is one.
  if (opts.target == Target::Ice40 && opts.pnr && opts.board) {
    std::string v = eda::versionLine({"dpkg-query", "-W", "-f=fpga-icestorm ${Version}\n", "fpga-icestorm"});
    rep.tools["icepack"] = v.rfind("fpga-icestorm ", 0) == 0 ? "icepack from " + v : "icepack (version not reported)";
  }
}

std::string runDesign(const Design& d, const Options& opts, SelectorResult& out, Report& rep) {
  const std::string& M = d.module;
  bool record = rep.commands.empty() && rep.scripts.empty();
  out.selector = d.selector;
  out.dir = d.dir;
  if (opts.target == Target::Generic) {
    std::string script = fmt::format(
        "read_verilog {0}.v\n"
        "synth -flatten -top {0}_core\n"
        "tee -q -o generic_stat.json stat -json\n"
        "tee -q -o generic_ltp.txt ltp -noff\n",
        M);
    if (auto e = runYosys(d.dir, "generic.ys", script, "generic.log", rep, record); !e.empty()) return e;
    GenericResult g;
    if (auto e = readStat(d.dir + "/generic_stat.json", M + "_core", g.cells); !e.empty()) return e;
    if (auto e = readLtp(d.dir + "/generic_ltp.txt", g.depth, &g.path); !e.empty()) return e;
    out.generic = g;
    return "";
  }

  Ice40Result r;
  // What is placed and routed: the module, or the top given in d.pnrTop.
  const std::string& P = d.pnrTop.empty() ? M : d.pnrTop;
  const std::vector<HdlPort>& pports = d.pnrTop.empty() ? d.ports : d.pnrPorts;
  std::string extra;
  for (const std::string& f : d.extraFiles) extra += " " + f;
  std::string pcf;  // mapped first: a module that does not fit the board fails before any tool runs
  if (opts.pnr && opts.board)
    if (auto e = mapPorts(*opts.board, P, pports, &pcf); !e.empty()) return e;
  std::string script = fmt::format(
      "read_verilog {0}.v\n"
      "synth_ice40 -top {0}_core\n"
      "tee -q -o ice40_core_stat.json stat -json\n"
      "tee -q -o ice40_core_ltp.txt ltp -noff\n"
      "write_json ice40_core_netlist.json\n",
      M);
  if (auto e = runYosys(d.dir, "ice40_core.ys", script, "ice40_core.log", rep, record); !e.empty()) return e;
  if (auto e = readStat(d.dir + "/ice40_core_stat.json", M + "_core", r.core); !e.empty()) return e;
  if (auto e = readLtp(d.dir + "/ice40_core_ltp.txt", r.levels, &r.path); !e.empty()) return e;
  {
    json net = json::parse(eda::readFile(d.dir + "/ice40_core_netlist.json"), nullptr, false);
    if (net.is_discarded()) return fmt::format("cannot parse the netlist '{}/ice40_core_netlist.json'", d.dir);
    std::string err;
    r.lutDepth = longestWeightedPath(net, M + "_core", {"SB_LUT4"}, &err);
    if (!err.empty()) return err;
  }
  if (!opts.pnr) {
    out.ice40 = r;
    return "";
  }

  r.pnr = true;
  r.top = P;
  bool scan = !opts.board;
  r.wrapper = scan ? "scan" : "direct";
  if (auto e = writeText(d.dir + "/" + P + "_pnr.v", wrapperVerilog(P, pports, scan)); !e.empty()) return e;
  if (opts.board) {
    r.pcf = P + ".pcf";
    if (auto e = writeText(d.dir + "/" + r.pcf, pcf); !e.empty()) return e;
  }
  std::string pnrScript = fmt::format(
      "read_verilog {0}.v{2} {1}_pnr.v\n"
      "synth_ice40 -top {1}_pnr -json {1}_pnr.json\n"
      "tee -q -o ice40_pnr_stat.json stat -json\n",
      M, P, extra);
  if (auto e = runYosys(d.dir, "ice40_pnr.ys", pnrScript, "ice40_pnr.log", rep, record); !e.empty()) return e;
  if (auto e = readStat(d.dir + "/ice40_pnr_stat.json", P + "_pnr", r.module); !e.empty()) return e;

  std::vector<double> fmaxes;
  std::vector<std::string> ascs;
  for (int seed : opts.seeds) {
    std::string log = fmt::format("nextpnr_seed{}.log", seed), rpt = fmt::format("nextpnr_seed{}.json", seed);
    std::vector<std::string> argv{"nextpnr-ice40", "--" + opts.device, "--package", opts.package, "--json",
                                  P + "_pnr.json", "--top", P + "_pnr", "--seed", std::to_string(seed), "--freq",
                                  fmt::format("{:g}", opts.freqMHz), "--timing-allow-fail", "--report", rpt};
    if (opts.board) {
      argv.insert(argv.end(), {"--pcf", r.pcf, "--asc", fmt::format("{}_seed{}.asc", P, seed)});
      ascs.push_back(fmt::format("{}_seed{}.asc", P, seed));
    }
    std::error_code ec;
    fs::remove(d.dir + "/" + log, ec);
    fs::remove(d.dir + "/" + rpt, ec);
    if (record) {
      std::string cmd;
      for (const auto& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
      rep.commands.push_back(cmd + " > " + log + " 2>&1");
    }
    eda::RunResult res = eda::run(argv, d.dir, log);
    if (!res.ok()) return toolFailure("nextpnr-ice40", res, d.dir + "/" + log);
    double f = readFmax(d.dir + "/" + rpt, d.dir + "/" + log);
    if (f <= 0) return fmt::format("nextpnr-ice40 reported no Fmax; log: {}/{}", d.dir, log);
    r.seeds.push_back({seed, f, log});
    fmaxes.push_back(f);
  }
  r.fmaxMHz = eda::median(fmaxes);
  if (opts.board) {
    // The bitstream of the seed whose Fmax is the median (the lower middle
    // one for an even count): the run the report's figure describes.
    std::vector<size_t> order(fmaxes.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return fmaxes[a] < fmaxes[b]; });
    size_t mid = order[(order.size() - 1) / 2];
    r.bitstream = P + ".bin";
    std::vector<std::string> argv{"icepack", ascs[mid], r.bitstream};
    if (record) rep.commands.push_back(fmt::format("icepack {} {} > icepack.log 2>&1", ascs[mid], r.bitstream));
    std::error_code ec;
    fs::remove(d.dir + "/icepack.log", ec);
    eda::RunResult res = eda::run(argv, d.dir, "icepack.log");
    if (!res.ok()) return toolFailure("icepack", res, d.dir + "/icepack.log");
  }
  out.ice40 = r;
  return "";
}

}  // namespace gapps::synth
