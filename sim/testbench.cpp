// The self-checking Verilog test bench and its golden vectors: see testbench.h.
//
// The bench drives the clock with explicit delays (inputs at t, rising edge at
// t+5, check at t+6, falling edge at t+10), so it needs nothing beyond
// Verilog-2005 and reads the same under every simulator. Comparisons use !==
// so that an X or Z output counts as a mismatch.
#include "sim/testbench.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "ir/eval.h"
#include "sim/vectors.h"
#include "verilog/verilog.h"
#include "verilog/verilog_names.h"

namespace gapps::sim {

namespace {

// The most pairs one choice of block b can name: 1 per pair, a product's
// parts' summed (EvalResult::chosen). O(tree).
size_t maxChosen(const Program& p, const Block& b) {
  size_t most = 0;
  for (const Item& it : b.items) {
    size_t n = 1;
    if (it.kind == Item::ProductItem) {
      n = 0;
      for (const Block& part : p.products[it.index].parts) n += maxChosen(p, part);
    }
    most = std::max(most, n);
  }
  return std::max<size_t>(most, 1);
}

// A Verilog string literal for s (IEEE 1364-2005 3.6: \", \\, \n, \t, \ooo).
std::string vlogString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u >= 0x7f) {
      out += fmt::format("\\{:03o}", u);
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// Text inside a $display format string: % and the string escapes doubled.
std::string displaySafe(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '%') out += "%%";
    else if (c == '"' || c == '\\') out += std::string("\\") + c;
    else out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? ' ' : c;
  }
  return out;
}

std::string decl(int w, bool isSigned) {
  std::string s = isSigned ? "signed " : "";
  if (w > 1 || isSigned) s += fmt::format("[{}:0] ", w - 1);
  return s;
}

// Appends the low w bits of v to a most-significant-first bit string.
void appendBits(std::string& bits, uint64_t v, int w) {
  for (int b = w - 1; b >= 0; --b) bits += ((v >> b) & 1) ? '1' : '0';
}

std::string toHex(const std::string& bits) {
  size_t pad = (4 - bits.size() % 4) % 4;
  std::string b = std::string(pad, '0') + bits, out;
  for (size_t i = 0; i < b.size(); i += 4) {
    int d = (b[i] - '0') * 8 + (b[i + 1] - '0') * 4 + (b[i + 2] - '0') * 2 + (b[i + 3] - '0');
    out += "0123456789abcdef"[d];
  }
  return out;
}

int bitsFor(uint64_t maxValue) {
  int w = 1;
  while (w < 64 && (maxValue >> w) != 0) ++w;
  return w;
}

}  // namespace

