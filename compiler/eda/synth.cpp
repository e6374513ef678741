// Synthesis reports with yosys and nextpnr-ice40: see synth.h.
//
// Each flow writes its yosys script into the selector's directory, runs it
// there (log to a file), and reads back what the script wrote with `tee -q -o`:
// stat -json (cells by type) and ltp -noff (the longest path). Nothing here
// scrapes yosys's console output, except nextpnr's "Max frequency" line as a
// fallback when its --report JSON is missing.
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

// Data bits of the inputs (inputs = true) or of the outputs, clk and rst aside.
long dataBits(const std::vector<HdlPort>& ports, bool inputs) {
  long n = 0;
  for (const HdlPort& p : ports)
    if (p.isInput == inputs && p.name != "clk" && p.name != "rst") n += p.width;
  return n;
}

}  // namespace

std::string wrapperVerilog(const std::string& module, const std::vector<HdlPort>& ports, bool scan) {
  auto range = [](long w) { return w == 1 ? std::string() : fmt::format("[{}:0] ", w - 1); };
  // Internal names carry a prefix that no port name starts with (one more
  // underscore until none does), so they cannot collide with the ports.
  std::string pre = "pnr_";
  for (bool clash = true; clash;) {
    clash = false;
    for (const HdlPort& p : ports)
      if (p.name.rfind(pre, 0) == 0) clash = true;
    if (clash) pre += "_";
  }
  auto q = [&](const std::string& n) { return pre + n; };
  std::string v = fmt::format(
      "// {0}_pnr: {0} for place and route, written by gapps synth. Every input of\n"
      "// {0} is registered here, so each path through {0}_core runs from a\n"
      "// register to {0}'s output registers and nextpnr's Fmax is the core's.\n",
      module);
  std::string conns;
  for (const HdlPort& p : ports)
    conns += fmt::format("{}    .{}({})", conns.empty() ? "" : ",\n", p.name, p.name == "clk" ? "clk" : q(p.name));
  std::string decls;
  for (const HdlPort& p : ports)
    if (p.name != "clk") decls += fmt::format("  {} {}{};\n", p.isInput ? "reg " : "wire", range(p.width), q(p.name));
  std::string inst = fmt::format("  {} {} (\n{}\n  );\nendmodule\n`default_nettype wire\n", module, q("dut"), conns);
  if (!scan) {
    v += fmt::format("// Ports: {}'s own, for the board's pins.\n`default_nettype none\nmodule {}_pnr (\n", module,
                     module);
    for (size_t i = 0; i < ports.size(); ++i)
      v += fmt::format("  {} wire {}{}{}\n", ports[i].isInput ? "input " : "output", range(ports[i].width),
                       ports[i].name, i + 1 < ports.size() ? "," : "");
    v += ");\n" + decls + "  always @(posedge clk) begin\n";
    for (const HdlPort& p : ports)
      if (p.isInput && p.name != "clk") v += fmt::format("    {} <= {};\n", q(p.name), p.name);
    v += "  end\n";
    for (const HdlPort& p : ports)
      if (!p.isInput) v += fmt::format("  assign {} = {};\n", p.name, q(p.name));
    return v + inst;
  }
  long ni = dataBits(ports, true), no = dataBits(ports, false);
  std::vector<std::string> ins, outs;
  for (const HdlPort& p : ports)
    if (p.name != "clk" && p.name != "rst") (p.isInput ? ins : outs).push_back(q(p.name));
  auto cat = [](const std::vector<std::string>& xs) {
    std::string s;
    for (const auto& x : xs) s += (s.empty() ? "" : ", ") + x;
    return "{" + s + "}";
  };
  std::string in = q("in"), out = q("out");
  v += fmt::format(
      "// Ports: a scan chain, so that any number of port bits fits a package:\n"
      "// scan_in shifts into the {} input bits (the first bit in ends up as the\n"
      "// MSB of the inputs concatenated in port order); scan_load copies the {}\n"
      "// output bits into a shift register that scan_out shifts out, MSB first.\n"
      "`default_nettype none\nmodule {}_pnr (\n  input  wire clk,\n  input  wire rst,\n"
      "  input  wire scan_in,\n  input  wire scan_load,\n  output wire scan_out\n);\n",
      ni, no, module);
  v += decls + fmt::format("  reg {}{};\n  reg {}{};\n", range(std::max(ni, 1L)), in, range(std::max(no, 1L)), out);
  v += "  always @(posedge clk) begin\n";
  for (const HdlPort& p : ports)
    if (p.name == "rst") v += fmt::format("    {} <= rst;\n", q("rst"));
  v += ni > 1 ? fmt::format("    {0} <= {{{0}[{1}:0], scan_in}};\n", in, ni - 2) : fmt::format("    {} <= scan_in;\n", in);
  if (!ins.empty()) v += fmt::format("    {} <= {};\n", cat(ins), in);
  if (no > 1)
    v += fmt::format("    {0} <= scan_load ? {1} : {{{0}[{2}:0], 1'b0}};\n", out, cat(outs), no - 2);
  else if (no == 1)
    v += fmt::format("    {} <= scan_load ? {} : 1'b0;\n", out, cat(outs));
  v += "  end\n";
  v += fmt::format("  assign scan_out = {}{};\n", out, no > 1 ? fmt::format("[{}]", no - 1) : "");
  return v + inst;
}

