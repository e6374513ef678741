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
  uint64_t set = 0;  // an item's set bits are those of everything below it
  // An n-ary `and` folds left into nested products; a side that is itself one
  // unconditional product under the same environment gives its parts instead,
  // so that (and A B C) is one product of three (the merge, the leftmost
  // value, is associative).
  uint64_t setA = 0, setB = 0;
  for (const RawPair& p : view(conds_, sa)) setA |= p.set;
  for (const RawPair& p : view(conds_, sb)) setB |= p.set;
  // A merge function need not be associative: merge(a, merge(b, c)) is the
  // right side kept whole where a field with one is set on both sides.
  bool flattenRight = true;
  for (uint64_t m = setA & setB; m; m &= m - 1)
    if (mod_.merge[static_cast<size_t>(__builtin_ctzll(m))].body) flattenRight = false;
  auto addSide = [&](Res r, bool flatten) {
    const PairSpan ps = view(conds_, r);
    for (const RawPair& p : ps) set |= p.set;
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

}  // namespace gapps::reduction
