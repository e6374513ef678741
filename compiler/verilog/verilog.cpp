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
// the goal its rule reduced (`p1_ach_facing_cond`; pairWireStem in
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
// Cost: O(nodes + pairs x fields) time and output.
#include "verilog/verilog.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "verilog/verilog_names.h"

namespace gapps {

namespace {

using ojson = nlohmann::ordered_json;

i128 lowMask(int w) { return w >= 126 ? ~static_cast<i128>(0) : pow2(w) - 1; }

uint64_t rangeMask(int lo, int hi) {
  uint64_t upto = hi >= 63 ? ~0ULL : (1ULL << (hi + 1)) - 1;
  return upto & ~((1ULL << lo) - 1);
}

// A value that fits w bits (signed or unsigned view) as a sized literal; negative
// values as a negated unsigned literal, parenthesized so that it reads as a unit.
std::string valueLit(i128 v, int w) {
  if (v < 0) return fmt::format("(-{}'d{})", w, toString(-v));
  return fmt::format("{}'d{}", w, toString(v));
}

// Bits hi..lo of constant v's infinite two's complement.
std::string constBits(i128 v, int hi, int lo) {
  int w = hi - lo + 1;
  if (lo == 0 && ((v < 0 && v >= -pow2(w - 1)) || (v >= 0 && v <= lowMask(w)))) return valueLit(v, w);
  i128 seg = (v >> std::min(lo, 126)) & lowMask(w);
  return fmt::format("{}'d{}", w, toString(seg));
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\x{:02x}", u);
    } else {
      out += c;
    }
  }
  return out + "\"";
}


std::string decl(int width, bool isSigned, bool scalar) {
  std::string s = isSigned ? "signed " : "";
  if (!scalar) s += fmt::format("[{}:0] ", width - 1);
  return s;
}

// Field defaults fit 64 bits, signed or unsigned.
ojson asJsonInt(i128 v) {
  return v < 0 ? ojson(static_cast<int64_t>(v)) : ojson(static_cast<uint64_t>(v));
}

class Emitter {
public:
  Emitter(const Program& p, const SourceManager& sm, const EmitOptions& o, VerilogNames names)
      : p_(p), dag_(p.dag), sm_(sm), opts_(o), names_(std::move(names)) {
    const size_t n = dag_.size();
    wire_.assign(n, 0);
    enc_.assign(n, {});
    used_.assign(n, 0);
    size_t strings = std::max<size_t>(dag_.stringCount(), 1);
    globalWidth_ = unsignedWidth(static_cast<i128>(strings - 1));
  }

  void run(EmitResult* r) {
    demand();
    std::string core = coreModule(r);
    if (!r->errors.empty()) return;
    r->moduleName = names_.module;
    r->verilog = header() + "`default_nettype none\n\n" + topModule() + "\n" + core + "\n`default_nettype wire\n";
    r->manifest = manifest().dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  }

private:
  const std::vector<FieldDecl>& fields() const { return p_.fields(); }
  bool isStrField(size_t f) const { return fields()[f].type.kind == VType::Str; }

  // ---- which wires are needed -------------------------------------------------
  // One backward sweep: operands have smaller ids than their users.
  void demand() {
    auto needValue = [&](NodeId x) {
      Op op = dag_.node(x).op;
      if (op != Op::Const && op != Op::Input) wire_[static_cast<size_t>(x)] = 1;
    };
    auto needField = [&](NodeId x, size_t f) {
      if (dag_.node(x).op == Op::Const) return;
      auto& e = enc_[static_cast<size_t>(x)];
      if (e.empty()) e.assign(fields().size(), 0);
      e[f] = 1;
    };
    for (const Pair& pr : p_.pairs) {
      needValue(pr.cond);
      for (size_t f = 0; f < pr.action.size(); ++f) {
        NodeId a = pr.action[f];
        if (a == kNoNode) continue;
        if (isStrField(f))
          needField(a, f);
        else
          needValue(a);
      }
    }
    for (size_t i = dag_.size(); i-- > 0;) {
      const Node& n = dag_.node(static_cast<NodeId>(i));
      if (wire_[i])
        for (NodeId a : n.args) needValue(a);
      if (!enc_[i].empty()) {
        // Only a mux of strings gets here (string nodes are muxes and literals).
        needValue(n.args[0]);
        for (size_t f = 0; f < enc_[i].size(); ++f)
          if (enc_[i][f]) {
            needField(n.args[1], f);
            needField(n.args[2], f);
          }
      }
    }
  }

  // ---- operand texts -----------------------------------------------------------
  std::string wireName(NodeId x) const {
    const Node& n = dag_.node(x);
    if (n.op == Op::Input) return names_.inputs[static_cast<size_t>(n.value)];
    return fmt::format("{}{}", names_.expr, x);
  }

  void mark(NodeId x, int hi, int lo) {
    if (dag_.node(x).op == Op::Const) return;
    used_[static_cast<size_t>(x)] |= rangeMask(lo, hi);
  }