int longestWeightedPath(const json& netlist, const std::string& module, const std::vector<std::string>& weighted,
                        std::string* error) {
  if (!netlist.contains("modules") || !netlist["modules"].contains(module)) {
    *error = fmt::format("the netlist has no module '{}'", module);
    return 0;
  }
  const json& m = netlist["modules"][module];
  struct Cell {
    int weight = 0;
    bool ff = false;
    std::vector<long> inBits;
  };
  std::vector<Cell> cells;
  std::map<long, size_t> driver;  // signal bit -> cell driving it
  if (m.contains("cells")) {
    for (const auto& [name, c] : m["cells"].items()) {
      Cell cell;
      std::string type = c.value("type", "");
      cell.weight = std::find(weighted.begin(), weighted.end(), type) != weighted.end() ? 1 : 0;
      cell.ff = type.rfind("SB_DFF", 0) == 0 || type.rfind("$_DFF", 0) == 0 || type.rfind("$_SDFF", 0) == 0 ||
                type == "$dff" || type == "$sdff" || type == "$adff";
      const json& dirs = c.contains("port_directions") ? c["port_directions"] : json::object();
      if (!c.contains("connections")) continue;
      for (const auto& [port, bits] : c["connections"].items()) {
        std::string dir = dirs.contains(port) ? dirs[port].get<std::string>() : "input";
        for (const auto& b : bits) {
          if (!b.is_number_integer()) continue;  // constants "0", "1", "x"
          if (dir == "output")
            driver[b.get<long>()] = cells.size();
          else
            cell.inBits.push_back(b.get<long>());
        }
      }
      cells.push_back(std::move(cell));
    }
  }
  // depth[i]: weighted cells on the longest path ending at cell i, i included.
  // Iterative depth-first search (a chain of thousands of cells would overflow
  // the stack if recursive); each cell is finished once: O(cells + pins).
  std::vector<int> depth(cells.size(), 0);
  std::vector<char> state(cells.size(), 0);  // 0 new, 1 on the stack, 2 done
  int best = 0;
  for (size_t root = 0; root < cells.size(); ++root) {
    if (state[root]) continue;
    std::vector<std::pair<size_t, size_t>> stack{{root, 0}};
    state[root] = 1;
    while (!stack.empty()) {
      auto& [c, next] = stack.back();
      const Cell& cell = cells[c];
      bool pushed = false;
      while (!cell.ff && next < cell.inBits.size()) {
        auto it = driver.find(cell.inBits[next++]);
        if (it == driver.end() || cells[it->second].ff) continue;
        size_t d = it->second;
        if (state[d] == 1) {
          *error = fmt::format("combinational loop in module '{}'", module);
          return 0;
        }
        if (state[d] == 0) {
          state[d] = 1;
          stack.push_back({d, 0});
          pushed = true;
          break;
        }
      }
      if (pushed) continue;
      int in = 0;
      if (!cell.ff)
        for (long b : cell.inBits) {
          auto it = driver.find(b);
          if (it != driver.end() && !cells[it->second].ff) in = std::max(in, depth[it->second]);
        }
      depth[c] = in + cell.weight;
      best = std::max(best, depth[c]);
      state[c] = 2;
      stack.pop_back();
    }
  }
  return best;
}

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

// ---------------------------------------------------------------- reports

