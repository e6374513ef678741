// The reduced program: its small accessors and its printing (`gapps reduce`): see program.h.
#include <fmt/format.h>

#include "ir/program.h"

namespace gapps {

std::vector<std::string> Program::inputNames() const {
  std::vector<std::string> v;
  for (const auto& i : module->inputs) v.push_back(i.name);
  return v;
}

int Program::stringIndex(size_t field, const std::string& s) const {
  const auto& t = stringTables[field];
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] == s) return static_cast<int>(i);
  return -1;
}

std::string printProgram(const Program& p, const SourceManager& sm) {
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
  // Name a shared node once it would print as more than a few symbols; ids
  // increase topologically, so definitions come out before their uses.
  std::unordered_map<NodeId, std::string> named;
  std::vector<int> size(dag.size(), 1);
  std::string out;
  out += fmt::format("; program '{}': {} inputs, {} fields, {} pairs\n", p.module->name, p.inputs().size(),
                     p.fields().size(), p.pairs.size());
  for (size_t i = 0; i < dag.size(); ++i) {
    if (!reach[i]) continue;
    const Node& n = dag.node(static_cast<NodeId>(i));
    int s = 1;
    for (NodeId a : n.args) s += named.count(a) ? 1 : size[static_cast<size_t>(a)];
    size[i] = s;
    if (uses[i] >= 2 && s >= 4) {
      std::string def = dag.print(static_cast<NodeId>(i), inputs, &named);
      std::string name = fmt::format("t{}", i);
      out += fmt::format("{} = {}\n", name, def);
      named.emplace(static_cast<NodeId>(i), name);
    }
  }
  for (size_t k = 0; k < p.pairs.size(); ++k) {
    const Pair& pr = p.pairs[k];
    out += fmt::format("[{}] {} ->", k, dag.print(pr.cond, inputs, &named));
    for (size_t f = 0; f < pr.action.size(); ++f)
      out += fmt::format(" {}={}", p.fields()[f].name,
                         pr.action[f] == kNoNode ? "_" : dag.print(pr.action[f], inputs, &named));
    out += fmt::format("  ; {} at {}\n", pr.origin.goal, sm.format(pr.origin.formLoc));
  }
  out += fmt::format("{} pairs\n", p.pairs.size());
  return out;
}

}  // namespace gapps
