// The Reducer: the state of one reduction and the members that do its jobs,
// each job in a file of its own (internal to compiler/reduce/):
//
//   reduce.cpp   the goal forms: eval of do, and, or, not, if, prio, prio-and
//                by the form of the goal tree (ir/goal.h), the context of
//                messages (the chain of goals)
//   goals.cpp    ach/maint goals: matching rule heads, applying rules, the
//                memo of ground goals, goals that recur in their own reduction
//   merge.cpp    `and`: conjunctive rules, the cross product, merging actions
//   product.cpp  `and` of independent sides kept as a product, its domain, closing it
//
// and the data they share in rule_index.h, conditions.h and pairs.h. The end,
// the program lowered to the DAG and its string tables, is a component of its
// own that the Reducer calls (Finisher, finish.h), and the text of goal terms
// (messages, origins) is GoalTexts (goal_text.h). The
// members marked inline are defined in the one file that calls them, on a path
// taken per pair, so that the compiler inlines them there as it would a
// function private to that file.
#pragma once

#include <fmt/format.h>

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include <absl/container/flat_hash_map.h>
#include <absl/container/flat_hash_set.h>

#include "ir/goal.h"
#include "ir/program.h"
#include "reduce/conditions.h"
#include "reduce/finish.h"
#include "reduce/goal_text.h"
#include "reduce/lower_rex.h"
#include "reduce/pairs.h"
#include "reduce/reduce.h"
#include "reduce/rule_index.h"
#include "support/arena.h"

namespace gapps::reduction {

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
  Reducer(std::shared_ptr<const Module> mod, TermArena& terms, DiagEngine& diags, const ReduceOptions& opts);
  std::unique_ptr<Program> run();

private:
  // ---- context of messages (reduce.cpp) -------------------------------------

  const OriginRec* origin(Loc formLoc) { return origins_.make(OriginRec{ctx_.goal, ctx_.ruleLoc, formLoc}); }
  // The chain of goals being reduced, innermost first, as notes of a message.
  std::vector<std::pair<Loc, std::string>> chainNotes();
  // Stops once a result has more than --max-pairs pairs. O(1) unless it stops.
  void checkSize(size_t n, const Goal* g) {
    if (n > opts_.maxPairs) sizeError(g);
  }
  [[noreturn]] void sizeError(const Goal* g);
  // Stops once a term has grown past the limits of term.h, reporting at `at`
  // (unless the Rex lowering reported it first).
  // O(1) unless it stops: the text of `goal` is made only for the message.
  void checkGrowth(Loc at, const char* what, const Term* goal = nullptr) {
    if (terms_.overflowed()) growthError(at, what, goal);
  }
  [[noreturn]] void growthError(Loc at, const char* what, const Term* goal);
  [[noreturn]] void nestedTooDeep(const Goal* g);
  // After a reduction without errors: a warning for each rule no goal used,
  // defrex head no call reached and constant never read (unless written
  // `:unused`), in source order, and for a program of no pairs.
  void reportUnused();
  void reportNoPairs();
  // The text of goal terms (goal_text.h).
  std::string goalText(const Term* g) const { return texts_.goalText(g); }
  std::string shortText(const Term* g) const { return texts_.shortText(g); }
  std::string shortText(const Goal* g) const { return texts_.shortText(g); }
  const Term* mk(std::vector<const Term*> kids, Loc loc) { return terms_.list(std::move(kids), loc); }

  // ---- the goal forms (reduce.cpp) ------------------------------------------

  Res eval(const Goal* g, Env env);
  Res evalOr(const Goal* g, Env env);
  Res evalPrioAnd(const Goal* g, Env env);
  inline Res evalDo(const Goal* g, Env env);
  // The goal (not g), pushed one level inward (GoalArena::negate); nullptr for
  // the empty program, and after the error of negating a prio or prio-and at `at`.
  const Goal* negate(const Goal* g, Loc at);
  Res evalIf(const Goal* g, Env env);
  Res evalPrio(const Goal* g, const std::vector<const Goal*>& alts, Env env);

  // ---- ach/maint goals (goals.cpp) ------------------------------------------

  // Unifies a rule head (template, renamed to `base`) with the goal (ach PAT [ARGS])
  // and binds the head's Rex parameters to the goal's argument expressions.
  bool matchHead(const GoalHead& h, const Term* goal, int base, Env& env);
  // `goal`: the term of the goal the rule is applied to, (ach PAT [ARGS]), or
  // (and A B) for a conjunctive rule.
  Res applyRule(const GoalRule& r, const Term* goal, int base, Env e, Env callerEnv);
  Res evalGoal(const Goal* g, Env env);
  // For the warning of a goal (ach/maint PAT [ARGS]) no rule matches: the
  // rule of its name and why it does not match, or the rules of near names.
  struct NearRule {
    std::string hint;  // appended to the message; "" if there is none
    Loc loc;           // of the rule the note names
    std::string note;
  };
  const NearRule& nearRule(const Term* rg);
  Res memoize(const Term* g, const Term* rg, Res res, Env env);
  Res memoHit(const Res& m, Env env);
  // The action array with every term resolved under env: act itself when no
  // term changes (O(fields), no allocation), else a new array.
  const Term* const* resolveActs(const Term* const* act, Env env);

