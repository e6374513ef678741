// Goal reduction: eval(G) from §2.2 of the paper, as LANGUAGE.md fixes it.
//
// A raw pair is (env, cond, action): the compile-time bindings it was produced
// under, a persistent condition tree, and one term (or ⊥) per field. Rex terms
// stay terms until the end, because a variable may be bound anywhere in a pair's
// derivation; then every term is resolved with the pair's final bindings and
// lowered to the expression DAG. Terms that are already ground are lowered early
// where that decides something (a mergeability test, a constant `if`).
//
//   eval (do i x)            = [(true, ⊥..x..⊥)]
//   eval (or A B ..)         = eval A ++ eval B ++ ..
//   eval (and A B)           = the union of the bodies of the conjunctive rules that
//                              match (A, B) or (B, A), if any; else
//                              [ (c' ∧ c'' ∧ mergeable(a', a''), merge(a', a''))
//                                | (c', a') <- eval A, (c'', a'') <- eval B under c''s bindings ]
//                              kept as the product of eval A and eval B where they are
//                              independent (LANGUAGE.md, "Independent conjunctions"):
//                              product.cpp; the flat list above stays its meaning
//   eval (not G)             = eval (negate G): De Morgan, (not (if c A B)) = (if c ¬A ¬B),
//                              ¬ach P = maint ¬P, ¬maint P = ach ¬P, ¬¬P = P, ¬do = []
//   eval (if c A B)          = [(c ∧ ci, ai) | ..eval A] ++ [(¬c ∧ ci, ai) | ..eval B]
//   eval (ach P args)        = eval body(R1) ++ eval body(R2) ++ .. for each rule Ri whose
//                              head unifies with the goal (renamed apart; Rex parameters
//                              bound to args)
//   eval (prio G1 .. Gn)     = Π1 ++ (¬dom Π1 ∧ Π2) ++ .. ++ (¬dom Π1 ∧ .. ∧ ¬dom Πn-1 ∧ Πn)
//   eval (prio-and G1 .. Gn) = eval (prio (and G1 .. Gn) (and G1 .. Gn-1) .. G1)
//
// A prio guard is marked droppable; it is dropped at the end unless the pair
// went through a cross product (its condition tree has a product node above the
// guard), because only there can an earlier pair of Π1 fail to stand first.
//
// Cost: linear in the pairs produced times the depth of their derivations, paid
// once at the end (a pair's condition has a conjunct per enclosing `if`): a
// large result is a shared sequence (Res, SeqNode) that `or`, `if` and a
// goal's rules extend in O(1) however many pairs it holds. Ground ach/maint
// goals are memoized; conditions are shared trees, so a cross product costs
// O(1) per pair plus one term per field.
//
// A goal is a tree of the goal IR (ir/goal.h): eval switches on its form, and a
// rule's body is instantiated as a tree, its ground subtrees shared.
//
// This file: the forms other than ach/maint (goals.cpp) and and (merge.cpp),
// and the context of messages; the Reducer's layout is in reducer.h.
#include "reduce/reduce.h"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "reduce/reducer.h"

