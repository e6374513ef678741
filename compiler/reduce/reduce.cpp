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
#include "reduce/reduce.h"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include <absl/container/flat_hash_map.h>
#include <absl/container/flat_hash_set.h>
#include <absl/container/inlined_vector.h>

#include "support/arena.h"
#include "reduce/lower_rex.h"

namespace gapps {

namespace {

// 32 bytes: a deep reduction makes one per pair per enclosing `if` and a wide
// one per pair per cross product, millions at 100,000 pairs, and the first
// touch of that memory (page faults, zeroing) was a large share of the run. So
// the kinds' operands share storage: a Leaf's term, an And's (a, b), a Guard's
// (dom, ndom).
struct CondNode {
  enum Kind : uint8_t { True, Leaf, And, Guard } kind = True;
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
    const CondNode* const* dom;            // Guard: ¬(dom[0] ∨ .. ∨ dom[ndom-1])
  };
  union {
    const CondNode* b = nullptr;  // And
    size_t ndom;                  // Guard
  };
  static constexpr NodeId kUnlowered = -2;
};
static_assert(sizeof(CondNode) <= 32, "CondNode: see the comment on its size");

struct OriginRec {
  const Term* goal;  // nullptr: the top goal
  Loc ruleLoc;
  Loc formLoc;
};

// Plain data, copied freely: `act` is an immutable array of one term (or
// nullptr, ⊥) per field, in actArena_.
struct RawPair {
  Env env;
  const CondNode* cond;
  const Term* const* act;
  const OriginRec* origin;
  uint64_t set = 0;  // bit i: act[i] is set (with at most 64 fields; see combine)
};
using Pairs = std::vector<RawPair>;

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

bool anyEnv(const Pairs& ps) {
  return std::any_of(ps.begin(), ps.end(), [](const RawPair& p) { return p.env != nullptr; });
}

Seq leafSeq(const RawPair& p) {
  auto n = std::make_shared<SeqNode>();
  n->size = 1;
  n->anyEnv = p.env;
  n->one = p;
  return n;
}
Seq leafSeq(Pairs ps) {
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
  bool anyEnv() const { return seq ? seq->anyEnv : gapps::anyEnv(pairs); }
  Seq toSeq() && { return seq ? std::move(seq) : leafSeq(std::move(pairs)); }
};

// The pairs of a result in a row (Reducer::view).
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

struct LimitError {};

// Goals nested in one derivation (eval() calls within eval() calls). A goal
// term nests at most kMaxTermDepth (term.h), and each rule application adds a
// few levels; past this the reduction stops with an error instead of
// overflowing the C++ stack (compile.cpp gives the compilation a large one).
constexpr int kMaxGoalNesting = 2 * kMaxTermDepth;

struct NestGuard {
  explicit NestGuard(int& n) : n_(n) { ++n_; }
  ~NestGuard() { --n_; }
  NestGuard(const NestGuard&) = delete;
  NestGuard& operator=(const NestGuard&) = delete;
  int& n_;
};

class Reducer {
public:
  Reducer(std::shared_ptr<const Module> mod, TermArena& terms, DiagEngine& diags, const ReduceOptions& opts)
      : mod_(*mod), terms_(terms), diags_(diags), opts_(opts), prog_(std::make_unique<Program>()),
        lower_(mod_, prog_->dag, terms_, diags_) {
    prog_->module = std::move(mod);
    trueNode_ = node(CondNode{});
    notSym_ = terms_.sym("not", Loc{});
    eqSym_ = terms_.sym("=", Loc{});
    for (size_t i = 0; i < kFormCount; ++i) formNames_[i] = terms_.intern(kFormText[i]);
    maintName_ = formNames_[static_cast<size_t>(Form::Maint)];
    terms_.enableGrowthChecks();  // from here on terms are built by substitution: term.h
    for (const FieldDecl& f : mod_.fields) fieldTypes_.push_back(f.type.valueType());
    buildRuleIndex();
  }