  // A bool, or a string in the program-wide ids, used whole.
  std::string ref(NodeId x) {
    const Node& n = dag_.node(x);
    if (n.op == Op::Const) {
      if (n.type.kind == VType::Bool) return n.value ? "1'b1" : "1'b0";
      if (n.type.kind == VType::Str) {
        usedGlobalIds_ = true;
        return fmt::format("{}'d{}", globalWidth_, toString(n.value));
      }
      return valueLit(n.value, n.type.width);
    }
    if (n.type.kind == VType::Str) usedGlobalIds_ = true;
    mark(x, wireWidth(x) - 1, 0);
    return wireName(x);
  }

  // A string node as field f's table index.
  std::string fieldRef(NodeId x, size_t f) {
    const Node& n = dag_.node(x);
    int w = fieldPortWidth(p_, f);
    if (n.op == Op::Const) {
      int idx = p_.stringIndex(f, dag_.stringOf(n.value));
      if (idx < 0) internal_ = fmt::format("string {} is not in {}'s table", quote(dag_.stringOf(n.value)),
                                           fields()[f].name);
      return fmt::format("{}'d{}", w, std::max(idx, 0));
    }
    return fmt::format("{}{}_{}", names_.expr, x, names_.fields[f]);
  }

  int wireWidth(NodeId x) const {
    const Node& n = dag_.node(x);
    if (n.type.kind == VType::Str) return globalWidth_;
    return n.type.width;  // bool: 1
  }

  // Bits hi..lo (hi >= lo >= 0) of x's value in infinite two's complement, as a
  // Verilog primary of hi-lo+1 bits. Bools are unsigned one-bit values.
  std::string bits(NodeId x, int hi, int lo) {
    if (hi < lo || lo < 0) {
      internal_ = fmt::format("bit range [{}:{}] of node {}", hi, lo, x);
      return "1'b0";
    }
    const Node& n = dag_.node(x);
    if (n.op == Op::Const) return constBits(n.value, hi, lo);
    const int wx = n.type.width;
    const bool sx = n.type.isSigned, scalar = n.type.kind == VType::Bool;
    const std::string name = wireName(x);
    auto sel = [&](int h, int l) {
      mark(x, h, l);
      if (h == wx - 1 && l == 0) return name;
      if (h == l) return fmt::format("{}[{}]", name, h);
      return fmt::format("{}[{}:{}]", name, h, l);
    };
    std::vector<std::string> parts;  // most significant first
    if (hi >= wx) {
      int cnt = hi - std::max(lo, wx) + 1;
      if (sx) {
        std::string s = scalar ? name : sel(wx - 1, wx - 1);
        mark(x, wx - 1, wx - 1);
        parts.push_back(cnt == 1 ? s : fmt::format("{{{}{{{}}}}}", cnt, s));
      } else {
        parts.push_back(fmt::format("{}'b0", cnt));
      }
    }
    if (lo < wx) {
      if (scalar) mark(x, 0, 0);
      parts.push_back(scalar ? name : sel(std::min(hi, wx - 1), lo));
    }
    if (parts.size() == 1) return parts[0];
    return "{" + parts[0] + ", " + parts[1] + "}";
  }

  std::string compare(Op op, NodeId a, NodeId b) {
    const ValueType& ta = dag_.node(a).type;
    const ValueType& tb = dag_.node(b).type;
    const char* sym = op == Op::Eq ? "==" : op == Op::Ne ? "!=" : op == Op::Lt ? "<" : "<=";
    if (ta.kind == VType::Str || tb.kind == VType::Str) {
      if (ta.kind != tb.kind || (op != Op::Eq && op != Op::Ne)) internal_ = "a string compared other than by = or /=";
      return fmt::format("{} {} {}", ref(a), sym, ref(b));
    }
    const bool sgn = ta.isSigned || tb.isSigned;
    auto need = [&](const ValueType& t) { return sgn && !t.isSigned ? t.width + 1 : t.width; };
    const int w = std::max(need(ta), need(tb));
    std::string A = bits(a, w - 1, 0), B = bits(b, w - 1, 0);
    if (sgn && (op == Op::Lt || op == Op::Le)) {
      A = "$signed(" + A + ")";
      B = "$signed(" + B + ")";
    }
    return fmt::format("{} {} {}", A, sym, B);
  }

  // A balanced tree of a bool n-ary operator: depth ceil(log2 n), not n-1.
  std::string tree(const std::vector<NodeId>& args, size_t lo, size_t hi, const char* sym, bool top) {
    if (hi - lo == 1) return ref(args[lo]);
    size_t mid = lo + (hi - lo + 1) / 2;
    std::string s = tree(args, lo, mid, sym, false) + " " + sym + " " + tree(args, mid, hi, sym, false);
    return top ? s : "(" + s + ")";
  }

