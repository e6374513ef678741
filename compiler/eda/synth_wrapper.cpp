// The place-and-route top around an emitted module (see synth.h, wrapperVerilog):
// its ports on pins as they are, or, when they do not fit a package, a scan chain.
#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "eda/synth.h"

namespace gapps::synth {

namespace {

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

}  // namespace gapps::synth
