// `gapps check`: completeness, dead pairs and empty goals, decided by Z3 (see check.h).
//
// The program's tree is walked depth first, each block with its context R
// (check.h); a flat program is one block, R true. Three incremental solvers
// over one encoding of the program (smt.h, TreeTerms for valid and dom):
//   prefix   h_k -> c_k for every pair, and ¬valid(j) for each item j once it
//            has been looked at, in order, under the literal r_B -> R_B of its
//            block B (plain assertions in the top block). Pair k can be chosen
//            iff sat(prefix; assuming r_B, h_k); some input has no pair iff
//            prefix alone is sat at the end. What the solver learns carries
//            over from pair to pair.
//   guarded  g_j -> ¬valid(j) for every item looked at: it explains a dead
//            pair k. The g_j in the unsat core of (g of the earlier items of
//            k's block, r_B, h_k) name items that cover pair k; deletion makes
//            the set smaller (a core need not be minimal), each test a query
//            on `scratch`.
//   scratch  push/pop: R ∧ c_k alone (unsat: the condition is unsatisfiable
//            there) and with a few ¬valid(j), so that these cost the size of
//            those items and not of the program (a sat answer on the big
//            solvers costs a model of the whole formula). An earlier pair of
//            the block with the identical condition (the same DAG node) is
//            reported without asking.
// Cost: pairs + 1 queries, plus up to 2 + kMinimize per dead pair explained;
// the formulas are linear in the tree (each R shares its parent's term).
#include "analysis/check.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <optional>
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

// A query's answer, counting it and the unknowns (checkCounted, smt.h).
z3::check_result ask(z3::solver& s, const z3::expr_vector& assumptions, CheckResult& r) {
  return checkCounted(s, assumptions, r.queries, r.unknowns);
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
    n += p.status == PairStatus::Unsat || p.status == PairStatus::Shadowed || p.status == PairStatus::Dead ||
         p.status == PairStatus::Unreached;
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
  const size_t nIn = p.inputs().size();
  for (size_t i = 0; i < in.size(); ++i) {
    const bool state = i >= nIn;
    const std::string& name = state ? p.states()[i - nIn].name : p.inputs()[i].name;
    const VType k = state ? p.states()[i - nIn].type.kind : p.inputs()[i].type.kind;
    s += (i ? " " : "") + name + "=" + (k == VType::Bool ? (in[i] ? "true" : "false") : toString(in[i]));
  }
  return s;
}