  // The expression of node x's wire (value encoding).
  std::string expr(NodeId x) {
    const Node& n = dag_.node(x);
    const int w = n.type.width;
    const auto& a = n.args;
    const int k = static_cast<int>(n.value);
    auto B = [&](size_t i) { return bits(a[i], w - 1, 0); };
    switch (n.op) {
      case Op::Add: return B(0) + " + " + B(1);
      case Op::Sub: return B(0) + " - " + B(1);
      case Op::Mul: return B(0) + " * " + B(1);
      case Op::Neg: return "-" + B(0);
      case Op::Abs: {
        const Node& an = dag_.node(a[0]);
        std::string sign = bits(a[0], an.type.width - 1, an.type.width - 1);
        std::string v = B(0);
        return fmt::format("{} ? -{} : {}", sign, v, v);
      }
      case Op::Min: return "(" + compare(Op::Lt, a[0], a[1]) + ") ? " + B(0) + " : " + B(1);
      case Op::Max: return "(" + compare(Op::Lt, a[0], a[1]) + ") ? " + B(1) + " : " + B(0);
      case Op::Shl:
        // The result has a nonzero value, so it needs more than k bits.
        if (w <= k) break;
        return fmt::format("{{{}, {}'b0}}", bits(a[0], w - 1 - k, 0), k);
      case Op::Shr: return bits(a[0], w - 1 + k, k);
      case Op::BitAnd: return B(0) + " & " + B(1);
      case Op::BitOr: return B(0) + " | " + B(1);
      case Op::BitXor: return B(0) + " ^ " + B(1);
      case Op::BitNot: return "~" + B(0);
      case Op::Eq:
      case Op::Ne:
      case Op::Lt:
      case Op::Le: return compare(n.op, a[0], a[1]);
      case Op::And: return tree(a, 0, a.size(), "&", true);
      case Op::Or: return tree(a, 0, a.size(), "|", true);
      case Op::Not: return "~" + ref(a[0]);
      case Op::Xor: return ref(a[0]) + " ^ " + ref(a[1]);
      case Op::Mux:
        if (n.type.kind == VType::Int) return ref(a[0]) + " ? " + B(1) + " : " + B(2);
        return ref(a[0]) + " ? " + ref(a[1]) + " : " + ref(a[2]);
      case Op::Const:
      case Op::Input: break;
    }
    internal_ = fmt::format("no lowering for node {} ({})", x, opName(n.op));
    return "1'b0";
  }

  // One-level s-expression of a node for its comment: (op operand...).
  std::string describe(NodeId x) const {
    const Node& n = dag_.node(x);
    std::string s = std::string("(") + opName(n.op);
    for (NodeId a : n.args) {
      const Node& an = dag_.node(a);
      s += " ";
      if (an.op == Op::Const) {
        if (an.type.kind == VType::Bool) s += an.value ? "true" : "false";
        else if (an.type.kind == VType::Str) s += quote(dag_.stringOf(an.value));
        else s += toString(an.value);
      } else {
        s += wireName(a);
      }
    }
    if (n.op == Op::Shl || n.op == Op::Shr) s += " " + toString(n.value);
    s += ")";
    if (n.type.kind == VType::Int) s += fmt::format(" in [{}, {}]", toString(n.type.lo), toString(n.type.hi));
    return commentSafe(s);
  }

