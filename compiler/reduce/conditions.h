// Condition trees of the reduction: a raw pair's condition as a persistent tree
// of leaves (Rex terms), conjunctions and prio guards, shared between pairs.
//
// A tree is never changed once made, so a cross product or an `if` shares its
// operands' trees and adds one node: O(1) per pair. Nodes live in an arena
// owned by Conditions and die with it.
#pragma once

#include <cstdint>
#include <vector>

#include "ir/expr.h"
#include "ir/term.h"
#include "support/arena.h"

namespace gapps::reduction {

// 32 bytes: a deep reduction makes one per pair per enclosing `if` and a wide
// one per pair per cross product, O(pairs x depth) nodes, and the first touch
// of their memory (page faults, zeroing) is a large share of the run
// (bench/results/history.md). So the kinds' operands share storage: a Leaf's
// term, an And's (a, b), a Guard's (dom, ndom).
struct CondNode {
  enum Kind : uint8_t { True, Leaf, And, Guard, Any } kind = True;
  bool ground = true;
  bool product = false;  // And: made by a cross product
  // A Guard is in the tree outside any guard's alternatives: only then does the
  // tree's lowering depend on the mode (`real`, guards kept or dropped).
  bool hasGuard = false;
  // A ground node's lowering, once made (kUnlowered before): [0] with droppable
  // guards dropped, [1] with every guard. Kept here rather than in a map: the
  // end of a deep reduction looks up every node of every pair's tree.
  mutable NodeId lowered[2] = {kUnlowered, kUnlowered};
  union {
    const Term* term = nullptr;            // Leaf
    const CondNode* a;                     // And
    const CondNode* const* dom;            // Guard: ¬(dom[0] ∨ .. ∨ dom[ndom-1]); Any: the disjunction
  };
  union {
    const CondNode* b = nullptr;  // And
    size_t ndom;                  // Guard, Any
  };
  static constexpr NodeId kUnlowered = -2;
};
static_assert(sizeof(CondNode) <= 32, "CondNode: see the comment on its size");

// Makes the nodes of condition trees and owns them.
class Conditions {
public:
  explicit Conditions(TermArena& terms) : terms_(terms), true_(node(CondNode{})) {}
  Conditions(const Conditions&) = delete;
  Conditions& operator=(const Conditions&) = delete;

  // The one True node: every unconditional pair's condition.
  const CondNode* trueNode() const { return true_; }
  const CondNode* node(CondNode n) { return nodes_.make(n); }
  const CondNode* leaf(const Term* t) {
    CondNode n;
    n.kind = CondNode::Leaf;
    n.term = t;
    n.ground = t->ground;
    return node(std::move(n));
  }
  const CondNode* conj(const CondNode* a, const CondNode* b, bool product) {
    // A product node's one effect beyond the conjunction is the mode it lowers
    // its operands in (collectAnd), which a tree without guards ignores: so a
    // cross product with an unconditional side makes no node (most of the
    // products of a wide conjunction, whose `do` goals have no condition).
    if (a->kind == CondNode::True && (!product || !b->hasGuard)) return b;
    if (b->kind == CondNode::True && (!product || !a->hasGuard)) return a;
    return andNode(a, b, product);
  }
  // Built in place: the hottest allocation of a deep reduction (O(1)).
  const CondNode* andNode(const CondNode* a, const CondNode* b, bool product) {
    CondNode* n = new (nodes_.alloc(1)) CondNode;
    n->kind = CondNode::And;
    n->a = a;
    n->b = b;
    n->product = product;
    n->ground = a->ground && b->ground;
    n->hasGuard = a->hasGuard || b->hasGuard;
    return n;
  }
  // ¬(dom[0] ∨ .. ∨ dom[n-1]), a prio guard: the alternatives are copied.
  const CondNode* guard(const std::vector<const CondNode*>& dom);
  // dom[0] ∨ .. ∨ dom[n-1], never dropped: the domain of a product's part
  // (a prio's guard of a product says the product applies, not one pair).
  const CondNode* any(const std::vector<const CondNode*>& dom);
  // The condition tree with every leaf resolved under env; ground parts shared.
  // O(nodes not ground) new nodes.
  const CondNode* subst(const CondNode* c, Env env);

private:
  TermArena& terms_;
  ArrayArena<CondNode> nodes_;
  ArrayArena<const CondNode*> domArena_;
  const CondNode* true_;
};

}  // namespace gapps::reduction