namespace {

const char* targetName(Target t) { return t == Target::Generic ? "generic" : "ice40"; }

std::string num(double v) {
  if (std::floor(v) == v && std::fabs(v) < 1e15) return fmt::format("{}", static_cast<long long>(v));
  return fmt::format("{:.1f}", v);
}

// A row of the side-by-side table: a label and one value per selector
// (nullopt: not measured).
struct Row {
  std::string label;
  std::vector<std::optional<double>> values;
  bool section = false;  // a heading line, no values
  std::string key;       // the JSON name of its ratio, e.g. "generic.depth"
};

std::vector<Row> buildRows(const Report& r) {
  std::vector<Row> rows;
  auto add = [&](std::string key, std::string label, auto get) {
    Row row{std::move(label), {}, false, std::move(key)};
    for (const SelectorResult& s : r.selectors) row.values.push_back(get(s));
    rows.push_back(row);
  };
  auto heading = [&](std::string label) { rows.push_back(Row{std::move(label), {}, true, ""}); };
  std::set<std::string> types;
  const std::string& M = r.module;
  if (r.options.target == Target::Generic) {
    for (const auto& s : r.selectors)
      if (s.generic)
        for (const auto& [t, c] : s.generic->cells.byType) types.insert(t);
    heading(fmt::format("generic: synth -flatten -top {}_core", M));
    add("generic.cells", "cells", [](const SelectorResult& s) -> std::optional<double> {
      return s.generic ? std::optional<double>(s.generic->cells.total) : std::nullopt;
    });
    for (const auto& t : types)
      add("generic.cellsByType." + t, "  " + t, [t](const SelectorResult& s) -> std::optional<double> {
        return s.generic ? std::optional<double>(s.generic->cells.count(t)) : std::nullopt;
      });
    add("generic.depth", "depth (ltp -noff)", [](const SelectorResult& s) -> std::optional<double> {
      return s.generic ? std::optional<double>(s.generic->depth) : std::nullopt;
    });
    return rows;
  }
  for (const auto& s : r.selectors)
    if (s.ice40)
      for (const auto& [t, c] : s.ice40->core.byType) types.insert(t);
  auto ice = [](auto f) {
    return [f](const SelectorResult& s) -> std::optional<double> {
      return s.ice40 ? std::optional<double>(f(*s.ice40)) : std::nullopt;
    };
  };
  heading(fmt::format("ice40 core: synth_ice40 -top {}_core", M));
  add("ice40.core.cells", "cells", ice([](const Ice40Result& x) { return x.core.total; }));
  for (const auto& t : types)
    add("ice40.core.cellsByType." + t, "  " + t, ice([t](const Ice40Result& x) { return x.core.count(t); }));
  add("ice40.core.lutDepth", "LUT depth (SB_LUT4 on the longest path)", ice([](const Ice40Result& x) { return x.lutDepth; }));
  add("ice40.core.levels", "logic levels (ltp -noff, all cells)", ice([](const Ice40Result& x) { return x.levels; }));
  bool pnr = false;
  std::string wrapper, top = M;
  for (const auto& s : r.selectors)
    if (s.ice40 && s.ice40->pnr) {
      pnr = true;
      wrapper = s.ice40->wrapper;
      if (!s.ice40->top.empty()) top = s.ice40->top;
    }
  if (!pnr) return rows;
  heading(fmt::format("ice40 module {0} in its {1} wrapper: synth_ice40 -top {0}_pnr", top, wrapper));
  add("ice40.module.cells", "cells", ice([](const Ice40Result& x) { return x.module.total; }));
  add("ice40.module.lut4", "  SB_LUT4", ice([](const Ice40Result& x) { return x.module.count("SB_LUT4"); }));
  add("ice40.module.carry", "  SB_CARRY", ice([](const Ice40Result& x) { return x.module.count("SB_CARRY"); }));
  add("ice40.module.dff", "  flip-flops (SB_DFF*)", ice([](const Ice40Result& x) { return x.module.countPrefix("SB_DFF"); }));
  heading(fmt::format("place and route: nextpnr-ice40 --{} --package {} --freq {:g}", r.options.device,
                      r.options.package, r.options.freqMHz));
  for (size_t i = 0; i < r.options.seeds.size(); ++i)
    add(fmt::format("ice40.fmaxMHz.seed{}", r.options.seeds[i]), fmt::format("Fmax, seed {} (MHz)", r.options.seeds[i]),
        ice([i](const Ice40Result& x) { return i < x.seeds.size() ? x.seeds[i].fmaxMHz : 0.0; }));
  add("ice40.fmaxMHz",
      r.options.seeds.size() == 1 ? std::string("Fmax (MHz)")
                                  : fmt::format("Fmax, median of {} seeds (MHz)", r.options.seeds.size()),
      ice([](const Ice40Result& x) { return x.fmaxMHz; }));
  return rows;
}

bool hasRatio(const Report& r) {
  return r.selectors.size() == 2 && r.selectors[0].selector == "linear" && r.selectors[1].selector == "log";
}

std::string ratio(const std::optional<double>& lin, const std::optional<double>& log) {
  if (!lin || !log || *lin == 0) return "-";
  return fmt::format("{:.2f}", *log / *lin);
}

std::string indent(const std::string& text, const std::string& pad) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out += pad + line + "\n";
  return out;
}