  // ---- conjunction and merging (merge.cpp) ----------------------------------

  Res evalAnd(const Goal* g, Env env);
  // The conjunctive rules that match the binary `and` g = (and A B), A and B
  // ach/maint goals, in the goal's order and reversed: false if none does,
  // else *out is the union of their bodies.
  bool conjRules(const Goal* g, Env env, Res* out);
  // The steps of an `and` once its operands' programs are known, each as
  // evalAnd has always taken it: conjoin keeps a product where the sides are
  // independent and it is smaller (else crossFlat); crossFlat is the cross
  // product of both sides expanded (B evaluated under env); crossPerEnv
  // evaluates B under each distinct environment of A's pairs (B reads a
  // variable A may bind), and with evals not null leaves there B's programs
  // in the order they were made.
  Res conjoin(Res sa, Res sb, const OriginRec* orig, Env env, const Goal* g);
  Res crossFlat(Res sa, Res sb, const OriginRec* orig, Env env, const Goal* g);
  Res crossPerEnv(Res sa, const Goal* B, const OriginRec* orig, const Goal* g, std::vector<Res>* evals);
  // The counts of a product of a and b (its expansion's pairs, saturating, and
  // its own); true if it has fewer pairs than its expansion. Kept only where
  // it is smaller: a product whose sides have one pair each (or 2 and 2) is no
  // fewer pairs than its expansion, and a flat pair is the cheaper circuit
  // (one AND, no merge). Inline: asked at each step of a conjunction.
  bool smaller(PairSpan a, PairSpan b, uint64_t* flat, size_t* pairs) {
    uint64_t fa, fb;
    size_t na, nb;
    counts(a, &fa, &na);
    counts(b, &fb, &nb);
    const unsigned __int128 f = static_cast<unsigned __int128>(fa) * fb;
    *flat = f >= UINT64_MAX ? UINT64_MAX : static_cast<uint64_t>(f);
    *pairs = na + nb;
    return f > na + nb;
  }

  // One pair of a cross product; false if it is unmergeable at compile time
  // (noted in refused_).
  inline bool combine(const RawPair& p, const RawPair& q, const OriginRec* orig, RawPair& r);
  // The combinations the cross product in progress refused, a field on which
  // the two values never merge, for the warning of an `and` that refuses them
  // all (reportEmptied): one per field, at most kRefusalsKept fields. A cross
  // product's own are those from refusedFrom_ on (a RefusalMark opens it;
  // nested products below it keep theirs apart). O(1) a refusal, off the path
  // of a combination that merges.
  struct Refusal {
    size_t field;
    const Term* a;
    const Term* b;
    Env ea, eb;
    const OriginRec* pa;
    const OriginRec* pb;
  };
  static constexpr size_t kRefusalsKept = 4;
  void noteRefused(size_t field, const RawPair& p, const RawPair& q);
  struct RefusalMark {
    explicit RefusalMark(Reducer& r) : r_(r), saved_(r.refusedFrom_) { r.refusedFrom_ = r.refused_.size(); }
    ~RefusalMark() {
      r_.refused_.resize(r_.refusedFrom_);
      r_.refusedFrom_ = saved_;
    }
    RefusalMark(const RefusalMark&) = delete;
    RefusalMark& operator=(const RefusalMark&) = delete;
    Reducer& r_;
    size_t saved_;
  };
  // The `and` g made no pair of its sides' `tried` combinations: the warning
  // at g naming the refused fields, their values and the defmergeability that
  // would merge them, and g among the empty goals.
  void reportEmptied(const Goal* g, size_t tried);
  // Field i set on both sides (a, b): its mergeability test joins r.cond and its
  // merged value goes to out; false if unmergeable at compile time.
  bool mergeField(size_t i, const Term* a, const Term* b, const OriginRec* orig, RawPair& r, const Term*& out);
  // The decided outcomes of the default mergeability test (equal values) by the
  // operands' addresses: a cross product merges the same two action terms once
  // per pair of pairs, and the test (resolve, two lowerings, each a hash lookup)
  // is a large share of a wide conjunction. Exact: the test is a function of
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
  inline MergeSeen* mergeSeen(size_t i, const Term* a, const Term* b, Env env);
  const Term* mergeBody(const MergeDef& d, const Term* a, const Term* b);
  // r with its products expanded (the pairs a cross product needs); r itself when it has none.
  Res flatten(Res r);
  // The pairs of r with its products expanded, in place: r's own when it has none.
  PairSpan expandedView(Res& r);
  // The pairs of r in order, every product replaced by the pairs of its
  // expansion: what the cross product of its parts makes, in order.
  Pairs expandAll(Res r);
  void expandItem(const RawPair& it, Pairs& out);

  // ---- independent conjunctions (product.cpp) --------------------------------