  // ---- the core ------------------------------------------------------------------
  std::string portList(bool top, bool registered) {
    struct Row {
      std::string type, name, comment;
    };
    std::vector<Row> rows;
    if (top) {
      rows.push_back({"input  wire", "clk", ""});
      rows.push_back({"input  wire", "rst", "synchronous, active high: fields to their defaults, error to 0"});
    }
    for (size_t i = 0; i < p_.inputs().size(); ++i) {
      const InputDecl& in = p_.inputs()[i];
      ValueType t = in.type.valueType();
      rows.push_back({"input  wire " + decl(t.width, t.isSigned, in.type.kind == VType::Bool), names_.inputs[i],
                      commentSafe(in.name + ": " + in.type.str())});
    }
    const char* out = registered ? "output reg  " : "output wire ";
    for (size_t f = 0; f < fields().size(); ++f) {
      const FieldDecl& fd = fields()[f];
      std::string c = fd.name + ": " + fd.type.str() + ", default ";
      if (fd.type.kind == VType::Str)
        c += "index 0 " + quote(fd.dfltString) + " (table: in " + names_.core + " and the manifest)";
      else if (fd.type.kind == VType::Bool) c += fd.dflt ? "true" : "false";
      else c += toString(fd.dflt);
      rows.push_back({out + decl(fieldPortWidth(p_, f), fd.type.kind == VType::Int && fd.type.isSigned,
                                 fd.type.kind == VType::Bool),
                      names_.fields[f], commentSafe(c)});
    }
    rows.push_back({std::string(out), "error", "no pair applies"});
    size_t tw = 0, nw = 0;
    for (const Row& r : rows) {
      tw = std::max(tw, r.type.size());
      nw = std::max(nw, r.name.size() + 1);
    }
    std::string s;
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      std::string nm = r.name + (i + 1 < rows.size() ? "," : "");
      std::string line = fmt::format("    {:<{}} {:<{}}", r.type, tw, nm, nw);
      if (!r.comment.empty()) line += "  // " + r.comment;
      while (!line.empty() && line.back() == ' ') line.pop_back();
      s += line + "\n";
    }
    return s;
  }

  std::string stringTablesComment() const {
    std::string s;
    for (size_t f = 0; f < fields().size(); ++f) {
      if (!isStrField(f)) continue;
      s += fmt::format("    // {} (string field '{}'): index ->", names_.fields[f], commentSafe(fields()[f].name));
      const auto& t = p_.stringTables[f];
      for (size_t i = 0; i < t.size(); ++i) s += fmt::format("{} {} {}", i ? "," : "", i, commentSafe(quote(t[i])));
      s += "\n";
    }
    return s;
  }

  std::string coreModule(EmitResult* r) {
    const size_t nf = fields().size();
    std::string body;
    // Expression wires.
    body += "    // ---- expression wires: one per DAG node a pair uses (tN as in `gapps reduce`)\n";
    for (size_t i = 0; i < dag_.size(); ++i) {
      NodeId x = static_cast<NodeId>(i);
      const Node& n = dag_.node(x);
      if (wire_[i]) {
        std::string e = expr(x);
        if (n.type.kind == VType::Str) {
          body += fmt::format("    wire {}{}{} = {};  // {}, program-wide string id\n",
                              decl(globalWidth_, false, false), names_.expr, i, e, describe(x));
        } else {
          body += fmt::format("    wire {}{}{} = {};  // {}\n",
                              decl(n.type.width, n.type.isSigned, n.type.kind == VType::Bool), names_.expr, i, e,
                              describe(x));
        }
      }
      if (!enc_[i].empty())
        for (size_t f = 0; f < nf; ++f) {
          if (!enc_[i][f]) continue;
          body += fmt::format("    wire {}{}{}_{} = {} ? {} : {};  // {} as an index into {}'s table\n",
                              decl(fieldPortWidth(p_, f), false, false), names_.expr, i, names_.fields[f],
                              ref(n.args[0]),
                              fieldRef(n.args[1], f), fieldRef(n.args[2], f), describe(x), names_.fields[f]);
        }
    }
    // Pairs.
    body += "\n    // ---- pairs, in priority order: p<k>_<goal>_cond, and each field's stored value\n";
    for (size_t k = 0; k < p_.pairs.size(); ++k) {
      const Pair& pr = p_.pairs[k];
      std::string where = "at " + sm_.format(pr.origin.formLoc);
      if (pr.origin.ruleLoc.valid()) where += ", rule at " + sm_.format(pr.origin.ruleLoc);
      body += fmt::format("    // pair {}: {} {}\n", k, commentSafe(pr.origin.goal), commentSafe(where));
      body += fmt::format("    wire {} = {};\n", condWire(k), ref(pr.cond));
      for (size_t f = 0; f < nf; ++f) {
        const FieldDecl& fd = fields()[f];
        NodeId a = pr.action[f];
        int w = fieldPortWidth(p_, f);
        std::string val, note;
        if (a == kNoNode) {
          val = defaultLit(f);
          note = "unspecified: the default";
        } else if (fd.type.kind == VType::Str) {
          if (dag_.node(a).type.kind != VType::Str) internal_ = "a non-string action for a string field";
          val = fieldRef(a, f);
          if (dag_.node(a).op == Op::Const) note = quote(dag_.stringOf(dag_.node(a).value));
        } else if (fd.type.kind == VType::Bool) {
          if (dag_.node(a).type.kind != VType::Bool) internal_ = "a non-bool action for a bool field";
          val = ref(a);
        } else {
          const ValueType& t = dag_.node(a).type;
          if (t.kind != VType::Int) internal_ = "a non-integer action for an integer field";
          val = bits(a, w - 1, 0);
          ValueType ft = fd.type.valueType();
          if (t.lo < ft.lo || t.hi > ft.hi)
            note = fmt::format("wraps: [{}, {}] stored modulo 2^{} into {}", toString(t.lo), toString(t.hi),
                               w, fd.type.str());
        }
        std::string line = fmt::format("    wire {}{} = {};", decl(w, fd.type.kind == VType::Int && fd.type.isSigned,
                                                                       fd.type.kind == VType::Bool),
                                       actionWire(k, f), val);
        if (!note.empty()) line += "  // " + commentSafe(note);
        body += line + "\n";
      }
    }
    body += "\n" + selector();
    // Outputs.
    body += "\n    // ---- outputs: slices of the selected vector; error when no pair applies\n";
    int hi = dataWidth() - 1;
    for (size_t f = 0; f < nf; ++f) {
      int w = fieldPortWidth(p_, f);
      if (w == dataWidth())
        body += fmt::format("    assign {} = {}out;\n", names_.fields[f], names_.sel);
      else if (w == 1)
        body += fmt::format("    assign {} = {}out[{}];\n", names_.fields[f], names_.sel, hi);
      else
        body += fmt::format("    assign {} = {}out[{}:{}];\n", names_.fields[f], names_.sel, hi, hi - w + 1);
      hi -= w;
    }
    body += fmt::format("    assign error = ~{}any;\n", names_.sel);
    body += unusedSink();

    if (!internal_.empty()) {
      r->errors.push_back({Severity::Error, Loc{}, "internal error in the Verilog backend: " + internal_, {}});
      return "";
    }
    std::string s;
    s += fmt::format("// {}: the combinational core of '{}'. The output is the action of the first pair\n",
                     names_.core, commentSafe(p_.module->name));
    s += "// whose condition holds; unspecified fields and the no-pair case take the defaults.\n";
    // (A comment that starts with the word "verilator" is a Verilator metacomment.)
    s += "// The file holds two modules by design, so the lint rule of one module per file\n";
    s += "// (DECLFILENAME) is switched off around this declaration only.\n";
    s += "/* verilator lint_off DECLFILENAME */\n";
    s += fmt::format("module {} (\n", names_.core);
    s += "/* verilator lint_on DECLFILENAME */\n";
    s += portList(false, false);
    s += ");\n";
    std::string tables = stringTablesComment();
    if (!tables.empty()) s += "    // String fields are table indices:\n" + tables;
    if (usedGlobalIds_) {
      s += "    // Strings inside conditions are compared as program-wide ids:";
      for (size_t i = 0; i < dag_.stringCount(); ++i)
        s += fmt::format("{} {} {}", i ? "," : "", i, commentSafe(quote(dag_.stringOf(static_cast<i128>(i)))));
      s += "\n";
    }
    if (!tables.empty() || usedGlobalIds_) s += "\n";
    s += body;
    s += "endmodule\n";
    return s;
  }

  std::string defaultLit(size_t f) const {
    const FieldDecl& fd = fields()[f];
    if (fd.type.kind == VType::Bool) return fd.dflt ? "1'b1" : "1'b0";
    int w = fieldPortWidth(p_, f);
    if (fd.type.kind == VType::Str) return fmt::format("{}'d0", w);
    return constBits(fd.dflt, w - 1, 0);
  }

  int dataWidth() const {
    int w = 0;
    for (size_t f = 0; f < fields().size(); ++f) w += fieldPortWidth(p_, f);
    return w;
  }

  // Pair k's wires: <stem>_cond and <stem>_<field>, the stem p<k>_<goal> naming
  // the goal the pair came from (pairWireStem in verilog_names.h).
  std::string condWire(size_t k) const { return names_.condWire(k); }
  std::string actionWire(size_t k, size_t f) const { return names_.actionWire(k, f); }

  std::string pairData(size_t k) const {
    if (fields().size() == 1) return actionWire(k, 0);
    std::string s = "{";
    for (size_t f = 0; f < fields().size(); ++f) s += (f ? ", " : "") + actionWire(k, f);
    return s + "}";
  }

  // ---- the selector ----------------------------------------------------------------
  // `wire <decl><name> = sel ? a : b;`, the operands on lines of their own when the
  // line would be long (the concatenated field wires of a pair).
  static std::string muxWire(const std::string& decl, const std::string& name, const std::string& sel,
                             const std::string& a, const std::string& b) {
    std::string one = fmt::format("    wire {}{} = {} ? {} : {};\n", decl, name, sel, a, b);
    if (one.size() <= 101) return one;
    return fmt::format("    wire {}{} = {}\n        ? {}\n        : {};\n", decl, name, sel, a, b);
  }

  std::string selector() {
    const size_t n = p_.pairs.size();
    const int w = dataWidth();
    std::string s;
    std::string dflt = "{";
    for (size_t f = 0; f < fields().size(); ++f) dflt += (f ? ", " : "") + defaultLit(f);
    dflt += "}";
    if (fields().size() == 1) dflt = defaultLit(0);
    std::string vec = fmt::format("[{}:0] ", w - 1);
    const long long cells = static_cast<long long>(n) * w + (n ? static_cast<long long>(n) - 1 : 0);  // both shapes
    // `log` with N <= 3 pairs emits the chain: there the chain is within the bound
    // (N <= ceil(log2(2N)) levels) with as many generic cells; at N <= 2 the tree
    // below is the chain, and at N = 3 the tree's one select OR costs an iCE40 LUT
    // (3 pairs of 16 bits, synth_ice40 of yosys 0.23: 34 SB_LUT4 against 33), for
    // a level (2 against 3). From 4 pairs on the tree is shallower and takes no
    // more LUTs than the chain (bench/results/selector.md). Cost: none in cells.
    const bool chain = opts_.selector == SelectorKind::Linear || n <= 3;
    if (chain) {
      if (opts_.selector == SelectorKind::Linear)
        s += "    // ---- selector `linear`, generated: a priority chain of 2:1 muxes from the last pair\n";
      else
        s += fmt::format(
            "    // ---- selector `log`, generated for N = {} <= 3 pairs as the chain (as shallow as the\n"
            "    // tree there, N <= ceil(log2(2N)), in fewer iCE40 LUTs): 2:1 muxes from the last pair\n",
            n);
      s += fmt::format(
          "    // to the first, sel_chain_i = cond_i ? data_i : sel_chain_(i+1), the last falling\n"
          "    // back on the defaults. Data is the concatenation of a pair's field wires ({} bits).\n"
          "    // Depth: N = {} mux levels (never rebalanced by synthesis); size: N muxes of W bits\n"
          "    // plus an OR tree of N-1 gates for sel_any, N*W + N - 1 = {} cells.\n",
          w, n, cells);
      s += fmt::format("    localparam {}{} = {};\n", vec, sel("dflt"), dflt);
      if (n == 0) {
        s += fmt::format("    wire {} = 1'b0;  // no pairs: error always\n", sel("any"));
        s += fmt::format("    wire {}{} = {};\n", vec, sel("out"), sel("dflt"));
        return s;
      }
      for (size_t i = n; i-- > 0;)
        s += muxWire(vec, sel(fmt::format("chain_{}", i)), condWire(i), pairData(i),
                     i + 1 == n ? sel("dflt") : sel(fmt::format("chain_{}", i + 1)));
      s += fmt::format("    wire {} = |{{", sel("any"));
      for (size_t i = 0; i < n; ++i) s += (i == 0 ? "" : i % 4 == 0 ? ",\n        " : ", ") + condWire(i);
      s += "};\n";
      s += fmt::format("    wire {}{} = {};\n", vec, sel("out"), sel("chain_0"));
      return s;
    }
    // log: a tree of first-valid nodes (v, d) = (v1 | v2, v1 ? d1 : d2) over N + 1
    // leaves, the pairs and then the defaults as a leaf that is always valid
    // (v = 1, d = sel_dflt). A node over m leaves gives the largest power of two
    // below m to its right subtree and the rest, m - 2^floor(log2(m-1)), to its
    // left, so the subtrees are complete from the right and the defaults sit at
    // the bottom of the right spine. The operator is associative, so the tree
    // equals the priority chain. A node whose range holds the defaults is always
    // valid: its v is the constant 1 (no gate) and its mux is the last one, so
    // the defaults need no extra level (a tree over the pairs alone and then a
    // mux with the defaults is one level deeper where N + 1 is a power of two, and
    // its first-valid ORs pack into fewer iCE40 LUTs this way: 90 SB_LUT4 against
    // 99 at N = 7, 49 against 50 at N = 4; bench/results/selector.md).
    // Depth: ceil(log2(N + 1)) <= ceil(log2(2N)) levels of 2:1 muxes for the data
    // and of ORs for sel_any.
    // Size: N muxes of W bits and N - 1 ORs, N*W + N - 1 cells, as the chain.
    auto ceilLog2 = [](size_t m) {
      int k = 0;
      while ((static_cast<size_t>(1) << k) < m) ++k;
      return k;
    };
    const int depth = ceilLog2(n + 1), bound = ceilLog2(2 * n);
    s += fmt::format(
        "    // ---- selector `log`, generated: a tree of first-valid nodes over the N = {} pairs and\n"
        "    // the defaults, (v, d) = (v1 | v2, v1 ? d1 : d2), the left (earlier) pair winning; the\n"
        "    // operator is associative, so the tree equals the priority chain. sel_<a>_<b>_v/_d\n"
        "    // covers pairs a..b, sel_<a>_dflt_d pairs a.. and the defaults (always valid: no v).\n"
        "    // Each node gives its right subtree the largest power of two below its leaf count.\n"
        "    // Depth: ceil(log2(N + 1)) = {} mux levels (bound ceil(log2(2N)) = {}); size: N muxes\n"
        "    // of W = {} bits and N - 1 ORs, N*W + N - 1 = {} cells, as many as the chain.\n",
        n, depth, bound, w, cells);
    s += fmt::format("    localparam {}{} = {};\n", vec, sel("dflt"), dflt);
    s += treeNode(0, n, n, vec);  // here n >= 4: no pairs is the chain's case
    s += fmt::format("    wire {} = {};\n", sel("any"), nodeV(0, n - 1));
    s += fmt::format("    wire {}{} = {};\n", vec, sel("out"), sel("0_dflt_d"));
    return s;
  }

  // The wires of the log selector's subtree over leaves a..b (leaf n: the
  // defaults), children first. The caller names the node with nodeV/nodeD. A
  // node holding the defaults has no select of its own to make (it is valid),
  // but the OR of its pairs, sel_<a>_<N-1>_v, builds sel_any along the spine in
  // the tree's own shape: ceil(log2(N + 1)) levels, where one OR of the spine's
  // subtrees written left to right is a chain abc does not rebalance. O(b - a).
  std::string treeNode(size_t a, size_t b, size_t n, const std::string& vec) {
    if (a == b) return "";
    const size_t m = b - a + 1;
    size_t right = 1;
    while (right * 2 < m) right *= 2;  // the largest power of two below m
    const size_t lb = b - right, ra = b - right + 1;
    std::string s = treeNode(a, lb, n, vec);
    s += treeNode(ra, b, n, vec);
    const std::string lv = nodeV(a, lb);
    const size_t hi = std::min(b, n - 1);  // the last pair covered
    if (ra <= hi) s += fmt::format("    wire {}{}_{}_v = {} | {};\n", names_.sel, a, hi, lv, nodeV(ra, hi));
    s += muxWire(vec, nodeD(a, b, n), lv, nodeD(a, lb, n), nodeD(ra, b, n));
    return s;
  }
  std::string nodeV(size_t a, size_t b) const {
    return a == b ? condWire(a) : fmt::format("{}{}_{}_v", names_.sel, a, b);
  }
  std::string sel(const std::string& rest) const { return names_.sel + rest; }
  std::string nodeD(size_t a, size_t b, size_t n) const {
    if (a == b) return a == n ? sel("dflt") : pairData(a);
    return b == n ? fmt::format("{}{}_dflt_d", names_.sel, a) : fmt::format("{}{}_{}_d", names_.sel, a, b);
  }

  // ---- bits no output depends on ------------------------------------------------------
  std::string unusedSink() {
    std::vector<std::string> parts;
    auto collect = [&](NodeId x) {
      int wx = wireWidth(x);
      bool scalar = dag_.node(x).type.kind == VType::Bool;
      uint64_t u = used_[static_cast<size_t>(x)];
      std::string name = wireName(x);
      if (u == rangeMask(0, wx - 1)) return;
      if (u == 0) {
        parts.push_back(name);
        return;
      }
      for (int b = wx - 1; b >= 0;) {
        if (u >> b & 1) {
          --b;
          continue;
        }
        int top = b;
        while (b >= 0 && !(u >> b & 1)) --b;
        int bot = b + 1;
        parts.push_back(scalar ? name : top == bot ? fmt::format("{}[{}]", name, top)
                                                   : fmt::format("{}[{}:{}]", name, top, bot));
      }
    };
    for (size_t i = 0; i < dag_.size(); ++i) {
      NodeId x = static_cast<NodeId>(i);
      if (dag_.node(x).op == Op::Input || wire_[i]) collect(x);
    }
    // Every input is a node (ExprDag registers them first), read or not.
    if (parts.empty()) return "";
    std::string s =
        "\n    // Bits no output depends on: operands computed modulo 2^W read only their low bits,\n"
        "    // and the program may not read every input. Verilator does not report a signal\n"
        "    // whose name contains 'unused'; synthesis removes the wire.\n"
        "    wire " + names_.unused + " = &{1'b0";
    for (size_t i = 0; i < parts.size(); ++i) s += (i % 8 == 7 ? ",\n        " : ", ") + parts[i];
    s += ", 1'b0};\n";
    return s;
  }

  // ---- the registered top ----------------------------------------------------------------
  std::string topModule() {
    std::string s;
    s += fmt::format("// {}: the circuit of program '{}', outputs registered. Inputs are sampled at\n",
                     names_.module, commentSafe(p_.module->name));
    s += "// the rising edge of clk and the outputs hold the core's result from that edge on:\n";
    s += "// one clock of latency.\n";
    s += fmt::format("module {} (\n", names_.module);
    s += portList(true, true);
    s += ");\n";
    for (size_t f = 0; f < fields().size(); ++f) {
      const FieldDecl& fd = fields()[f];
      s += fmt::format("    wire {}{}_{};\n",
                       decl(fieldPortWidth(p_, f), fd.type.kind == VType::Int && fd.type.isSigned,
                            fd.type.kind == VType::Bool),
                       names_.coreInst, names_.fields[f]);
    }
    s += fmt::format("    wire {}_error;\n\n", names_.coreInst);
    s += fmt::format("    {} {} (\n", names_.core, names_.coreInst);
    std::vector<std::pair<std::string, std::string>> conns;
    for (const std::string& in : names_.inputs) conns.push_back({in, in});
    for (const std::string& f : names_.fields) conns.push_back({f, names_.coreInst + "_" + f});
    conns.push_back({"error", names_.coreInst + "_error"});
    size_t nw = 0;
    for (const auto& c : conns) nw = std::max(nw, c.first.size());
    for (size_t i = 0; i < conns.size(); ++i)
      s += fmt::format("        .{:<{}} ({}){}\n", conns[i].first, nw, conns[i].second,
                       i + 1 < conns.size() ? "," : "");
    s += "    );\n\n";
    s += "    always @(posedge clk) begin\n";
    s += "        if (rst) begin\n";
    for (size_t f = 0; f < fields().size(); ++f)
      s += fmt::format("            {} <= {};\n", names_.fields[f], defaultLit(f));
    s += "            error <= 1'b0;\n";
    s += "        end else begin\n";
    for (size_t f = 0; f < fields().size(); ++f)
      s += fmt::format("            {} <= {}_{};\n", names_.fields[f], names_.coreInst, names_.fields[f]);
    s += fmt::format("            error <= {}_error;\n", names_.coreInst);
    s += "        end\n";
    s += "    end\n";
    s += "endmodule\n";
    return s;
  }

  std::string header() const {
    const std::string& src = p_.module->mainFile;
    std::string s;
    s += fmt::format("// {}.v: generated by gapps {} from {}; do not edit.\n", names_.module, opts_.toolVersion,
                     commentSafe(src));
    s += fmt::format("// Regenerate with: gapps emit {} {}\n", commentSafe(src), commentSafe(optionsText()));
    s += fmt::format("// Program '{}': {} inputs, {} fields, {} pairs; ports and encodings in {}.json.\n",
                     commentSafe(p_.module->name), p_.inputs().size(), fields().size(), p_.pairs.size(),
                     names_.module);
    s += "//\n";
    s += fmt::format("// Module {}: registered outputs one clock after the inputs; rst (synchronous,\n",
                     names_.module);
    s += "// active high) loads the field defaults and error = 0.\n";
    s += fmt::format("// Module {}: the combinational core, whose depth is the circuit's.\n", names_.core);
    s += "//\n";
    s += "// Every expression node is a wire of its exact width; operands are extended or\n";
    s += "// truncated explicitly, so Verilog's sizing and signedness rules decide nothing and\n";
    s += "// the circuit computes what `gapps eval` computes. Merger functions and mergeability\n";
    s += "// tests not decided at compile time are part of the pairs' conditions and actions.\n";
    s += "// The selector is generated logic (not an instance of hdl/), one wire per node.\n\n";
    return s;
  }

  // The command-line options that decide this output (selector and -O); the
  // rest (limits, --strict, the output folder) change nothing in it.
  std::string optionsText() const {
    return fmt::format("--selector {}{}", selectorName(opts_.selector), opts_.optimized ? " -O" : "");
  }

  // ---- the manifest ------------------------------------------------------------------------
  ojson manifest() const {
    ojson m;
    m["format"] = "gapps-manifest";
    m["format_version"] = 1;
    m["tool"] = {{"name", "gapps"}, {"version", opts_.toolVersion}};
    m["source"] = p_.module->mainFile;
    m["module"] = names_.module;
    m["core_module"] = names_.core;
    m["verilog"] = names_.module + ".v";
    m["selector"] = selectorName(opts_.selector);
    m["optimized"] = opts_.optimized;
    m["options"] = optionsText();  // every option of `gapps emit` that changes the output
    m["latency"] = 1;
    m["clock"] = "clk";
    m["reset"] = {{"port", "rst"}, {"synchronous", true}, {"active", "high"}};
    ojson ports = ojson::array();
    auto port = [](const std::string& name, const char* dir, int width, bool sgn, const char* kind) {
      ojson j;
      j["name"] = name;
      j["direction"] = dir;
      j["width"] = width;
      j["signed"] = sgn;
      j["kind"] = kind;
      return j;
    };
    ports.push_back(port("clk", "input", 1, false, "clock"));
    ports.push_back(port("rst", "input", 1, false, "reset"));
    for (size_t i = 0; i < p_.inputs().size(); ++i) {
      const InputDecl& in = p_.inputs()[i];
      ValueType t = in.type.valueType();
      ojson j = port(names_.inputs[i], "input", t.width, t.isSigned, "input");
      j["source_name"] = in.name;
      j["type"] = in.type.str();
      j["index"] = i;
      ports.push_back(j);
    }
    for (size_t f = 0; f < fields().size(); ++f) {
      const FieldDecl& fd = fields()[f];
      ojson j = port(names_.fields[f], "output", fieldPortWidth(p_, f), fd.type.kind == VType::Int && fd.type.isSigned,
                     "field");
      j["source_name"] = fd.name;
      j["type"] = fd.type.str();
      j["index"] = f;
      j["encoding"] = fd.type.kind == VType::Str ? "string-index" : fd.type.kind == VType::Bool ? "bool" : "integer";
      j["default"] = fd.type.kind == VType::Str ? ojson(0) : asJsonInt(fd.dflt);
      if (fd.type.kind == VType::Str) j["default_string"] = fd.dfltString;
      ports.push_back(j);
    }
    ports.push_back(port("error", "output", 1, false, "error"));
    m["ports"] = ports;
    ojson tables = ojson::array();
    for (size_t f = 0; f < fields().size(); ++f)
      if (isStrField(f)) tables.push_back({{"field", fields()[f].name}, {"port", names_.fields[f]},
                                           {"strings", p_.stringTables[f]}});
    m["string_tables"] = tables;
    ojson pairs = ojson::array();
    for (size_t k = 0; k < p_.pairs.size(); ++k) {
      const Pair& pr = p_.pairs[k];
      ojson j;
      j["index"] = k;
      j["goal"] = pr.origin.goal;
      j["location"] = sm_.format(pr.origin.formLoc);
      j["rule_location"] = pr.origin.ruleLoc.valid() ? ojson(sm_.format(pr.origin.ruleLoc)) : ojson(nullptr);
      j["cond_wire"] = condWire(k);
      ojson acts = ojson::array();
      for (size_t f = 0; f < fields().size(); ++f) acts.push_back(actionWire(k, f));
      j["action_wires"] = acts;
      pairs.push_back(j);
    }
    m["pairs"] = pairs;
    return m;
  }

  const Program& p_;
  const ExprDag& dag_;
  const SourceManager& sm_;
  EmitOptions opts_;
  VerilogNames names_;
  std::vector<char> wire_;                // node has wire t<N> (strings: program-wide ids)
  std::vector<std::vector<char>> enc_;    // per node: fields needing t<N>_<field>
  std::vector<uint64_t> used_;            // per wire: the bits something reads
  int globalWidth_ = 1;
  bool usedGlobalIds_ = false;
  std::string internal_;                  // an invariant the backend relies on failed
};

}  // namespace

const char* selectorName(SelectorKind k) { return k == SelectorKind::Linear ? "linear" : "log"; }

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
  Emitter(p, sm, opts, std::move(names)).run(&r);
  return r;
}

}  // namespace gapps