namespace {

// "name=value ..." of a program's states.
std::string formatStates(const Program& p, const std::vector<i128>& st) {
  std::string s;
  for (size_t i = 0; i < st.size(); ++i)
    s += (i ? " " : "") + p.states()[i].name + "=" +
         (p.states()[i].type.kind == VType::Bool ? (st[i] ? "true" : "false") : toString(st[i]));
  return s;
}

// The verdict over any state, for the line beside the reachable one.
std::string anyStateText(const Program& p, const ReachCheck& rc) {
  switch (rc.anyState) {
    case Verdict::Holds: return "complete";
    case Verdict::Fails: return "incomplete: no condition holds for " + formatInputs(p, rc.anyStateCounterexample);
    case Verdict::Unknown: break;
  }
  return "unknown (the solver ran out of time)";
}

// Completeness over every input (and state, --any-state).
std::string completeness(const Program& p, const std::string& top, const CheckResult& r) {
  switch (r.complete) {
    case Verdict::Holds:
      return fmt::format("{}: note: complete: some condition holds for every input, so 'error' is never 1\n", top);
    case Verdict::Fails:
      return fmt::format(
          "{}: warning: incomplete: the program does not strongly satisfy its goal; no condition holds for\n"
          "    {}\n"
          "  and 'error' is 1 there (the evaluator agrees)\n",
          top, formatInputs(p, r.counterexample));
    case Verdict::Unknown: break;
  }
  return fmt::format("{}: warning: completeness unknown: the solver ran out of time\n", top);
}

// Completeness over the steps reachable from reset (ReachCheck), then the
// answer over any state beside it.
std::string reachCompleteness(const Program& p, const std::string& top, const CheckResult& r) {
  const ReachCheck& rc = r.reach;
  std::string out;
  switch (r.complete) {
    case Verdict::Holds:
      out += fmt::format("{}: note: complete over the reachable states: 'error' is never 1 in a step reachable from "
                         "reset (k-induction closed at k={})\n",
                         top, rc.provedAt);
      break;
    case Verdict::Fails: {
      const size_t last = rc.inputs.size() - 1;
      out += fmt::format("{}: warning: incomplete: 'error' is 1 at step {} from reset of this input sequence (the "
                         "evaluator agrees):\n",
                         top, last);
      for (size_t t = 0; t <= last; ++t)
        out += fmt::format("    step {}: {}; state {}{}\n", t, formatInputs(p, rc.inputs[t]), formatStates(p, rc.states[t]),
                           t == last ? "  -> error=1" : "");
      break;
    }
    case Verdict::Unknown:
      out += rc.outOfTime
                 ? fmt::format("{}: warning: completeness over the reachable states unknown: the solver ran out of "
                               "time\n",
                               top)
                 : fmt::format("{}: warning: completeness over the reachable states unknown: no sequence of up to {} "
                               "steps from reset gives 'error' = 1, and the induction did not close up to k={} "
                               "(--depth {})\n",
                               top, rc.depth + 1, rc.depth, rc.depth);
      break;
  }
  out += fmt::format("{}: note: over any state (--any-state): {}\n", top, anyStateText(p, rc));
  return out;
}

}  // namespace

namespace {

// The analysis of one program's tree, block by block, depth first (see the
// banner). A block's scope: its context R as a term (true for the top), a
// literal standing for it in `prefix` and `guarded` (none for the top, whose
// items' ¬valid are plain assertions), and the innermost product it is a part of.
struct Scope {
  std::optional<z3::expr> lit;
  z3::expr ctxTerm;
  int product;
};

class Checker {
public:
  Checker(const Program& p, const CheckOptions& o, CheckResult& r)
      : p_(p), r_(r), enc_(ctx_, p.dag, makeInputVars(ctx_, *p.module)), tree_(enc_, p), prefix_(ctx_),
        guarded_(ctx_), scratch_(ctx_), none_(ctx_), ev_(p) {
    if (o.timeoutMs)
      for (z3::solver* sv : {&prefix_, &guarded_, &scratch_}) sv->set("timeout", o.timeoutMs);
    cond_.resize(p.pairs.size());
    g_.resize(p.pairs.size());
    gProduct_.resize(p.products.size());
  }

  void run() {
    block(tree_.top(), Scope{std::nullopt, ctx_.bool_val(true), -1});
    // Every top item's ¬valid is asserted: some input has no pair iff sat.
    z3::check_result a = ask(prefix_, none_, r_);
    if (a == z3::unsat) {
      r_.complete = Verdict::Holds;
    } else if (a == z3::sat) {
      r_.complete = Verdict::Fails;
      r_.counterexample = enc_.inputVector(prefix_.get_model());
      if (!ev_.run(r_.counterexample).error)
        r_.internalErrors.push_back(fmt::format("the solver says no condition holds for {}, the evaluator disagrees",
                                                formatInputs(p_, r_.counterexample)));
    }
  }

private:
  // ¬valid(it) in `prefix` once it has been looked at, under the scope's literal.
  void assertFailed(const Scope& s, const z3::expr& notValid) {
    prefix_.add(s.lit ? z3::implies(*s.lit, notValid) : notValid);
  }
  z3::expr guard(const Item& it) { return it.kind == Item::PairItem ? *g_[it.index] : *gProduct_[it.index]; }

