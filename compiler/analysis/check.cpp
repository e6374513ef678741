// `gapps check`: completeness, dead pairs and empty goals, decided by Z3 (see check.h).
//
// Three incremental solvers over one encoding of the program (smt.h):
//   prefix   h_k -> c_k for every pair, and ¬c_j added for each pair j once it
//            has been looked at, in order. Pair k can be chosen iff
//            sat(prefix; assuming h_k); some input has no pair iff prefix alone
//            is sat at the end. One assumption per query, and what the solver
//            learns carries over from pair to pair.
//   guarded  g_j -> ¬c_j for every pair looked at: it explains a dead pair k.
//            The g_j in the unsat core of (g_0 .. g_{k-1}, h_k) name earlier
//            pairs that cover pair k; deletion makes the set smaller (a core
//            need not be minimal), each test a query on `scratch`.
//   scratch  push/pop: c_k alone (unsat: the condition is unsatisfiable) and
//            c_k with a few ¬c_j, so that these cost the size of those pairs
//            and not of the program (a sat answer on the big solvers costs a
//            model of the whole formula). An earlier pair with the identical
//            condition (the same DAG node) is reported without asking.
// Cost: n + 1 queries, plus up to 2 + kMinimize per dead pair explained.
#include "analysis/check.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <set>

#include "ir/eval.h"
#include "analysis/smt.h"

