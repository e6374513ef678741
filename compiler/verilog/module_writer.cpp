// The Verilog text of a reduced program: see module_writer.h; verilog.cpp's
// header comment gives the lowering rules and the names of the wires.
#include "verilog/module_writer.h"

#include <fmt/format.h>

#include <algorithm>

#include "verilog/selector.h"
#include "verilog/text.h"

namespace gapps::vlog {

std::string ModuleWriter::portList(bool top, bool registered) {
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

std::string ModuleWriter::stringTablesComment() const {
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

std::string ModuleWriter::coreModule(EmitResult* r) {
  const size_t nf = fields().size();
  std::string body = low_.expressionWires();
  // Pairs.
  body += "\n    // ---- pairs, in priority order: p<k>_<goal>_cond, and each field's stored value\n";
  for (size_t k = 0; k < p_.pairs.size(); ++k) {
    const Pair& pr = p_.pairs[k];
    std::string where = "at " + sm_.format(pr.origin.formLoc);
    if (pr.origin.ruleLoc.valid()) where += ", rule at " + sm_.format(pr.origin.ruleLoc);
    body += fmt::format("    // pair {}: {} {}\n", k, commentSafe(pr.origin.goal), commentSafe(where));
    body += fmt::format("    wire {} = {};\n", condWire(k), low_.ref(pr.cond));
    for (size_t f = 0; f < nf; ++f) {
      if (!carried_[k][f]) continue;  // ⊥, and its part's selector has no such field
      const FieldDecl& fd = fields()[f];
      NodeId a = pr.action[f];
      int w = fieldPortWidth(p_, f);
      std::string val, note;
      if (a == kNoNode) {
        val = defaultLit(f);
        note = "unspecified: the default";
      } else if (fd.type.kind == VType::Str) {
        if (dag_.node(a).type.kind != VType::Str) low_.fail("a non-string action for a string field");
        val = low_.fieldRef(a, f);
        if (dag_.node(a).op == Op::Const) note = quote(dag_.stringOf(dag_.node(a).value));
      } else if (fd.type.kind == VType::Bool) {
        if (dag_.node(a).type.kind != VType::Bool) low_.fail("a non-bool action for a bool field");
        val = low_.ref(a);
      } else {
        const ValueType& t = dag_.node(a).type;
        if (t.kind != VType::Int) low_.fail("a non-integer action for an integer field");
        val = low_.bits(a, w - 1, 0);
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
  body += "\n" + (p_.factored() ? treeSelectors() : selector());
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
  body += low_.unusedSink();

  if (!low_.internalError().empty()) {
    r->errors.push_back({Severity::Error, Loc{}, "internal error in the Verilog backend: " + low_.internalError(), {}});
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
  if (low_.usedGlobalIds()) {
    s += "    // Strings inside conditions are compared as program-wide ids:";
    for (size_t i = 0; i < dag_.stringCount(); ++i)
      s += fmt::format("{} {} {}", i ? "," : "", i, commentSafe(quote(dag_.stringOf(static_cast<i128>(i)))));
    s += "\n";
  }
  if (!tables.empty() || low_.usedGlobalIds()) s += "\n";
  s += body;
  s += "endmodule\n";
  return s;
}

std::string ModuleWriter::defaultLit(size_t f) const {
  const FieldDecl& fd = fields()[f];
  if (fd.type.kind == VType::Bool) return fd.dflt ? "1'b1" : "1'b0";
  int w = fieldPortWidth(p_, f);
  if (fd.type.kind == VType::Str) return fmt::format("{}'d0", w);
  return constBits(fd.dflt, w - 1, 0);
}

int ModuleWriter::dataWidth() const {
  int w = 0;
  for (size_t f = 0; f < fields().size(); ++f) w += fieldPortWidth(p_, f);
  return w;
}

// Pair k's wires: <stem>_<cond> and <stem>_<field>, the stem <pair><k>_<goal>
// naming the goal the pair came from (VerilogNames).
std::string ModuleWriter::condWire(size_t k) const {
  return names_.condWire(k);
}
std::string ModuleWriter::actionWire(size_t k, size_t f) const {
  return names_.actionWire(k, f);
}

std::string ModuleWriter::pairData(size_t k) const {
  if (fields().size() == 1) return actionWire(k, 0);
  std::string s = "{";
  for (size_t f = 0; f < fields().size(); ++f) s += (f ? ", " : "") + actionWire(k, f);
  return s + "}";
}

std::string ModuleWriter::selector() const {
  SelectorSpec s;
  s.kind = opts_.selector;
  s.width = dataWidth();
  s.dflt = "{";
  for (size_t f = 0; f < fields().size(); ++f) s.dflt += (f ? ", " : "") + defaultLit(f);
  s.dflt += "}";
  if (fields().size() == 1) s.dflt = defaultLit(0);
  for (size_t k = 0; k < p_.pairs.size(); ++k) {
    s.conds.push_back(condWire(k));
    s.data.push_back(pairData(k));
  }
  s.prefix = names_.sel;
  return SelectorWriter(std::move(s)).text();
}

namespace {

// exact: the fields this block carries at their exact width for a merger unit
// above it (no wrapped wire p<k>_<field> for them).
void carry(const Program& p, const Block& b, const std::vector<char>& out, const std::vector<char>& exact,
           std::vector<std::vector<char>>& per) {
  for (const Item& it : b.items) {
    if (it.kind == Item::PairItem) {
      per[it.index] = out;
      continue;
    }
    const Product& pd = p.products[it.index];
    std::vector<char> ex = exact;
    for (const Merge& m : pd.merges) ex[m.field] = 1;
    for (const Block& part : pd.parts) {
      std::vector<char> o = fieldsSetIn(p, part);
      for (size_t f = 0; f < o.size(); ++f) o[f] = o[f] && !ex[f];
      carry(p, part, o, ex, per);
    }
  }
}

}  // namespace

std::vector<std::vector<char>> carriedFields(const Program& p) {
  const std::vector<char> all(p.fields().size(), 1);
  std::vector<std::vector<char>> per(p.pairs.size(), all);
  if (p.factored()) carry(p, p.top, all, std::vector<char>(p.fields().size(), 0), per);
  return per;
}

std::string ModuleWriter::treeSelectors() {
  std::string s = fmt::format(
      "    // ---- the tree of the program (LANGUAGE.md, \"Independent conjunctions\"): {} product{}.\n"
      "    // A product's parts have selectors of their own, side by side, each over the fields it\n"
      "    // sets; the product applies when its condition and every part do ({}x<q>_valid, a\n"
      "    // balanced AND), and its action is the parts' chosen actions merged per field: the\n"
      "    // first part whose chosen pair sets the field (the set bits after a part's fields),\n"
      "    // or, for a field with a defmerge, a merger unit folding it over the parts' exact values.\n"
      "    // Cost: the parts' selectors summed, one AND tree per product, a mux per extra setter,\n"
      "    // a merge body per extra setter of a merged field.\n",
      p_.products.size(), p_.products.size() == 1 ? "" : "s", names_.sel);
  std::vector<size_t> all;
  for (size_t f = 0; f < fields().size(); ++f) all.push_back(f);
  arrivals_.emplace(p_, opts_.selector);
  return s + blockSelector(p_.top, names_.sel, all, {}, std::vector<int>(fields().size(), 0));
}

namespace {

// a & b & .. as a balanced tree: synthesis keeps the shape it is given, and a
// chain of n operands is n - 1 levels where the tree is ceil(log2 n).
std::string balancedAnd(const std::vector<std::string>& xs, size_t lo, size_t hi) {
  if (hi - lo == 1) return xs[lo];
  const size_t mid = lo + (hi - lo) / 2;
  std::string l = balancedAnd(xs, lo, mid), r = balancedAnd(xs, mid, hi);
  if (mid - lo > 1) l = "(" + l + ")";
  if (hi - mid > 1) r = "(" + r + ")";
  return l + " & " + r;
}

}  // namespace

std::string ModuleWriter::blockSelector(const Block& b, const std::string& prefix, const std::vector<size_t>& out,
                                        const std::vector<size_t>& need, const std::vector<int>& exactW) {
  const size_t nf = fields().size();
  std::string s;
  SelectorSpec spec;
  spec.kind = opts_.selector;
  // A field of exactW[f] > 0 bits is carried as its exact value (two's
  // complement, not yet stored modulo the field) for a merger unit above.
  auto isBool = [&](size_t f) { return fields()[f].type.kind == VType::Bool; };
  auto fw = [&](size_t f) { return exactW[f] ? exactW[f] : fieldPortWidth(p_, f); };
  auto dflt = [&](size_t f) {
    return exactW[f] && !isBool(f) ? constBits(fields()[f].dflt, exactW[f] - 1, 0) : defaultLit(f);
  };
  // Pair k's value of f as this block carries it.
  auto pairValue = [&](size_t k, size_t f) {
    if (!exactW[f]) return actionWire(k, f);
    const NodeId a = p_.pairs[k].action[f];
    if (a == kNoNode) return dflt(f);
    return isBool(f) ? low_.ref(a) : low_.bits(a, exactW[f] - 1, 0);
  };
  // The merged value of f as this block carries it: exact, or stored (wrapped).
  auto mergedValue = [&](NodeId x, size_t f) {
    return isBool(f) ? low_.ref(x) : low_.bits(x, fw(f) - 1, 0);
  };
  int width = static_cast<int>(need.size());
  for (size_t f : out) width += fw(f);
  spec.width = width;
  spec.prefix = prefix;
  spec.dontCareDefault = &b != &p_.top;  // a part: its output is read only where it applies
  auto concat = [](const std::vector<std::string>& parts) {
    if (parts.size() == 1) return parts[0];
    std::string c = "{";
    for (size_t i = 0; i < parts.size(); ++i) c += (i ? ", " : "") + parts[i];
    return c + "}";
  };
  std::vector<std::string> dflts;
  for (size_t f : out) dflts.push_back(dflt(f));
  for (size_t i = 0; i < need.size(); ++i) dflts.push_back("1'b0");
  spec.dflt = concat(dflts);
  for (const Item& it : b.items) {
    if (it.kind == Item::PairItem) {
      std::vector<std::string> d;
      for (size_t f : out) d.push_back(pairValue(it.index, f));
      for (size_t f : need) d.push_back(p_.pairs[it.index].action[f] != kNoNode ? "1'b1" : "1'b0");
      spec.conds.push_back(condWire(it.index));
      spec.data.push_back(concat(d));
      continue;
    }
    // A product: each part's selector over the fields it may set, then the
    // merge. A part gives a set bit for a field where a later part may set it
    // too (the merge asks whether this one did), the block above asks, or a
    // merger unit folds it.
    const Product& pd = p_.products[it.index];
    const std::string q = fmt::format("{}x{}_", names_.sel, it.index);
    const size_t np = pd.parts.size();
    std::vector<std::vector<char>> sets;
    for (const Block& part : pd.parts) sets.push_back(fieldsSetIn(p_, part));
    // The parts carry a merged field at its merger unit's operand width.
    std::vector<int> partW = exactW;
    for (const Merge& mg : pd.merges) {
      for (NodeId v : mg.value)
        if (v != kNoNode) partW[mg.field] = isBool(mg.field) ? 1 : dag_.node(v).type.width;
    }
    std::vector<std::vector<size_t>> partOut(np), partNeed(np);
    for (size_t m = 0; m < np; ++m)
      for (size_t f = 0; f < nf; ++f) {
        if (!sets[m][f]) continue;
        partOut[m].push_back(f);
        bool later = false;
        for (size_t o = m + 1; o < np && !later; ++o) later = sets[o][f];
        const Merge* mg = pd.mergeOf(f);
        const bool folded = mg && mg->set[m] != kNoNode && !dag_.isConst(mg->set[m]);  // its set bit is a leaf
        if (later || folded || std::find(need.begin(), need.end(), f) != need.end()) partNeed[m].push_back(f);
      }
    std::string where = "at " + sm_.format(pd.origin.formLoc);
    if (pd.origin.ruleLoc.valid()) where += ", rule at " + sm_.format(pd.origin.ruleLoc);
    s += fmt::format("\n    // product {}: {} parts of {} {}\n", it.index, np, commentSafe(pd.origin.goal),
                     commentSafe(where));
    for (size_t m = 0; m < np; ++m) {
      s += fmt::format("    // product {}, part {}: fields", it.index, m + 1);
      for (size_t f : partOut[m]) s += " " + names_.fields[f];
      s += "\n";
      s += blockSelector(pd.parts[m], fmt::format("{}{}_", q, m + 1), partOut[m], partNeed[m], partW);
    }
    // The slices of a part's selected data: its fields in order, then its set bits.
    auto partFw = [&](size_t f) { return partW[f] ? partW[f] : fieldPortWidth(p_, f); };
    auto partWidth = [&](size_t m) {
      int w = static_cast<int>(partNeed[m].size());
      for (size_t f : partOut[m]) w += partFw(f);
      return w;
    };
    auto slice = [&](size_t m, int hi, int w) {
      const std::string o = fmt::format("{}{}_out", q, m + 1);
      if (partWidth(m) == 1) return o;
      return w == 1 ? fmt::format("{}[{}]", o, hi) : fmt::format("{}[{}:{}]", o, hi, hi - w + 1);
    };
    auto fieldSlice = [&](size_t m, size_t f) {
      int hi = partWidth(m) - 1;
      for (size_t g : partOut[m]) {
        if (g == f) break;
        hi -= partFw(g);
      }
      return slice(m, hi, partFw(f));
    };
    auto setBit = [&](size_t m, size_t f) {
      const auto& pn = partNeed[m];
      const size_t j = static_cast<size_t>(std::find(pn.begin(), pn.end(), f) - pn.begin());
      return slice(m, static_cast<int>(pn.size() - 1 - j), 1);
    };
    std::vector<std::string> valids;
    if (low_.ref(pd.cond) != "1'b1") valids.push_back(low_.ref(pd.cond));
    for (size_t m = 0; m < np; ++m) valids.push_back(fmt::format("{}{}_any", q, m + 1));
    s += fmt::format("    wire {}valid = {};\n", q, balancedAnd(valids, 0, valids.size()));
    // Merger units: each setter part's chosen value and set bit into the
    // leaves of the merge (declared with the expression wires).
    for (const Merge& mg : pd.merges) {
      s += fmt::format("    // merger unit of {}: the defmerge folded over the parts that set it\n",
                       names_.fields[mg.field]);
      for (size_t m = 0; m < np; ++m) {
        if (mg.value[m] == kNoNode) continue;
        // A part left with no pair that sets it (-O dropped them) gives the
        // default, unset.
        const bool sets_ = sets[m][mg.field];
        const int lw = isBool(mg.field) ? 1 : dag_.node(mg.value[m]).type.width;
        const std::string dv = isBool(mg.field) ? defaultLit(mg.field) : constBits(fields()[mg.field].dflt, lw - 1, 0);
        // Every leaf has a wire (ExprLowering::demand), read or not.
        s += fmt::format("    assign {} = {};\n", low_.wireOf(mg.value[m]), sets_ ? fieldSlice(m, mg.field) : dv);
        if (!dag_.isConst(mg.set[m]))
          s += fmt::format("    assign {} = {};\n", low_.wireOf(mg.set[m]), sets_ ? setBit(m, mg.field) : "1'b0");
      }
    }
    std::vector<std::string> d;
    for (size_t f : out) {
      const FieldDecl& fd = fields()[f];
      const std::string ty = exactW[f] ? decl(fw(f), false, isBool(f))
                                       : decl(fieldPortWidth(p_, f), fd.type.kind == VType::Int && fd.type.isSigned,
                                              isBool(f));
      std::vector<size_t> setters;
      for (size_t m = 0; m < np; ++m)
        if (sets[m][f]) setters.push_back(m);
      const std::string name = q + names_.fields[f];
      if (const Merge* mg = pd.mergeOf(f)) {
        s += fmt::format("    wire {}{} = {};  // merged: {}\n", ty, name, mergedValue(mg->out, f),
                         exactW[f] ? "exact, for the merger unit above" : "stored modulo the field");
      } else if (setters.empty()) {
        s += fmt::format("    wire {}{} = {};  // set by no part: the default\n", ty, name, dflt(f));
      } else if (setters.size() == 1) {
        s += fmt::format("    wire {}{} = {};  // set by part {} only\n", ty, name, fieldSlice(setters[0], f),
                         setters[0] + 1);
      } else {
        // The first part (in order) whose chosen pair sets it; the last
        // setter's value otherwise (its default where it does not set it
        // either, as it should be where none does).
        std::string v = fieldSlice(setters.back(), f);
        for (size_t i = setters.size() - 1; i-- > 0;)
          v = fmt::format("{} ? {} : {}", setBit(setters[i], f), fieldSlice(setters[i], f),
                          i + 2 == setters.size() ? v : "(" + v + ")");
        s += fmt::format("    wire {}{} = {};  // the first part that sets it\n", ty, name, v);
      }
      d.push_back(name);
    }
    for (size_t f : need) {
      std::string any;
      for (size_t m = 0; m < np; ++m)
        if (sets[m][f]) any += (any.empty() ? "" : " | ") + setBit(m, f);
      const std::string name = fmt::format("{}set_{}", q, names_.fields[f]);
      s += fmt::format("    wire {} = {};\n", name, any.empty() ? "1'b0" : any);
      d.push_back(name);
    }
    spec.conds.push_back(q + "valid");
    spec.data.push_back(concat(d));
  }
  s += fmt::format("    // {}: the selector of {} items\n", prefix == names_.sel ? "the program" : prefix,
                   b.items.size());
  arrivals_->annotate(b, spec);
  return s + SelectorWriter(std::move(spec)).text();
}

// ---- the registered top ----------------------------------------------------------------
std::string ModuleWriter::topModule() {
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

std::string ModuleWriter::header() const {
  const std::string& src = p_.module->mainFile;
  std::string s;
  s += fmt::format("// {}.v: generated by gapps {} from {}; do not edit.\n", names_.module, opts_.toolVersion,
                   commentSafe(src));
  s += fmt::format("// Regenerate with: gapps emit {} {}\n", commentSafe(src), commentSafe(emitOptionsText(opts_)));
  std::string pairs = fmt::format("{} pairs", p_.pairs.size());
  if (p_.factored()) {
    const uint64_t flat = flatCount(p_, p_.top);
    pairs += fmt::format(" in {} product{} ({} flat pairs)", p_.products.size(), p_.products.size() == 1 ? "" : "s",
                         flat == UINT64_MAX ? std::string("over 2^64") : std::to_string(flat));
  }
  s += fmt::format("// Program '{}': {} inputs, {} fields, {}; ports and encodings in {}.json.\n",
                   commentSafe(p_.module->name), p_.inputs().size(), fields().size(), pairs, names_.module);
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

}  // namespace gapps::vlog