  void block(const Block& b, const Scope& s) {
    // ¬valid of the items so far, for a part's context: a chain of ands,
    // each link shared by the next, and only in a block that has a product
    // (a flat program's solvers see exactly the terms they always did).
    const bool parts = std::any_of(b.items.begin(), b.items.end(),
                                   [](const Item& it) { return it.kind == Item::ProductItem; });
    z3::expr before = ctx_.bool_val(true);
    for (size_t pos = 0; pos < b.items.size(); ++pos) {
      const Item& it = b.items[pos];
      if (it.kind == Item::PairItem)
        pair(b, pos, s);
      else
        product(it.index, s, before);
      if (parts) before = before && !tree_.valid(it);
    }
  }

  // Part m of product k at a place whose context is R ∧ before: R ∧ before ∧
  // cond ∧ the other parts' domains. Each part is a block of its own.
  void product(uint32_t k, const Scope& s, const z3::expr& before) {
    const Product& pd = p_.products[k];
    for (size_t m = 0; m < pd.parts.size(); ++m) {
      z3::expr_vector c(ctx_);
      c.push_back(s.ctxTerm);
      c.push_back(before);
      c.push_back(enc_.boolean(pd.cond));
      for (size_t j = 0; j < pd.parts.size(); ++j)
        if (j != m) c.push_back(tree_.partDom(k, j));
      z3::expr term = z3::mk_and(c);
      z3::expr lit = ctx_.bool_const(fmt::format("r!{}.{}", k, m).c_str());
      prefix_.add(z3::implies(lit, term));
      guarded_.add(z3::implies(lit, term));
      block(pd.parts[m], Scope{lit, term, static_cast<int>(k)});
    }
    const z3::expr notValid = !tree_.valid({Item::ProductItem, k});
    gProduct_[k] = ctx_.bool_const(fmt::format("g!*{}", k).c_str());
    assertFailed(s, notValid);
    guarded_.add(z3::implies(*gProduct_[k], notValid));
  }

  // sat(R ∧ c_k ∧ ¬valid(j) for j in js), on the scratch solver: its cost is
  // that of these items, not of the program.
  z3::check_result coverQuery(const Scope& s, size_t k, const std::vector<Item>& js) {
    scratch_.push();
    if (s.lit) scratch_.add(s.ctxTerm);
    scratch_.add(*cond_[k]);
    for (const Item& j : js) scratch_.add(!tree_.valid(j));
    z3::check_result a = ask(scratch_, none_, r_);
    scratch_.pop();
    return a;
  }

  void pair(const Block& b, size_t pos, const Scope& s) {
    const size_t k = b.items[pos].index;
    PairCheck& pc = r_.pairs[k];
    pc.product = s.product;
    cond_[k] = enc_.boolean(p_.pairs[k].cond);
    g_[k] = ctx_.bool_const(fmt::format("g!{}", k).c_str());
    z3::expr hk = ctx_.bool_const(fmt::format("h!{}", k).c_str());
    prefix_.add(z3::implies(hk, *cond_[k]));
    z3::expr_vector as(ctx_);
    if (s.lit) as.push_back(*s.lit);
    as.push_back(hk);
    z3::check_result a = ask(prefix_, as, r_);
    if (a == z3::sat) {
      pc.status = PairStatus::Live;
      pc.witness = enc_.inputVector(prefix_.get_model());
      EvalResult er = ev_.run(pc.witness);
      if (std::find(er.chosen.begin(), er.chosen.end(), k) == er.chosen.end())
        r_.internalErrors.push_back(
            p_.factored() ? fmt::format("the solver says {} chooses pair [{}], the evaluator chooses {}",
                                        formatInputs(p_, pc.witness), k,
                                        er.chosen.empty() ? std::string("none")
                                                          : pairList({er.chosen.begin(), er.chosen.end()}))
                          : fmt::format("the solver says {} chooses pair [{}], the evaluator says pair {}",
                                        formatInputs(p_, pc.witness), k, er.pair));
    } else if (a == z3::unsat) {
      explainDead(b, pos, s, hk);
    }
    assertFailed(s, !*cond_[k]);
    guarded_.add(z3::implies(*g_[k], !*cond_[k]));
  }

