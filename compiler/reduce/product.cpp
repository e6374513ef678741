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

// The fields some pair of ps may set.
uint64_t setOf(PairSpan ps) {
  uint64_t s = 0;
  for (const RawPair& p : ps) s |= p.set;
  return s;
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
  for (uint64_t m = setOf(a) & setOf(b); m; m &= m - 1) {
    const size_t f = static_cast<size_t>(__builtin_ctzll(m));
    // A merge function is a merger unit over the chosen values (Merge in
    // program.h), for int and bool fields; a string field's merge couples
    // the sides (the product is expanded, exactly).
    if (mod_.merge[f].body && mod_.fields[f].type.kind == VType::Str) return false;
    if (const Term* mg = mod_.mergeability[f].body) {
      // Mergeable whatever the values: the merge is the field's, or the
      // default, the left value.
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
  // An n-ary `and` folds left into nested products; a side that is itself one
  // unconditional product under the same environment gives its parts instead,
  // so that (and A B C) is one product of three (the default merge, the
  // leftmost value, is associative, and a merge function folds left over the
  // parts as (and (and A B) C) does; a right side stays whole below).
  const uint64_t setA = setOf(view(conds_, sa)), setB = setOf(view(conds_, sb));
  const uint64_t set = setA | setB;  // an item's set bits are those of everything below it
  // A merge function need not be associative: merge(a, merge(b, c)) is the
  // right side kept whole where a field with one is set on both sides.
  bool flattenRight = true;
  for (uint64_t m = setA & setB; m; m &= m - 1)
    if (mod_.merge[static_cast<size_t>(__builtin_ctzll(m))].body) flattenRight = false;
  auto addSide = [&](Res r, bool flatten) {
    const PairSpan ps = view(conds_, r);
    if (flatten && ps.n == 1) {
      const RawPair& p = *ps.begin();
      if (isProduct(p) && p.cond == trueNode_ && p.env == env && p.origin->product->base == env) {
        for (const Seq& s : p.origin->product->parts) rec->parts.push_back(s);
        return;
      }
    }
    rec->parts.push_back(std::move(r).toSeq());
  };
  addSide(std::move(sa), true);
  addSide(std::move(sb), flattenRight);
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
// result evalAnd would have made. Until then the groups are a prefix of the
// chain and the conjuncts after it, and the only work evalAnd did not do is a
// mask of fields per conjunct and, where a conjunct is coupled with a product
// of two groups or more, independent() on each group whose fields meet its
// own: a chain with nothing to regroup is reduced as before (the same program,
// byte for byte on every example). From there each conjunct joins the groups
// it is coupled with (chainJoin); where that couples further groups, their
// conjuncts are conjoined again in written order from their stored programs
// (a conjunct that reads a variable of its group is evaluated again; a group
// with G0 starts from the prefix's program). Cost: the evaluations of
// evalAnd, plus per conjunct a test of each group (a mask, and independent()
// where the masks meet), O(n^2) mask tests of the order for n conjuncts, and
// the cross products of the groups that merge, redone once per merge. (The
// bookkeeping: 0.3% more instructions in the reduction of bench-rules and
// bench-deep, 4% in bench-wide, whose chains of 24 goals are mostly `do`s of
// one pair.)
//
// A conjunctive rule (LANGUAGE.md §3.1) matches a binary `and` as written:
// only (and G0 G1) has two ach/maint operands, and where a rule matches it the
// chain is evalAnd's, unchanged. The order of the product is not the written
// order, so `gapps reduce --flat` lists the combinations of such a product
// in its parts' order (the outputs are the same in every situation).

struct Reducer::Chain {
  struct Link {  // conjunct k of the chain
    const Goal* goal = nullptr;
    const Goal* andGoal = nullptr;  // k >= 1: the `and` whose right operand it is
    std::vector<int> vars;          // its variables after env, sorted
    bool bound = false;             // reads a variable of an earlier conjunct
    bool evaluated = false;
    // The order's test may read its programs: own is still there (the first
    // group's are consumed by its cross products) or evals was kept.
    bool known = false;
    uint64_t set = 0;  // the fields own may set
    Res own;           // not bound: its program under env
    // Bound: its programs as last evaluated, one per environment, for the
    // order's test; kept once conjuncts are regrouped (`record`).
    std::vector<Res> evals;
  };
  Env env;
  std::vector<Link> links;
  bool record = false;
  // Once regrouped: `base`, the program of conjuncts 0 .. baseEnd in written
  // order, where every fold in written order of a group with G0 starts.
  Res base;
  size_t baseEnd = 0;
};

struct Reducer::ChainGroup {
  std::vector<uint32_t> members;  // written order
  std::vector<int> vars;          // its conjuncts' variables, sorted
  Res res;                        // its program: the members conjoined in written order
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
  if (b.empty()) return a;
  std::vector<T> out;
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

// A copy of a program to hand on (a sequence by pointer, a vector by value),
// the original kept.
Res copyOf(const Res& r) { return r.seq ? Res{{}, r.seq} : Res{r.pairs, nullptr}; }

// r as one sequence, so that copies share it.
Res shared(Conditions& conds, Res r) {
  if (r.seq && r.seq->kind == SeqNode::Leaf) return r;
  return Res{{}, leafSeq(take(conds, std::move(r)))};
}

}  // namespace

bool Reducer::chainOwn(Chain& c, size_t k) {
  Chain::Link& l = c.links[k];
  if (!l.evaluated) {
    l.own = eval(l.goal, c.env);
    l.set = setOf(view(conds_, l.own));
    l.evaluated = l.known = true;
  }
  return l.own.size() > 0;
}

Res Reducer::chainFold(Chain& c, Res acc, const std::vector<uint32_t>& ms, size_t from) {
  for (size_t i = from; i < ms.size(); ++i) {
    if (acc.size() == 0) return {};
    Chain::Link& l = c.links[ms[i]];
    const OriginRec* orig = origin(l.andGoal->loc);
    if (l.bound) {
      acc = crossPerEnv(std::move(acc), l.goal, orig, l.andGoal, c.record ? &l.evals : nullptr);
      l.known = c.record;
    } else {
      if (!chainOwn(c, ms[i])) return {};
      acc = conjoin(std::move(acc), copyOf(l.own), orig, c.env, l.andGoal);
    }
  }
  return acc;
}

Res Reducer::chainFoldGroup(Chain& c, const std::vector<uint32_t>& ms) {
  // A group with G0 has conjuncts 0 .. baseEnd first, whose program is base.
  if (ms[0] == 0) return chainFold(c, copyOf(c.base), ms, c.baseEnd + 1);
  return chainFold(c, copyOf(c.links[ms[0]].own), ms, 1);
}

bool Reducer::coupled(Res& r, uint64_t rset, PairSpan ps, uint64_t set) {
  // Fields apart: independent() would find nothing to test.
  return (rset & set) != 0 && !independent(view(conds_, r), ps);
}

std::vector<size_t> Reducer::coupledGroups(std::vector<ChainGroup>& groups, PairSpan ps,
                                           const std::vector<size_t>& skip) {
  const uint64_t set = setOf(ps);
  std::vector<size_t> out;
  for (size_t i = 0; i < groups.size(); ++i)
    if (std::find(skip.begin(), skip.end(), i) == skip.end() && coupled(groups[i].res, groups[i].set, ps, set))
      out.push_back(i);
  return out;
}

bool Reducer::chainJoin(Chain& c, std::vector<ChainGroup>& groups, size_t k) {
  Chain::Link& l = c.links[k];
  std::vector<size_t> join;  // indices into groups, ascending
  if (l.bound) {
    for (size_t i = 0; i < groups.size(); ++i)
      if (meet(groups[i].vars, l.vars)) join.push_back(i);
  } else {
    if (!chainOwn(c, k)) return false;
    join = coupledGroups(groups, view(conds_, l.own), {});
  }
  std::vector<uint32_t> members;
  for (size_t i : join) members = joined(members, groups[i].members);
  // The joined groups' program, then conjunct k (written after all of them).
  Res res;
  if (join.empty()) {
    res = copyOf(l.own);
  } else {
    Res acc = join.size() == 1 ? copyOf(groups[join[0]].res) : chainFoldGroup(c, members);
    if (acc.size() == 0) return false;
    const OriginRec* orig = origin(l.andGoal->loc);
    if (l.bound) {
      res = crossPerEnv(std::move(acc), l.goal, orig, l.andGoal, &l.evals);
      l.known = true;
    } else {
      res = conjoin(std::move(acc), copyOf(l.own), orig, c.env, l.andGoal);
    }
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
    res = chainFoldGroup(c, members);
  }
  ChainGroup ng;
  ng.members = std::move(members);
  for (size_t i : join) ng.vars = joined(ng.vars, groups[i].vars);
  ng.vars = joined(ng.vars, l.vars);
  ng.res = shared(conds_, std::move(res));
  ng.set = setOf(view(conds_, ng.res));
  for (auto it = join.rbegin(); it != join.rend(); ++it) groups.erase(groups.begin() + static_cast<ptrdiff_t>(*it));
  // Groups in order of their first conjunct.
  auto at = std::find_if(groups.begin(), groups.end(),
                         [&](const ChainGroup& x) { return x.members[0] > ng.members[0]; });
  groups.insert(at, std::move(ng));
  size_t total = 0;
  for (const ChainGroup& x : groups) total += x.res.size();
  checkSize(total, c.links.back().andGoal);
  return true;
}

bool Reducer::chainOrderKeepsValues(Chain& c, const std::vector<ChainGroup>& groups) {
  std::vector<uint32_t> order;
  for (const ChainGroup& x : groups) order.insert(order.end(), x.members.begin(), x.members.end());
  // A conjunct's programs: its own, or those it had under its group's environments.
  auto programs = [&](uint32_t m) -> Res* { return c.links[m].bound ? c.links[m].evals.data() : &c.links[m].own; };
  auto count = [&](uint32_t m) { return c.links[m].bound ? c.links[m].evals.size() : size_t{1}; };
  std::vector<uint64_t> sets(c.links.size(), 0);
  for (uint32_t m : order) {
    const Chain::Link& l = c.links[m];
    if (!l.known) continue;
    sets[m] = l.set;  // a bound one's: those of its programs
    for (size_t i = 0; l.bound && i < count(m); ++i) sets[m] |= setOf(view(conds_, programs(m)[i]));
  }
  for (size_t j = 0; j < order.size(); ++j)
    for (size_t i = 0; i < j; ++i) {
      const uint32_t b = order[i], a = order[j];  // b stands before a
      if (b < a) continue;                        // as written
      // (Not met: a conjunct of the group of G0 before the regrouping, whose
      // group is first and holds every conjunct written before it.)
      if (!c.links[a].known || !c.links[b].known) return false;
      for (uint64_t m = sets[a] & sets[b]; m; m &= m - 1) {
        const size_t f = static_cast<size_t>(__builtin_ctzll(m));
        if (mod_.merge[f].body) return false;
        NodeId v = kNoNode;
        for (uint32_t x : {a, b})
          for (size_t r = 0; r < count(x); ++r)
            if (!sameValue(view(conds_, programs(x)[r]), f, &v)) return false;
      }
    }
  return true;
}

// What evalAnd makes of the conjuncts so far, while the chain is taken as
// evalAnd takes it (chainPrefix), and how they are coupled: conjuncts 0 ..
// first are one group (its fields firstSet, variables firstVars, program
// firstRes, or acc itself while firstIsAcc), and each later one a group of
// its own (its Link's own). An independent conjunct is a group of its own; one
// coupled with every group joins them all in one. The first group's own
// programs are consumed by its cross products.
struct Reducer::ChainPrefix {
  Res acc;
  size_t first = 0;
  Res firstRes;
  bool firstIsAcc = true;
  uint64_t firstSet = 0;
  std::vector<int> firstVars;
  uint64_t accSet = 0;  // the fields of all the groups

  // The first group's program kept apart from acc, which is about to change.
  void keepFirst(Conditions& conds) {
    if (!firstIsAcc) return;
    acc = shared(conds, std::move(acc));
    firstRes = copyOf(acc);
    firstIsAcc = false;
  }
  // Every group joined in one with conjunct k. Its fields: those of acc's
  // pairs where k is bound (its own are not known apart), else those the
  // groups and k may set (a cross product drops pairs, never adds a field).
  void joinAll(Chain& c, Conditions& conds, size_t k) {
    for (size_t j = first + 1; j <= k; ++j) {
      if (!c.links[j].vars.empty()) firstVars = joined(firstVars, c.links[j].vars);
      c.links[j].known = 0;
    }
    first = k;
    if (!firstIsAcc) firstRes = Res{};
    firstIsAcc = true;
    firstSet = accSet = c.links[k].bound ? setOf(view(conds, acc)) : accSet | c.links[k].set;
  }
};

Res Reducer::evalChain(const Goal* g, Env env) {
  Chain c;
  c.env = env;
  size_t n = 1;
  const Goal* x = g;
  for (; x->form == GoalForm::And; x = x->kids[0]) ++n;
  c.links.resize(n);
  size_t at = n;
  for (x = g; x->form == GoalForm::And; x = x->kids[0]) {
    c.links[--at].goal = x->kids[1];
    c.links[at].andGoal = x;
  }
  c.links[0].goal = x;
  c.links[0].andGoal = nullptr;
  std::vector<int> earlier;
  for (Chain::Link& l : c.links) {
    collectVars(terms_, l.goal, env, l.vars);
    if (l.vars.empty()) continue;
    std::sort(l.vars.begin(), l.vars.end());
    l.vars.erase(std::unique(l.vars.begin(), l.vars.end()), l.vars.end());
    l.bound = meet(l.vars, earlier);
    earlier = joined(earlier, l.vars);
  }
  // A conjunctive rule on (and G0 G1): the chain as evalAnd takes it.
  if (Res r; conjRules(c.links[1].andGoal, env, &r)) {
    std::vector<uint32_t> all(n);
    for (size_t k = 0; k < n; ++k) all[k] = static_cast<uint32_t>(k);
    return chainFold(c, std::move(r), all, 2);
  }

  if (!chainOwn(c, 0)) return {};
  ChainPrefix pf;
  pf.acc = std::move(c.links[0].own);
  c.links[0].known = 0;
  pf.firstSet = pf.accSet = c.links[0].set;
  pf.firstVars = c.links[0].vars;
  size_t k = 1;
  if (!chainPrefix(c, pf, &k)) return {};
  if (k == n) return std::move(pf.acc);
  return chainRegroup(c, g, pf, k);
}

bool Reducer::chainPrefix(Chain& c, ChainPrefix& pf, size_t* stop) {
  const size_t n = c.links.size();
  const Env env = c.env;
  size_t k = *stop;
  for (; k < n; ++k) {
    Chain::Link& l = c.links[k];
    const size_t ngroups = k - pf.first;
    const OriginRec* orig = origin(l.andGoal->loc);
    if (l.bound) {
      size_t sharing = meet(pf.firstVars, l.vars);
      for (size_t j = pf.first + 1; j < k; ++j) sharing += meet(c.links[j].vars, l.vars);
      if (ngroups >= 2 && sharing < ngroups) break;
      pf.acc = crossPerEnv(std::move(pf.acc), l.goal, orig, l.andGoal, nullptr);
      if (pf.acc.size() == 0) return false;
      pf.joinAll(c, conds_, k);
      continue;
    }
    if (!chainOwn(c, k)) return false;
    uint64_t flat;
    size_t pairs;
    const bool small = smaller(view(conds_, pf.acc), view(conds_, l.own), &flat, &pairs);
    if (small && independent(view(conds_, pf.acc), view(conds_, l.own))) {
      pf.keepFirst(conds_);
      checkSize(pairs, l.andGoal);
      pf.acc = makeProduct(std::move(pf.acc), copyOf(l.own), flat, pairs, orig, env, l.andGoal);
      pf.accSet |= l.set;
      continue;
    }
    // Coupled with some groups and not others (the fields of none: nothing to
    // test). Tested only where the product was smaller: otherwise one side is
    // a pair or two, and crossing is what evalAnd does and near as small.
    bool apart = (pf.accSet & l.set) == 0;
    if (small && !apart && ngroups >= 2) {
      const PairSpan ps = view(conds_, l.own);
      size_t nc = coupled(pf.firstRes, pf.firstSet, ps, l.set);
      for (size_t j = pf.first + 1; j < k; ++j) nc += coupled(c.links[j].own, c.links[j].set, ps, l.set);
      if (nc > 0 && nc < ngroups) break;
      apart = nc == 0;
    }
    // Crossed, as evalAnd does: coupled with every group, or no smaller; in
    // the second case, independent of them all, still a group of its own (a
    // later conjunct may couple with one group and not another).
    if (apart) {
      pf.keepFirst(conds_);
      pf.acc = crossFlat(std::move(pf.acc), copyOf(l.own), orig, env, l.andGoal);
      pf.accSet |= l.set;
    } else {
      pf.acc = crossFlat(std::move(pf.acc), std::move(l.own), orig, env, l.andGoal);
      pf.joinAll(c, conds_, k);
    }
    if (pf.acc.size() == 0) return false;
  }
  *stop = k;
  return true;
}

Res Reducer::chainRegroup(Chain& c, const Goal* g, ChainPrefix& pf, size_t k) {
  const size_t n = c.links.size();
  const Env env = c.env;
  // Regrouped from conjunct k on: the groups so far as ChainGroups, then chainJoin.
  pf.keepFirst(conds_);
  c.record = true;
  c.base = copyOf(pf.firstRes);
  c.baseEnd = pf.first;
  std::vector<ChainGroup> groups;
  groups.push_back({{}, pf.firstVars, std::move(pf.firstRes), pf.firstSet});
  for (size_t j = 0; j <= pf.first; ++j) groups[0].members.push_back(static_cast<uint32_t>(j));
  for (size_t j = pf.first + 1; j < k; ++j)
    groups.push_back({{static_cast<uint32_t>(j)}, c.links[j].vars, copyOf(c.links[j].own), c.links[j].set});
  for (; k < n; ++k)
    if (!chainJoin(c, groups, k)) return {};
  // The conjuncts written in another order: only where it changes no value.
  std::vector<uint32_t> all(n);
  for (size_t i = 0; i < n; ++i) all[i] = static_cast<uint32_t>(i);
  auto inOrder = [&]() {
    c.record = false;
    return chainFoldGroup(c, all);
  };
  if (!chainOrderKeepsValues(c, groups)) return inOrder();
  const OriginRec* orig = origin(g->loc);
  Res out = copyOf(groups[0].res);
  for (size_t i = 1; i < groups.size(); ++i) {
    Res sb = copyOf(groups[i].res);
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
