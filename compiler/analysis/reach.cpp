// `gapps check` of a program with state over the steps reachable from reset
// (check.h, checkReachable): k-induction, as Kind 2 and SymbiYosys do it,
// on the one encoding of the core (smt.h), unrolled.
//
// A frame is one step of the core: its inputs and states as variables, its
// outputs (OutputTerms: error, the pair the tree chooses, the fields as
// stored) and its states' next values; frame t+1's states are frame t's
// next values. Two incremental solvers over one context:
//   base  frames 0 .. k from reset (frame 0's states their :init). For k =
//         0, 1, ...: is error@k satisfiable? Then the model is the shortest
//         input sequence from reset to a step with `error` = 1 (replayed
//         through the evaluator, which must agree step by step). Else
//         ¬error@k is asserted (no path has it, so nothing is lost). Pairs:
//         while some pending pair can be chosen at step k, a model of the
//         disjunction is a witness sequence, whose replay marks every pair
//         it chooses at any step.
//   step  frames 0 .. k+1 from any state, pairwise distinct in their states
//         (the simple-path constraint), asserted frame by frame, each query
//         at depth k made before frame k+2 exists. For a property P (¬error,
//         or pair j not chosen): P@0 .. P@k and ¬P@(k+1) unsatisfiable, with
//         the base case holding to depth k, proves P in every reachable
//         step: the shortest path from reset to a step where P fails is
//         simple and P holds before its end, so it is either at most k steps
//         long (the base case finds it) or its last k+2 states satisfy the
//         step's formula. Properties are chosen by assumption literals
//         (a@t -> P@t, b@t -> ¬P@t), so one solver serves every property.
// Neither by k = --depth: unknown (a pair is then not called dead). A query
// the budget cuts short ends the base case of its property there: later
// inductions would rest on it, so they are not made.
// Cost: per depth, one base query for `error`, one per witness found, one
// step query per pending property; the formulas are (k + 2) copies of the
// core, each linear in the tree.
#include <fmt/format.h>

#include <algorithm>
#include <deque>
#include <memory>
#include <optional>

#include "analysis/check.h"
#include "analysis/smt.h"
#include "ir/eval.h"

namespace gapps {

namespace {

// One step of the core: its leaves (inputs, then states), encoder and outputs.
struct Frame {
  std::vector<z3::expr> vars;
  std::unique_ptr<SmtEncoder> enc;
  std::unique_ptr<OutputTerms> out;
  std::optional<z3::expr> error;
  std::vector<z3::expr> next;
};

// Frames over one context, their variables named NAME@<tag><t>.
class Unrolling {
public:
  Unrolling(z3::context& ctx, const Program& p, std::string tag) : ctx_(ctx), p_(p), tag_(std::move(tag)) {}

  Frame& at(size_t t) {
    while (frames_.size() <= t) {
      auto f = std::make_unique<Frame>();
      f->vars = makeInputVars(ctx_, *p_.module, fmt::format("@{}{}", tag_, frames_.size()));
      f->enc = std::make_unique<SmtEncoder>(ctx_, p_.dag, f->vars);
      f->out = std::make_unique<OutputTerms>(ctx_, *f->enc, p_);
      f->error = f->out->error();
      f->next = f->out->next();
      frames_.push_back(std::move(f));
    }
    return *frames_[t];
  }
  // Frame t's state variables.
  std::vector<z3::expr> states(size_t t) {
    const Frame& f = at(t);
    return {f.vars.begin() + static_cast<long>(p_.inputs().size()), f.vars.end()};
  }
  // Frame t+1's states are frame t's next values.
  z3::expr link(size_t t) {
    const std::vector<z3::expr> s = states(t + 1);
    z3::expr_vector eq(ctx_);
    for (size_t i = 0; i < s.size(); ++i) eq.push_back(s[i] == at(t).next[i]);
    return z3::mk_and(eq);
  }
  // The states of frames a and b differ.
  z3::expr distinct(size_t a, size_t b) {
    const std::vector<z3::expr> x = states(a), y = states(b);
    z3::expr_vector ne(ctx_);
    for (size_t i = 0; i < x.size(); ++i) ne.push_back(x[i] != y[i]);
    return z3::mk_or(ne);
  }

private:
  z3::context& ctx_;
  const Program& p_;
  std::string tag_;
  std::deque<std::unique_ptr<Frame>> frames_;
};

class Reach {
public:
  Reach(const Program& p, const CheckOptions& o, CheckResult& r)
      : p_(p), o_(o), r_(r), base_(ctx_, p, "b"), step_(ctx_, p, "i"), bs_(ctx_), ss_(ctx_), ev_(p) {
    if (o.timeoutMs)
      for (z3::solver* sv : {&bs_, &ss_}) sv->set("timeout", o.timeoutMs);
    const size_t np = p.pairs.size();
    pending_.assign(np, 0);
    for (size_t k = 0; k < np; ++k)
      pending_[k] = r.pairs[k].status == PairStatus::Live || r.pairs[k].status == PairStatus::Unknown;
    r_.reach.unreachedAt.assign(np, -1);
    r_.reach.witnessSteps.assign(np, 0);
  }

