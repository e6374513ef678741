// The operations on a goal's result that build or flatten sequences (pairs.h):
// wrapping in a condition, materializing, viewing.
#include "reduce/pairs.h"

namespace gapps::reduction {

Res wrap(Conditions& conds, const CondNode* c, Res r) {
  if (c == conds.trueNode() || r.size() == 0) return r;  // conj(true, x) is x
  if (!r.seq && r.pairs.size() <= kEager) {
    for (RawPair& p : r.pairs) p.cond = conds.conj(c, p.cond, false);
    return r;
  }
  auto n = std::make_shared<SeqNode>();
  n->kind = SeqNode::Wrap;
  n->size = r.size();
  n->cond = c;
  Seq inner = std::move(r).toSeq();
  n->anyEnv = inner->anyEnv;
  n->kids.push_back(std::move(inner));
  return Res{{}, std::move(n)};
}

namespace {

// Appends the pairs of s to out (materialize).
void append(Conditions& conds, const SeqNode* s, Pairs& out) {
  switch (s->kind) {
    case SeqNode::Leaf: out.insert(out.end(), s->leafPairs(), s->leafPairs() + s->size); return;
    case SeqNode::Cat:
      for (const Seq& k : s->kids) append(conds, k.get(), out);
      return;
    case SeqNode::Wrap: {
      const size_t at = out.size();
      append(conds, s->kids[0].get(), out);
      for (size_t i = at; i < out.size(); ++i) out[i].cond = conds.conj(s->cond, out[i].cond, false);
      return;
    }
  }
}

}  // namespace

Pairs materialize(Conditions& conds, const Seq& s) {
  Pairs out;
  if (!s) return out;
  out.reserve(s->size);
  append(conds, s.get(), out);
  return out;
}

PairSpan viewMaterialized(Conditions& conds, Res& r) {
  r = Res{materialize(conds, r.seq), nullptr};
  return {r.pairs.data(), r.pairs.size()};
}

}  // namespace gapps::reduction