  // ---- rule index ----------------------------------------------------------
  //
  // A goal can unify only with heads of its kind whose pattern has the same
  // principal functor (symbol, number, string, or list head and length), so the
  // single-head rules are indexed by that key; rules whose pattern (or list head)
  // is a variable match any goal and are in every list. Without the index each
  // goal tried every rule: O(goals x rules), quadratic in the program. Building
  // it is O(rules x distinct keys) at worst, O(rules) in the usual case of few
  // variable patterns; lists keep source order.
  // The key: kind (with ach/maint), then the symbol or string (interned, so its
  // address names it), the integer, or the list's length and head symbol. A list
  // whose head is neither a symbol nor a variable gets no key (its rule is tried
  // on every goal), which is rare and only slower. O(1), no allocation.
  struct PatKey {
    int kind = 0;
    const std::string* name = nullptr;
    i128 ival = 0;
    size_t len = 0;
    bool operator==(const PatKey& o) const {
      return kind == o.kind && name == o.name && ival == o.ival && len == o.len;
    }
  };
  struct PatKeyHash {
    size_t operator()(const PatKey& k) const {
      size_t h = std::hash<const void*>()(k.name) ^ (static_cast<size_t>(k.kind) * 0x9e3779b97f4a7c15ULL);
      h ^= std::hash<uint64_t>()(static_cast<uint64_t>(k.ival)) + (h << 6) + (h >> 2);
      return h ^ (k.len * 0x100000001b3ULL);
    }
  };
  static std::optional<PatKey> patternKey(bool maint, const Term* t, Env env) {
    t = TermArena::walk(t, env);
    PatKey k;
    k.kind = (maint ? 8 : 0) + static_cast<int>(t->kind);
    switch (t->kind) {
      case TermKind::Var: return std::nullopt;
      case TermKind::Sym:
      case TermKind::Str: k.name = t->name; return k;
      case TermKind::Int: k.ival = t->ival; return k;
      case TermKind::List: {
        k.len = t->size();
        if (t->size() == 0) return k;
        const Term* h = TermArena::walk(t->kids[0], env);
        if (h->kind != TermKind::Sym) return std::nullopt;
        k.name = h->name;
        return k;
      }
    }
    return std::nullopt;
  }
  void buildRuleIndex() {
    std::unordered_map<PatKey, std::vector<size_t>, PatKeyHash> byKey;
    std::vector<PatKey> order;  // keys in order of first appearance: a deterministic build
    for (size_t i = 0; i < mod_.rules.size(); ++i) {
      const GoalHead& h = mod_.rules[i].heads[0];
      auto k = patternKey(h.maint, h.pattern, nullptr);
      if (k) {
        auto& v = byKey[*k];
        if (v.empty()) order.push_back(*k);
        v.push_back(i);
      } else {
        wildRules_.push_back(i);
      }
      allRules_.push_back(i);
    }
    for (const PatKey& k : order) {
      const std::vector<size_t>& v = byKey[k];
      std::vector<size_t> merged;
      std::merge(v.begin(), v.end(), wildRules_.begin(), wildRules_.end(), std::back_inserter(merged));
      ruleIndex_.emplace(k, std::move(merged));
    }
  }
  // The rules that may match goal g (ach/maint PAT ARGS), in source order.
  const std::vector<size_t>& candidateRules(const Term* g, Env env) const {
    auto k = patternKey(g->kids[0]->name == maintName_, g->kids[1], env);
    if (!k) return allRules_;
    auto it = ruleIndex_.find(*k);
    return it == ruleIndex_.end() ? wildRules_ : it->second;
  }

  std::unique_ptr<Program> run() {
    if (!mod_.topGoal) return std::move(prog_);
    try {
      ctx_ = {nullptr, Loc{}};
      const Term* top = terms_.instantiate(mod_.topGoal, terms_.freshVars(mod_.topVars));
      finish(eval(top, nullptr).toSeq());
    } catch (const LimitError&) {
    }
    return std::move(prog_);
  }

private:
  // ---- building blocks -----------------------------------------------------

  const CondNode* node(CondNode n) {
    return nodes_.make(n);
  }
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
  const CondNode* guard(const std::vector<const CondNode*>& dom) {
    CondNode n;
    n.kind = CondNode::Guard;
    n.ground = true;
    n.hasGuard = true;
    for (const CondNode* d : dom) n.ground = n.ground && d->ground;
    n.dom = domArena_.copy(dom.data(), dom.size());
    n.ndom = dom.size();
    return node(std::move(n));
  }
  // The condition tree with every leaf resolved under env; ground parts shared.
  const CondNode* subst(const CondNode* c, Env env) {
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
    }
    return c;
  }
  // ---- pair sequences (SeqNode) --------------------------------------------