  void run() {
    ReachCheck& rc = r_.reach;
    rc.done = true;
    rc.depth = o_.depth;
    rc.anyState = r_.complete;
    rc.anyStateCounterexample = r_.counterexample;
    r_.counterexample.clear();
    r_.complete = Verdict::Unknown;
    const std::vector<i128> init = ev_.initialState();
    const std::vector<z3::expr> s0 = base_.states(0);
    for (size_t i = 0; i < s0.size(); ++i) {
      const TypeSpec& t = p_.states()[i].type;
      bs_.add(s0[i] == (t.kind == VType::Bool ? ctx_.bool_val(init[i] != 0) : base_.at(0).enc->constAt(init[i], t.width)));
    }
    for (size_t k = 0; k <= static_cast<size_t>(o_.depth) && anythingPending(); ++k) {
      if (k > 0) bs_.add(base_.link(k - 1));
      if (errPending_ && errBase_) baseError(k);
      if (pairBase_) witnesses(k);
      stepFrame(k + 1);
      if (errPending_ && errBase_) induction(k, nullptr);
      for (size_t j = 0; j < pending_.size(); ++j)
        if (pending_[j] && pairBase_) induction(k, &j);
    }
    // What no depth decided: unknown, and a pair not called dead.
    for (size_t j = 0; j < pending_.size(); ++j)
      if (pending_[j] && !rc.witnessSteps[j]) {
        r_.pairs[j].status = PairStatus::Unknown;
        ++r_.unknowns;
      }
    rc.queries = queries_;
    r_.queries += queries_;
  }

private:
  bool anythingPending() const {
    return (errPending_ && errBase_) ||
           (pairBase_ && std::any_of(pending_.begin(), pending_.end(), [](char c) { return c != 0; }));
  }
  z3::expr lit(const std::string& name) { return ctx_.bool_const(name.c_str()); }

  z3::check_result ask(z3::solver& s, const z3::expr_vector& as) { return checkCounted(s, as, queries_, r_.unknowns); }
  // Can `bad` hold at the last frame of the base unrolling? Asked under a
  // fresh literal `name`, so that the solver keeps nothing of the question.
  z3::check_result askBase(const std::string& name, const z3::expr& bad) {
    z3::expr l = lit(name);
    bs_.add(z3::implies(l, bad));
    z3::expr_vector as(ctx_);
    as.push_back(l);
    return ask(bs_, as);
  }

  // The model's steps 0 .. k of the base unrolling: each step's inputs and state.
  void trace(const z3::model& m, size_t k, std::vector<std::vector<i128>>& ins, std::vector<std::vector<i128>>& sts) {
    const size_t nIn = p_.inputs().size();
    for (size_t t = 0; t <= k; ++t) {
      std::vector<i128> v = base_.at(t).enc->inputVector(m);
      ins.emplace_back(v.begin(), v.begin() + static_cast<long>(nIn));
      sts.emplace_back(v.begin() + static_cast<long>(nIn), v.end());
    }
  }
  // The steps through the evaluator from reset: its results, and whether
  // each step's state is the solver's.
  bool replay(const std::vector<std::vector<i128>>& ins, const std::vector<std::vector<i128>>& sts,
              std::vector<EvalResult>& out) {
    std::vector<i128> state = ev_.initialState();
    bool same = true;
    for (size_t t = 0; t < ins.size(); ++t) {
      same = same && state == sts[t];
      EvalResult er;
      ev_.step(ins[t], state, er);
      out.push_back(std::move(er));
    }
    return same;
  }