  // Pair k (item pos of b) is never chosen: why. Unsat, or the earlier items
  // of its block that cover it.
  void explainDead(const Block& b, size_t pos, const Scope& s, const z3::expr& hk) {
    const size_t k = b.items[pos].index;
    PairCheck& pc = r_.pairs[k];
    pc.status = PairStatus::Shadowed;
    // An earlier pair with the very same condition is the clearest reason.
    for (size_t i = 0; i < pos && pc.shadowers.empty() && pc.status == PairStatus::Shadowed; ++i) {
      const Item& j = b.items[i];
      if (j.kind == Item::PairItem && p_.pairs[j.index].cond == p_.pairs[k].cond) {
        if (r_.pairs[j.index].status == PairStatus::Unsat)
          pc.status = PairStatus::Unsat;
        else
          pc.shadowers.push_back(j.index);
      }
    }
    if (pc.status != PairStatus::Shadowed || !pc.shadowers.empty()) return;
    if (explained_++ >= kExplain) {
      pc.status = PairStatus::Dead;
      return;
    }
    if (coverQuery(s, k, {}) == z3::unsat) {
      pc.status = PairStatus::Unsat;
      return;
    }
    // The guards in an unsat core name earlier items that cover this pair.
    z3::expr_vector ga(ctx_);
    for (size_t i = 0; i < pos; ++i) ga.push_back(guard(b.items[i]));
    if (s.lit) ga.push_back(*s.lit);
    ga.push_back(hk);
    guarded_.add(z3::implies(hk, *cond_[k]));
    std::vector<Item> cover;
    if (ask(guarded_, ga, r_) == z3::unsat) {
      std::set<unsigned> core;
      for (const z3::expr& e : guarded_.unsat_core()) core.insert(e.id());
      for (size_t i = 0; i < pos; ++i)
        if (core.count(guard(b.items[i]).id())) cover.push_back(b.items[i]);
    }
    // Z3's cores need not be minimal: drop members while the rest still
    // covers the pair (at most kMinimize queries).
    for (size_t i = std::min(cover.size(), kMinimize); i-- > 0 && cover.size() > 1;) {
      std::vector<Item> rest = cover;
      rest.erase(rest.begin() + static_cast<long>(i));
      if (coverQuery(s, k, rest) == z3::unsat) cover = rest;
    }
    for (const Item& j : cover) (j.kind == Item::PairItem ? pc.shadowers : pc.shadowerProducts).push_back(j.index);
  }

  const Program& p_;
  CheckResult& r_;
  z3::context ctx_;
  SmtEncoder enc_;
  TreeTerms tree_;
  // `prefix` decides, `guarded` names the covering items, `scratch` (push/pop)
  // answers the small questions about a few items only.
  z3::solver prefix_, guarded_, scratch_;
  const z3::expr_vector none_;
  Evaluator ev_;
  size_t explained_ = 0;
  std::vector<std::optional<z3::expr>> cond_, g_, gProduct_;
};

}  // namespace

