// `-O`: dead pairs and implied conjuncts removed, proved by Z3 (see optimize.h).
//
// One incremental solver holds ¬c'_j for every kept pair j so far (c'_j its new
// condition; the disjunction of the c'_j equals that of the original c_j, so
// either would do), and for the pair k at hand h_k -> c_k, a_i -> x_i and
// b_i -> ¬x_i for its conjuncts x_i. Then
//     pair k dead          unsat(h_k)
//     x_i implied          unsat(a_j for the kept j ≠ i, b_i)
// Conjuncts are tried left to right, each against the ones still kept, so the
// result is a maximal set of droppable conjuncts (not necessarily the largest).
// The earlier pairs are assertions, not assumptions, so a query's set-up does
// not grow with the program, and what the solver learns carries over.
#include "analysis/optimize.h"

#include <fmt/format.h>

#include "analysis/smt.h"

namespace gapps {

namespace {

z3::check_result ask(z3::solver& s, const z3::expr_vector& as, OptimizeReport& r) {
  ++r.queries;
  z3::check_result a;
  try {
    a = s.check(as);
  } catch (const z3::exception&) {
    a = z3::unknown;
  }
  if (a == z3::unknown) ++r.unknowns;
  return a;
}

}  // namespace

size_t conditionNodeCount(const Program& p) {
  std::vector<char> seen(p.dag.size(), 0);
  std::vector<NodeId> stack;
  for (const Pair& pr : p.pairs) stack.push_back(pr.cond);
  size_t n = 0;
  while (!stack.empty()) {
    NodeId x = stack.back();
    stack.pop_back();
    if (seen[static_cast<size_t>(x)]) continue;
    seen[static_cast<size_t>(x)] = 1;
    const Node& nd = p.dag.node(x);
    if (nd.op == Op::Const || nd.op == Op::Input) continue;
    ++n;
    for (NodeId a : nd.args) stack.push_back(a);
  }
  return n;
}

Program optimizeProgram(const Program& p, const CheckOptions& o, OptimizeReport* report) {
  OptimizeReport local;
  OptimizeReport& r = report ? *report : local;
  r = OptimizeReport{};
  Program q;
  q.module = p.module;
  q.dag = p.dag;  // new conditions are appended; existing node ids stay valid
  q.emptyGoals = p.emptyGoals;
  q.stringTables = p.stringTables;

  z3::context ctx;
  SmtEncoder enc(ctx, q.dag, makeInputVars(ctx, *p.module));
  z3::solver s(ctx);
  if (o.timeoutMs) s.set("timeout", o.timeoutMs);
  int fresh = 0;
  auto literal = [&]() { return ctx.bool_const(fmt::format("o!{}", fresh++).c_str()); };

  for (size_t k = 0; k < p.pairs.size(); ++k) {
    const Pair& pr = p.pairs[k];
    z3::expr hk = literal();
    s.add(z3::implies(hk, enc.boolean(pr.cond)));
    z3::expr_vector as(ctx);
    as.push_back(hk);
    if (ask(s, as, r) == z3::unsat) {
      r.droppedPairs.push_back(k);
      r.newIndex.push_back(-1);
      continue;
    }
    const Node& cn = q.dag.node(pr.cond);
    std::vector<NodeId> conj = cn.op == Op::And ? cn.args : std::vector<NodeId>{pr.cond};
    std::vector<z3::expr> a, b;
    for (NodeId x : conj) {
      a.push_back(literal());
      b.push_back(literal());
      s.add(z3::implies(a.back(), enc.boolean(x)));
      s.add(z3::implies(b.back(), !enc.boolean(x)));
    }
    std::vector<char> kept(conj.size(), 1);
    for (size_t i = 0; i < conj.size(); ++i) {
      if (q.dag.isTrue(conj[i])) continue;
      z3::expr_vector ai(ctx);
      for (size_t j = 0; j < conj.size(); ++j)
        if (j != i && kept[j]) ai.push_back(a[j]);
      ai.push_back(b[i]);
      if (ask(s, ai, r) == z3::unsat) {
        kept[i] = 0;
        r.droppedConjuncts.push_back({k, conj[i]});
      }
    }
    std::vector<NodeId> rest;
    for (size_t i = 0; i < conj.size(); ++i)
      if (kept[i]) rest.push_back(conj[i]);
    Pair np = pr;
    np.cond = rest.size() == conj.size() ? pr.cond : q.dag.mkAnd(rest);
    s.add(!enc.boolean(np.cond));
    r.newIndex.push_back(static_cast<int>(q.pairs.size()));
    q.pairs.push_back(std::move(np));
  }
  r.condNodesBefore = conditionNodeCount(p);
  r.condNodesAfter = conditionNodeCount(q);
  return q;
}

std::string formatOptimizeReport(const Program& original, const OptimizeReport& r) {
  std::vector<std::string> names = original.inputNames();
  std::string out;
  size_t c = 0;
  for (size_t k = 0; k < r.newIndex.size(); ++k) {
    if (r.newIndex[k] < 0) out += fmt::format("-O: pair [{}] dropped: it can never be chosen\n", k);
    for (; c < r.droppedConjuncts.size() && r.droppedConjuncts[c].pair == k; ++c) {
      std::string t = original.dag.print(r.droppedConjuncts[c].node, names);
      if (t.size() > 100) t = t.substr(0, 97) + "...";
      out +=
          fmt::format("-O: pair [{}]: conjunct {} dropped: implied by the earlier pairs' failure and the rest\n", k, t);
    }
  }
  out += fmt::format(
      "-O: {} of {} pairs dropped, {} conjuncts dropped; condition operators {} -> {}; {} unknown ({} queries)\n",
      r.droppedPairs.size(), r.newIndex.size(), r.droppedConjuncts.size(), r.condNodesBefore, r.condNodesAfter,
      r.unknowns, r.queries);
  return out;
}

}  // namespace gapps