namespace gapps {

namespace {

// Explaining a dead pair (unsatisfiable, or which earlier pairs cover it) costs
// a query on the pair alone, one with an assumption per earlier pair, and up
// to kMinimize more: it is done for the first kExplain dead pairs that no
// identical earlier condition explains; later ones are only reported dead.
constexpr size_t kMinimize = 16;
constexpr size_t kExplain = 200;

// A query's answer, counting unknowns; a solver exception (a resource limit
// the solver raises instead of answering) is an unknown too.
z3::check_result ask(z3::solver& s, const z3::expr_vector& assumptions, CheckResult& r) {
  ++r.queries;
  z3::check_result a;
  try {
    a = s.check(assumptions);
  } catch (const z3::exception&) {
    a = z3::unknown;
  }
  if (a == z3::unknown) ++r.unknowns;
  return a;
}

std::string shorten(std::string s, size_t n = 100) {
  if (s.size() > n) s = s.substr(0, n - 3) + "...";
  return s;
}

std::string pairList(const std::vector<size_t>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt::format("[{}]", v[i]);
  return s;
}

}  // namespace

size_t CheckResult::deadCount() const {
  size_t n = 0;
  for (const PairCheck& p : pairs)
    n += p.status == PairStatus::Unsat || p.status == PairStatus::Shadowed || p.status == PairStatus::Dead;
  return n;
}

bool CheckResult::anyFinding() const {
  return complete != Verdict::Holds || deadCount() > 0 || !emptyGoals.empty() || unknowns > 0 ||
         !internalErrors.empty();
}

std::string solverVersion() {
  unsigned major, minor, build, rev;
  Z3_get_version(&major, &minor, &build, &rev);
  return fmt::format("Z3 {}.{}.{}", major, minor, build);
}

std::string formatInputs(const Program& p, const std::vector<i128>& in) {
  std::string s;
  for (size_t i = 0; i < in.size(); ++i) {
    const InputDecl& d = p.inputs()[i];
    s += (i ? " " : "") + d.name + "=" + (d.type.kind == VType::Bool ? (in[i] ? "true" : "false") : toString(in[i]));
  }
  return s;
}

CheckResult checkProgram(const Program& p, const CheckOptions& o) {
  auto t0 = std::chrono::steady_clock::now();
  CheckResult r;
  const size_t n = p.pairs.size();
  r.pairs.resize(n);

  z3::context ctx;
  SmtEncoder enc(ctx, p.dag, makeInputVars(ctx, *p.module));
  // `prefix` decides, `guarded` names the covering pairs, `scratch` (push/pop)
  // answers the small questions about a few pairs only, so that their cost
  // does not grow with the program.
  z3::solver prefix(ctx), guarded(ctx), scratch(ctx);
  if (o.timeoutMs)
    for (z3::solver* sv : {&prefix, &guarded, &scratch}) sv->set("timeout", o.timeoutMs);
  std::vector<z3::expr> cond, g;
  const z3::expr_vector none(ctx);
  // sat(c_k ∧ ¬c_j for j in js), on the scratch solver.
  auto coverQuery = [&](size_t k, const std::vector<size_t>& js) {
    scratch.push();
    scratch.add(cond[k]);
    for (size_t j : js) scratch.add(!cond[j]);
    z3::check_result a = ask(scratch, none, r);
    scratch.pop();
    return a;
  };

  Evaluator ev(p);
  size_t explained = 0;
  for (size_t k = 0; k < n; ++k) {
    PairCheck& pc = r.pairs[k];
    cond.push_back(enc.boolean(p.pairs[k].cond));
    g.push_back(ctx.bool_const(fmt::format("g!{}", k).c_str()));
    z3::expr hk = ctx.bool_const(fmt::format("h!{}", k).c_str());
    prefix.add(z3::implies(hk, cond[k]));
    z3::expr_vector as(ctx);
    as.push_back(hk);
    z3::check_result a = ask(prefix, as, r);
    if (a == z3::sat) {
      pc.status = PairStatus::Live;
      pc.witness = enc.inputVector(prefix.get_model());
      EvalResult er = ev.run(pc.witness);
      if (er.pair != static_cast<int>(k))
        r.internalErrors.push_back(fmt::format("the solver says {} chooses pair [{}], the evaluator says pair {}",
                                               formatInputs(p, pc.witness), k, er.pair));
    } else if (a == z3::unsat) {
      pc.status = PairStatus::Shadowed;
      // An earlier pair with the very same condition is the clearest reason.
      for (size_t j = 0; j < k && pc.shadowers.empty() && pc.status == PairStatus::Shadowed; ++j)
        if (p.pairs[j].cond == p.pairs[k].cond) {
          if (r.pairs[j].status == PairStatus::Unsat)
            pc.status = PairStatus::Unsat;
          else
            pc.shadowers.push_back(j);
        }
      if (pc.status == PairStatus::Shadowed && pc.shadowers.empty() && explained++ >= kExplain) {
        pc.status = PairStatus::Dead;
      } else if (pc.status == PairStatus::Shadowed && pc.shadowers.empty()) {
        if (coverQuery(k, {}) == z3::unsat) {
          pc.status = PairStatus::Unsat;
        } else {
          // The g_j in an unsat core name earlier pairs that cover this one.
          z3::expr_vector ga(ctx);
          for (size_t j = 0; j < k; ++j) ga.push_back(g[j]);
          ga.push_back(hk);
          guarded.add(z3::implies(hk, cond[k]));
          if (ask(guarded, ga, r) == z3::unsat) {
            std::set<unsigned> core;
            for (const z3::expr& e : guarded.unsat_core()) core.insert(e.id());
            for (size_t j = 0; j < k; ++j)
              if (core.count(g[j].id())) pc.shadowers.push_back(j);
          }
          // Z3's cores need not be minimal: drop members while the rest still
          // covers the pair (at most kMinimize queries).
          for (size_t i = std::min(pc.shadowers.size(), kMinimize); i-- > 0 && pc.shadowers.size() > 1;) {
            std::vector<size_t> rest = pc.shadowers;
            rest.erase(rest.begin() + static_cast<long>(i));
            if (coverQuery(k, rest) == z3::unsat) pc.shadowers = rest;
          }
        }
      }
    }
    prefix.add(!cond[k]);
    guarded.add(z3::implies(g[k], !cond[k]));
  }

  z3::check_result a = ask(prefix, none, r);
  if (a == z3::unsat) {
    r.complete = Verdict::Holds;
  } else if (a == z3::sat) {
    r.complete = Verdict::Fails;
    r.counterexample = enc.inputVector(prefix.get_model());
    if (!ev.run(r.counterexample).error)
      r.internalErrors.push_back(fmt::format("the solver says no condition holds for {}, the evaluator disagrees",
                                             formatInputs(p, r.counterexample)));
  }

  std::set<std::pair<Loc, std::string>> seen;
  for (const EmptyGoal& e : p.emptyGoals)
    if (seen.insert({e.loc, e.goal}).second) r.emptyGoals.push_back(e);
  std::stable_sort(r.emptyGoals.begin(), r.emptyGoals.end(),
                   [](const EmptyGoal& x, const EmptyGoal& y) { return x.loc < y.loc; });
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::string formatCheck(const Program& p, const SourceManager& sm, const CheckResult& r) {
  std::string out;
  const std::string top = sm.format(p.module->topLoc);
  std::vector<std::string> names = p.inputNames();
  out += fmt::format("{}: checking '{}': {} pair{} over {} input{} ({})\n", p.module->mainFile, p.module->name,
                     p.pairs.size(), p.pairs.size() == 1 ? "" : "s", p.inputs().size(),
                     p.inputs().size() == 1 ? "" : "s", solverVersion());
  switch (r.complete) {
    case Verdict::Holds:
      out += fmt::format("{}: note: complete: some condition holds for every input, so 'error' is never 1\n", top);
      break;
    case Verdict::Fails:
      out += fmt::format(
          "{}: warning: incomplete: the program does not strongly satisfy its goal; no condition holds for\n"
          "    {}\n"
          "  and 'error' is 1 there (the evaluator agrees)\n",
          top, formatInputs(p, r.counterexample));
      break;
    case Verdict::Unknown:
      out += fmt::format("{}: warning: completeness unknown: the solver ran out of time\n", top);
      break;
  }
  auto pairLine = [&](size_t k) {
    const Pair& pr = p.pairs[k];
    std::string s = fmt::format("[{}] {} ->", k, shorten(p.dag.print(pr.cond, names)));
    for (size_t f = 0; f < pr.action.size(); ++f)
      s += fmt::format(" {}={}", p.fields()[f].name,
                       pr.action[f] == kNoNode ? "_" : shorten(p.dag.print(pr.action[f], names), 40));
    return shorten(s, 160);
  };
  auto origin = [&](size_t k) {
    const Origin& og = p.pairs[k].origin;
    std::string s;
    if (og.ruleLoc.valid())
      s += fmt::format("{}: note: made by the rule for '{}'\n", sm.format(og.ruleLoc), og.goal);
    else
      s += fmt::format("{}: note: made by the top goal\n", sm.format(p.module->topLoc));
    return s;
  };
  for (size_t k = 0; k < r.pairs.size(); ++k) {
    const PairCheck& pc = r.pairs[k];
    const std::string at = sm.format(p.pairs[k].origin.formLoc);
    if (pc.status == PairStatus::Unsat)
      out += fmt::format("{}: warning: pair [{}] can never be chosen: its condition is unsatisfiable\n  {}\n", at, k,
                         pairLine(k)) +
             origin(k);
    else if (pc.status == PairStatus::Shadowed && pc.shadowers.size() == 1 &&
             p.pairs[pc.shadowers[0]].cond == p.pairs[k].cond)
      out += fmt::format("{}: warning: pair [{}] can never be chosen: pair [{}] has the same condition\n  {}\n", at, k,
                         pc.shadowers[0], pairLine(k)) +
             origin(k);
    else if (pc.status == PairStatus::Dead || (pc.status == PairStatus::Shadowed && pc.shadowers.empty()))
      out += fmt::format(
                 "{}: warning: pair [{}] can never be chosen: wherever its condition holds, an earlier pair's "
                 "holds too{}\n  {}\n",
                 at, k, pc.status == PairStatus::Dead ? fmt::format(" (reasons are given for {} only)", kExplain) : "",
                 pairLine(k)) +
             origin(k);
    else if (pc.status == PairStatus::Shadowed)
      out += fmt::format(
                 "{}: warning: pair [{}] can never be chosen: wherever its condition holds, that of {} {} holds "
                 "too\n  {}\n",
                 at, k, pc.shadowers.size() == 1 ? "earlier pair" : "one of the earlier pairs", pairList(pc.shadowers),
                 pairLine(k)) +
             origin(k);
    else if (pc.status == PairStatus::Unknown)
      out +=
          fmt::format("{}: warning: pair [{}]: unknown whether it can be chosen (the solver ran out of time)\n", at, k);
  }
  for (const EmptyGoal& e : r.emptyGoals)
    out += fmt::format("{}: warning: the goal '{}' reduced to nothing: {}\n", sm.format(e.loc), e.goal,
                       e.noRule ? "no rule matches it" : "its rules gave no pair (every combination was unmergeable)");
  for (const std::string& e : r.internalErrors) out += fmt::format("gapps: internal error: {}\n", e);
  const char* comp = r.complete == Verdict::Holds   ? "complete"
                     : r.complete == Verdict::Fails ? "incomplete"
                                                    : "completeness unknown";
  size_t dead = r.deadCount();
  out += fmt::format("{}: {} dead pair{}, {} empty goal{}, {} unknown; {} quer{} in {:.2f} s\n", comp, dead,
                     dead == 1 ? "" : "s", r.emptyGoals.size(), r.emptyGoals.size() == 1 ? "" : "s", r.unknowns,
                     r.queries, r.queries == 1 ? "y" : "ies", r.seconds);
  return out;
}

EquivResult checkEquivalent(const Program& a, const Program& b, const CheckOptions& o) {
  EquivResult res;
  z3::context ctx;
  std::vector<z3::expr> in = makeInputVars(ctx, *a.module);
  SmtEncoder ea(ctx, a.dag, in), eb(ctx, b.dag, in);
  // A program's outputs: the first true pair's stored action, else the defaults.
  auto outputs = [&](const Program& p, SmtEncoder& e) {
    z3::expr_vector v(ctx);
    z3::expr err = ctx.bool_val(true);
    for (size_t k = p.pairs.size(); k-- > 0;) err = z3::ite(e.boolean(p.pairs[k].cond), ctx.bool_val(false), err);
    v.push_back(err);
    for (size_t f = 0; f < p.fields().size(); ++f) {
      z3::expr x = e.stored(p, f, kNoNode);
      for (size_t k = p.pairs.size(); k-- > 0;)
        x = z3::ite(e.boolean(p.pairs[k].cond), e.stored(p, f, p.pairs[k].action[f]), x);
      v.push_back(x);
    }
    return v;
  };
  z3::expr_vector oa = outputs(a, ea), ob = outputs(b, eb);
  z3::expr differ = ctx.bool_val(false);
  for (unsigned i = 0; i < oa.size(); ++i) differ = differ || oa[i] != ob[i];
  z3::solver s(ctx);
  if (o.timeoutMs) s.set("timeout", o.timeoutMs);
  s.add(differ);
  z3::check_result r;
  try {
    r = s.check();
  } catch (const z3::exception&) {
    r = z3::unknown;
  }
  if (r == z3::unsat) res.equal = Verdict::Holds;
  if (r == z3::sat) {
    res.equal = Verdict::Fails;
    res.counterexample = ea.inputVector(s.get_model());
  }
  return res;
}

}  // namespace gapps
