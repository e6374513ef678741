// ach/maint goals in the reduction: the rules whose heads match a goal, each
// applied to it, the memo of ground goals and goals that recur in their own
// reduction (reducer.h).
#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "reduce/reducer.h"
#include "support/suggest.h"

namespace gapps::reduction {

bool Reducer::matchHead(const GoalHead& h, const Term* goal, int base, Env& env) {
  if ((goal->kids[0]->name == maintName_) != h.maint) return false;
  const Term* args = goal->kids[2];
  if (args->size() != h.params.size()) return false;
  auto e = terms_.unify(terms_.instantiate(h.pattern, base), goal->kids[1], env);
  if (!e) return false;
  env = *e;
  for (size_t k = 0; k < h.params.size(); ++k) env = terms_.bind(env, base + h.params[k], args->kids[k]);
  return true;
}

// Evaluates a matched rule's body. Bindings of the rule's own variables are
// substituted into the body; only bindings of the caller's variables are kept
// in the environment handed on (so binding chains stay short).
Res Reducer::applyRule(const GoalRule& r, const Term* goal, int base, Env e, Env callerEnv) {
  const Goal* body = goals_.instantiate(r.body, base, e, terms_);
  Env out = callerEnv;
  std::vector<std::pair<int, const Term*>> kept;
  for (Env b = e; b != callerEnv && b; b = b->parent)
    if (b->var < base) kept.push_back({b->var, b->val});
  for (auto it = kept.rbegin(); it != kept.rend(); ++it) out = terms_.bind(out, it->first, terms_.resolve(it->second, e));
  Ctx saved = ctx_;
  // The goal is resolved when it is printed (finish, chainNotes): the pairs'
  // environments extend e's bindings of the caller's variables.
  ctx_ = {goal, r.loc};
  checkGrowth(goal->loc, "a goal", goal);
  if (static_cast<int>(chain_.size()) >= opts_.maxDepth) {
    diags_.error(goal->loc,
                 fmt::format("reduction deeper than {} nested rule applications (--max-depth): '{}'", opts_.maxDepth,
                             shortText(terms_.resolve(goal, e))),
                 chainNotes());
    throw LimitError{};
  }
  chain_.push_back({goal, e, goal->loc});
  Res p = eval(body, out);
  chain_.pop_back();
  ctx_ = saved;
  return p;
}

Res Reducer::evalGoal(const Goal* goal, Env env) {
  const Term* g = goal->term;  // (ach PAT [ARGS]): what is matched, memoized and printed
  const Term* rg = terms_.resolve(g, env);
  checkGrowth(g->loc, "a goal", g);
  if (rg->ground) {
    auto it = memo_.find(rg);
    if (it != memo_.end()) return memoHit(it->second, env);
  }
  // A ground goal is its own only variant: it is looked up by value (its cached
  // hash, then structure), in O(1) rather than a key as long as its text, which
  // for a large goal on a long chain would cost O(depth x size) time and memory.
  std::string key = rg->ground ? std::string() : variantKey(rg, nullptr);
  if (rg->ground ? groundOnChain_.count(rg) > 0 : onChain_.count(key) > 0) {
    diags_.error(g->loc, fmt::format("the goal '{}' recurs in its own reduction", shortText(rg)), chainNotes());
    return {};
  }
  if (rg->ground)
    groundOnChain_.insert(rg);
  else
    onChain_.insert(key);
  ResBuilder out;
  bool matched = false;
  for (size_t ri : rules_.candidates(goal->form == GoalForm::Maint, g->kids[1], env)) {
    const GoalRule& r = mod_.rules[ri];
    int base = terms_.freshVars(r.nvars);
    Env e = env;
    if (!matchHead(r.heads[0], g, base, e)) continue;
    matched = true;
    ruleUsed_[ri] = 1;
    Res p = applyRule(r, g, base, e, env);
    checkSize(out.size + p.size(), goal);
    out.add(std::move(p));
  }
  if (rg->ground)
    groundOnChain_.erase(rg);
  else
    onChain_.erase(key);
  if (!matched) {
    const NearRule& near = nearRule(rg);
    std::vector<std::pair<Loc, std::string>> notes = chainNotes();
    if (near.loc.valid()) notes.push_back({near.loc, near.note});
    diags_.report({Severity::Warning, g->loc, fmt::format("no rule matches the goal '{}'{}", shortText(rg), near.hint),
                   std::move(notes), "a goal that no rule matches"});
  }
  Res res = out.done();
  if (res.size() == 0) prog_->emptyGoals.push_back({goalText(rg), g->loc, !matched});
  if (rg->ground) return memoize(g, rg, std::move(res), env);
  return res;
}

namespace {

// The name a goal's pattern goes by: its head symbol, or the pattern itself
// when that is a symbol; "" for anything else.
const std::string* patternName(const Term* p) {
  if (p->kind == TermKind::Sym) return p->name;
  if (p->kind == TermKind::List && !p->kids.empty() && p->kids[0]->kind == TermKind::Sym) return p->kids[0]->name;
  return nullptr;
}

}  // namespace

// Made only for a warning, once per kind and name of goal: a generated
// program can miss one goal at many places. O(rules x name length^2).
const Reducer::NearRule& Reducer::nearRule(const Term* rg) {
  const bool maint = rg->kids[0]->name == maintName_;
  const std::string* name = patternName(rg->kids[1]);
  const std::string key = (maint ? "maint " : "ach ") + (name ? *name : toString(rg->kids[1], 120));
  auto [it, fresh] = nearRules_.try_emplace(key);
  NearRule& out = it->second;
  if (!fresh) return out;
  // A rule of the same name that does not match: say why.
  for (const GoalRule& r : mod_.rules) {
    const GoalHead& h = r.heads[0];
    const std::string* hn = patternName(h.pattern);
    if (!name || !hn || *hn != *name) continue;
    const size_t args = rg->kids[2]->size();
    std::string why;
    if (h.maint != maint)
      why = h.maint ? "it is a rule for a 'maint' goal" : "it is a rule for an 'ach' goal";
    else if (h.params.size() != args)
      why = fmt::format("it takes {} Rex argument{} and the goal gives {}", h.params.size(),
                        h.params.size() == 1 ? "" : "s", args);
    else
      why = fmt::format("its pattern does not unify with '{}'", shortText(rg->kids[1]));
    out.hint = fmt::format("; the rule for '{}' has its name, but {}", r.headText, why);
    out.loc = r.loc;
    out.note = fmt::format("the rule for '{}' is here", r.headText);
    return out;
  }
  if (!name) return out;
  // Else the rules whose names are near the goal's (edit distance).
  std::vector<std::string> names;
  for (const GoalRule& r : mod_.rules)
    if (const std::string* hn = patternName(r.heads[0].pattern)) names.push_back(*hn);
  std::vector<std::string> near = nearestNames(*name, names);
  if (near.empty()) return out;
  std::vector<std::string> heads;
  for (const GoalRule& r : mod_.rules) {
    const std::string* hn = patternName(r.heads[0].pattern);
    if (!hn || std::find(near.begin(), near.end(), *hn) == near.end()) continue;
    if (std::find(heads.begin(), heads.end(), r.headText) != heads.end()) continue;
    if (heads.empty()) {
      out.loc = r.loc;
      out.note = fmt::format("the rule for '{}' is here", r.headText);
    }
    heads.push_back(r.headText);
    if (heads.size() == 3) break;
  }
  out.hint = fmt::format("; did you mean {}?", quotedList(heads));
  return out;
}

// Nothing outside can bind a variable made inside a ground goal's reduction,
// so its pairs are closed over their own bindings and memoized. A pair
// without bindings is closed already (subst and resolve are the identity): a
// result without any is memoized as it is, a large one in O(1). Deep chains
// of ground goals are all such.
Res Reducer::memoize(const Term* g, const Term* rg, Res res, Env env) {
  if (res.anyEnv()) {
    Pairs ps = take(conds_, std::move(res));
    for (RawPair& p : ps)
      if (p.env) p = closePair(p);
    res = Res{std::move(ps), nullptr};
  }
  checkGrowth(g->loc, "a goal", g);
  if (!res.seq && res.pairs.size() > kEager) res = Res{{}, std::move(res).toSeq()};
  return memoHit(memo_.emplace(rg, std::move(res)).first->second, env);
}

// A memoized (closed) result handed to a caller under env: its pairs carry
// env on, for what follows them in a cross product. O(1) for a large result
// without bindings, else a copy.
Res Reducer::memoHit(const Res& m, Env env) {
  if (m.seq && !env) return m;
  Pairs ps = m.seq ? materialize(conds_, m.seq) : m.pairs;
  for (RawPair& p : ps) p.env = env;
  return Res{std::move(ps), nullptr};
}

const Term* const* Reducer::resolveActs(const Term* const* act, Env env) {
  const size_t nf = mod_.fields.size();
  size_t i = 0;
  const Term* changed = nullptr;
  for (; i < nf; ++i) {
    if (!act[i]) continue;
    const Term* r = terms_.resolve(act[i], env);
    if (r != act[i]) {
      changed = r;
      break;
    }
  }
  if (i == nf) return act;
  const Term** out = actArena_.alloc(nf);
  std::copy(act, act + i, out);
  out[i] = changed;
  for (++i; i < nf; ++i) out[i] = act[i] ? terms_.resolve(act[i], env) : nullptr;
  return out;
}

}  // namespace gapps::reduction
