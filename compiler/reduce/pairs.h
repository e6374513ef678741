// The pairs of a goal during the reduction: a raw pair, and a goal's result as
// a small vector (eager) or a persistent shared sequence (lazy), with the
// operations `or`, `if` and a goal's rules combine them by.
//
// A raw pair is (env, cond, action): the compile-time bindings it was produced
// under, a condition tree (conditions.h), and one term (or ⊥) per field.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include <absl/container/inlined_vector.h>

#include "reduce/conditions.h"
#include "support/source.h"

namespace gapps {
struct Goal;
}

namespace gapps::reduction {

struct ProductRec;

// Where a pair came from: the goal whose rule made it, the rule, the form.
struct OriginRec {
  const Term* goal;  // nullptr: the top goal
  Loc ruleLoc;
  Loc formLoc;
  // Not null: the "pair" is a product of independent parts (product.cpp), its
  // act nullptr, its cond what is conjoined outside the parts.
  const ProductRec* product = nullptr;
};

// Plain data, copied freely: `act` is an immutable array of one term (or
// nullptr, ⊥) per field, in the Reducer's arena.
struct RawPair {
  Env env;
  const CondNode* cond;
  const Term* const* act;
  const OriginRec* origin;
  uint64_t set = 0;  // bit i: act[i] is set (with at most 64 fields; see combine)
};
using Pairs = std::vector<RawPair>;

inline bool isProduct(const RawPair& p) { return p.origin->product != nullptr; }

// A goal's pairs as a persistent sequence: never changed once made, shared by
// the memo and every use of a goal. `or`, a goal's rules and `if` combine
// large results in O(1) (Cat, Wrap) where vectors copied every pair at every
// level and an `if` made a condition node per pair: a chain of d nested rule
// applications was O(pairs x d) time and memory before the end, and each
// memoized goal on it held a copy of all the pairs below it. What needs the
// pairs themselves (a cross product, a prio, closing a memoized goal that has
// bindings) materializes them: there a Wrap's condition joins each pair's tree
// by conj, exactly as an eager `if` did. The end walks the tree with the Wraps
// above a pair on a stack (finish), O(pairs x d) once, as the flat conditions
// it makes are. Reference counted: what a cross product consumes is freed then.
struct SeqNode;
using Seq = std::shared_ptr<const SeqNode>;  // nullptr: no pairs
using SeqParts = absl::InlinedVector<Seq, 2>;
struct SeqNode {
  enum Kind : uint8_t { Leaf, Cat, Wrap } kind = Leaf;
  bool anyEnv = false;  // some pair has compile-time bindings
  size_t size = 0;      // pairs
  RawPair one{};        // Leaf of one pair
  Pairs pairs;          // Leaf of more
  SeqParts kids;        // Cat: in order; Wrap: the one sequence wrapped
  const CondNode* cond = nullptr;  // Wrap: conjoined on the left of each pair's condition
  const RawPair* leafPairs() const { return size == 1 ? &one : pairs.data(); }
};

inline bool anyEnv(const Pairs& ps) {
  return std::any_of(ps.begin(), ps.end(), [](const RawPair& p) { return p.env != nullptr; });
}

inline Seq leafSeq(const RawPair& p) {
  auto n = std::make_shared<SeqNode>();
  n->size = 1;
  n->anyEnv = p.env;
  n->one = p;
  return n;
}
inline Seq leafSeq(Pairs ps) {
  if (ps.empty()) return nullptr;
  if (ps.size() == 1) return leafSeq(ps[0]);
  auto n = std::make_shared<SeqNode>();
  n->size = ps.size();
  n->anyEnv = anyEnv(ps);
  n->pairs = std::move(ps);
  return n;
}

// What eval returns: a small result as a vector of its own (eager: a vector
// is one allocation, a sequence node one more, and most results are small), a
// large one as a sequence (lazy). A cross product's result is a vector of any
// size, as it is made pair by pair; it becomes a sequence when something is
// joined to it.
constexpr size_t kEager = 32;  // pairs: copying these at each level is O(1)
struct Res {
  Pairs pairs;  // eager
  Seq seq;      // lazy; pairs is empty then
  size_t size() const { return seq ? seq->size : pairs.size(); }
  bool anyEnv() const { return seq ? seq->anyEnv : reduction::anyEnv(pairs); }
  Seq toSeq() && { return seq ? std::move(seq) : leafSeq(std::move(pairs)); }
};

// The pairs of a result in a row (view).
struct PairSpan {
  const RawPair* data = nullptr;
  size_t n = 0;
  const RawPair* begin() const { return data; }
  const RawPair* end() const { return data + n; }
};

// Results joined in order, the size known at each step (for checkSize): eager
// while the whole is at most kEager pairs, else a Cat of sequences.
struct ResBuilder {
  Pairs tail;      // the eager pairs after the last part
  SeqParts parts;  // the sequences before them
  size_t size = 0;
  void add(Res r) {
    if (r.size() == 0) return;
    size += r.size();
    if (!r.seq && tail.size() + r.pairs.size() <= kEager) {
      if (tail.empty())
        tail = std::move(r.pairs);
      else
        tail.insert(tail.end(), r.pairs.begin(), r.pairs.end());
      return;
    }
    flush();
    if (r.seq)
      parts.push_back(std::move(r.seq));
    else
      tail = std::move(r.pairs);
  }
  Res done() {
    if (parts.empty()) return Res{std::move(tail), nullptr};
    flush();
    if (parts.size() == 1) return Res{{}, std::move(parts[0])};
    auto n = std::make_shared<SeqNode>();
    n->kind = SeqNode::Cat;
    n->size = size;
    for (const Seq& k : parts) n->anyEnv = n->anyEnv || k->anyEnv;
    n->kids = std::move(parts);
    return Res{{}, std::move(n)};
  }

private:
  void flush() {
    if (!tail.empty()) parts.push_back(leafSeq(std::move(tail)));
    tail.clear();
  }
};

// An `and` of independent sides kept as a product (LANGUAGE.md, "Independent
// conjunctions"): its parts, each a sequence of its own, evaluated under
// `base`; the pairs of its expansion come from `flat` (the `and`).
struct ProductRec {
  SeqParts parts;  // two or more, none empty
  Env base;        // the parts' pairs' environments extend it (nullptr once closed)
  const OriginRec* flatOrigin;
  const Goal* goal = nullptr;  // the `and`, for a message
  size_t pairs = 0;  // the factored pairs below it
  uint64_t flat = 0;  // the pairs of its expansion (saturating)
};

// ---- operations on results (pairs.cpp) --------------------------------------

// The pairs of r, each with c conjoined on the left of its condition: in
// place if r is small and eager, else a Wrap, O(1).
Res wrap(Conditions& conds, const CondNode* c, Res r);
// The pairs of s in order, each Wrap's condition joined by conj, inner ones
// first: the trees an eager reduction built. O(pairs x Wraps above them).
Pairs materialize(Conditions& conds, const Seq& s);
// The pairs of r as a vector: r's own, or its sequence materialized.
inline Pairs take(Conditions& conds, Res r) { return r.seq ? materialize(conds, r.seq) : std::move(r.pairs); }
// The pairs of r in a row, valid while r is: a vector's or a Leaf's in place
// (no copy: most operands of a cross product), any other sequence
// materialized into r first (viewMaterialized). Inline: the reduction views
// a result at each step of a conjunction.
PairSpan viewMaterialized(Conditions& conds, Res& r);
inline PairSpan view(Conditions& conds, Res& r) {
  if (!r.seq) return {r.pairs.data(), r.pairs.size()};
  if (r.seq->kind != SeqNode::Leaf) return viewMaterialized(conds, r);
  return {r.seq->leafPairs(), r.seq->size};
}

}  // namespace gapps::reduction