Testbench generateTestbench(const Program& p, const VerilogNames& names, const TestbenchOptions& o) {
  Testbench t;
  t.module = names.module + "_tb";
  t.tbFile = t.module + ".v";
  t.vectorFile = names.module + "_vectors.hex";
  const size_t ni = p.inputs().size(), nf = p.fields().size(), np = p.pairs.size();
  std::vector<int> iw, fw;
  std::vector<bool> is, fs;
  for (const InputDecl& in : p.inputs()) {
    iw.push_back(in.type.kind == VType::Bool ? 1 : in.type.width);
    is.push_back(in.type.kind == VType::Int && in.type.isSigned);
  }
  for (size_t f = 0; f < nf; ++f) {
    fw.push_back(fieldPortWidth(p, f));
    fs.push_back(p.fields()[f].type.kind == VType::Int && p.fields()[f].type.isSigned);
  }
  const int pw = bitsFor(np);  // holds pair + 1 in 0..np
  // The chosen pairs a row names: 1 for a flat program; for a factored one the
  // most a choice can hold, one per part along a product (EvalResult::chosen).
  const size_t slots = maxChosen(p, p.topBlock());
  int inW = 1, outW = 1 + pw * static_cast<int>(slots);
  for (int w : iw) inW += w;
  for (int w : fw) outW += w;
  const int rowW = inW + outW;

  // ---- the vectors ----------------------------------------------------------------
  Evaluator ev(p);
  VectorSource src(p.inputs(), o.seed, o.vectors);
  std::vector<uint64_t> dflt(nf, 0);
  for (size_t f = 0; f < nf; ++f)
    if (p.fields()[f].type.kind != VType::Str) dflt[f] = rawBits(p.fields()[f].dflt, fw[f]);
  std::vector<i128> in;
  std::string hex;
  uint64_t done = 0, resets = 0;
  bool resetHere = false;
  uint64_t lastResetAt = ~uint64_t{0};
  while (done < o.vectors) {
    resetHere = resets < 2 || (o.resetEvery && done > 0 && done % o.resetEvery == 0 && lastResetAt != done);
    std::string bits;
    if (resetHere) {
      src.side(in);
      if (resets >= 2) lastResetAt = done;
      ++resets;
      bits += '1';
      for (size_t i = 0; i < ni; ++i) appendBits(bits, rawBits(in[i], iw[i]), iw[i]);
      for (size_t f = 0; f < nf; ++f) appendBits(bits, dflt[f], fw[f]);
      bits += '0';
      for (size_t j = 0; j < slots; ++j) appendBits(bits, 0, pw);
    } else {
      src.next(in);
      EvalResult r = ev.run(in);
      bits += '0';
      for (size_t i = 0; i < ni; ++i) appendBits(bits, rawBits(in[i], iw[i]), iw[i]);
      for (size_t f = 0; f < nf; ++f) appendBits(bits, rawBits(r.fields[f], fw[f]), fw[f]);
      bits += r.error ? '1' : '0';
      // The pairs chosen (one per part of a product), each + 1, 0 past them.
      for (size_t j = 0; j < slots; ++j)
        appendBits(bits, j < r.chosen.size() ? static_cast<uint64_t>(r.chosen[j]) + 1 : 0, pw);
      ++done;
    }
    hex += toHex(bits) + "\n";
  }
  t.rows = done + resets;
  t.hex = fmt::format("// {}: golden vectors for {}, computed by gapps {}'s reference evaluator.\n",
                      t.vectorFile, t.tbFile, o.toolVersion) +
          fmt::format("// {} rows of {} bits: {{rst, inputs, expected fields, error, pair + 1{}}}; {}.\n", t.rows,
                      rowW, slots == 1 ? "" : fmt::format(" per part, {} of them", slots), src.describe()) +
          hex;

  // ---- the bench ----------------------------------------------------------------------
  // The bench's own names (ROWS, rows, exp_<field>, i, ...) are written as
  // markers and given their spelling at the end: a name a port already has gets
  // underscores appended, so no program's port names can collide with them.
  auto I = [](const std::string& n) { return "\x01" + n + "\x02"; };
  const std::string ROWS = I("ROWS"), ROW_BITS = I("ROW_BITS"), SHOW = I("SHOW"), rowsN = I("rows"),
                    vfile = I("vector_file"), rowRst = I("row_rst"), expErr = I("exp_error"),
                    heldErr = I("held_error"), expPair = I("exp_pair"), dut = I("dut"), conds = I("circuit_conds"),
                    firstTrue = I("first_true"), iN = I("i"), vecs = I("vectors"), mism = I("mismatches"),
                    rowBad = I("row_bad");
  std::vector<std::string> expF, heldF, strF;
  for (size_t f = 0; f < nf; ++f) {
    expF.push_back(I("exp_" + names.fields[f]));
    heldF.push_back(I("held_" + names.fields[f]));
    strF.push_back(I("str_" + names.fields[f]));
  }

  std::string s;
  const std::string& src0 = p.module->mainFile;
  s += fmt::format("// {}: generated by gapps {} from {}; do not edit.\n", t.tbFile, o.toolVersion, commentSafe(src0));
  s += fmt::format("// Regenerate with: gapps testbench {} --vectors {} --seed {}{}{}\n", commentSafe(src0), o.vectors,
                   o.seed, o.selector.empty() ? "" : " --selector " + o.selector, o.noFactor ? " --no-factor" : "");
  s += "//\n";
  s += fmt::format("// A self-checking test bench for module {} ({}.v). Its golden vectors, in\n", names.module,
                   names.module);
  s += fmt::format("// {}, were computed by the reference evaluator: {} vectors and {} reset\n", t.vectorFile, done,
                   resets);
  s += "// cycles. Each row is driven for one clock; just before the rising edge the outputs\n";
  s += "// must not have moved since the last edge (registered outputs, synchronous reset),\n";
  s += "// just after it they must be this row's (one clock of latency). Prints\n";
  s += "// `N vectors, M mismatches`, then PASS or FAIL. With Icarus Verilog, in this directory:\n";
  s += fmt::format("//   iverilog -g2005 -o {} {} {}.v && vvp {}\n", t.module, t.tbFile, names.module, t.module);
  s += "// +vectors=FILE reads another vector file; -DGAPPS_TB_NO_PROBE drops the references to\n";
  s += "// dut.core.p<k>_<goal>_cond (used to report the pair the circuit chose), e.g. for a netlist.\n";
  s += "`timescale 1ns / 1ps\n`default_nettype none\n\n";
  s += fmt::format("module {};\n", t.module);
  s += fmt::format("    localparam {} = {};\n", ROWS, t.rows);
  s += fmt::format("    localparam {} = {};\n", ROW_BITS, rowW);
  s += fmt::format("    localparam {} = 10;  // mismatches printed in full\n\n", SHOW);
  s += fmt::format("    reg [{}-1:0] {} [0:{}-1];\n", ROW_BITS, rowsN, ROWS);
  s += fmt::format("    reg [8*1024-1:0] {};\n\n", vfile);
  s += "    reg clk = 1'b0;\n    reg rst = 1'b1;\n";
  for (size_t i = 0; i < ni; ++i) s += fmt::format("    reg {}{} = 0;\n", decl(iw[i], is[i]), names.inputs[i]);
  for (size_t f = 0; f < nf; ++f) s += fmt::format("    wire {}{};\n", decl(fw[f], fs[f]), names.fields[f]);
  s += "    wire error;\n\n";
  s += "    // This row's expected outputs, and the outputs held since the last edge.\n";
  s += fmt::format("    reg {};\n", rowRst);
  for (size_t f = 0; f < nf; ++f) s += fmt::format("    reg {}{}, {};\n", decl(fw[f], fs[f]), expF[f], heldF[f]);
  s += fmt::format("    reg {}, {};\n", expErr, heldErr);
  if (slots == 1)
    s += fmt::format("    reg [{}:0] {};  // pair + 1; 0: no pair applies\n\n", pw - 1, expPair);
  else
    s += fmt::format("    reg [{}:0] {};  // {} x (pair + 1): the pair of each part chosen, 0 past them\n\n",
                     pw * static_cast<int>(slots) - 1, expPair, slots);

  s += fmt::format("    {} {} (\n        .clk(clk),\n        .rst(rst)", names.module, dut);
  for (size_t i = 0; i < ni; ++i) s += fmt::format(",\n        .{}({})", names.inputs[i], names.inputs[i]);
  for (size_t f = 0; f < nf; ++f) s += fmt::format(",\n        .{}({})", names.fields[f], names.fields[f]);
  s += ",\n        .error(error)\n    );\n\n";

  // String tables, for readable messages.
  for (size_t f = 0; f < nf; ++f) {
    if (p.fields()[f].type.kind != VType::Str) continue;
    const auto& table = p.stringTables[f];
    size_t len = 1;
    for (const auto& str : table) len = std::max(len, str.size());
    s += fmt::format("    // {}'s string table\n", commentSafe(p.fields()[f].name));
    s += fmt::format("    function [{}:0] {};\n        input [{}:0] index;\n        begin\n", 8 * len - 1, strF[f],
                     fw[f] - 1);
    s += "            case (index)\n";
    for (size_t k = 0; k < table.size(); ++k) s += fmt::format("                {}: {} = {};\n", k, strF[f], vlogString(table[k]));
    s += fmt::format("                default: {} = \"?\";\n", strF[f]);
    s += "            endcase\n        end\n    endfunction\n\n";
  }

  if (np > 0) {
    s += "`ifndef GAPPS_TB_NO_PROBE\n";
    s += "    // The pair conditions inside the design: the first true one is the pair it chose.\n";
    s += fmt::format("    wire [{}:0] {} = {{", np - 1, conds);
    for (size_t k = np; k-- > 0;)
      s += fmt::format("{}{}.{}.{}{}", (np - 1 - k) % 4 == 0 && k + 1 != np ? "\n        " : "", dut,
                       names.coreInst, names.condWire(k), k ? ", " : "");
    s += "};\n";
    s += fmt::format("    function integer {};\n        input [{}:0] c;\n        integer k;\n", firstTrue, np - 1);
    s += fmt::format("        begin\n            {} = -1;\n", firstTrue);
    s += fmt::format("            for (k = {}; k >= 0; k = k - 1)\n", np - 1);
    s += fmt::format("                if (c[k]) {} = k;\n        end\n    endfunction\n", firstTrue);
    s += "`endif\n\n";
  }

  // Field values as text: a decimal (signed where declared), true/false, or a string.
  auto valueFmt = [&](size_t f) -> std::string {
    const TypeSpec& ty = p.fields()[f].type;
    if (ty.kind == VType::Bool) return "%0s";
    if (ty.kind == VType::Str) return "%0d \\\"%0s\\\"";
    return "%0d";
  };
  auto valueArgs = [&](size_t f, const std::string& v) -> std::string {
    const TypeSpec& ty = p.fields()[f].type;
    if (ty.kind == VType::Bool) return fmt::format("{} ? \"true\" : \"false\"", v);
    if (ty.kind == VType::Str) return fmt::format("{}, {}({})", v, strF[f], v);
    return v;
  };
  // One $display of the outputs; `vals` names each field's value, `err` the error's.
  auto outputsLine = [&](const std::string& label, const std::vector<std::string>& vals, const std::string& err) {
    std::string f1 = "  " + label, args;
    for (size_t f = 0; f < nf; ++f) {
      f1 += fmt::format(" {}={}", displaySafe(p.fields()[f].name), valueFmt(f));
      args += ", " + valueArgs(f, vals[f]);
    }
    f1 += " error=%0s";
    args += fmt::format(", {} ? \"true\" : \"false\"", err);
    return fmt::format("                $display(\"{}\"{});\n", f1, args);
  };
  std::string inFmt = "  inputs    rst=%0d", inArgs = ", rst";
  for (size_t i = 0; i < ni; ++i) {
    bool b = p.inputs()[i].type.kind == VType::Bool;
    inFmt += fmt::format(" {}={}", displaySafe(p.inputs()[i].name), b ? "%0s" : "%0d");
    inArgs += b ? fmt::format(", {} ? \"true\" : \"false\"", names.inputs[i]) : ", " + names.inputs[i];
  }

  // A mismatch report's head: count it (once per row) and print its first lines.
  auto mismatchHead = [&](const std::string& cond, const std::string& when) {
    std::string c = fmt::format("            if ({}) begin\n", cond);
    c += fmt::format("                if (!{}) {} = {} + 1;\n", rowBad, mism, mism);
    c += fmt::format("                {} = 1'b1;\n", rowBad);
    c += fmt::format("                if ({} <= {}) begin\n", mism, SHOW);
    c += fmt::format("                $display(\"mismatch %0d: row %0d (%0s), {}\", {}, {}, {} ? \"a reset row\" : "
                     "\"a vector\");\n",
                     when, mism, iN, rowRst);
    c += fmt::format("                $display(\"{}\"{});\n", inFmt, inArgs);
    return c;
  };
  auto differs = [&](const std::vector<std::string>& want, const std::string& wantErr) {
    std::string c;
    for (size_t f = 0; f < nf; ++f) c += fmt::format("{} !== {} || ", names.fields[f], want[f]);
    return c + fmt::format("error !== {}", wantErr);
  };

  // Before the edge: nothing may have moved since the last edge.
  std::string before = mismatchHead(differs(heldF, heldErr), "before the clock edge: the outputs changed without a clock edge");
  before += outputsLine("held     ", heldF, heldErr);
  before += outputsLine("now      ", names.fields, "error");
  before += "                end\n            end\n";

  // After the edge: this row's expected values.
  std::string after = mismatchHead(differs(expF, expErr), "after the clock edge");
  after += outputsLine("expected ", expF, expErr);
  after += fmt::format(
      "                if ({0} == 0) $display(\"            %0s\", {1} ? \"the defaults, in reset\" : "
      "\"no pair applies: error\");\n"
      "                else $display(\"            pair %0d\", {0} - 1);\n",
      slots == 1 ? expPair : fmt::format("{}[{}:{}]", expPair, pw * static_cast<int>(slots) - 1,
                                          pw * static_cast<int>(slots - 1)),
      rowRst);
  if (slots > 1) {
    // The other parts' pairs of a product, as `gapps reduce` numbers them.
    for (size_t j = 1; j < slots; ++j) {
      const int hi = pw * static_cast<int>(slots - j) - 1, lo = hi - pw + 1;
      after += fmt::format("                if ({0}[{1}:{2}] != 0) $display(\"            and pair %0d\", {0}[{1}:{2}] - 1);\n",
                           expPair, hi, lo);
    }
  }
  after += outputsLine("actual   ", names.fields, "error");
  if (np > 0) {
    after += "`ifndef GAPPS_TB_NO_PROBE\n";
    after += fmt::format(
        "                $display(\"            the first true condition in the circuit: %0d (-1: none)\", {}({}));\n",
        firstTrue, conds);
    after += "`endif\n";
  }
  after += "                end\n            end\n";

  s += fmt::format("    integer {}, {}, {};\n    reg {};\n\n", iN, vecs, mism, rowBad);
  s += "    initial begin\n";
  s += fmt::format("        if (!$value$plusargs(\"vectors=%s\", {0})) {0} = \"{1}\";\n", vfile, t.vectorFile);
  s += fmt::format("        $readmemh({}, {});\n", vfile, rowsN);
  s += fmt::format("        {} = 0;\n        {} = 0;\n", vecs, mism);
  s += fmt::format("        for ({0} = 0; {0} < {1}; {0} = {0} + 1) begin\n", iN, ROWS);
  s += fmt::format("            {} = 1'b0;\n", rowBad);
  std::string lhs = "{rst";
  for (size_t i = 0; i < ni; ++i) lhs += ", " + names.inputs[i];
  lhs += "}";
  std::string elhs = "{";
  for (size_t f = 0; f < nf; ++f) elhs += expF[f] + ", ";
  elhs += expErr + ", " + expPair + "}";
  s += fmt::format("            {} = {}[{}][{}-1:{}];\n", lhs, rowsN, iN, ROW_BITS, outW);
  s += fmt::format("            {} = {}[{}][{}:0];\n", elhs, rowsN, iN, outW - 1);
  s += fmt::format("            {} = rst;\n", rowRst);
  s += "            #1;\n";
  s += "            // The state before the first reset is unknown: row 0 is not checked before its edge.\n";
  s += fmt::format("            if ({} > 0) begin\n", iN);
  s += before;
  s += "            end\n";
  s += "            #4 clk = 1'b1;\n            #1;\n";
  s += after;
  for (size_t f = 0; f < nf; ++f) s += fmt::format("            {} = {};\n", heldF[f], names.fields[f]);
  s += fmt::format("            {} = error;\n", heldErr);
  s += fmt::format("            if (!{}) {} = {} + 1;\n", rowRst, vecs, vecs);
  s += "            #4 clk = 1'b0;\n";
  s += "        end\n";
  s += fmt::format("        $display(\"%0d vectors, %0d mismatches\", {}, {});\n", vecs, mism);
  s += fmt::format("        if ({} == 0) $display(\"PASS\");\n        else $display(\"FAIL\");\n", mism);
  s += "        $finish;\n    end\nendmodule\n\n`default_nettype wire\n";

  // Spell the markers: each distinct name once, avoiding the design's port and module names.
  std::set<std::string> taken = {"clk", "rst", "error", names.module, names.core, t.module};
  taken.insert(names.inputs.begin(), names.inputs.end());
  taken.insert(names.fields.begin(), names.fields.end());
  std::map<std::string, std::string> spelled;
  for (size_t at = 0; (at = s.find('\x01', at)) != std::string::npos;) {
    size_t end = s.find('\x02', at);
    std::string name = s.substr(at + 1, end - at - 1);
    auto it = spelled.find(name);
    if (it == spelled.end()) {
      std::string id = name;
      while (taken.count(id)) id += "_";
      taken.insert(id);
      it = spelled.emplace(name, id).first;
    }
    s.replace(at, end - at + 1, it->second);
    at += it->second.size();
  }
  t.tb = std::move(s);
  return t;
}

}  // namespace gapps::sim