  void baseError(size_t k) {
    Frame& f = base_.at(k);
    const z3::check_result a = askBase(fmt::format("e!{}", k), *f.error);
    if (a == z3::unknown) {
      errBase_ = false;
      r_.reach.outOfTime = true;
      return;
    }
    if (a == z3::unsat) {
      bs_.add(!*f.error);  // no path from reset has it: nothing is lost
      return;
    }
    errPending_ = false;
    r_.complete = Verdict::Fails;
    trace(bs_.get_model(), k, r_.reach.inputs, r_.reach.states);
    std::vector<EvalResult> rs;
    const bool same = replay(r_.reach.inputs, r_.reach.states, rs);
    if (!same || !rs.back().error)
      r_.internalErrors.push_back(fmt::format(
          "the solver says 'error' is 1 at step {} of a sequence from reset; the evaluator {}", k,
          same ? "says it is 0 there" : "reaches other states along it"));
  }

  void witnesses(size_t k) {
    Frame& f = base_.at(k);
    const std::vector<z3::expr>& chosen = f.out->chosen();
    for (int round = 0;; ++round) {
      z3::expr_vector any(ctx_);
      for (size_t j = 0; j < pending_.size(); ++j)
        if (pending_[j]) any.push_back(chosen[j]);
      if (any.empty()) return;
      const z3::check_result a = askBase(fmt::format("w!{}.{}", k, round), z3::mk_or(any));
      if (a == z3::unknown) {
        pairBase_ = false;
        r_.reach.outOfTime = true;
      }
      if (a != z3::sat) return;
      std::vector<std::vector<i128>> ins, sts;
      trace(bs_.get_model(), k, ins, sts);
      std::vector<EvalResult> rs;
      const bool same = replay(ins, sts, rs);
      bool found = false;
      for (size_t t = 0; t < rs.size(); ++t)
        for (uint32_t j : rs[t].chosen)
          if (pending_[j]) {
            pending_[j] = 0;
            r_.pairs[j].status = PairStatus::Live;
            r_.reach.witnessSteps[j] = static_cast<int>(t + 1);
            found = found || t == k;
          }
      if (!same || !found) {
        r_.internalErrors.push_back(fmt::format(
            "the solver says a pair not yet seen is chosen at step {} of a sequence from reset; the evaluator {}", k,
            same ? "chooses none there" : "reaches other states along it"));
        pairBase_ = false;
        return;
      }
    }
  }

  // The step solver gets frame t: linked to frame t-1, its states distinct
  // from every earlier frame's, and the literals of every property at t.
  void stepFrame(size_t t) {
    while (stepFrames_ <= t) {
      const size_t u = stepFrames_++;
      Frame& f = step_.at(u);
      if (u > 0) {
        ss_.add(step_.link(u - 1));
        for (size_t v = 0; v < u; ++v) ss_.add(step_.distinct(v, u));
      }
      const std::vector<z3::expr>& chosen = f.out->chosen();
      holds_.emplace_back();
      fails_.emplace_back();
      for (size_t j = 0; j <= pending_.size(); ++j) {
        // Property j: pair j not chosen; the last, pending_.size(): `error` = 0.
        const bool err = j == pending_.size();
        const z3::expr bad = err ? *f.error : chosen[j];
        z3::expr a = lit(fmt::format("a!{}.{}", j, u)), b = lit(fmt::format("b!{}.{}", j, u));
        ss_.add(z3::implies(a, !bad));
        ss_.add(z3::implies(b, bad));
        holds_.back().push_back(a);
        fails_.back().push_back(b);
      }
    }
  }

  // The induction step at depth k for `error` (pair null) or pair *pair.
  void induction(size_t k, const size_t* pair) {
    const size_t j = pair ? *pair : pending_.size();
    z3::expr_vector as(ctx_);
    for (size_t t = 0; t <= k; ++t) as.push_back(holds_[t][j]);
    as.push_back(fails_[k + 1][j]);
    if (ask(ss_, as) != z3::unsat) return;
    if (!pair) {
      errPending_ = false;
      r_.complete = Verdict::Holds;
      r_.reach.provedAt = static_cast<int>(k);
      return;
    }
    pending_[j] = 0;
    r_.pairs[j].status = PairStatus::Unreached;
    r_.reach.unreachedAt[j] = static_cast<int>(k);
  }

  const Program& p_;
  const CheckOptions& o_;
  CheckResult& r_;
  z3::context ctx_;
  Unrolling base_, step_;
  z3::solver bs_, ss_;
  Evaluator ev_;
  int queries_ = 0;
  bool errPending_ = true, errBase_ = true, pairBase_ = true;
  std::vector<char> pending_;  // per pair: some state chooses it, no reachable step is known to
  size_t stepFrames_ = 0;
  std::vector<std::vector<z3::expr>> holds_, fails_;  // per step frame, per property
};

}  // namespace

void checkReachable(const Program& p, const CheckOptions& o, CheckResult& r) { Reach(p, o, r).run(); }

}  // namespace gapps