  // a and b (resolved under env) have a variable in common: one side may bind
  // what the other reads, so B is not one program but one per pair of A.
  bool sharesVars(const Goal* a, const Goal* b, Env env);
  // On every field both sides may set, every pair of their values merges at
  // compile time with no test (identical, or a mergeability that is the
  // constant true, and no merge function): the product may stay a product.
  bool independent(PairSpan a, PairSpan b);
  bool sameValue(PairSpan ps, size_t f, NodeId* val);
  // An n-ary `and`, (and (and G0 G1) .. Gn-1) folded left, n >= 3, its
  // coupled conjuncts grouped and the groups kept as the parts of one product
  // (product.cpp, the comment there).
  struct Chain;
  struct ChainGroup;
  struct ChainPrefix;
  Res evalChain(const Goal* g, Env env);
  // The chain from conjunct *stop on as evalAnd takes it, into p.acc, until a
  // conjunct is coupled with some groups and not others: *stop is that one (n:
  // none). False if the program is empty.
  bool chainPrefix(Chain& c, ChainPrefix& p, size_t* stop);
  // From conjunct k on, each joins the groups it is coupled with (chainJoin);
  // the groups are then the parts of one product where their order keeps
  // every value, else the chain is conjoined in written order.
  Res chainRegroup(Chain& c, const Goal* g, ChainPrefix& p, size_t k);
  // Conjunct k evaluated under the chain's environment, once: false if its program is empty.
  bool chainOwn(Chain& c, size_t k);
  // acc, the program of ms[0 .. from), conjoined with ms[from ..] one at a
  // time in their order, each step evalAnd's: empty once any step is.
  Res chainFold(Chain& c, Res acc, const std::vector<uint32_t>& ms, size_t from);
  // The conjuncts ms (a group, or groups joined) conjoined in written order.
  Res chainFoldGroup(Chain& c, const std::vector<uint32_t>& ms);
  // Conjunct k joins the groups it is coupled with (by a variable, or by a
  // field: independent()), and the groups the result is then coupled with, in
  // one group folded in written order; false if its program is empty.
  bool chainJoin(Chain& c, std::vector<ChainGroup>& groups, size_t k);
  // r (its fields rset) and ps (its fields set) are coupled by a field: independent() says no.
  bool coupled(Res& r, uint64_t rset, PairSpan ps, uint64_t set);
  // Groups coupled with the program ps by a field.
  std::vector<size_t> coupledGroups(std::vector<ChainGroup>& groups, PairSpan ps, const std::vector<size_t>& skip);
  // The order of the groups moves no conjunct past another with which it may
  // set a field to different values, or one with a merge function.
  bool chainOrderKeepsValues(Chain& c, const std::vector<ChainGroup>& groups);
  // The product of sa and sb (flat: its expansion's pairs, pairs: its own).
  Res makeProduct(Res sa, Res sb, uint64_t flat, size_t pairs, const OriginRec* orig, Env env, const Goal* g);
  // The pairs of ps's expansion (saturating) and its factored pairs.
  void counts(PairSpan ps, uint64_t* flat, size_t* factored);
  // The bindings of `top` made after `base` bound again on top of `onto`, in order.
  Env rebase(Env top, Env base, Env onto);
  // The domain of an item, for a prio's guard: its condition, and for a
  // product the disjunction of each part's domains.
  const CondNode* domOf(const RawPair& q);
  // A pair closed over its own bindings (memoize); a product's parts each closed.
  RawPair closePair(RawPair p);
  RawPair closeProduct(const RawPair& it);

  // ---- state ----------------------------------------------------------------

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
  GoalTexts texts_;
  Finisher finisher_;  // the end: the program lowered to the DAG (finish.h)
  Conditions conds_;
  RuleIndex rules_;
  ArrayArena<const Term*> actArena_;
  ArrayArena<OriginRec> origins_;
  const CondNode* trueNode_;
  const Term* notSym_;
  const Term* eqSym_;
  const Term* andSym_;  // the head of a conjunctive rule's goal term
  const std::string* maintName_ = nullptr;
  GoalArena goals_;  // the goals the reduction makes: rule bodies instantiated, negations, prio-and's
  Ctx ctx_{nullptr, Loc{}};
  std::vector<ChainEntry> chain_;
  std::unordered_set<std::string> onChain_;
  absl::flat_hash_set<const Term*, TermHash, TermEq> groundOnChain_;
  absl::flat_hash_map<const Term*, Res, TermHash, TermEq> memo_;  // small: eager; large: a sequence
  int evalNesting_ = 0;
  std::unordered_map<std::string, NearRule> nearRules_;  // nearRule's, by kind and name of goal
  std::deque<ProductRec> products_;  // stable addresses; holds shared sequences, so not an ArrayArena
  std::vector<MergeSeen> mergeSeen_ = std::vector<MergeSeen>(kMergeSeen);
  absl::flat_hash_set<const Goal*> prioAndConj_;  // the `and`s evalPrioAnd made (for reportEmptied's words)
  std::vector<char> ruleUsed_, conjUsed_;  // per rule of mod_.rules, mod_.conjRules: some goal used it
  std::vector<Refusal> refused_;
  size_t refusedFrom_ = 0;
};

}  // namespace gapps::reduction
