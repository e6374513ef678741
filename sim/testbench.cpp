// The self-checking Verilog test bench and its golden vectors: see testbench.h.
//
// The bench drives the clock with explicit delays (inputs at t, rising edge at
// t+5, check at t+6, falling edge at t+10), so it needs nothing beyond
// Verilog-2005 and reads the same under every simulator. Comparisons use !==
// so that an X or Z output counts as a mismatch.
#include "testbench.h"

#include <fmt/format.h>

#include <algorithm>

#include "eval.h"
#include "vectors.h"
#include "verilog.h"

namespace gapps::sim {

namespace {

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

// Text safe inside a // comment.
std::string commentSafe(const std::string& s) {
  std::string out;
  for (char c : s) out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? ' ' : c;
  return out;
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
  int inW = 1, outW = 1 + pw;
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
      appendBits(bits, 0, pw);
    } else {
      src.next(in);
      EvalResult r = ev.run(in);
      bits += '0';
      for (size_t i = 0; i < ni; ++i) appendBits(bits, rawBits(in[i], iw[i]), iw[i]);
      for (size_t f = 0; f < nf; ++f) appendBits(bits, rawBits(r.fields[f], fw[f]), fw[f]);
      bits += r.error ? '1' : '0';
      appendBits(bits, static_cast<uint64_t>(r.pair + 1), pw);
      ++done;
    }
    hex += toHex(bits) + "\n";
  }
  t.rows = done + resets;
  t.hex = fmt::format("// {}: golden vectors for {}, computed by gapps {}'s reference evaluator.\n",
                      t.vectorFile, t.tbFile, o.toolVersion) +
          fmt::format("// {} rows of {} bits: {{rst, inputs, expected fields, error, pair + 1}}; {}.\n", t.rows,
                      rowW, src.describe()) +
          hex;

  // ---- the bench ----------------------------------------------------------------------
  std::string& s = t.tb;
  const std::string& src0 = p.module->mainFile;
  s += fmt::format("// {}: generated by gapps {} from {}; do not edit.\n", t.tbFile, o.toolVersion, commentSafe(src0));
  s += fmt::format("// Regenerate with: gapps testbench {} --vectors {} --seed {}{}\n", commentSafe(src0), o.vectors,
                   o.seed, o.selector.empty() ? "" : " --selector " + o.selector);
  s += "//\n";
  s += fmt::format("// A self-checking test bench for module {} ({}.v). Its golden vectors, in\n", names.module,
                   names.module);
  s += fmt::format("// {}, were computed by the reference evaluator: {} vectors and {} reset\n", t.vectorFile, done,
                   resets);
  s += "// cycles. Each row is driven for one clock; just before the rising edge the outputs\n";
  s += "// must still hold the previous row's values (registered outputs, synchronous reset),\n";
  s += "// just after it this row's (one clock of latency). Prints `N vectors, M mismatches`,\n";
  s += "// then PASS or FAIL. With Icarus Verilog, in this directory:\n";
  s += fmt::format("//   iverilog -g2005 -o {} {} {}.v && vvp {}\n", t.module, t.tbFile, names.module, t.module);
  s += "// +vectors=FILE reads another vector file; -DGAPPS_TB_NO_PROBE drops the references to\n";
  s += "// dut.core.p<k>_cond (used to report the pair the circuit chose), e.g. for a netlist.\n";
  s += "`timescale 1ns / 1ps\n`default_nettype none\n\n";
  s += fmt::format("module {};\n", t.module);
  s += fmt::format("    localparam ROWS = {};\n", t.rows);
  s += fmt::format("    localparam ROW_BITS = {};\n", rowW);
  s += "    localparam SHOW = 10;  // mismatches printed in full\n\n";
  s += "    reg [ROW_BITS-1:0] rows [0:ROWS-1];\n";
  s += "    reg [8*1024-1:0] vector_file;\n\n";
  s += "    reg clk = 1'b0;\n    reg rst = 1'b1;\n";
  for (size_t i = 0; i < ni; ++i) s += fmt::format("    reg {}{} = 0;\n", decl(iw[i], is[i]), names.inputs[i]);
  for (size_t f = 0; f < nf; ++f) s += fmt::format("    wire {}{};\n", decl(fw[f], fs[f]), names.fields[f]);
  s += "    wire error;\n\n";
  s += "    // This row's expected outputs, and the outputs held since the last edge.\n";
  s += "    reg row_rst;\n";
  for (size_t f = 0; f < nf; ++f)
    s += fmt::format("    reg {}exp_{}, held_{};\n", decl(fw[f], fs[f]), names.fields[f], names.fields[f]);
  s += "    reg exp_error, held_error;\n";
  s += fmt::format("    reg [{}:0] exp_pair;  // pair + 1; 0: no pair applies\n\n", pw - 1);

