// Condition trees of the reduction: the prio guard and substitution, the two
// builders that allocate more than one node (conditions.h).
#include "reduce/conditions.h"

namespace gapps::reduction {

const CondNode* Conditions::guard(const std::vector<const CondNode*>& dom) {
  CondNode n;
  n.kind = CondNode::Guard;
  n.ground = true;
  n.hasGuard = true;
  for (const CondNode* d : dom) n.ground = n.ground && d->ground;
  n.dom = domArena_.copy(dom.data(), dom.size());
  n.ndom = dom.size();
  return node(std::move(n));
}

const CondNode* Conditions::any(const std::vector<const CondNode*>& dom) {
  CondNode n;
  n.kind = CondNode::Any;
  n.ground = true;
  for (const CondNode* d : dom) n.ground = n.ground && d->ground;
  n.dom = domArena_.copy(dom.data(), dom.size());
  n.ndom = dom.size();
  return node(std::move(n));
}

const CondNode* Conditions::subst(const CondNode* c, Env env) {
  if (c->ground || !env) return c;
  switch (c->kind) {
    case CondNode::True: return c;
    case CondNode::Leaf: return leaf(terms_.resolve(c->term, env));
    case CondNode::And: {
      const CondNode* a = subst(c->a, env);
      const CondNode* b = subst(c->b, env);
      if (a == c->a && b == c->b) return c;
      return andNode(a, b, c->product);
    }
    case CondNode::Guard: {
      std::vector<const CondNode*> d;
      for (size_t i = 0; i < c->ndom; ++i) d.push_back(subst(c->dom[i], env));
      return guard(d);
    }
    case CondNode::Any: {
      std::vector<const CondNode*> d;
      for (size_t i = 0; i < c->ndom; ++i) d.push_back(subst(c->dom[i], env));
      return any(d);
    }
  }
  return c;
}

}  // namespace gapps::reduction
