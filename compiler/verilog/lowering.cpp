// Expression lowering for the Verilog backend: see lowering.h, and verilog.cpp's
// header comment for the rules (exact widths by explicit bit selection).
#include "verilog/lowering.h"

#include <fmt/format.h>

#include <algorithm>

#include "verilog/text.h"
#include "verilog/verilog.h"

namespace gapps::vlog {

ExprLowering::ExprLowering(const Program& p, const VerilogNames& names)
    : p_(p), dag_(p.dag), names_(names) {
  const size_t n = dag_.size();
  wire_.assign(n, 0);
  enc_.assign(n, {});
  used_.assign(n, 0);
  size_t strings = std::max<size_t>(dag_.stringCount(), 1);
  globalWidth_ = unsignedWidth(static_cast<i128>(strings - 1));
  demand();
}

std::string ExprLowering::expressionWires() {
  const size_t nf = fields().size();
  std::string body;
  body += "    // ---- expression wires: one per DAG node a pair uses (tN as in `gapps reduce`)\n";
  for (size_t i = 0; i < dag_.size(); ++i) {
    NodeId x = static_cast<NodeId>(i);
    const Node& n = dag_.node(x);
    if (wire_[i] && n.op == Op::Chosen) {
      // Assigned after the part's selector (ModuleWriter::blockSelector).
      body += fmt::format("    wire {}{}{};  // a part's choice (its value or set bit), assigned at its merger unit\n",
                          decl(n.type.width, n.type.isSigned, n.type.kind == VType::Bool), names_.expr, i);
    } else if (wire_[i]) {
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
  return body;
}

// ---- which wires are needed -------------------------------------------------
// One backward sweep: operands have smaller ids than their users.
void ExprLowering::demand() {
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
  for (const Product& pd : p_.products) {
    needValue(pd.cond);
    // A merger unit's leaves have wires whether or not its merge reads them
    // (the writer assigns each); bits nothing reads go to the unused sink.
    for (const Merge& m : pd.merges) {
      needValue(m.out);
      for (NodeId x : m.value)
        if (x != kNoNode) needValue(x);
      for (NodeId x : m.set)
        if (x != kNoNode) needValue(x);
    }
  }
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
std::string ExprLowering::wireName(NodeId x) const {
  const Node& n = dag_.node(x);
  if (n.op == Op::Input) return names_.inputs[static_cast<size_t>(n.value)];
  return fmt::format("{}{}", names_.expr, x);
}

void ExprLowering::mark(NodeId x, int hi, int lo) {
  if (dag_.node(x).op == Op::Const) return;
  used_[static_cast<size_t>(x)] |= rangeMask(lo, hi);
}

// A bool, or a string in the program-wide ids, used whole.
std::string ExprLowering::ref(NodeId x) {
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
std::string ExprLowering::fieldRef(NodeId x, size_t f) {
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

int ExprLowering::wireWidth(NodeId x) const {
  const Node& n = dag_.node(x);
  if (n.type.kind == VType::Str) return globalWidth_;
  return n.type.width;  // bool: 1
}

// Bits hi..lo (hi >= lo >= 0) of x's value in infinite two's complement, as a
// Verilog primary of hi-lo+1 bits. Bools are unsigned one-bit values.
std::string ExprLowering::bits(NodeId x, int hi, int lo) {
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

std::string ExprLowering::compare(Op op, NodeId a, NodeId b) {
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
std::string ExprLowering::tree(const std::vector<NodeId>& args, size_t lo, size_t hi, const char* sym, bool top) {
  if (hi - lo == 1) return ref(args[lo]);
  size_t mid = lo + (hi - lo + 1) / 2;
  std::string s = tree(args, lo, mid, sym, false) + " " + sym + " " + tree(args, mid, hi, sym, false);
  return top ? s : "(" + s + ")";
}

// The expression of node x's wire (value encoding).
std::string ExprLowering::expr(NodeId x) {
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
    case Op::Input:
    case Op::Chosen:
    case Op::State:  // a program with state is not lowered yet (pipeline.cpp)
    case Op::Field: break;
  }
  internal_ = fmt::format("no lowering for node {} ({})", x, opName(n.op));
  return "1'b0";
}

// One-level s-expression of a node for its comment: (op operand...).
std::string ExprLowering::describe(NodeId x) const {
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

// ---- bits no output depends on ------------------------------------------------------
std::string ExprLowering::unusedSink() {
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

}  // namespace gapps::vlog