namespace gapps::reduction {

namespace {

std::vector<std::string> fieldNamesOf(const Module& m) {
  std::vector<std::string> names;
  for (const FieldDecl& f : m.fields) names.push_back(f.name);
  return names;
}

}  // namespace

Reducer::Reducer(std::shared_ptr<const Module> mod, TermArena& terms, DiagEngine& diags, const ReduceOptions& opts)
    : mod_(*mod), terms_(terms), diags_(diags), opts_(opts), prog_(std::make_unique<Program>()),
      lower_(mod_, prog_->dag, terms_, diags_), texts_(terms_, fieldNamesOf(mod_)), finisher_(mod_, *prog_, lower_, terms_, diags_, texts_),
      conds_(terms_), rules_(mod_) {
  prog_->module = std::move(mod);
  trueNode_ = conds_.trueNode();
  notSym_ = terms_.sym("not", Loc{});
  eqSym_ = terms_.sym("=", Loc{});
  andSym_ = terms_.sym("and", Loc{});
  maintName_ = texts_.formName(GoalForm::Maint);
  terms_.enableGrowthChecks();  // from here on terms are built by substitution: term.h
  ruleUsed_.assign(mod_.rules.size(), 0);
  conjUsed_.assign(mod_.conjRules.size(), 0);
}

std::unique_ptr<Program> Reducer::run() {
  if (!mod_.topGoal) return std::move(prog_);
  try {
    ctx_ = {nullptr, Loc{}};
    const Goal* top = goals_.instantiate(mod_.topGoal, terms_.freshVars(mod_.topVars), nullptr, terms_);
    finisher_.finish(eval(top, nullptr).toSeq());
  } catch (const LimitError&) {
    return std::move(prog_);
  }
  // Only after a reduction that has its meaning: no error of its own (a
  // warning made an error by --strict leaves the program whole).
  if (diags_.errorCount() == diags_.promotedCount()) {
    reportNoPairs();
    reportUnused();
  }
  return std::move(prog_);
}

void Reducer::reportNoPairs() {
  if (!prog_->pairs.empty()) return;
  diags_.warning(mod_.topLoc, "the program reduces to no pairs: 'error' is always 1 and every field keeps its default");
}

void Reducer::reportUnused() {
  struct Unused {
    Loc loc;
    std::string message, note;
  };
  std::vector<Unused> found;
  for (size_t k = 0; k < mod_.rules.size(); ++k)
    if (!ruleUsed_[k] && !mod_.rules[k].unusedOk)
      found.push_back({mod_.rules[k].loc, fmt::format("the rule for '{}' is never used: no goal of the program matches it",
                                                      mod_.rules[k].headText),
                       "(defgoalr HEAD GOAL :unused) keeps a rule without this warning"});
  for (size_t k = 0; k < mod_.conjRules.size(); ++k)
    if (!conjUsed_[k] && !mod_.conjRules[k].unusedOk)
      found.push_back({mod_.conjRules[k].loc,
                       fmt::format("the rule for '{}' is never used: no 'and' of the program matches it",
                                   mod_.conjRules[k].headText),
                       "(defgoalr HEAD GOAL :unused) keeps a rule without this warning"});
  for (const auto& [name, defs] : mod_.rexdefs)
    for (const RexDef& d : defs)
      if (!lower_.used(d) && !d.unusedOk)
        found.push_back(
            {d.loc,
             defs.size() == 1
                 ? fmt::format("the function '{}' is never used: no call of the program reaches it", name)
                 : fmt::format("the definition '{}' of '{}' is never used: no call of the program matches it first",
                               d.headText, name),
             "(defrex (NAME ARG...) BODY :unused) keeps a definition without this warning"});
  for (const auto& [name, c] : mod_.consts)
    if (!c.read && !c.unusedOk)
      found.push_back({c.loc, fmt::format("the constant '{}' is never read", name),
                       "(defconst NAME VALUE :unused) keeps a constant without this warning"});
  std::stable_sort(found.begin(), found.end(), [](const Unused& a, const Unused& b) { return a.loc < b.loc; });
  for (Unused& u : found)
    diags_.report({Severity::Warning, u.loc, std::move(u.message), {{Loc{}, std::move(u.note)}},
                   "a rule, function or constant never used"});
}

// ---- context of messages ----------------------------------------------------

std::vector<std::pair<Loc, std::string>> Reducer::chainNotes() {
  std::vector<std::pair<Loc, std::string>> notes;
  size_t n = chain_.size();
  for (size_t k = 0; k < n; ++k) {
    size_t i = n - 1 - k;  // innermost first
    if (n > 16 && k == 8) {
      notes.push_back({Loc{}, fmt::format("... {} more goals ...", n - 16)});
      k = n - 8 - 1;
      continue;
    }
    const Term* goal = terms_.resolve(chain_[i].goal, chain_[i].env);
    notes.push_back({chain_[i].loc, fmt::format("while reducing '{}'", shortText(goal))});
  }
  return notes;
}

void Reducer::sizeError(const Goal* g) {
  diags_.error(g->loc,
               fmt::format("the program of '{}' grows past {} pairs (--max-pairs)", shortText(g), opts_.maxPairs),
               chainNotes());
  throw LimitError{};
}

void Reducer::growthError(Loc at, const char* what, const Term* goal) {
  if (terms_.takeOverflowReport()) {
    std::string where = goal ? fmt::format("the reduction of '{}'", shortText(goal)) : std::string(what);
    diags_.error(at, termGrowthMessage(where), chainNotes());
  }
  throw LimitError{};
}

// ---- the goal forms ---------------------------------------------------------

Res Reducer::eval(const Goal* g, Env env) {
  NestGuard nest(evalNesting_);
  if (evalNesting_ > kMaxGoalNesting) nestedTooDeep(g);
  switch (g->form) {
    case GoalForm::Do: return evalDo(g, env);
    case GoalForm::And: return evalAnd(g, env);
    case GoalForm::Or: return evalOr(g, env);
    case GoalForm::Not: {
      const Goal* n = negate(g->kids[0], g->loc);
      return n ? eval(n, env) : Res{};
    }
    case GoalForm::If: return evalIf(g, env);
    case GoalForm::Ach:
    case GoalForm::Maint: return evalGoal(g, env);
    case GoalForm::Prio: return evalPrio(g, {g->begin(), g->end()}, env);
    case GoalForm::PrioAnd: return evalPrioAnd(g, env);
  }
  return {};
}
// eval() is on the stack twice per rule application, so every form with
// locals of its own has a function of its own: a deep derivation's stack is
// the sum of these frames (under AddressSanitizer, several times larger).

void Reducer::nestedTooDeep(const Goal* g) {
  diags_.error(g->loc, fmt::format("goals nested deeper than {} levels in the reduction", kMaxGoalNesting),
               chainNotes());
  throw LimitError{};
}

Res Reducer::evalOr(const Goal* g, Env env) {
  ResBuilder out;
  for (const Goal* k : *g) {
    Res p = eval(k, env);
    checkSize(out.size + p.size(), g);
    out.add(std::move(p));
  }
  return out.done();
}

Res Reducer::evalPrioAnd(const Goal* g, Env env) {
  // (prio (and G1 .. Gn) (and G1 .. Gn-1) .. G1), each and folded left
  std::vector<const Goal*> alts;
  for (size_t n = g->nkids; n >= 1; --n) {
    const Goal* acc = (*g)[0];
    for (size_t i = 1; i < n; ++i) {
      acc = goals_.node(GoalForm::And, {acc, (*g)[i]}, g->loc, terms_);
      prioAndConj_.insert(acc);
    }
    alts.push_back(acc);
  }
  return evalPrio(g, alts, env);
}

Res Reducer::evalDo(const Goal* g, Env env) {
  const size_t f = g->field;
  const Term** act = actArena_.alloc(mod_.fields.size());
  std::fill(act, act + mod_.fields.size(), nullptr);
  act[f] = g->term;
  return Res{{RawPair{env, trueNode_, act, origin(g->loc), f < 64 ? uint64_t{1} << f : 0}}, nullptr};
}

// Negation itself is a transformation of the tree (GoalArena::negate); what it
// leaves undefined is an error here, where the goal's context is known.
const Goal* Reducer::negate(const Goal* g, Loc at) {
  if (g->form == GoalForm::Prio || g->form == GoalForm::PrioAnd) {
    diags_.error(at, fmt::format("'not' cannot be applied to '{}': negate its goals instead", goalFormName(g->form)),
                 {{g->loc, "the goal negated"}});
    return nullptr;
  }
  return goals_.negate(g, terms_);
}

Res Reducer::evalIf(const Goal* g, Env env) {
  const Term* c = g->term;
  int decided = -1;  // a ground condition that is constant decides the branch now
  if (c->ground) {
    NodeId n = lower_.lowerBool(c);
    if (n != kNoNode && prog_->dag.isConst(n)) decided = prog_->dag.isTrue(n) ? 1 : 0;
  }
  ResBuilder out;
  if (decided != 0) {
    Res a = eval(g->thenGoal(), env);
    out.add(wrap(conds_, decided == 1 ? trueNode_ : conds_.leaf(c), std::move(a)));
  }
  if (g->elseGoal() && decided != 1) {
    Res b = eval(g->elseGoal(), env);
    const CondNode* l = decided == 0 ? trueNode_ : conds_.leaf(mk({notSym_, c}, c->loc));
    checkSize(out.size + b.size(), g);
    out.add(wrap(conds_, l, std::move(b)));
  }
  return out.done();
}

Res Reducer::evalPrio(const Goal* g, const std::vector<const Goal*>& alts, Env env) {
  Pairs out;
  const CondNode* guards = trueNode_;
  for (size_t i = 0; i < alts.size(); ++i) {
    Res ps = eval(alts[i], env);  // p points into it
    const PairSpan p = view(conds_, ps);
    std::vector<const CondNode*> dom;
    if (i + 1 < alts.size())
      for (const RawPair& q : p) dom.push_back(domOf(q));
    checkGrowth(g->loc, "a 'prio'");
    checkSize(out.size() + p.n, g);
    for (RawPair q : p) {
      q.cond = conds_.conj(guards, q.cond, false);
      out.push_back(q);
    }
    if (!dom.empty()) guards = conds_.conj(guards, conds_.guard(std::move(dom)), false);
  }
  return Res{std::move(out), nullptr};
}

}  // namespace gapps::reduction

namespace gapps {

std::unique_ptr<Program> reduce(std::shared_ptr<const Module> mod, TermArena& terms, DiagEngine& diags,
                                const ReduceOptions& opts) {
  return reduction::Reducer(std::move(mod), terms, diags, opts).run();
}

}  // namespace gapps