  s += fmt::format("    {} dut (\n        .clk(clk),\n        .rst(rst)", names.module);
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
    s += fmt::format("    function [{}:0] str_{};\n        input [{}:0] index;\n        begin\n", 8 * len - 1,
                     names.fields[f], fw[f] - 1);
    s += "            case (index)\n";
    for (size_t k = 0; k < table.size(); ++k)
      s += fmt::format("                {}: str_{} = {};\n", k, names.fields[f], vlogString(table[k]));
    s += fmt::format("                default: str_{} = \"?\";\n", names.fields[f]);
    s += "            endcase\n        end\n    endfunction\n\n";
  }

  if (np > 0) {
    s += "`ifndef GAPPS_TB_NO_PROBE\n";
    s += "    // The pair conditions inside the design: the first true one is the pair it chose.\n";
    s += fmt::format("    wire [{}:0] circuit_conds = {{", np - 1);
    for (size_t k = np; k-- > 0;)
      s += fmt::format("{}dut.core.p{}_cond{}", (np - 1 - k) % 4 == 0 && k + 1 != np ? "\n        " : "", k,
                       k ? ", " : "");
    s += "};\n";
    s += fmt::format("    function integer first_true;\n        input [{}:0] c;\n        integer k;\n", np - 1);
    s += "        begin\n            first_true = -1;\n";
    s += fmt::format("            for (k = {}; k >= 0; k = k - 1)\n", np - 1);
    s += "                if (c[k]) first_true = k;\n        end\n    endfunction\n";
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
    if (ty.kind == VType::Str) return fmt::format("{}, str_{}({})", v, names.fields[f], v);
    return v;
  };
  auto outputsLine = [&](const std::string& label, const std::string& prefix, const std::string& err) {
    std::string f1 = "  " + label, args;
    for (size_t f = 0; f < nf; ++f) {
      f1 += fmt::format(" {}={}", displaySafe(p.fields()[f].name), valueFmt(f));
      args += ", " + valueArgs(f, prefix + names.fields[f]);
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
    c += "                if (!row_bad) mismatches = mismatches + 1;\n";
    c += "                row_bad = 1'b1;\n";
    c += "                if (mismatches <= SHOW) begin\n";
    c += fmt::format("                $display(\"mismatch %0d: row %0d (%0s), {}\", mismatches, i, row_rst ? "
                     "\"a reset row\" : \"a vector\");\n",
                     when);
    c += fmt::format("                $display(\"{}\"{});\n", inFmt, inArgs);
    return c;
  };
  auto differs = [&](const std::string& prefix) {
    std::string c;
    for (size_t f = 0; f < nf; ++f) c += fmt::format("{} !== {}{} || ", names.fields[f], prefix, names.fields[f]);
    return c + fmt::format("error !== {}error", prefix);
  };

  // Before the edge: nothing may have moved since the last edge.
  std::string before = mismatchHead(differs("held_"), "before the clock edge: the outputs changed without a clock edge");
  before += outputsLine("held     ", "held_", "held_error");
  before += outputsLine("now      ", "", "error");
  before += "                end\n            end\n";

  // After the edge: this row's expected values.
  std::string after = mismatchHead(differs("exp_"), "after the clock edge");
  after += outputsLine("expected ", "exp_", "exp_error");
  after += "                if (exp_pair == 0) $display(\"            %0s\", row_rst ? \"the defaults, in reset\" : "
           "\"no pair applies: error\");\n"
           "                else $display(\"            pair %0d\", exp_pair - 1);\n";
  after += outputsLine("actual   ", "", "error");
  if (np > 0) {
    after += "`ifndef GAPPS_TB_NO_PROBE\n";
    after += "                $display(\"            the first true condition in the circuit: %0d (-1: none)\", "
             "first_true(circuit_conds));\n";
    after += "`endif\n";
  }
  after += "                end\n            end\n";

  s += "    integer i, vectors, mismatches;\n    reg row_bad;\n\n";
  s += "    initial begin\n";
  s += fmt::format("        if (!$value$plusargs(\"vectors=%s\", vector_file)) vector_file = \"{}\";\n", t.vectorFile);
  s += "        $readmemh(vector_file, rows);\n";
  s += "        vectors = 0;\n        mismatches = 0;\n";
  s += "        for (i = 0; i < ROWS; i = i + 1) begin\n";
  s += "            row_bad = 1'b0;\n";
  std::string lhs = "{rst";
  for (size_t i = 0; i < ni; ++i) lhs += ", " + names.inputs[i];
  lhs += "}";
  std::string elhs = "{";
  for (size_t f = 0; f < nf; ++f) elhs += "exp_" + names.fields[f] + ", ";
  elhs += "exp_error, exp_pair}";
  s += fmt::format("            {} = rows[i][ROW_BITS-1:{}];\n", lhs, outW);
  s += fmt::format("            {} = rows[i][{}:0];\n", elhs, outW - 1);
  s += "            row_rst = rst;\n";
  s += "            #1;\n";
  s += "            // The state before the first reset is unknown: row 0 is not checked before its edge.\n";
  s += "            if (i > 0) begin\n";
  s += before;
  s += "            end\n";
  s += "            #4 clk = 1'b1;\n            #1;\n";
  s += after;
  for (size_t f = 0; f < nf; ++f) s += fmt::format("            held_{0} = {0};\n", names.fields[f]);
  s += "            held_error = error;\n";
  s += "            if (!row_rst) vectors = vectors + 1;\n";
  s += "            #4 clk = 1'b0;\n";
  s += "        end\n";
  s += "        $display(\"%0d vectors, %0d mismatches\", vectors, mismatches);\n";
  s += "        if (mismatches == 0) $display(\"PASS\");\n        else $display(\"FAIL\");\n";
  s += "        $finish;\n    end\nendmodule\n\n`default_nettype wire\n";
  return t;
}

}  // namespace gapps::sim
