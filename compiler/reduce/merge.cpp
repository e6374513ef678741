// Conjunction in the reduction: eval (and A B) by the conjunctive rules or as
// the cross product of the pairs of A and B, each pair's actions merged field
// by field by the mergeability test and the merge function of each field set
// on both sides (reducer.h). The steps of a binary `and` (conjRules, conjoin,
// crossFlat, crossPerEnv) are functions of their own because a chain of
// conjuncts (product.cpp, evalChain) takes them one conjunct at a time.
// combine is in this file with the cross products, so that it is inlined
// into their loops.
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include <absl/container/flat_hash_map.h>

#include "reduce/reducer.h"

namespace gapps::reduction {

namespace {

// At most n bytes of a value's text, for a message.
std::string cut(std::string s, size_t n) {
  if (s.size() > n) s = s.substr(0, n - 3) + "...";
  return s;
}

}  // namespace

Res Reducer::evalAnd(const Goal* g, Env env) {
  const Goal* A = g->kids[0];
  const Goal* B = g->kids[1];
  // A left-folded chain of three or more conjuncts: grouped by coupling (product.cpp).
  if (opts_.factor && mod_.fields.size() <= 64 && A->form == GoalForm::And) return evalChain(g, env);
  Res out;
  if (conjRules(g, env, &out)) return out;
  const OriginRec* orig = origin(g->loc);
  if (opts_.factor && mod_.fields.size() <= 64 && !sharesVars(A, B, env)) {
    // Neither side reads a variable the other may bind: B is one program
    // whatever A's pairs bound, evaluated once under env.
    Res sa = eval(A, env);
    if (sa.size() == 0) return {};  // as the cross product: B is never reduced
    Res sb = eval(B, env);
    if (sb.size() == 0) return {};
    return conjoin(std::move(sa), std::move(sb), orig, env, g);
  }
  return crossPerEnv(eval(A, env), B, orig, g, nullptr);
}

bool Reducer::conjRules(const Goal* g, Env env, Res* res) {
  const Goal* A = g->kids[0];
  const Goal* B = g->kids[1];
  if (mod_.conjRules.empty() || !A->isAchMaint() || !B->isAchMaint()) return false;
  ResBuilder out;
  bool any = false;
  // The goal a conjunctive rule is applied to, as a term (for the memo of
  // origins, the chain of goals and messages): made once, when a rule matches.
  const Term* goal = nullptr;
  for (size_t ri = 0; ri < mod_.conjRules.size(); ++ri) {
    const GoalRule& r = mod_.conjRules[ri];
    for (int order = 0; order < 2; ++order) {
      const Term* x = order == 0 ? A->term : B->term;
      const Term* y = order == 0 ? B->term : A->term;
      int base = terms_.freshVars(r.nvars);
      Env e = env;
      if (!matchHead(r.heads[0], x, base, e) || !matchHead(r.heads[1], y, base, e)) continue;
      any = true;
      conjUsed_[ri] = 1;
      if (!goal) goal = mk({andSym_, A->term, B->term}, g->loc);
      Res p = applyRule(r, goal, base, e, env);
      checkSize(out.size + p.size(), g);
      out.add(std::move(p));
      break;  // each rule at most once
    }
  }
  if (any) *res = out.done();
  return any;
}

Res Reducer::conjoin(Res sa, Res sb, const OriginRec* orig, Env env, const Goal* g) {
  uint64_t flat;
  size_t pairs;
  if (smaller(view(conds_, sa), view(conds_, sb), &flat, &pairs) && independent(view(conds_, sa), view(conds_, sb))) {
    checkSize(pairs, g);
    return makeProduct(std::move(sa), std::move(sb), flat, pairs, orig, env, g);
  }
  return crossFlat(std::move(sa), std::move(sb), orig, env, g);
}

Res Reducer::crossFlat(Res sa, Res sb, const OriginRec* orig, Env env, const Goal* g) {
  // Coupled by a field, or no smaller: the cross product of the expanded
  // sides, each pair with both sides' bindings (B's made on top of env,
  // moved onto A's).
  // Viewed in place where neither has a product (a sequence is not copied).
  const PairSpan xa = expandedView(sa);
  const PairSpan xb = expandedView(sb);
  Pairs out;
  out.reserve(std::min<size_t>(xa.n * xb.n, 4096));
  RefusalMark mark(*this);
  for (const RawPair& p : xa)
    for (const RawPair& q : xb) {
      RawPair r;
      if (!combine(p, q, orig, r)) continue;
      r.env = rebase(q.env, env, p.env);
      checkSize(out.size() + 1, g);
      out.push_back(r);
    }
  if (out.empty()) reportEmptied(g, xa.n * xb.n);
  return Res{std::move(out), nullptr};
}

Res Reducer::crossPerEnv(Res a, const Goal* B, const OriginRec* orig, const Goal* g, std::vector<Res>* evals) {
  Res sa = flatten(std::move(a));  // pa points into it
  const PairSpan pa = view(conds_, sa);
  Pairs out;
  // B is evaluated once per distinct binding environment of A's pairs. Most
  // often all share one, which needs no map (a map and a vector grown pair by
  // pair were three allocations per `and`).
  std::optional<Res> b0;  // pb0 points into it
  PairSpan pb0;
  Env e0 = nullptr;
  absl::flat_hash_map<Env, Pairs> byEnv;  // the environments after the first
  std::vector<Env> later;                 // their order of first use, kept only for evals
  RefusalMark mark(*this);
  size_t tried = 0;
  for (const RawPair& p : pa) {
    PairSpan pb;  // valid until the next emplace (a flat map moves its values)
    if (!b0) {
      e0 = p.env;
      b0 = flatten(eval(B, p.env));
      pb = pb0 = view(conds_, *b0);
      out.reserve(std::min<size_t>(pa.n * pb.n, 4096));  // most products keep most pairs
    } else if (p.env == e0) {
      pb = pb0;
    } else {
      auto it = byEnv.find(p.env);
      if (it == byEnv.end()) {
        it = byEnv.emplace(p.env, expandAll(eval(B, p.env))).first;
        if (evals) later.push_back(p.env);
      }
      pb = {it->second.data(), it->second.size()};
    }
    tried += pb.n;
    for (const RawPair& q : pb) {
      RawPair r;
      if (!combine(p, q, orig, r)) continue;
      checkSize(out.size() + 1, g);
      out.push_back(std::move(r));
    }
  }
  if (out.empty()) reportEmptied(g, tried);
  if (evals) {
    // B's programs in the order they were made (the caller lowers their values
    // in this order: deterministic ids in the DAG).
    evals->clear();
    if (b0) evals->push_back(std::move(*b0));
    for (Env e : later) evals->push_back(Res{std::move(byEnv[e]), nullptr});
  }
  return Res{std::move(out), nullptr};
}

PairSpan Reducer::expandedView(Res& r) {
  const PairSpan ps = view(conds_, r);
  if (std::none_of(ps.begin(), ps.end(), [](const RawPair& p) { return isProduct(p); })) return ps;
  r = Res{expandAll(std::move(r)), nullptr};
  return view(conds_, r);
}

// A result with its products expanded: itself (no copy) when it has none.
Res Reducer::flatten(Res r) {
  const PairSpan ps = view(conds_, r);
  if (std::none_of(ps.begin(), ps.end(), [](const RawPair& p) { return isProduct(p); })) return r;
  return Res{expandAll(std::move(r)), nullptr};
}

void Reducer::expandItem(const RawPair& it, Pairs& out) {
  const ProductRec& rec = *it.origin->product;
  Pairs acc;
  bool first = true;
  for (const Seq& s : rec.parts) {
    Pairs part = expandAll(Res{{}, s});
    if (first) {
      acc = std::move(part);
      first = false;
      continue;
    }
    Pairs next;
    for (const RawPair& p : acc)
      for (const RawPair& q : part) {
        RawPair r;
        if (!combine(p, q, rec.flatOrigin, r)) continue;  // mergeable by independent(): kept
        r.env = rebase(q.env, rec.base, p.env);
        checkSize(out.size() + next.size() + 1, rec.goal);
        next.push_back(r);
      }
    acc = std::move(next);
  }
  for (RawPair& r : acc) {
    r.cond = conds_.conj(it.cond, r.cond, false);
    r.env = rebase(r.env, rec.base, it.env);
    out.push_back(r);
  }
}

Pairs Reducer::expandAll(Res r) {
  Pairs ps = take(conds_, std::move(r));
  if (std::none_of(ps.begin(), ps.end(), [](const RawPair& p) { return isProduct(p); })) return ps;
  Pairs out;
  for (const RawPair& p : ps) {
    if (isProduct(p))
      expandItem(p, out);
    else
      out.push_back(p);
  }
  return out;
}

bool Reducer::combine(const RawPair& p, const RawPair& q, const OriginRec* orig, RawPair& r) {
  r.env = q.env;
  r.origin = orig;
  r.cond = conds_.conj(p.cond, q.cond, true);
  const size_t nf = mod_.fields.size();
  r.set = p.set | q.set;
  if (nf <= 64) {
    // By the masks of set fields: a copy of p's actions, q's where p has ⊥, and
    // the mergeability logic only on the fields both set (most cross products
    // set few fields on each side: O(fields) copy plus O(shared) work).
    // Built in a buffer and stored only if it differs from p's and q's arrays:
    // a goal conjoined with one that sets no new field (or with one that sets
    // them all) shares an array, and a wide conjunction's intermediate
    // products were most of the reduction's memory.
    const Term* buf[64];
    std::copy(p.act, p.act + nf, buf);
    for (uint64_t m = q.set & ~p.set; m; m &= m - 1) {
      const size_t i = static_cast<size_t>(__builtin_ctzll(m));
      buf[i] = q.act[i];
    }
    // The result equals a side that sets every field set (the masks) and
    // whose values the merges kept: ⊥ is nullptr, so the other fields agree.
    bool likeP = (q.set & ~p.set) == 0;
    bool likeQ = (p.set & ~q.set) == 0;
    for (uint64_t m = q.set & p.set; m; m &= m - 1) {
      const size_t i = static_cast<size_t>(__builtin_ctzll(m));
      if (!mergeField(i, p.act[i], q.act[i], orig, r, buf[i])) {
        noteRefused(i, p, q);
        return false;
      }
      likeP = likeP && buf[i] == p.act[i];
      likeQ = likeQ && buf[i] == q.act[i];
    }
    r.act = likeP ? p.act : likeQ ? q.act : actArena_.copy(buf, nf);
    return true;
  }
  const Term** act = actArena_.alloc(nf);
  r.act = act;
  for (size_t i = 0; i < nf; ++i) {
    const Term* a = p.act[i];
    const Term* b = q.act[i];
    if (!a || !b) {
      act[i] = a ? a : b;
      continue;
    }
    if (!mergeField(i, a, b, orig, r, act[i])) {
      noteRefused(i, p, q);
      return false;
    }
  }
  return true;
}

bool Reducer::mergeField(size_t i, const Term* a, const Term* b, const OriginRec* orig, RawPair& r,
                         const Term*& out) {
  {
    const MergeDef& mg = mod_.mergeability[i];
    const MergeDef& mf = mod_.merge[i];
    const Term* test = nullptr;
    if (mg.body) {
      test = mergeBody(mg, a, b);
    } else if (MergeSeen* seen = mergeSeen(i, a, b, r.env); seen->outcome != MergeSeen::Unknown) {
      if (seen->outcome == MergeSeen::Never) return false;
      // Same: mergeable, no run-time test
    } else {
      const Term* ra = terms_.resolve(a, r.env);
      const Term* rb = terms_.resolve(b, r.env);
      if (ra->ground && rb->ground) {
        // A bool field's values are lowered as bools, so that the literals 0 and 1
        // are false and true here as they are in the stored action.
        const bool isBool = mod_.fields[i].type.kind == VType::Bool;
        NodeId na = isBool ? lower_.lowerBool(ra) : lower_.lower(ra);
        NodeId nb = isBool ? lower_.lowerBool(rb) : lower_.lower(rb);
        if (na != kNoNode && nb != kNoNode && na == nb) {
          test = nullptr;  // identical: mergeable, no run-time test
          *seen = {a, b, r.env, i, MergeSeen::Same};
        } else if (na != kNoNode && nb != kNoNode && prog_->dag.isConst(na) && prog_->dag.isConst(nb)) {
          *seen = {a, b, r.env, i, MergeSeen::Never};
          return false;  // distinct constants: never mergeable
        } else {
          test = mk({eqSym_, ra, rb}, orig->formLoc);
        }
      } else {
        test = mk({eqSym_, a, b}, orig->formLoc);
      }
    }
    if (test) {
      if (test->ground) {
        NodeId n = lower_.lowerBool(test);
        if (n != kNoNode && prog_->dag.isFalse(n)) return false;
        if (n == kNoNode || !prog_->dag.isTrue(n)) r.cond = conds_.conj(r.cond, conds_.leaf(test), false);
      } else {
        r.cond = conds_.conj(r.cond, conds_.leaf(test), false);
      }
    }
    out = mf.body ? mergeBody(mf, a, b) : a;
  }
  return true;
}

void Reducer::noteRefused(size_t field, const RawPair& p, const RawPair& q) {
  for (size_t k = refusedFrom_; k < refused_.size(); ++k)
    if (refused_[k].field == field) return;
  if (refused_.size() - refusedFrom_ >= kRefusalsKept) return;
  refused_.push_back({field, p.act[field], q.act[field], p.env, q.env, p.origin, q.origin});
}

void Reducer::reportEmptied(const Goal* g, size_t tried) {
  if (tried == 0 || refused_.size() == refusedFrom_) return;
  std::string fields, why;
  std::vector<std::pair<Loc, std::string>> notes;
  for (size_t k = refusedFrom_; k < refused_.size(); ++k) {
    const Refusal& x = refused_[k];
    const FieldDecl& fd = mod_.fields[x.field];
    const std::string a = cut(toString(terms_.resolve(x.a, x.ea), 41), 40);
    const std::string b = cut(toString(terms_.resolve(x.b, x.eb), 41), 40);
    const bool last = k + 1 == refused_.size();
    fields += fmt::format("{}'{}' ({} and {})", k == refusedFrom_ ? "" : last ? " and " : ", ", fd.name, a, b);
    notes.push_back({x.pa->formLoc, fmt::format("'{}' is {} here", fd.name, a)});
    notes.push_back({x.pb->formLoc, fmt::format("and {} here", b)});
    const MergeDef& mg = mod_.mergeability[x.field];
    const MergeDef& mf = mod_.merge[x.field];
    const std::string combined =
        mf.body ? "its defmerge then combines them" : "the left one is kept, or a defmerge says how to combine them";
    if (mg.body)
      notes.push_back({mg.loc, fmt::format("the defmergeability of '{}' is false for {} and {}: one that holds for "
                                           "them makes them mergeable ({})",
                                           fd.name, a, b, combined)});
    else
      notes.push_back({mf.body ? mf.loc : fd.loc,
                       fmt::format("'{}' has no defmergeability, so two of its values merge only where they are "
                                   "equal; (defmergeability {} (v1 v2) true) makes any two mergeable ({})",
                                   fd.name, fd.name, combined)});
  }
  const bool one = refused_.size() - refusedFrom_ == 1;
  why = fmt::format("every combination of its goals is unmergeable on the field{} {}", one ? "" : "s", fields);
  for (auto& n : chainNotes()) notes.push_back(std::move(n));
  // A prio-and's alternatives are conjunctions it makes (reduce.cpp): named as its.
  const char* what = prioAndConj_.count(g) ? "the conjunction of the goals of this 'prio-and'" : "this 'and'";
  diags_.report({Severity::Warning, g->loc, fmt::format("{} reduces to nothing: {}", what, why), std::move(notes),
                 "an 'and' that reduces to nothing"});
  prog_->emptyGoals.push_back({shortText(g), g->loc, false, why});
}

Reducer::MergeSeen* Reducer::mergeSeen(size_t i, const Term* a, const Term* b, Env env) {
  size_t h = reinterpret_cast<uintptr_t>(a) * 0x9e3779b97f4a7c15ULL;
  h ^= reinterpret_cast<uintptr_t>(b) * 0xc2b2ae3d27d4eb4fULL;
  h ^= reinterpret_cast<uintptr_t>(env) * 0x165667b19e3779f9ULL;
  h ^= i * 0x27d4eb2f165667c5ULL;
  MergeSeen& m = mergeSeen_[(h >> 40) % kMergeSeen];
  if (m.a != a || m.b != b || m.env != env || m.field != i) m = MergeSeen{};
  return &m;
}

const Term* Reducer::mergeBody(const MergeDef& d, const Term* a, const Term* b) {
  const Term* r = instantiateMerge(terms_, d, a, b);
  checkGrowth(d.loc, "a merge");
  return r;
}

}  // namespace gapps::reduction