// " after -O, of 22" after the pair count of an optimised report: "9 pairs after -O, of 22".
std::string optimizedNote(const Report& r) {
  return r.optimized ? fmt::format(" after -O, of {}", r.pairsBeforeOptimize) : "";
}

}  // namespace

std::string formatText(const Report& r) {
  std::string out = fmt::format("gapps synth: {} (module {}, {} pair{}{}), target {}\n\n", r.source, r.module, r.pairs,
                                r.pairs == 1 ? "" : "s", optimizedNote(r), targetName(r.options.target));
  if (!r.command.empty()) out += "command: " + r.command + "\n\n";
  std::vector<Row> rows = buildRows(r);
  size_t w = 8;
  for (const Row& row : rows)
    if (!row.section) w = std::max(w, row.label.size() + 2);
  bool ratioCol = hasRatio(r);
  std::string head = fmt::format("{:<{}}", "", w);
  for (const auto& s : r.selectors) head += fmt::format("  {:>9}", s.selector);
  if (ratioCol) head += fmt::format("  {:>10}", "log/linear");
  out += head + "\n";
  for (const Row& row : rows) {
    if (row.section) {
      out += row.label + "\n";
      continue;
    }
    std::string line = fmt::format("  {:<{}}", row.label, w - 2);
    for (const auto& v : row.values) line += fmt::format("  {:>9}", v ? num(*v) : "-");
    if (ratioCol) line += fmt::format("  {:>10}", ratio(row.values[0], row.values[1]));
    out += line + "\n";
  }
  for (const auto& s : r.selectors) {
    const PathEnds* p = s.generic ? &s.generic->path : s.ice40 ? &s.ice40->path : nullptr;
    if (p && !p->from.empty()) out += fmt::format("longest path ({}): {} -> {}\n", s.selector, p->from, p->to);
  }
  for (const auto& s : r.selectors)
    if (s.ice40 && !s.ice40->bitstream.empty())
      out += fmt::format("bitstream ({}): {}/{} (pins: {}/{})\n", s.selector, s.dir, s.ice40->bitstream, s.dir,
                         s.ice40->pcf);
  out += "\ntools\n";
  for (const auto& [tool, v] : r.tools) out += fmt::format("  {}: {}\n", tool, v);
  out += "commands, run in each selector's directory\n";
  for (const auto& c : r.commands) out += "  " + c + "\n";
  for (const auto& [name, text] : r.scripts) out += "script " + name + "\n" + indent(text, "  ");
  if (r.workDirKept) {
    out += "work directory (Verilog, scripts, logs): " + r.workDir + "\n";
    for (const auto& s : r.selectors) out += fmt::format("  {}: {}\n", s.selector, s.dir);
  } else {
    out += "logs: removed with the temporary work directory (give -o DIR to keep them)\n";
  }
  return out;
}

