// The reduced program: its small accessors and its printing (`gapps reduce`): see program.h.
#include <fmt/format.h>

#include <algorithm>

#include "ir/program.h"

namespace gapps {

std::vector<std::string> Program::inputNames() const {
  std::vector<std::string> v;
  for (const auto& i : module->inputs) v.push_back(i.name);
  for (const auto& s : module->states) v.push_back(s.name);
  for (const auto& f : module->fields) v.push_back(f.name);
  return v;
}

int Program::stringIndex(size_t field, const std::string& s) const {
  const auto& t = stringTables[field];
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] == s) return static_cast<int>(i);
  return -1;
}

std::string printProgram(const Program& p, const SourceManager& sm, const PrintOptions& opts) {
  const ExprDag& dag = p.dag;
  std::vector<std::string> inputs = p.inputNames();
  // Uses of each node among the nodes reachable from the pairs.
  std::vector<int> uses(dag.size(), 0);
  std::vector<char> reach(dag.size(), 0);
  std::vector<NodeId> stack;
  auto root = [&](NodeId n) {
    if (n == kNoNode) return;
    ++uses[static_cast<size_t>(n)];
    stack.push_back(n);
  };
  for (const Pair& pr : p.pairs) {
    root(pr.cond);
    for (NodeId a : pr.action) root(a);
  }
  for (const Product& pd : p.products) {
    root(pd.cond);
    for (const Merge& m : pd.merges) root(m.out);
  }
  for (NodeId n : p.next) root(n);
  while (!stack.empty()) {
    NodeId n = stack.back();
    stack.pop_back();
    if (reach[static_cast<size_t>(n)]) continue;
    reach[static_cast<size_t>(n)] = 1;
    for (NodeId a : dag.node(n).args) {
      ++uses[static_cast<size_t>(a)];
      stack.push_back(a);
    }
  }
  // A merger unit's leaves have one name wherever they are printed,
  // `partK.FIELD` (part K's chosen value) and `partK.FIELD?` (whether its
  // chosen pair sets it); a node over a product's leaves belongs to that
  // product (a leaf is one product's), and is defined under it, beside its
  // merge lines, where those names mean that product's parts.
  std::unordered_map<NodeId, std::string> named;
  std::vector<int> owner(dag.size(), -1);
  for (size_t q = 0; q < p.products.size(); ++q)
    for (const Merge& m : p.products[q].merges) {
      const std::string& fn = p.fields()[m.field].name;
      for (size_t k = 0; k < m.value.size(); ++k) {
        if (m.value[k] == kNoNode) continue;
        named[m.value[k]] = fmt::format("part{}.{}", k + 1, fn);
        owner[static_cast<size_t>(m.value[k])] = static_cast<int>(q);
        if (!dag.isConst(m.set[k])) {
          named[m.set[k]] = fmt::format("part{}.{}?", k + 1, fn);
          owner[static_cast<size_t>(m.set[k])] = static_cast<int>(q);
        }
      }
    }
  // Name a shared node once it would print as more than a few symbols; ids
  // increase topologically, so definitions come out before their uses.
  // A defnext's test of a string field is on its table index (Op::Field):
  // printed with the string, as written.
  for (size_t i = 0; i < dag.size() && p.hasState(); ++i) {
    const Node& n = dag.node(static_cast<NodeId>(i));
    if (!reach[i] || (n.op != Op::Eq && n.op != Op::Ne) || dag.node(n.args[0]).op != Op::Field) continue;
    const size_t f = static_cast<size_t>(dag.node(n.args[0]).value);
    if (p.fields()[f].type.kind != VType::Str || !dag.isConst(n.args[1])) continue;
    std::string s = "\"";
    for (char c : p.stringTables[f][static_cast<size_t>(dag.node(n.args[1]).value)]) {
      if (c == '"' || c == '\\') s += '\\';
      s += c;
    }
    named.emplace(static_cast<NodeId>(i), fmt::format("({} {} {}\")", opName(n.op), p.fields()[f].name, s));
  }
  std::vector<int> size(dag.size(), 1);
  std::vector<char> define(dag.size(), 0);
  for (size_t i = 0; i < dag.size(); ++i) {
    if (!reach[i] || named.count(static_cast<NodeId>(i))) continue;
    const Node& n = dag.node(static_cast<NodeId>(i));
    int s = 1;
    for (NodeId a : n.args) {
      s += define[static_cast<size_t>(a)] ? 1 : size[static_cast<size_t>(a)];
      owner[i] = std::max(owner[i], owner[static_cast<size_t>(a)]);
    }
    size[i] = s;
    define[i] = uses[i] >= 2 && s >= 4;
  }
  // The definitions of the nodes that belong to product q (-1: the top's).
  auto definitions = [&](int q, const std::string& indent) {
    std::string d;
    for (size_t i = 0; i < dag.size(); ++i) {
      if (!define[i] || owner[i] != q) continue;
      std::string def = dag.print(static_cast<NodeId>(i), inputs, &named);
      std::string name = fmt::format("t{}", i);
      d += fmt::format("{}{} = {}\n", indent, name, def);
      named.emplace(static_cast<NodeId>(i), name);
    }
    return d;
  };
  std::string out;
  out += fmt::format("; program '{}': {} inputs, {}{} fields, {} pairs\n", p.module->name, p.inputs().size(),
                     p.hasState() ? fmt::format("{} state{}, ", p.states().size(), p.states().size() == 1 ? "" : "s")
                                  : "",
                     p.fields().size(), p.pairs.size());
  out += definitions(-1, "");
  auto pairLine = [&](size_t k, const std::string& indent) {
    const Pair& pr = p.pairs[k];
    out += fmt::format("{}[{}] {} ->", indent, k, dag.print(pr.cond, inputs, &named));
    bool any = false;
    for (size_t f = 0; f < pr.action.size(); ++f) {
      if (pr.action[f] == kNoNode && !opts.allFields) continue;
      out += fmt::format(" {}={}", p.fields()[f].name,
                         pr.action[f] == kNoNode ? "_" : dag.print(pr.action[f], inputs, &named));
      any = true;
    }
    if (!any) out += " (no field)";
    out += fmt::format("  ; {} at {}\n", pr.origin.goal, sm.format(pr.origin.formLoc));
  };
  // A state's next value: its defnext (ir/program.h, Program::next).
  auto nextLines = [&]() {
    for (size_t s = 0; s < p.next.size(); ++s)
      out += fmt::format("next {} = {}  ; defnext at {}\n", p.states()[s].name, dag.print(p.next[s], inputs, &named),
                         sm.format(p.states()[s].nextLoc));
  };
  if (!p.factored()) {
    for (size_t k = 0; k < p.pairs.size(); ++k) pairLine(k, "");
    nextLines();
    out += fmt::format("{} pairs\n", p.pairs.size());
    return out;
  }
  // The tree: a product, then each part's items two columns further in.
  auto block = [&](auto& self, const Block& b, const std::string& indent) -> void {
    for (const Item& it : b.items) {
      if (it.kind == Item::PairItem) {
        pairLine(it.index, indent);
        continue;
      }
      const Product& pd = p.products[it.index];
      const uint64_t n = flatCount(p, it);
      out += fmt::format("{}[*{}] {} -> product of {} parts, {} flat pairs  ; {} at {}\n", indent, it.index,
                         dag.print(pd.cond, inputs, &named), pd.parts.size(),
                         n == UINT64_MAX ? std::string("over 2^64") : std::to_string(n), pd.origin.goal,
                         sm.format(pd.origin.formLoc));
      for (size_t k = 0; k < pd.parts.size(); ++k) {
        out += fmt::format("{}  part {}:\n", indent, k + 1);
        self(self, pd.parts[k], indent + "    ");
      }
      // Its merger units, over its leaves (named above), after what they share.
      out += definitions(static_cast<int>(it.index), indent + "  ");
      for (const Merge& m : pd.merges)
        out += fmt::format("{}  merge {} = {}  ; the defmerge folded over the parts that set it\n", indent,
                           p.fields()[m.field].name, dag.print(m.out, inputs, &named));
    }
  };
  block(block, p.top, "");
  nextLines();
  const uint64_t flat = flatCount(p, p.top);
  out += fmt::format("{} pairs in {} product{} ({} flat pairs)\n", p.pairs.size(), p.products.size(), p.products.size() == 1 ? "" : "s",
                     flat == UINT64_MAX ? std::string("over 2^64") : std::to_string(flat));
  return out;
}