CheckResult checkProgram(const Program& p, const CheckOptions& o) {
  auto t0 = std::chrono::steady_clock::now();
  CheckResult r;
  r.pairs.resize(p.pairs.size());
  Checker(p, o, r).run();
  if (p.hasState() && !o.anyState) checkReachable(p, o, r);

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
  std::string tree;
  if (p.factored()) {
    const uint64_t flat = flatCount(p, p.top);
    tree = fmt::format(" in {} product{} ({} flat pairs)", p.products.size(), p.products.size() == 1 ? "" : "s",
                       flat == UINT64_MAX ? std::string("over 2^64") : std::to_string(flat));
  }
  std::string states;
  if (p.hasState())
    states = fmt::format(" and {} state{}{}", p.states().size(), p.states().size() == 1 ? "" : "s",
                         r.reach.done ? fmt::format(", over the steps reachable from reset (k-induction to k={})",
                                                    r.reach.depth)
                                      : std::string(" as free inputs (--any-state)"));
  out += fmt::format("{}: checking '{}': {} pair{}{} over {} input{}{} ({})\n", p.module->mainFile, p.module->name,
                     p.pairs.size(), p.pairs.size() == 1 ? "" : "s", tree, p.inputs().size(),
                     p.inputs().size() == 1 ? "" : "s", states, solverVersion());
  out += r.reach.done ? reachCompleteness(p, top, r) : completeness(p, top, r);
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
    // A pair in a part of a product is analysed where that part can be
    // chosen, against the earlier items of its part (check.h).
    const bool inPart = pc.product >= 0;
    const std::string where = inPart ? fmt::format(" in product [*{}]", pc.product) : "";
    std::string covers = pairList(pc.shadowers);
    for (size_t j : pc.shadowerProducts) covers += fmt::format("{}[*{}]", covers.empty() ? "" : ", ", j);
    const size_t nCovers = pc.shadowers.size() + pc.shadowerProducts.size();
    const char* coverWhat = pc.shadowerProducts.empty() ? (nCovers == 1 ? "earlier pair" : "one of the earlier pairs")
                            : nCovers == 1              ? "earlier product"
                                                        : "one of the earlier items";
    if (pc.status == PairStatus::Unsat)
      out += fmt::format("{}: warning: pair [{}] can never be chosen: its condition is unsatisfiable{}\n  {}\n", at, k,
                         inPart ? fmt::format(" where product [*{}] can apply", pc.product) : "", pairLine(k)) +
             origin(k);
    else if (pc.status == PairStatus::Shadowed && nCovers == 1 && pc.shadowers.size() == 1 &&
             p.pairs[pc.shadowers[0]].cond == p.pairs[k].cond)
      out += fmt::format("{}: warning: pair [{}] can never be chosen: pair [{}] has the same condition\n  {}\n", at, k,
                         pc.shadowers[0], pairLine(k)) +
             origin(k);
    else if (pc.status == PairStatus::Dead || (pc.status == PairStatus::Shadowed && nCovers == 0))
      out += fmt::format(
                 "{}: warning: pair [{}] can never be chosen: wherever its condition holds{}, an earlier {} "
                 "holds too{}\n  {}\n",
                 at, k, where, inPart ? "item of its part" : "pair's",
                 pc.status == PairStatus::Dead ? fmt::format(" (reasons are given for {} only)", kExplain) : "",
                 pairLine(k)) +
             origin(k);
    else if (pc.status == PairStatus::Shadowed)
      out += fmt::format(
                 "{}: warning: pair [{}] can never be chosen: wherever its condition holds{}, that of {} {} holds "
                 "too\n  {}\n",
                 at, k, where, coverWhat, covers, pairLine(k)) +
             origin(k);
    else if (pc.status == PairStatus::Unreached)
      out += fmt::format("{}: warning: pair [{}] can never be chosen in a step reachable from reset (a state no "
                         "input sequence reaches chooses it; k-induction closed at k={})\n  {}\n",
                         at, k, r.reach.unreachedAt[k], pairLine(k)) +
             origin(k);
    else if (pc.status == PairStatus::Unknown && r.reach.done && !r.reach.outOfTime)
      out += fmt::format("{}: warning: pair [{}]: unknown whether a step reachable from reset chooses it: none of up "
                         "to {} steps does, and the induction did not close up to k={} (so it is not called dead)\n",
                         at, k, r.reach.depth + 1, r.reach.depth);
    else if (pc.status == PairStatus::Unknown)
      out +=
          fmt::format("{}: warning: pair [{}]: unknown whether it can be chosen (the solver ran out of time)\n", at, k);
  }
  for (const EmptyGoal& e : r.emptyGoals)
    out += fmt::format("{}: warning: the goal '{}' reduced to nothing: {}\n", sm.format(e.loc), e.goal,
                       e.noRule ? "no rule matches it" : !e.why.empty() ? e.why : "its rules gave no pair");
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

}  // namespace gapps