json toJson(const Report& r) {
  json j;
  j["source"] = r.source;
  j["module"] = r.module;
  j["pairs"] = r.pairs;
  j["optimized"] = r.optimized;
  j["command"] = r.command;
  if (r.optimized) j["pairsBeforeOptimize"] = r.pairsBeforeOptimize;
  j["target"] = targetName(r.options.target);
  j["tools"] = r.tools;
  j["scripts"] = r.scripts;
  j["commands"] = r.commands;
  j["workDir"] = r.workDirKept ? json(r.workDir) : json(nullptr);
  if (r.options.target == Target::Ice40 && r.options.pnr) {
    j["pnr"] = {{"device", r.options.device},
                {"package", r.options.package},
                {"freqMHz", r.options.freqMHz},
                {"seeds", r.options.seeds},
                {"board", r.options.board ? json(r.options.board->name) : json(nullptr)}};
  }
  auto cellsJson = [](const Cells& c) { return json{{"total", c.total}, {"byType", c.byType}}; };
  json sel = json::object();
  for (const SelectorResult& s : r.selectors) {
    json x;
    if (r.workDirKept) x["dir"] = s.dir;
    auto pathJson = [](const PathEnds& p) { return json{{"from", p.from}, {"to", p.to}}; };
    if (s.generic)
      x["generic"] = {
          {"cells", cellsJson(s.generic->cells)}, {"depth", s.generic->depth}, {"longestPath", pathJson(s.generic->path)}};
    if (s.ice40) {
      const Ice40Result& i = *s.ice40;
      x["ice40"]["core"] = {{"cells", cellsJson(i.core)},
                            {"lut4", i.core.count("SB_LUT4")},
                            {"carry", i.core.count("SB_CARRY")},
                            {"lutDepth", i.lutDepth},
                            {"levels", i.levels},
                            {"longestPath", pathJson(i.path)}};
      if (i.pnr) {
        json seeds = json::array();
        for (const auto& sd : i.seeds) seeds.push_back({{"seed", sd.seed}, {"fmaxMHz", sd.fmaxMHz}});
        x["ice40"]["module"] = {{"wrapper", i.wrapper},
                                {"top", i.top},
                                {"cells", cellsJson(i.module)},
                                {"lut4", i.module.count("SB_LUT4")},
                                {"carry", i.module.count("SB_CARRY")},
                                {"dff", i.module.countPrefix("SB_DFF")},
                                {"seeds", seeds},
                                {"fmaxMHz", i.fmaxMHz}};
        if (!i.bitstream.empty() && r.workDirKept) {
          x["ice40"]["module"]["bitstream"] = s.dir + "/" + i.bitstream;
          x["ice40"]["module"]["pcf"] = s.dir + "/" + i.pcf;
        }
      }
    }
    sel[s.selector] = x;
  }
  j["selectors"] = sel;
  if (hasRatio(r)) {
    json ratios = json::object();
    for (const Row& row : buildRows(r)) {
      if (row.section || !row.values[0] || !row.values[1] || *row.values[0] == 0) continue;
      ratios[row.key] = *row.values[1] / *row.values[0];
    }
    j["ratioLogOverLinear"] = ratios;
  }
  return j;
}

std::string formatMarkdown(const Report& r) {
  std::string out = fmt::format("## gapps synth: `{}` ({} pair{}{}, target {})\n\n", r.module, r.pairs,
                                r.pairs == 1 ? "" : "s", optimizedNote(r), targetName(r.options.target));
  out += fmt::format("Source: `{}`.\n\n", r.source);
  if (!r.command.empty()) out += fmt::format("Command: `{}`.\n\n", r.command);
  bool ratioCol = hasRatio(r);
  std::string head = "| |", rule = "|---|";
  for (const auto& s : r.selectors) {
    head += " " + s.selector + " |";
    rule += "---:|";
  }
  if (ratioCol) {
    head += " log/linear |";
    rule += "---:|";
  }
  out += head + "\n" + rule + "\n";
  for (const Row& row : buildRows(r)) {
    if (row.section) {
      out += "| **" + row.label + "** |";
      for (size_t i = 0; i < r.selectors.size() + (ratioCol ? 1 : 0); ++i) out += " |";
      out += "\n";
      continue;
    }
    std::string label = row.label;
    size_t lead = label.find_first_not_of(' ');
    label = (lead > 0 ? std::string("&nbsp;&nbsp;") : std::string()) + label.substr(lead);
    std::string line = "| " + label + " |";
    for (const auto& v : row.values) line += " " + (v ? num(*v) : std::string("-")) + " |";
    if (ratioCol) line += " " + ratio(row.values[0], row.values[1]) + " |";
    out += line + "\n";
  }
  out += "\nTools: ";
  bool first = true;
  for (const auto& [tool, v] : r.tools) {
    out += (first ? "" : "; ") + v;
    first = false;
  }
  out += ".\n\nCommands (in each selector's directory):\n\n```\n";
  for (const auto& c : r.commands) out += c + "\n";
  out += "```\n";
  for (const auto& [name, text] : r.scripts) out += "\n`" + name + "`:\n\n```\n" + text + "```\n";
  return out;
}

}  // namespace gapps::synth
