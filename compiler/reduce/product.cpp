// Independent conjunctions in the reduction (LANGUAGE.md, "Independent
// conjunctions"; ../FACTORING.md's argument): an `and` whose sides share no
// compile-time variable and can merge every pair of their values at compile
// time is kept as a product of its sides, O(|A| + |B|), where the cross
// product is O(|A| x |B|). Where something couples them later (a cross
// product that needs the pairs), the product is expanded into exactly the
// pairs the cross product would have made (reducer.h).
#include <algorithm>
#include <vector>

#include "reduce/reducer.h"

namespace gapps::reduction {

namespace {

// The variables of t after env (each variable resolved to what it is bound to).
void collectVars(TermArena& terms, const Term* t, Env env, std::vector<int>& out) {
  if (t->ground) return;
  t = TermArena::walk(t, env);
  if (t->kind == TermKind::Var) {
    out.push_back(t->var);
    return;
  }
  for (const Term* k : t->kids) collectVars(terms, k, env, out);
}

void collectVars(TermArena& terms, const Goal* g, Env env, std::vector<int>& out) {
  if (g->ground) return;
  if (g->term) collectVars(terms, g->term, env, out);
  for (const Goal* k : *g) collectVars(terms, k, env, out);
}

}  // namespace

Env Reducer::rebase(Env top, Env base, Env onto) {
  if (top == base) return onto;
  if (onto == base) return top;
  std::vector<const Binding*> made;
  for (Env b = top; b && b != base; b = b->parent) made.push_back(b);
  for (auto it = made.rbegin(); it != made.rend(); ++it) onto = terms_.bind(onto, (*it)->var, (*it)->val);
  return onto;
}

bool Reducer::sharesVars(const Goal* a, const Goal* b, Env env) {
  if (a->ground || b->ground) return false;
  std::vector<int> va, vb;
  collectVars(terms_, a, env, va);
  collectVars(terms_, b, env, vb);
  std::sort(va.begin(), va.end());
  std::sort(vb.begin(), vb.end());
  std::vector<int> both;
  std::set_intersection(va.begin(), va.end(), vb.begin(), vb.end(), std::back_inserter(both));
  return !both.empty();
}

// The value every pair below `ps` that sets field f gives it, lowered as the
// default mergeability test lowers it: *val stays kNoNode if none sets it;
// false if two differ or one is not ground.
bool Reducer::sameValue(PairSpan ps, size_t f, NodeId* val) {
  const bool isBool = mod_.fields[f].type.kind == VType::Bool;
  for (const RawPair& p : ps) {
    if (!(p.set >> f & 1)) continue;
    if (isProduct(p)) {
      for (const Seq& part : p.origin->product->parts) {
        Res r{{}, part};
        if (!sameValue(view(conds_, r), f, val)) return false;
      }
      continue;
    }
    const Term* t = terms_.resolve(p.act[f], p.env);
    if (!t->ground) return false;
    NodeId n = isBool ? lower_.lowerBool(t) : lower_.lower(t);
    if (n == kNoNode || (*val != kNoNode && *val != n)) return false;
    *val = n;
  }
  return true;
}

bool Reducer::independent(PairSpan a, PairSpan b) {
  uint64_t sa = 0, sb = 0;
  for (const RawPair& p : a) sa |= p.set;
  for (const RawPair& q : b) sb |= q.set;
  for (uint64_t m = sa & sb; m; m &= m - 1) {
    const size_t f = static_cast<size_t>(__builtin_ctzll(m));
    // A merge function needs a merger unit over both chosen values: not yet
    // built, so such a field couples the sides (the product is expanded).
    if (mod_.merge[f].body) return false;
    if (const Term* mg = mod_.mergeability[f].body) {
      // Mergeable whatever the values: the merge is the default, the left value.
      if (!mg->ground) return false;
      NodeId n = lower_.lowerBool(mg);
      if (n == kNoNode || !prog_->dag.isTrue(n)) return false;
      continue;
    }
    NodeId v = kNoNode;
    if (!sameValue(a, f, &v) || !sameValue(b, f, &v)) return false;
  }
  return true;
}

void Reducer::counts(PairSpan ps, uint64_t* flat, size_t* factored) {
  unsigned __int128 f = 0;
  size_t n = 0;
  for (const RawPair& p : ps) {
    f += isProduct(p) ? p.origin->product->flat : 1;
    n += isProduct(p) ? p.origin->product->pairs : 1;
  }
  *flat = f >= UINT64_MAX ? UINT64_MAX : static_cast<uint64_t>(f);
  *factored = n;
}

Res Reducer::makeProduct(Res sa, Res sb, uint64_t flat, size_t pairs, const OriginRec* orig, Env env,
                         const Goal* g) {
  auto* rec = &products_.emplace_back();
  rec->flat = flat;
  rec->pairs = pairs;
  rec->base = env;
  rec->flatOrigin = orig;
  rec->goal = g;
  uint64_t set = 0;  // an item's set bits are those of everything below it
  // An n-ary `and` folds left into nested products; a side that is itself one
  // unconditional product under the same environment gives its parts instead,
  // so that (and A B C) is one product of three (the merge, the leftmost
  // value, is associative).
  auto addSide = [&](Res r) {
    const PairSpan ps = view(conds_, r);
    for (const RawPair& p : ps) set |= p.set;
    if (ps.n == 1) {
      const RawPair& p = *ps.begin();
      if (isProduct(p) && p.cond == trueNode_ && p.env == env && p.origin->product->base == env) {
        for (const Seq& s : p.origin->product->parts) rec->parts.push_back(s);
        return;
      }
    }
    rec->parts.push_back(std::move(r).toSeq());
  };
  addSide(std::move(sa));
  addSide(std::move(sb));
  const OriginRec* o = origins_.make(OriginRec{orig->goal, orig->ruleLoc, orig->formLoc, rec});
  // The item's environment is the one its parts' pairs extend: what a later
  // cross product evaluates its other side under (the parts' own bindings
  // reach only their own variables, which that side does not read).
  return Res{{RawPair{env, trueNode_, nullptr, o, set}}, nullptr};
}

const CondNode* Reducer::domOf(const RawPair& q) {
  const CondNode* c = conds_.subst(q.cond, q.env);
  if (!isProduct(q)) return c;
  for (const Seq& s : q.origin->product->parts) {
    Res r{{}, s};
    std::vector<const CondNode*> alts;
    for (const RawPair& p : view(conds_, r)) alts.push_back(domOf(p));
    c = conds_.conj(c, conds_.any(alts), false);
  }
  return c;
}

RawPair Reducer::closeProduct(const RawPair& it) {
  const ProductRec& rec = *it.origin->product;
  auto* closed = &products_.emplace_back();
  closed->base = nullptr;
  const OriginRec* f = rec.flatOrigin;
  closed->flatOrigin = f->goal && !f->goal->ground
                     ? origins_.make(OriginRec{terms_.resolve(f->goal, it.env), f->ruleLoc, f->formLoc})
                     : f;
  closed->pairs = rec.pairs;
  closed->flat = rec.flat;
  closed->goal = rec.goal;
  for (const Seq& s : rec.parts) {
    Pairs ps = take(conds_, Res{{}, s});
    for (RawPair& p : ps) p = closePair(p);
    closed->parts.push_back(leafSeq(std::move(ps)));
  }
  RawPair out = it;
  const OriginRec* o = it.origin;
  const Term* g = o->goal && !o->goal->ground ? terms_.resolve(o->goal, it.env) : o->goal;
  out.origin = origins_.make(OriginRec{g, o->ruleLoc, o->formLoc, closed});
  out.cond = conds_.subst(it.cond, it.env);
  out.env = nullptr;
  return out;
}

RawPair Reducer::closePair(RawPair p) {
  if (isProduct(p)) return closeProduct(p);
  if (!p.env) return p;
  p.cond = conds_.subst(p.cond, p.env);
  p.act = resolveActs(p.act, p.env);
  if (p.origin->goal && !p.origin->goal->ground)
    p.origin = origins_.make(OriginRec{terms_.resolve(p.origin->goal, p.env), p.origin->ruleLoc, p.origin->formLoc});
  p.env = nullptr;
  return p;
}


// ---- chains of conjuncts ----------------------------------------------------
//
// The front end folds (and G0 .. Gn-1) left, and evalAnd alone would see
// binary ands: (and A B C) with A and C coupled and B independent of both
// becomes the product [A, B], which C then couples with, so that all three
// are expanded: |A| x |B| x |C| pairs where [A x C, B] would do. A chain is
// taken here as a whole instead. Its conjuncts are partitioned into groups:
// coupled conjuncts (a variable one binds and the other reads, or a field on
// which independent() finds their programs coupled), transitively, are in one
// group, whose program is the cross product of its conjuncts in their written
// order (bindings flow left to right as ever); the groups, ordered by their
// first conjunct, are the parts of one product.
//
// Exact (../FACTORING.md's lemma): a group's true combinations in written
// order are those of the chain restricted to it, and with the groups
// independent, the first true combination of the chain is made of each
// group's first. What the new order changes is the order of the merges: where
// several conjuncts set a field, the first one's value is kept (a mergeability
// that is the constant true) and a `defmerge` folds in order. So a conjunct may
// move past another (stand before one it was written after) only where, on
// every field both may set, all their values are one expression and the field
// has no merge function (chainOrderKeepsValues); else the chain is conjoined
// in written order, as evalAnd would have.
//
// The conjuncts are evaluated in written order, each once under the chain's
// environment (one that reads a variable an earlier one binds: under each
// environment of its group's pairs, as evalAnd would), while the chain keeps
// evalAnd's own steps (conjoin, crossFlat, crossPerEnv) until a conjunct is
// found coupled with some groups and not others: only then does it leave the
// result evalAnd would have made, so that a chain with nothing to regroup is
// reduced exactly as before, operation for operation. From there each
// conjunct joins the groups it is coupled with (chainJoin); where that couples
// further groups, their conjuncts are conjoined again in written order from
// their stored programs (a conjunct that reads a variable of its group is
// evaluated again). Cost: the evaluations of evalAnd, plus per conjunct a test
// of each group (a mask of fields, and independent() where the masks meet),
// O(n^2) mask tests of the order for n conjuncts, and the cross products of
// the groups that merge, redone once per merge.
//
// A conjunctive rule (LANGUAGE.md §3.1) matches a binary `and` as written:
// only (and G0 G1) has two ach/maint operands, and where a rule matches it the
// chain is evalAnd's, unchanged. The order of the product is not the written
// order, so `gapps reduce --flat` lists the combinations of such a product
// in its parts' order (the outputs are the same in every situation).

struct Reducer::Chain {
  Env env;
  std::vector<const Goal*> goals;  // the conjuncts G0 .. Gn-1
  std::vector<const Goal*> ands;   // ands[k], k >= 1: the `and` whose right operand is goals[k]
  std::vector<std::vector<int>> vars;  // each conjunct's variables after env, sorted
  std::vector<char> bound;             // reads a variable of an earlier conjunct
  std::vector<char> evaluated;
  std::vector<Res> own;  // a conjunct that reads no earlier variable: its program under env
  // Each conjunct's programs as last evaluated (one per environment for a
  // bound one), for the order's test; a bound conjunct's are kept once
  // conjuncts are regrouped (`record`): before that, every bound conjunct is
  // in the group of G0, which is first, and no conjunct written before it is
  // in a later group, so the test never reads them.
  std::vector<std::vector<Res>> evals;
  bool record = false;
};

struct Reducer::ChainGroup {
  std::vector<uint32_t> members;  // written order
  std::vector<int> vars;          // its conjuncts' variables, sorted
  Res res;                        // its program: the members conjoined in written order (a sequence)
  uint64_t set = 0;               // the fields its pairs may set
};

namespace {

bool meet(const std::vector<int>& a, const std::vector<int>& b) {
  for (size_t i = 0, j = 0; i < a.size() && j < b.size();) {
    if (a[i] == b[j]) return true;
    a[i] < b[j] ? ++i : ++j;
  }
  return false;
}

template <class T>
std::vector<T> joined(const std::vector<T>& a, const std::vector<T>& b) {
  std::vector<T> out;
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

uint64_t setOf(PairSpan ps) {
  uint64_t s = 0;
  for (const RawPair& p : ps) s |= p.set;
  return s;
}

// r as one leaf sequence: copied by pointer into groups, products and tests,
// and viewed in place (no materializing at each use).
Res leafRes(Conditions& conds, Res r) {
  if (r.seq && r.seq->kind == SeqNode::Leaf) return r;
  return Res{{}, leafSeq(take(conds, std::move(r)))};
}

Res share(const Res& r) { return Res{{}, r.seq}; }

}  // namespace

bool Reducer::chainOwn(Chain& c, size_t k) {
  if (!c.evaluated[k]) {
    c.own[k] = leafRes(conds_, eval(c.goals[k], c.env));
    c.evaluated[k] = 1;
    c.evals[k].clear();
    c.evals[k].push_back(share(c.own[k]));
  }
  return c.own[k].size() > 0;
}

Res Reducer::chainFold(Chain& c, Res acc, const std::vector<uint32_t>& ms, size_t from) {
  for (size_t i = from; i < ms.size(); ++i) {
    if (acc.size() == 0) return {};
    const uint32_t m = ms[i];
    const OriginRec* orig = origin(c.ands[m]->loc);
    if (c.bound[m]) {
      acc = crossPerEnv(std::move(acc), c.goals[m], orig, c.ands[m], c.record ? &c.evals[m] : nullptr);
    } else {
      if (!chainOwn(c, m)) return {};
      acc = conjoin(std::move(acc), share(c.own[m]), orig, c.env, c.ands[m]);
    }
  }
  return acc;
}

std::vector<size_t> Reducer::coupledGroups(std::vector<ChainGroup>& groups, PairSpan ps,
                                           const std::vector<size_t>& skip) {
  const uint64_t set = setOf(ps);
  std::vector<size_t> out;
  for (size_t i = 0; i < groups.size(); ++i) {
    if (std::find(skip.begin(), skip.end(), i) != skip.end()) continue;
    // Fields apart: independent() would find nothing to test.
    if ((groups[i].set & set) == 0) continue;
    if (!independent(view(conds_, groups[i].res), ps)) out.push_back(i);
  }
  return out;
}

bool Reducer::chainJoin(Chain& c, std::vector<ChainGroup>& groups, size_t k) {
  std::vector<size_t> join;  // indices into groups, ascending
  if (c.bound[k]) {
    for (size_t i = 0; i < groups.size(); ++i)
      if (meet(groups[i].vars, c.vars[k])) join.push_back(i);
  } else {
    if (!chainOwn(c, k)) return false;
    join = coupledGroups(groups, view(conds_, c.own[k]), {});
  }
  std::vector<uint32_t> members;
  for (size_t i : join) members = joined(members, groups[i].members);
  // The joined groups' program, then conjunct k (written after all of them).
  Res res;
  if (join.empty()) {
    res = share(c.own[k]);
  } else {
    Res acc = join.size() == 1 ? share(groups[join[0]].res)
                               : chainFold(c, share(c.own[members[0]]), members, 1);
    if (acc.size() == 0) return false;
    const OriginRec* orig = origin(c.ands[k]->loc);
    res = c.bound[k] ? crossPerEnv(std::move(acc), c.goals[k], orig, c.ands[k], &c.evals[k])
                     : conjoin(std::move(acc), share(c.own[k]), orig, c.env, c.ands[k]);
  }
  members.push_back(static_cast<uint32_t>(k));
  // A group the result is coupled with joins too, and the whole is conjoined
  // again in written order, until no other group is coupled with it.
  for (;;) {
    if (res.size() == 0) return false;
    std::vector<size_t> more = coupledGroups(groups, view(conds_, res), join);
    if (more.empty()) break;
    for (size_t i : more) {
      members = joined(members, groups[i].members);
      join.push_back(i);
    }
    std::sort(join.begin(), join.end());
    res = chainFold(c, share(c.own[members[0]]), members, 1);
  }
  ChainGroup ng;
  ng.members = std::move(members);
  for (size_t i : join) ng.vars = joined(ng.vars, groups[i].vars);
  ng.vars = joined(ng.vars, c.vars[k]);
  ng.res = leafRes(conds_, std::move(res));
  ng.set = setOf(view(conds_, ng.res));
  for (auto it = join.rbegin(); it != join.rend(); ++it) groups.erase(groups.begin() + static_cast<ptrdiff_t>(*it));
  // Groups in order of their first conjunct.
  auto at = std::find_if(groups.begin(), groups.end(),
                         [&](const ChainGroup& x) { return x.members[0] > ng.members[0]; });
  groups.insert(at, std::move(ng));
  size_t total = 0;
  for (const ChainGroup& x : groups) total += x.res.size();
  checkSize(total, c.ands.back());
  return true;
}

bool Reducer::chainOrderKeepsValues(Chain& c, const std::vector<ChainGroup>& groups) {
  std::vector<uint32_t> order;
  for (const ChainGroup& x : groups) order.insert(order.end(), x.members.begin(), x.members.end());
  std::vector<uint64_t> sets(c.goals.size(), 0);
  for (uint32_t m : order)
    for (Res& r : c.evals[m]) sets[m] |= setOf(view(conds_, r));
  for (size_t j = 0; j < order.size(); ++j)
    for (size_t i = 0; i < j; ++i) {
      const uint32_t b = order[i], a = order[j];  // b stands before a
      if (b < a) continue;                        // as written
      for (uint64_t m = sets[a] & sets[b]; m; m &= m - 1) {
        const size_t f = static_cast<size_t>(__builtin_ctzll(m));
        if (mod_.merge[f].body) return false;
        NodeId v = kNoNode;
        for (uint32_t x : {a, b})
          for (Res& r : c.evals[x])
            if (!sameValue(view(conds_, r), f, &v)) return false;
      }
    }
  return true;
}

Res Reducer::evalChain(const Goal* g, Env env) {
  Chain c;
  c.env = env;
  const Goal* x = g;
  for (; x->form == GoalForm::And; x = x->kids[0]) {
    c.ands.push_back(x);
    c.goals.push_back(x->kids[1]);
  }
  c.ands.push_back(nullptr);
  c.goals.push_back(x);
  std::reverse(c.ands.begin(), c.ands.end());
  std::reverse(c.goals.begin(), c.goals.end());
  const size_t n = c.goals.size();
  c.vars.resize(n);
  c.bound.assign(n, 0);
  c.evaluated.assign(n, 0);
  c.own.resize(n);
  c.evals.resize(n);
  std::vector<int> earlier;
  for (size_t k = 0; k < n; ++k) {
    collectVars(terms_, c.goals[k], env, c.vars[k]);
    std::sort(c.vars[k].begin(), c.vars[k].end());
    c.vars[k].erase(std::unique(c.vars[k].begin(), c.vars[k].end()), c.vars[k].end());
    c.bound[k] = meet(c.vars[k], earlier);
    earlier = joined(earlier, c.vars[k]);
  }
  std::vector<uint32_t> all(n);
  for (size_t k = 0; k < n; ++k) all[k] = static_cast<uint32_t>(k);
  // A conjunctive rule on (and G0 G1): the chain as evalAnd takes it.
  if (Res r; conjRules(c.ands[1], env, &r)) return chainFold(c, std::move(r), all, 2);

  if (!chainOwn(c, 0)) return {};
  // Until a conjunct is coupled with some groups and not others, `acc` is what
  // evalAnd makes of the conjuncts so far, and the groups say how they are
  // coupled: an independent conjunct is a group of its own, one coupled with
  // all of them joins them all in one.
  Res acc = share(c.own[0]);
  std::vector<ChainGroup> groups(1);
  groups[0] = {{0}, c.vars[0], share(c.own[0]), setOf(view(conds_, c.own[0]))};
  auto joinAll = [&](size_t k) {
    ChainGroup all1;
    for (ChainGroup& y : groups) {
      all1.members.insert(all1.members.end(), y.members.begin(), y.members.end());
      all1.vars = joined(all1.vars, y.vars);
    }
    all1.members.push_back(static_cast<uint32_t>(k));
    all1.vars = joined(all1.vars, c.vars[k]);
    acc = leafRes(conds_, std::move(acc));
    all1.res = share(acc);
    all1.set = setOf(view(conds_, acc));
    groups.assign(1, std::move(all1));
  };
  bool regrouped = false;
  for (size_t k = 1; k < n; ++k) {
    if (regrouped) {
      if (!chainJoin(c, groups, k)) return {};
      continue;
    }
    const OriginRec* orig = origin(c.ands[k]->loc);
    if (c.bound[k]) {
      size_t sharing = 0;
      for (const ChainGroup& y : groups) sharing += meet(y.vars, c.vars[k]);
      if (groups.size() >= 2 && sharing < groups.size()) {
        regrouped = c.record = true;
        if (!chainJoin(c, groups, k)) return {};
        continue;
      }
      acc = crossPerEnv(std::move(acc), c.goals[k], orig, c.ands[k], nullptr);
      if (acc.size() == 0) return {};
      joinAll(k);
      continue;
    }
    if (!chainOwn(c, k)) return {};
    Res sb = share(c.own[k]);
    uint64_t flat;
    size_t pairs;
    const bool small = smaller(view(conds_, acc), view(conds_, sb), &flat, &pairs);
    if (small && independent(view(conds_, acc), view(conds_, sb))) {
      checkSize(pairs, c.ands[k]);
      acc = makeProduct(std::move(acc), std::move(sb), flat, pairs, orig, env, c.ands[k]);
      groups.push_back({{static_cast<uint32_t>(k)}, c.vars[k], share(c.own[k]), setOf(view(conds_, c.own[k]))});
      continue;
    }
    // Coupled with some groups and not others (the fields of none: nothing to test).
    const bool apart = (setOf(view(conds_, acc)) & setOf(view(conds_, sb))) == 0;
    if (!apart && groups.size() >= 2) {
      const size_t coupled = coupledGroups(groups, view(conds_, sb), {}).size();
      if (coupled > 0 && coupled < groups.size()) {
        regrouped = c.record = true;
        if (!chainJoin(c, groups, k)) return {};
        continue;
      }
    }
    // Crossed, as evalAnd does: coupled with every group, or no smaller; in
    // the second case, with its fields apart, still a group of its own (a
    // later conjunct may couple with one group and not another).
    acc = crossFlat(std::move(acc), std::move(sb), orig, env, c.ands[k]);
    if (acc.size() == 0) return {};
    if (apart)
      groups.push_back({{static_cast<uint32_t>(k)}, c.vars[k], share(c.own[k]), setOf(view(conds_, c.own[k]))});
    else
      joinAll(k);
  }
  if (!regrouped) return acc;
  // The conjuncts written in another order: only where it changes no value.
  auto inOrder = [&]() {
    c.record = false;
    return chainFold(c, share(c.own[0]), all, 1);
  };
  if (!chainOrderKeepsValues(c, groups)) return inOrder();
  const OriginRec* orig = origin(g->loc);
  Res out = share(groups[0].res);
  for (size_t i = 1; i < groups.size(); ++i) {
    Res sb = share(groups[i].res);
    uint64_t flat;
    size_t pairs;
    const bool small = smaller(view(conds_, out), view(conds_, sb), &flat, &pairs);
    // Each group was tested against each other one; the groups so far as one
    // program against the next is what makeProduct's parts rest on.
    if (!independent(view(conds_, out), view(conds_, sb))) return inOrder();
    if (small) {
      checkSize(pairs, g);
      out = makeProduct(std::move(out), std::move(sb), flat, pairs, orig, env, g);
    } else {
      out = crossFlat(std::move(out), std::move(sb), orig, env, g);
    }
  }
  return out;
}

}  // namespace gapps::reduction