  // The pairs of r, each with c conjoined on the left of its condition: in
  // place if r is small and eager, else a Wrap, O(1).
  Res wrap(const CondNode* c, Res r) {
    if (c == trueNode_ || r.size() == 0) return r;  // conj(true, x) is x
    if (!r.seq && r.pairs.size() <= kEager) {
      for (RawPair& p : r.pairs) p.cond = conj(c, p.cond, false);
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
  // Appends the pairs of s to out, each Wrap's condition joined by conj, inner
  // ones first: the trees an eager reduction built. O(pairs x Wraps above them).
  void append(const SeqNode* s, Pairs& out) {
    switch (s->kind) {
      case SeqNode::Leaf: out.insert(out.end(), s->leafPairs(), s->leafPairs() + s->size); return;
      case SeqNode::Cat:
        for (const Seq& k : s->kids) append(k.get(), out);
        return;
      case SeqNode::Wrap: {
        const size_t at = out.size();
        append(s->kids[0].get(), out);
        for (size_t i = at; i < out.size(); ++i) out[i].cond = conj(s->cond, out[i].cond, false);
        return;
      }
    }
  }
  Pairs materialize(const Seq& s) {
    Pairs out;
    if (!s) return out;
    out.reserve(s->size);
    append(s.get(), out);
    return out;
  }
  Pairs take(Res r) { return r.seq ? materialize(r.seq) : std::move(r.pairs); }
  // The pairs of r in a row, valid while r is: a vector's or a Leaf's in place
  // (no copy: most operands of a cross product), any other sequence
  // materialized into r first.
  PairSpan view(Res& r) {
    if (r.seq && r.seq->kind != SeqNode::Leaf) r = Res{materialize(r.seq), nullptr};
    if (!r.seq) return {r.pairs.data(), r.pairs.size()};
    return {r.seq->leafPairs(), r.seq->size};
  }

  const OriginRec* origin(Loc formLoc) {
    return origins_.make(OriginRec{ctx_.goal, ctx_.ruleLoc, formLoc});
  }
  std::vector<std::pair<Loc, std::string>> chainNotes() {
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
  void checkSize(size_t n, const Term* g) {
    if (n <= opts_.maxPairs) return;
    diags_.error(g->loc,
                 fmt::format("the program of '{}' grows past {} pairs (--max-pairs)", shortText(g), opts_.maxPairs),
                 chainNotes());
    throw LimitError{};
  }
  // Stops once a term has grown past the limits of term.h, reporting at `at`
  // (unless the Rex lowering reported it first).
  // O(1) unless it stops: the text of `goal` is made only for the message.
  void checkGrowth(Loc at, const char* what, const Term* goal = nullptr) {
    if (!terms_.overflowed()) return;
    if (terms_.takeOverflowReport()) {
      std::string where = goal ? fmt::format("the reduction of '{}'", shortText(goal)) : std::string(what);
      diags_.error(at,
                   fmt::format("a term grows past {} levels of nesting or {} nodes in {} (a rule that wraps its "
                               "variables, or uses one twice, at each step without end?)",
                               kMaxTermDepth, kMaxTermSize, where),
                   chainNotes());
    }
    throw LimitError{};
  }
  // A goal as the user wrote it: (ach P) for an ach with no Rex arguments.
  // `limit`: the text may stop once it is longer (shortText), so that naming a
  // deep goal costs O(limit), not O(size of the goal).
  std::string goalText(const Term* g, size_t limit = SIZE_MAX) const {
    if (g->kind != TermKind::List) return toString(g, limit);
    const Form f = formOf(g);
    const std::string& h = g->head();
    if ((f == Form::Ach || f == Form::Maint) && g->size() == 3 && g->kids[2]->size() == 0)
      return "(" + h + " " + toString(g->kids[1], limit) + ")";
    if (f == Form::And || f == Form::Or || f == Form::Not || f == Form::Prio || f == Form::PrioAnd) {
      std::string s = "(" + h;
      for (size_t i = 1; i < g->size() && s.size() <= limit; ++i) s += " " + goalText(g->kids[i], limit);
      return s + ")";
    }
    return toString(g, limit);
  }
  std::string shortText(const Term* g) const {
    std::string s = goalText(g, 121);
    if (s.size() > 120) s = s.substr(0, 117) + "...";
    return s;
  }
  const Term* mk(std::vector<const Term*> kids, Loc loc) { return terms_.list(std::move(kids), loc); }

  // The goal form of g, by the address of its interned head symbol: eval()
  // dispatches on every goal of every derivation, and string compares there
  // were a measurable share of the reduction.
  enum class Form { Do, And, Or, Not, If, Ach, Maint, Prio, PrioAnd, Empty, Other };
  static constexpr size_t kFormCount = 10;
  static constexpr const char* kFormText[kFormCount] = {"do",   "and",   "or",   "not",      "if",
                                                        "ach",  "maint", "prio", "prio-and", "%empty"};
  Form formOf(const Term* g) const {
    if (g->kind != TermKind::List || g->kids.empty() || g->kids[0]->kind != TermKind::Sym) return Form::Other;
    const std::string* h = g->kids[0]->name;
    for (size_t i = 0; i < kFormCount; ++i)
      if (formNames_[i] == h) return static_cast<Form>(i);
    return Form::Other;
  }

  // ---- evaluation ----------------------------------------------------------

  Res eval(const Term* g, Env env) {
    NestGuard nest(evalNesting_);
    if (evalNesting_ > kMaxGoalNesting) nestedTooDeep(g);
    const Form f = formOf(g);
    if (f == Form::Do) return evalDo(g, env);
    if (f == Form::And) return evalAnd(g, env);
    if (f == Form::Or) return evalOr(g, env);
    if (f == Form::Not) {
      const Term* n = negate(g->kids[1], g->loc);
      return n ? eval(n, env) : Res{};
    }
    if (f == Form::If) return evalIf(g, env);
    if (f == Form::Ach || f == Form::Maint) return evalGoal(g, env);
    if (f == Form::Prio) return evalPrio(g, {g->kids.begin() + 1, g->kids.end()}, env);
    if (f == Form::PrioAnd) return evalPrioAnd(g, env);
    if (f == Form::Empty) return {};
    diags_.error(g->loc, fmt::format("internal: unknown goal form '{}'", g->head()));
    return {};
  }
  // eval() is on the stack twice per rule application, so every form with
  // locals of its own has a function of its own: a deep derivation's stack is
  // the sum of these frames (under AddressSanitizer, several times larger).

  [[noreturn]] void nestedTooDeep(const Term* g) {
    diags_.error(g->loc, fmt::format("goals nested deeper than {} levels in the reduction", kMaxGoalNesting),
                 chainNotes());
    throw LimitError{};
  }

  Res evalOr(const Term* g, Env env) {
    ResBuilder out;
    for (size_t i = 1; i < g->size(); ++i) {
      Res p = eval(g->kids[i], env);
      checkSize(out.size + p.size(), g);
      out.add(std::move(p));
    }
    return out.done();
  }

  Res evalPrioAnd(const Term* g, Env env) {
    // (prio (and G1 .. Gn) (and G1 .. Gn-1) .. G1), each and folded left
    std::vector<const Term*> alts;
    for (size_t n = g->size() - 1; n >= 1; --n) {
      const Term* acc = g->kids[1];
      for (size_t i = 2; i <= n; ++i) acc = mk({terms_.sym("and", g->loc), acc, g->kids[i]}, g->loc);
      alts.push_back(acc);
    }
    return evalPrio(g, alts, env);
  }

  Res evalDo(const Term* g, Env env) {
    const size_t f = static_cast<size_t>(g->kids[1]->ival);
    const Term** act = actArena_.alloc(mod_.fields.size());
    std::fill(act, act + mod_.fields.size(), nullptr);
    act[f] = g->kids[2];
    return Res{{RawPair{env, trueNode_, act, origin(g->loc), f < 64 ? uint64_t{1} << f : 0}}, nullptr};
  }

  // The goal (not g), pushed one level inward; nullptr for the empty program.
  const Term* negate(const Term* g, Loc at) {
    const std::string& h = g->head();
    const Term* notS = terms_.sym("not", g->loc);
    auto neg = [&](const Term* x) { return mk({notS, x}, x->loc); };
    if (h == "do" || h == "%empty") return nullptr;
    if (h == "not") return g->kids[1];
    if (h == "and") return mk({terms_.sym("or", g->loc), neg(g->kids[1]), neg(g->kids[2])}, g->loc);
    if (h == "or") {
      const Term* acc = neg(g->kids[1]);
      for (size_t i = 2; i < g->size(); ++i) acc = mk({terms_.sym("and", g->loc), acc, neg(g->kids[i])}, g->loc);
      return acc;
    }
    if (h == "if") {
      std::vector<const Term*> k = {g->kids[0], g->kids[1], neg(g->kids[2])};
      if (g->size() == 4) k.push_back(neg(g->kids[3]));
      return mk(std::move(k), g->loc);
    }
    if (h == "ach" || h == "maint") {
      const Term* p = g->kids[1];
      const Term* np = (p->head() == "not" && p->size() == 2) ? p->kids[1] : mk({notS, p}, p->loc);
      return mk({terms_.sym(h == "ach" ? "maint" : "ach", g->kids[0]->loc), np, g->kids[2]}, g->loc);
    }
    diags_.error(at, fmt::format("'not' cannot be applied to '{}': negate its goals instead", h),
                 {{g->loc, "the goal negated"}});
    return nullptr;
  }

  Res evalIf(const Term* g, Env env) {
    const Term* c = g->kids[1];
    int decided = -1;  // a ground condition that is constant decides the branch now
    if (c->ground) {
      NodeId n = lower_.lowerBool(c);
      if (n != kNoNode && prog_->dag.isConst(n)) decided = prog_->dag.isTrue(n) ? 1 : 0;
    }
    ResBuilder out;
    if (decided != 0) {
      Res a = eval(g->kids[2], env);
      out.add(wrap(decided == 1 ? trueNode_ : leaf(c), std::move(a)));
    }
    if (g->size() == 4 && decided != 1) {
      Res b = eval(g->kids[3], env);
      const CondNode* l = decided == 0 ? trueNode_ : leaf(mk({notSym_, c}, c->loc));
      checkSize(out.size + b.size(), g);
      out.add(wrap(l, std::move(b)));
    }
    return out.done();
  }

  Res evalPrio(const Term* g, const std::vector<const Term*>& alts, Env env) {
    Pairs out;
    const CondNode* guards = trueNode_;
    for (size_t i = 0; i < alts.size(); ++i) {
      Res ps = eval(alts[i], env);  // p points into it
      const PairSpan p = view(ps);
      std::vector<const CondNode*> dom;
      if (i + 1 < alts.size())
        for (const RawPair& q : p) dom.push_back(subst(q.cond, q.env));
      checkGrowth(g->loc, "a 'prio'");
      checkSize(out.size() + p.n, g);
      for (RawPair q : p) {
        q.cond = conj(guards, q.cond, false);
        out.push_back(q);
      }
      if (!dom.empty()) guards = conj(guards, guard(std::move(dom)), false);
    }
    return Res{std::move(out), nullptr};
  }

  Res evalAnd(const Term* g, Env env) {
    const Term* A = g->kids[1];
    const Term* B = g->kids[2];
    auto isGoal = [this](const Term* t) {
      Form f = formOf(t);
      return f == Form::Ach || f == Form::Maint;
    };
    if (!mod_.conjRules.empty() && isGoal(A) && isGoal(B)) {
      ResBuilder out;
      bool any = false;
      for (const GoalRule& r : mod_.conjRules) {
        for (int order = 0; order < 2; ++order) {
          const Term* x = order == 0 ? A : B;
          const Term* y = order == 0 ? B : A;
          int base = terms_.freshVars(r.nvars);
          Env e = env;
          if (!matchHead(r.heads[0], x, base, e) || !matchHead(r.heads[1], y, base, e)) continue;
          any = true;
          Res p = applyRule(r, g, base, e, env);
          checkSize(out.size + p.size(), g);
          out.add(std::move(p));
          break;  // each rule at most once
        }
      }
      if (any) return out.done();
    }
    Res sa = eval(A, env);  // pa points into it
    const PairSpan pa = view(sa);
    Pairs out;
    // B is evaluated once per distinct binding environment of A's pairs. Most
    // often all share one, which needs no map (a map and a vector grown pair by
    // pair were three allocations per `and`).
    std::optional<Res> b0;  // pb0 points into it
    PairSpan pb0;
    Env e0 = nullptr;
    absl::flat_hash_map<Env, Pairs> byEnv;  // the environments after the first
    const OriginRec* orig = origin(g->loc);
    for (const RawPair& p : pa) {
      PairSpan pb;  // valid until the next emplace (a flat map moves its values)
      if (!b0) {
        e0 = p.env;
        b0 = eval(B, p.env);
        pb = pb0 = view(*b0);
        out.reserve(std::min<size_t>(pa.n * pb.n, 4096));  // most products keep most pairs
      } else if (p.env == e0) {
        pb = pb0;
      } else {
        auto it = byEnv.find(p.env);
        if (it == byEnv.end()) it = byEnv.emplace(p.env, take(eval(B, p.env))).first;
        pb = {it->second.data(), it->second.size()};
      }
      for (const RawPair& q : pb) {
        RawPair r;
        if (!combine(p, q, orig, r)) continue;
        checkSize(out.size() + 1, g);
        out.push_back(std::move(r));
      }
    }
    return Res{std::move(out), nullptr};
  }

  // One pair of a cross product; false if it is unmergeable at compile time.
  bool combine(const RawPair& p, const RawPair& q, const OriginRec* orig, RawPair& r) {
    r.env = q.env;
    r.origin = orig;
    r.cond = conj(p.cond, q.cond, true);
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
        if (!mergeField(i, p.act[i], q.act[i], orig, r, buf[i])) return false;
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
      if (!mergeField(i, a, b, orig, r, act[i])) return false;
    }
    return true;
  }

  // Field i set on both sides (a, b): its mergeability test joins r.cond and its
  // merged value goes to out; false if unmergeable at compile time.
  bool mergeField(size_t i, const Term* a, const Term* b, const OriginRec* orig, RawPair& r, const Term*& out) {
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
          if (n == kNoNode || !prog_->dag.isTrue(n)) r.cond = conj(r.cond, leaf(test), false);
        } else {
          r.cond = conj(r.cond, leaf(test), false);
        }
      }
      out = mf.body ? mergeBody(mf, a, b) : a;
    }
    return true;
  }

  // The decided outcomes of the default mergeability test (equal values) by the
  // operands' addresses: a cross product merges the same two action terms once
  // per pair of pairs, and the test (resolve, two lowerings, each a hash lookup)
  // was a large share of a wide conjunction. Exact: the test is a function of
  // (field, a, b, env), and a repeat of it makes no node and no message (the
  // lowerings are cached). Direct-mapped, O(1); a collision only recomputes.
  struct MergeSeen {
    enum Outcome : uint8_t { Unknown, Same, Never };
    const Term* a = nullptr;
    const Term* b = nullptr;
    Env env = nullptr;
    size_t field = 0;
    Outcome outcome = Unknown;
  };
  static constexpr size_t kMergeSeen = 1024;
  // The slot of (i, a, b, env): the entry if it holds them, else the slot reset.
  MergeSeen* mergeSeen(size_t i, const Term* a, const Term* b, Env env) {
    size_t h = reinterpret_cast<uintptr_t>(a) * 0x9e3779b97f4a7c15ULL;
    h ^= reinterpret_cast<uintptr_t>(b) * 0xc2b2ae3d27d4eb4fULL;
    h ^= reinterpret_cast<uintptr_t>(env) * 0x165667b19e3779f9ULL;
    h ^= i * 0x27d4eb2f165667c5ULL;
    MergeSeen& m = mergeSeen_[(h >> 40) % kMergeSeen];
    if (m.a != a || m.b != b || m.env != env || m.field != i) m = MergeSeen{};
    return &m;
  }

  const Term* mergeBody(const MergeDef& d, const Term* a, const Term* b) {
    int base = terms_.freshVars(d.nvars);
    Env e = terms_.bind(terms_.bind(nullptr, base, a), base + 1, b);
    const Term* r = terms_.instantiateResolved(d.body, base, e);
    checkGrowth(d.loc, "a merge");
    return r;
  }

  // Unifies a rule head (template, renamed to `base`) with the goal (ach PAT [ARGS])
  // and binds the head's Rex parameters to the goal's argument expressions.
  bool matchHead(const GoalHead& h, const Term* goal, int base, Env& env) {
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
  Res applyRule(const GoalRule& r, const Term* goal, int base, Env e, Env callerEnv) {
    const Term* body = terms_.instantiateResolved(r.body, base, e);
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

  Res evalGoal(const Term* g, Env env) {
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
    for (size_t ri : candidateRules(g, env)) {
      const GoalRule& r = mod_.rules[ri];
      int base = terms_.freshVars(r.nvars);
      Env e = env;
      if (!matchHead(r.heads[0], g, base, e)) continue;
      matched = true;
      Res p = applyRule(r, g, base, e, env);
      checkSize(out.size + p.size(), g);
      out.add(std::move(p));
    }
    if (rg->ground)
      groundOnChain_.erase(rg);
    else
      onChain_.erase(key);
    if (!matched)
      diags_.report({Severity::Warning, g->loc, fmt::format("no rule matches the goal '{}'", shortText(rg)),
                     chainNotes(), "a goal that no rule matches"});
    Res res = out.done();
    if (res.size() == 0) prog_->emptyGoals.push_back({goalText(rg), g->loc, !matched});
    if (rg->ground) return memoize(g, rg, std::move(res), env);
    return res;
  }
  // Nothing outside can bind a variable made inside a ground goal's reduction,
  // so its pairs are closed over their own bindings and memoized. A pair
  // without bindings is closed already (subst and resolve are the identity): a
  // result without any is memoized as it is, a large one in O(1). Deep chains
  // of ground goals are all such.
  Res memoize(const Term* g, const Term* rg, Res res, Env env) {
    if (res.anyEnv()) {
      Pairs ps = take(std::move(res));
      for (RawPair& p : ps) {
        if (!p.env) continue;
        p.cond = subst(p.cond, p.env);
        p.act = resolveActs(p.act, p.env);
        if (p.origin->goal && !p.origin->goal->ground) {
          p.origin =
              origins_.make(OriginRec{terms_.resolve(p.origin->goal, p.env), p.origin->ruleLoc, p.origin->formLoc});
        }
        p.env = nullptr;
      }
      res = Res{std::move(ps), nullptr};
    }
    checkGrowth(g->loc, "a goal", g);
    if (!res.seq && res.pairs.size() > kEager) res = Res{{}, std::move(res).toSeq()};
    return memoHit(memo_.emplace(rg, std::move(res)).first->second, env);
  }
  // A memoized (closed) result handed to a caller under env: its pairs carry
  // env on, for what follows them in a cross product. O(1) for a large result
  // without bindings, else a copy.
  Res memoHit(const Res& m, Env env) {
    if (m.seq && !env) return m;
    Pairs ps = m.seq ? materialize(m.seq) : m.pairs;
    for (RawPair& p : ps) p.env = env;
    return Res{std::move(ps), nullptr};
  }

  // The action array with every term resolved under env: act itself when no
  // term changes (O(fields), no allocation), else a new array.
  const Term* const* resolveActs(const Term* const* act, Env env) {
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

  // ---- the end: resolve, lower, drop false pairs ---------------------------

  NodeId lowerCond(const CondNode* c, Env env, bool real) {
    if (c->ground) {
      NodeId& slot = c->lowered[real ? 1 : 0];
      if (slot == CondNode::kUnlowered) slot = lowerCondUncached(c, env, real);
      return slot;
    }
    return lowerCondUncached(c, env, real);
  }
  // Lowers the operands of the and-tree at c, left to right, onto opsStack_.
  // Stops at the first error or false operand: returns false with *stop set to it.
  bool collectAnd(const CondNode* c, Env env, bool real, NodeId* stop) {
    const bool r = real || c->product;
    return pushOperand(c->a, env, r, stop) && pushOperand(c->b, env, r, stop);
  }
  // One operand of an and-tree: an And is opened unless it is ground and already lowered.
  bool pushOperand(const CondNode* k, Env env, bool real, NodeId* stop) {
    if (k->kind == CondNode::And && !(k->ground && k->lowered[real ? 1 : 0] != CondNode::kUnlowered))
      return collectAnd(k, env, real, stop);
    NodeId n = lowerCond(k, env, real);
    if (n == kNoNode || prog_->dag.isFalse(n)) {
      *stop = n;
      return false;
    }
    opsStack_.push_back(n);
    return true;
  }
  // The conjunction of the operands on opsStack_ above `at`, popped; `stop` if
  // collecting them stopped. One vector of the exact size per condition rather
  // than one grown operand by operand.
  NodeId popAnd(size_t at, bool ok, NodeId stop) {
    std::vector<NodeId> ops(opsStack_.begin() + static_cast<ptrdiff_t>(at), opsStack_.end());
    opsStack_.resize(at);
    if (!ok) return stop;
    return prog_->dag.mkAnd(std::move(ops));
  }
  NodeId lowerCondUncached(const CondNode* c, Env env, bool real) {
    ExprDag& dag = prog_->dag;
    switch (c->kind) {
      case CondNode::True: return dag.trueNode();
      case CondNode::Leaf: return lowerTerm(c->term, env, true);
      case CondNode::And: {
        // The operands of the whole and-tree, then one mkAnd: a condition of k
        // conjuncts costs O(k). (An mkAnd per And node re-flattens its right
        // operand, up to kFlatten operands, at every level: O(k x kFlatten) time
        // and as many DAG nodes per pair, which dominated deep reductions.)
        // The operands go on opsStack_ above `at` (a nested lowering, of a
        // guard's alternatives, works above them and pops its own).
        const size_t at = opsStack_.size();
        NodeId stop = kNoNode;
        const bool ok = collectAnd(c, env, real, &stop);
        return popAnd(at, ok, stop);
      }
      case CondNode::Guard: {
        if (!real) return dag.trueNode();
        std::vector<NodeId> d;
        for (size_t i = 0; i < c->ndom; ++i) {
          const CondNode* x = c->dom[i];
          NodeId n = lowerCond(x, env, true);
          if (n == kNoNode) return kNoNode;
          d.push_back(n);
        }
        return dag.mkNot(dag.mkOr(std::move(d)));
      }
    }
    return kNoNode;
  }

  NodeId lowerTerm(const Term* t, Env env, bool isBool) {
    const Term* r = terms_.resolve(t, env);
    checkGrowth(t->loc, "a Rex expression");
    if (!r->ground) {
      const Term* v = firstVar(r, nullptr);
      diags_.error(v ? v->loc : t->loc,
                   fmt::format("compile-time variable '{}' is never bound in the derivation of this pair",
                               v && v->name ? *v->name : "?"),
                   r == v ? std::vector<std::pair<Loc, std::string>>{}
                          : std::vector<std::pair<Loc, std::string>>{{t->loc, fmt::format("in '{}'", shortText(r))}});
      return kNoNode;
    }
    return isBool ? lower_.lowerBool(r) : lower_.lower(r);
  }

  NodeId lowerAction(const Term* t, Env env, size_t field) {
    const FieldDecl& f = mod_.fields[field];
    const Term* r = terms_.resolve(t, env);
    // A bool field takes the literals 0 and 1 too; any other value must have the
    // field's type, which is checked here for a message that names the field.
    const bool literal01 = r->kind == TermKind::Int && (r->ival == 0 || r->ival == 1);
    NodeId n = lowerTerm(t, env, f.type.kind == VType::Bool && literal01);
    if (n == kNoNode) return n;
    const ValueType& vt = prog_->dag.node(n).type;
    if (vt.kind != f.type.kind) {
      const char* want = f.type.kind == VType::Bool ? "bool" : f.type.kind == VType::Str ? "a string" : "an integer";
      diags_.error(r->loc, fmt::format("field '{}' of type {} takes {}, but '{}' is {}", f.name, f.type.str(), want,
                                       shortText(r),
                                       vt.kind == VType::Bool ? "bool" : vt.kind == VType::Str ? "a string" : "an integer"));
      return kNoNode;
    }
    if (vt.kind == VType::Int) {
      const ValueType& ft = fieldTypes_[field];
      // The message is a function of (r, field): a term shared by many pairs
      // (a memoized goal's action, a cross product's copies) is formatted once,
      // not once per pair only for the engine to drop the duplicate.
      if ((vt.lo < ft.lo || vt.hi > ft.hi) && fitWarned_.insert({r, field}).second)
        diags_.report({Severity::Warning, r->loc,
                       fmt::format("the value '{}' in [{}, {}] does not fit field '{}' of type {}: it is "
                                   "stored modulo 2^{}",
                                   shortText(r), toString(vt.lo), toString(vt.hi), f.name, f.type.str(),
                                   f.type.width),
                       {}, "a value that does not fit its field", true, vt.lo, vt.hi});
    }
    return n;
  }

  // The text of a pair's goal and its head (Origin::head). Pairs of a memoized
  // goal share its (ground, resolved once) goal term, so both are made once per
  // goal term, not once per pair.
  const std::pair<std::string, std::string>& originText(const Term* goal) {
    auto it = originText_.find(goal);
    if (it == originText_.end()) it = originText_.emplace(goal, std::make_pair(goalText(goal), goalHead(goal))).first;
    return it->second;
  }
  static std::string atomText(const Term* t) {
    while (t->isList() && t->size() > 0) t = t->kids[0];
    if (t->kind == TermKind::Int) return toString(t->ival);
    return t->name ? *t->name : std::string();
  }
  std::string goalHead(const Term* g) const {
    const Form f = formOf(g);
    if ((f == Form::Ach || f == Form::Maint) && g->size() > 1) return g->head() + "_" + atomText(g->kids[1]);
    if (f == Form::And && g->size() > 1) {
      std::string s;
      for (size_t i = 1; i < g->size(); ++i) s += (i > 1 ? "_and_" : "") + goalHead(g->kids[i]);
      return s;
    }
    return atomText(g);
  }

  // The program: the pairs of the top goal's sequence in order, each lowered.
  void finish(const Seq& top) {
    WrapStack wraps;
    if (top) finishSeq(*top, wraps);
    buildStringTables();
  }
  // The conditions of the Wraps above the part of the sequence being finished,
  // outermost first, and the lowerings of their longest prefix of ground leaves
  // that lowered to neither false nor an error. Every pair below shares that
  // prefix: a pair under k Wraps copies it (O(k) words) rather than making k
  // calls, which were a fifth of a deep reduction.
  struct WrapStack {
    std::vector<const CondNode*> conds;
    std::vector<NodeId> lowered;  // of conds[0 .. lowered.size())
    void push(const CondNode* c) { conds.push_back(c); }
    void pop() {
      conds.pop_back();
      if (lowered.size() > conds.size()) lowered.pop_back();
    }
  };
  void finishSeq(const SeqNode& s, WrapStack& wraps) {
    switch (s.kind) {
      case SeqNode::Leaf:
        for (const RawPair* p = s.leafPairs(); p != s.leafPairs() + s.size; ++p) finishPair(*p, lowerUnder(wraps, *p));
        return;
      case SeqNode::Cat:
        for (const Seq& k : s.kids) finishSeq(*k, wraps);
        return;
      case SeqNode::Wrap:
        wraps.push(s.cond);
        finishSeq(*s.kids[0], wraps);
        wraps.pop();
        return;
    }
  }
  // The lowered condition of p under the Wraps w1..wk: what lowerCond gives for
  // the tree conj(w1, conj(w2, .. conj(wk, p.cond))) that materialize would
  // build, in the same order of lowering, without building it: O(k + p's tree).
  NodeId lowerUnder(WrapStack& w, const RawPair& p) {
    const bool own = p.cond->kind != CondNode::True;  // conj(wk, true) is wk
    if (w.conds.empty()) return lowerCond(p.cond, p.env, false);
    if (w.conds.size() == 1 && !own) return lowerCond(w.conds[0], p.env, false);
    const size_t at = opsStack_.size();
    opsStack_.insert(opsStack_.end(), w.lowered.begin(), w.lowered.end());
    NodeId stop = kNoNode;
    bool ok = true;
    for (size_t i = w.lowered.size(); ok && i < w.conds.size(); ++i) {
      const CondNode* c = w.conds[i];
      ok = pushOperand(c, p.env, false, &stop);
      // A ground leaf lowers to one operand, the same for every pair.
      if (ok && i == w.lowered.size() && c->kind == CondNode::Leaf && c->ground) w.lowered.push_back(opsStack_.back());
    }
    if (ok && own) ok = pushOperand(p.cond, p.env, false, &stop);
    return popAnd(at, ok, stop);
  }
  // One pair of the program, its condition c lowered: dropped if c is false or
  // something in it could not be lowered (reported there).
  void finishPair(const RawPair& p, NodeId c) {
    Pair out;
    out.cond = c;
    out.action.reserve(mod_.fields.size());
    bool ok = c != kNoNode;
    for (size_t i = 0; i < mod_.fields.size(); ++i) {
      NodeId a = p.act[i] ? lowerAction(p.act[i], p.env, i) : kNoNode;
      ok = ok && (!p.act[i] || a != kNoNode);
      out.action.push_back(a);
    }
    if (!ok || prog_->dag.isFalse(c)) return;
    const OriginRec* o = p.origin;
    if (o->goal) {
      const auto& [text, head] = originText(terms_.resolve(o->goal, p.env));
      out.origin = {text, o->ruleLoc, o->formLoc, head};
    } else {
      out.origin = {"top-goal", o->ruleLoc, o->formLoc, "top"};
    }
    prog_->pairs.push_back(std::move(out));
  }

  // Each string field's table: its default first, then the strings its actions
  // can take, in order of their first appearance in the source.
  void buildStringTables() {
    const ExprDag& dag = prog_->dag;
    prog_->stringTables.assign(mod_.fields.size(), {});
    for (size_t f = 0; f < mod_.fields.size(); ++f) {
      if (mod_.fields[f].type.kind != VType::Str) continue;
      std::unordered_set<NodeId> seen;
      std::vector<std::string> found;
      std::vector<NodeId> stack;
      for (const Pair& p : prog_->pairs)
        if (p.action[f] != kNoNode) stack.push_back(p.action[f]);
      while (!stack.empty()) {
        NodeId n = stack.back();
        stack.pop_back();
        if (!seen.insert(n).second) continue;
        const Node& nd = dag.node(n);
        if (nd.op == Op::Const && nd.type.kind == VType::Str)
          found.push_back(dag.stringOf(nd.value));
        else if (nd.op == Op::Mux) {
          stack.push_back(nd.args[1]);
          stack.push_back(nd.args[2]);
        }
      }
      const auto& locs = lower_.stringLocs();
      std::sort(found.begin(), found.end(), [&](const std::string& a, const std::string& b) {
        auto ia = locs.find(a), ib = locs.find(b);
        Loc la = ia == locs.end() ? Loc{} : ia->second, lb = ib == locs.end() ? Loc{} : ib->second;
        if (la == lb) return a < b;
        return la < lb;
      });
      std::vector<std::string>& table = prog_->stringTables[f];
      table.push_back(mod_.fields[f].dfltString);
      for (const std::string& s : found)
        if (std::find(table.begin(), table.end(), s) == table.end()) table.push_back(s);
    }
  }

  struct Ctx {
    const Term* goal;
    Loc ruleLoc;
  };
  struct ChainEntry {  // a goal being reduced: its text is made only for a message
    const Term* goal;
    Env env;
    Loc loc;
  };

  const Module& mod_;
  TermArena& terms_;
  DiagEngine& diags_;
  ReduceOptions opts_;
  std::unique_ptr<Program> prog_;
  RexLowering lower_;
  ArrayArena<CondNode> nodes_;
  ArrayArena<const CondNode*> domArena_;
  ArrayArena<const Term*> actArena_;
  ArrayArena<OriginRec> origins_;
  const CondNode* trueNode_;
  const Term* notSym_;
  const Term* eqSym_;
  const std::string* formNames_[kFormCount] = {};
  const std::string* maintName_ = nullptr;
  Ctx ctx_{nullptr, Loc{}};
  std::vector<ChainEntry> chain_;
  std::unordered_set<std::string> onChain_;
  absl::flat_hash_set<const Term*, TermHash, TermEq> groundOnChain_;
  absl::flat_hash_map<const Term*, Res, TermHash, TermEq> memo_;  // small: eager; large: a sequence
  int evalNesting_ = 0;
  absl::flat_hash_map<const Term*, std::pair<std::string, std::string>> originText_;  // goal -> (text, head)
  absl::flat_hash_set<std::pair<const Term*, size_t>> fitWarned_;  // (value, field) warned of in lowerAction
  std::vector<ValueType> fieldTypes_;  // each field's range, made once (lowerAction asks per pair and field)
  std::vector<NodeId> opsStack_;  // collectAnd's operands, a stack of nested lowerings
  std::vector<MergeSeen> mergeSeen_ = std::vector<MergeSeen>(kMergeSeen);
  std::unordered_map<PatKey, std::vector<size_t>, PatKeyHash> ruleIndex_;  // pattern key -> candidate rules
  std::vector<size_t> wildRules_;                                   // rules with a variable pattern
  std::vector<size_t> allRules_;
};

}  // namespace

std::unique_ptr<Program> reduce(std::shared_ptr<const Module> mod, TermArena& terms, DiagEngine& diags,
                                const ReduceOptions& opts) {
  return Reducer(std::move(mod), terms, diags, opts).run();
}

std::vector<std::string> Program::inputNames() const {
  std::vector<std::string> v;
  for (const auto& i : module->inputs) v.push_back(i.name);
  return v;
}

int Program::stringIndex(size_t field, const std::string& s) const {
  const auto& t = stringTables[field];
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] == s) return static_cast<int>(i);
  return -1;
}

}  // namespace gapps