Block Program::topBlock() const {
  if (factored()) return top;
  Block b;
  b.items.reserve(pairs.size());
  for (size_t k = 0; k < pairs.size(); ++k) b.items.push_back({Item::PairItem, static_cast<uint32_t>(k)});
  return b;
}

uint64_t flatCount(const Program& p, const Item& it) {
  if (it.kind == Item::PairItem) return 1;
  unsigned __int128 n = 1;
  for (const Block& b : p.products[it.index].parts) {
    n *= flatCount(p, b);
    if (n >= UINT64_MAX) return UINT64_MAX;
  }
  return static_cast<uint64_t>(n);
}

uint64_t flatCount(const Program& p, const Block& b) {
  uint64_t n = 0;
  for (const Item& it : b.items) {
    const uint64_t k = flatCount(p, it);
    if (k >= UINT64_MAX - n) return UINT64_MAX;
    n += k;
  }
  return n;
}

namespace {

void setBelow(const Program& p, const Item& it, std::vector<char>& m) {
  if (it.kind == Item::PairItem) {
    for (size_t f = 0; f < m.size(); ++f) m[f] = m[f] || p.pairs[it.index].action[f] != kNoNode;
    return;
  }
  for (const Block& b : p.products[it.index].parts)
    for (const Item& k : b.items) setBelow(p, k, m);
}

}  // namespace

std::vector<char> fieldsSetIn(const Program& p, const Block& b) {
  std::vector<char> m(p.fields().size(), 0);
  for (const Item& it : b.items) setBelow(p, it, m);
  return m;
}

bool alwaysSets(const Program& p, const Block& b, size_t f) {
  for (const Item& it : b.items) {
    if (it.kind == Item::PairItem) {
      if (p.pairs[it.index].action[f] == kNoNode) return false;
      continue;
    }
    bool any = false;
    for (const Block& part : p.products[it.index].parts) any = any || alwaysSets(p, part, f);
    if (!any) return false;
  }
  return true;
}

ValueType exactRange(const Program& p, const Block& b, size_t f) {
  const i128 d = p.fields()[f].dflt;
  i128 lo = d, hi = d;
  auto add = [&](const ValueType& t) {
    lo = std::min(lo, t.lo);
    hi = std::max(hi, t.hi);
  };
  for (const Item& it : b.items) {
    if (it.kind == Item::PairItem) {
      const NodeId a = p.pairs[it.index].action[f];
      if (a != kNoNode) add(p.dag.node(a).type);
      continue;
    }
    const Product& pd = p.products[it.index];
    if (const Merge* m = pd.mergeOf(f)) {
      add(p.dag.node(m->out).type);
      continue;
    }
    for (const Block& part : pd.parts) add(exactRange(p, part, f));
  }
  return ValueType::range(lo, hi);
}

}  // namespace gapps
