// The Verilog backend (see verilog.h): the reduced program lowered to a
// combinational core of named wires, a generated selector, and a registered top.
//
// Lowering, node by node (ids ascending, so every wire is defined before use):
//   Input               the port itself (no wire)
//   Const               a literal at the width its user needs (no wire)
//   int node  N         wire t<N>, exactly its type's width and signedness
//   bool node N         wire t<N>, one bit
//   string node N       wire t<N> in the program-wide string ids (only where a
//                       comparison needs it) and wire t<N>_<field> in field f's
//                       table index (only where it feeds field f); string nodes
//                       are muxes of literals, so re-encoding costs nothing
// Exact widths: the operands of every operation are brought to the width it
// works in by bits(x, hi, lo), the bits hi..lo of x's value in infinite two's
// complement: a part-select, an explicit sign replication, or zero bits. Verilog's
// own sizing and signedness rules therefore decide nothing:
//   + - * neg    computed modulo 2^W, W the result width: exact, since the result
//                fits W bits and the low W bits of a sum or product depend only
//                on the low W bits of the operands
//   shl k        {bits(a, W-1-k, 0), k'b0};  shr k: bits(a, W-1+k, k) (floor)
//   bit ops      on bits(., W-1, 0): exact on two's complement; bitnot is
//                ~bits(a, W-1, 0), i.e. -a-1, or, of a (uint N) input, 2^N-1-a
//                (W <= N there, and the low W bits of both agree)
//   abs          sign(a) ? -A : A;  min/max: a comparison and a mux
//   comparisons  both operands extended to a common width, signed (each
//                unsigned operand gets one bit more) if either is signed and then
//                compared with $signed: integers compare as integers
//   store        bits(x, Wf-1, 0): the wrap modulo 2^Wf into the field's type
// Bits that no output depends on (the top of an operand computed modulo 2^W, an
// input no pair reads) go to one sink wire `unused_bits`, Verilator's documented
// idiom, so that -Wall reports no UNUSED and nothing is hidden.
//
// Each pair k becomes p<k>_<goal>_cond and p<k>_<goal>_<field> (the stored,
// encoded action; unspecified fields the default), <goal> the kind and functor of
// the goal its rule reduced (`p1_ach_facing_cond`; VerilogNames in
// verilog_names.h), with a comment giving the whole goal and the source locations
// of the form that made the pair and of its rule. The selector is generated per
// program rather than instantiated from hdl/ (same structures as
// hdl/gapps_sel_*.v): one named wire per node, named by the pairs it covers,
// which keeps the file self-contained, avoids a module name shared between two
// emitted designs, and keeps Verilator away from UNOPTFLAT.
// Two differences from hdl/ (see selector()): `log` with at most 3 pairs is the
// chain, and the generated tree takes the defaults as its last leaf, splitting
// each node at the largest power of two below its leaf count from the right
// (hdl/gapps_sel_log.v is the balanced tree over the pairs, then a mux with the
// defaults): one level shallower where N + 1 is a power of two, and no more
// iCE40 LUTs than the chain at any N measured.
// A factored program (Program::factored) has a selector per block of its tree:
// a product's parts side by side, each over the fields it sets, merged by set
// bits (module_writer.cpp, treeSelectors; a part's selector has no defaults).
// Files: lowering.cpp (demand analysis and expression texts), selector.cpp (the
// selector), module_writer.cpp (the modules and the header), manifest.cpp (the
// JSON manifest), verilog_names.cpp (every name), text.cpp (literals).
// Cost: O(nodes + pairs x fields) time and output.
#include "verilog/verilog.h"

#include <fmt/format.h>

#include <algorithm>

#include "verilog/lowering.h"
#include "verilog/module_writer.h"
#include "verilog/verilog_names.h"

namespace gapps {

namespace vlog {
std::string manifestJson(const Program& p, const SourceManager& sm, const EmitOptions& o, const VerilogNames& names);
}  // namespace vlog

const char* selectorName(SelectorKind k) { return k == SelectorKind::Linear ? "linear" : "log"; }

// The command-line options that decide an emitted file (selector, -O, --no-factor); the
// rest (limits, --strict, the output folder) change nothing in it.
std::string emitOptionsText(const EmitOptions& o) {
  return fmt::format("--selector {}{}{}", selectorName(o.selector), o.optimized ? " -O" : "",
                     o.noFactor ? " --no-factor" : "");
}

int fieldPortWidth(const Program& p, size_t f) {
  const TypeSpec& t = p.fields()[f].type;
  if (t.kind == VType::Bool) return 1;
  if (t.kind == VType::Str) {
    size_t n = std::max<size_t>(p.stringTables[f].size(), 1);
    return unsignedWidth(static_cast<i128>(n - 1));
  }
  return t.width;
}

EmitResult emitVerilog(const Program& p, const SourceManager& sm, const EmitOptions& opts) {
  EmitResult r;
  VerilogNames names = assignVerilogNames(p, sm, &r.errors);
  if (!r.errors.empty()) return r;
  r.notes = names.renamed;
  // The core first: its texts mark the bits the sink collects, and an internal
  // error stops the rest.
  vlog::ExprLowering low(p, names);
  vlog::ModuleWriter w(p, sm, opts, names, low);
  std::string core = w.coreModule(&r);
  if (!r.errors.empty()) return r;
  r.moduleName = names.module;
  r.verilog = w.header() + "`default_nettype none\n\n" + w.topModule() + "\n" + core + "\n`default_nettype wire\n";
  r.manifest = vlog::manifestJson(p, sm, opts, names);
  r.ports.push_back({"clk", 1, true, false, ""});
  r.ports.push_back({"rst", 1, true, false, ""});
  for (size_t i = 0; i < p.inputs().size(); ++i) {
    ValueType t = p.inputs()[i].type.valueType();
    r.ports.push_back({names.inputs[i], t.width, true, t.isSigned, p.inputs()[i].name});
  }
  for (size_t f = 0; f < p.fields().size(); ++f) {
    const FieldDecl& fd = p.fields()[f];
    r.ports.push_back({names.fields[f], fieldPortWidth(p, f), false,
                       fd.type.kind == VType::Int && fd.type.isSigned, fd.name});
  }
  r.ports.push_back({"error", 1, false, false, ""});
  return r;
}

}  // namespace gapps
