// Unit tests of state (LANGUAGE.md, "State: the perception component's
// memory"; STATE.md), one group per point of that section: state reads in
// every Rex expression, :init, defnext, fields read in a defnext as stored
// this step, simultaneous update, the wrap at the store, steps from reset;
// the evaluator's steps, factoring and merger units with state reads, -O with
// states as free inputs, and `check` over the reachable states (proven,
// refuted with its sequence replayed, unknown, pairs no reachable step
// chooses). The front end's errors are golden files (tests/golden/errors/state_*).
#include <gtest/gtest.h>

#include <random>

#include "analysis/check.h"
#include "analysis/optimize.h"
#include "ir/eval.h"
#include "ir/flatten.h"
#include "gen.h"
#include "pipeline/pipeline.h"
#include "test_util.h"

using namespace gapps;
using gapps::testing::compile;

namespace {

std::unique_ptr<Compilation> ok(const std::string& text) {
  auto c = compile(text);
  EXPECT_TRUE(c->ok()) << c->diags.render();
  return c;
}

// The program's steps from reset on `rows` (each the inputs of a step): per
// step the state during it, then the fields, pair and error.
struct Trace {
  std::vector<std::vector<i128>> states;
  std::vector<EvalResult> results;
};
Trace steps(const Program& p, const std::vector<std::vector<i128>>& rows) {
  Evaluator ev(p);
  Trace t;
  std::vector<i128> s = ev.initialState();
  for (const auto& in : rows) {
    t.states.push_back(s);
    EvalResult r;
    ev.step(in, s, r);
    t.results.push_back(r);
  }
  return t;
}

const char* kLatch = R"(
  (declare-inputs (set bool) (clear bool))
  (declare-action-vector (out int) (lit bool))
  (declare-state (on bool) (n (uint 4) :init 3))
  (declare-state)
  (defnext on (if set true (if clear false on)))
  (defnext n (if on (min 15 (+ n 1)) 0))
  (top-goal (prio (if on (and (do out n) (do lit true))) (do out (bitnot n))))
)";

// ---- declarations, :init, defnext ------------------------------------------

TEST(State, DeclarationsInitAndDefnextInAnyOrder) {
  auto c = ok(R"(
    (defnext b (not b))
    (declare-inputs (x (uint 4)))
    (declare-action-vector (y int))
    (defconst *start* 5)
    (declare-state (a (uint 4) :init *start*) (b bool :init true))
    (declare-state (c (int 3)) (d bool))
    (defnext a x)
    (defnext c (- c 1))
    (defnext d false)
    (top-goal (do y a))
  )");
  const Program& p = *c->program;
  ASSERT_EQ(p.states().size(), 4u);
  EXPECT_EQ(p.states()[0].name, "a");
  EXPECT_EQ(toString(p.states()[0].init), "5");
  EXPECT_EQ(toString(p.states()[1].init), "1");  // true
  EXPECT_EQ(toString(p.states()[2].init), "0");  // the default: 0 / false
  EXPECT_EQ(p.next.size(), 4u);
  Evaluator ev(p);
  EXPECT_EQ(ev.initialState(), (std::vector<i128>{5, 1, 0, 0}));
}

TEST(State, AProgramWithoutStateHasNone) {
  auto c = ok("(declare-inputs (x bool)) (declare-action-vector (y int)) (top-goal (if x (do y 1)))");
  const Program& p = *c->program;
  EXPECT_FALSE(p.hasState());
  EXPECT_TRUE(p.next.empty());
  EXPECT_TRUE(Evaluator(p).run({1}).next.empty());
  // The leaves: the inputs first, node i is input i; no state leaf.
  for (size_t i = 0; i < p.dag.size(); ++i) EXPECT_NE(p.dag.node(static_cast<NodeId>(i)).op, Op::State);
}

// Each misuse is an error (their texts: tests/golden/errors/state_*.err).
TEST(State, MisusesAreErrors) {
  const std::string h = "(declare-inputs (a bool)) (declare-action-vector (speed int) (speech string)) ";
  using gapps::testing::reduceErr;
  EXPECT_NE(reduceErr(h + "(declare-state (s bool)) (top-goal (do speed 1))").find("has no 'defnext'"),
            std::string::npos);
  EXPECT_NE(reduceErr(h + "(declare-state (s bool)) (defnext s a) (defnext s a) (top-goal (do speed 1))")
                .find("a second 'defnext'"),
            std::string::npos);
  EXPECT_NE(reduceErr(h + "(defnext s a) (top-goal (do speed 1))").find("not a declared state"), std::string::npos);
  EXPECT_NE(reduceErr(h + "(declare-state (s string)) (top-goal (do speed 1))").find("cannot be a string"),
            std::string::npos);
  EXPECT_NE(reduceErr(h + "(declare-state (s (uint 2) :init 4)) (defnext s s) (top-goal (do speed 1))")
                .find("does not fit"),
            std::string::npos);
  for (const char* name : {"a", "speed", "error", "step"})
    EXPECT_NE(reduceErr(h + "(declare-state (" + name + " bool)) (top-goal (do speed 1))").find("state"),
              std::string::npos)
        << name;
  EXPECT_NE(reduceErr(h + "(declare-state (s bool)) (defnext s a) (top-goal (do s 1))").find("is a state"),
            std::string::npos);
  EXPECT_NE(reduceErr(h + "(declare-state (s bool)) (defnext s ?x) (top-goal (do speed 1))")
                .find("compile-time variable"),
            std::string::npos);
  EXPECT_NE(reduceErr(h + "(declare-state (s bool)) (defnext s error) (top-goal (do speed 1))")
                .find("'error' cannot be read"),
            std::string::npos);
  EXPECT_NE(reduceErr(h + "(defconst speed 1) (declare-state (s int)) (defnext s speed) (top-goal (do speed 1))")
                .find("both an action field and a constant"),
            std::string::npos);
}

// ---- a state name reads the current value in every Rex expression ---------

TEST(State, ReadInConditionsValuesDefrexAndMerges) {
  auto c = ok(R"(
    (declare-inputs (x (uint 4)))
    (declare-action-vector (y int) (v int))
    (declare-state (s (uint 4) :init 2))
    (defnext s x)
    (defrex (twice) (* 2 s))
    (defmergeability v (p q) !1)
    (defmerge v (p q) (+ p q s))
    (top-goal (and (if (< s 8) (do y (twice)) (do y -1)) (do v 1) (do v 10)))
  )");
  const Program& p = *c->program;
  Evaluator ev(p);
  // The vector: the input, then the state.
  EvalResult r = ev.run({0, 2});
  EXPECT_EQ(toString(r.fields[0]), "4");
  EXPECT_EQ(toString(r.fields[1]), "13");  // merge: 1 + 10 + s
  r = ev.run({0, 9});
  EXPECT_EQ(toString(r.fields[0]), "-1");
  EXPECT_EQ(toString(r.fields[1]), "20");
}

TEST(State, BitnotOfAnUnsignedStateIsWithinItsWidth) {
  auto c = ok(R"(
    (declare-inputs (x bool))
    (declare-action-vector (y int) (z int))
    (declare-state (u (uint 4)) (i (int 4)))
    (defnext u (bitnot u))
    (defnext i (bitnot i))
    (top-goal (and (do y (bitnot u)) (do z (bitnot (+ u 0)))))
  )");
  const Program& p = *c->program;
  Evaluator ev(p);
  EvalResult r = ev.run({0, 5, 3});
  EXPECT_EQ(toString(r.fields[0]), "10");  // 2^4 - 1 - 5
  EXPECT_EQ(toString(r.fields[1]), "-6");  // of an expression: the exact -a-1
  EXPECT_EQ(r.next, (std::vector<i128>{10, -4}));
}

// ---- fields in a defnext: the action as stored this step ------------------

TEST(State, AFieldInADefnextIsTheStoredAction) {
  auto c = ok(R"(
    (declare-inputs (go bool) (big bool))
    (declare-action-vector (speed (int 4) :default 2) (flag bool) (speech string :default "quiet"))
    (declare-state (last (int 8)) (raised bool) (said (uint 2)))
    (defrex (was-fast) (> speed 5))
    (defnext last speed)
    (defnext raised (or flag (was-fast)))
    (defnext said (if (= speech "hi") 1 (if (/= speech "quiet") 2 0)))
    (top-goal (if go (and (do speed (if big 9 7)) (do speech "hi")) (if big (do flag true))))
  )");
  const Program& p = *c->program;
  Evaluator ev(p);
  // Set: the value wrapped into (int 4): 9 is stored as -7.
  EvalResult r = ev.run({1, 1, 0, 0, 0});
  EXPECT_EQ(r.next, (std::vector<i128>{-7, 0, 1}));
  r = ev.run({1, 0, 0, 0, 0});
  EXPECT_EQ(r.next, (std::vector<i128>{7, 1, 1}));  // through the defrex
  // ⊥: the default (speed 2, speech "quiet").
  r = ev.run({0, 1, 0, 0, 0});
  EXPECT_EQ(r.next, (std::vector<i128>{2, 1, 0}));
  // No pair applies: every field its default.
  r = ev.run({0, 0, 0, 0, 0});
  EXPECT_TRUE(r.error);
  EXPECT_EQ(r.next, (std::vector<i128>{2, 0, 0}));
}

TEST(State, AStringTheFieldNeverTakesDecidesTheTest) {
  auto c = ok(R"(
    (declare-inputs (go bool))
    (declare-action-vector (speech string))
    (declare-state (odd bool) (same bool))
    (defnext odd (= speech "never said"))
    (defnext same (/= speech "never said"))
    (top-goal (if go (do speech "hi")))
  )");
  const Program& p = *c->program;
  EXPECT_TRUE(p.dag.isFalse(p.next[0]));
  EXPECT_TRUE(p.dag.isTrue(p.next[1]));
}

// ---- simultaneous update, wrap at the store, steps from reset --------------

TEST(State, StatesUpdateTogether) {
  auto c = ok(R"(
    (declare-inputs (x bool))
    (declare-action-vector (y int))
    (declare-state (a (uint 3) :init 1) (b (uint 3) :init 6))
    (defnext a b)
    (defnext b a)
    (top-goal (do y (+ a b)))
  )");
  Trace t = steps(*c->program, {{0}, {0}, {0}});
  EXPECT_EQ(t.states[0], (std::vector<i128>{1, 6}));
  EXPECT_EQ(t.states[1], (std::vector<i128>{6, 1}));  // a swap swaps
  EXPECT_EQ(t.states[2], (std::vector<i128>{1, 6}));
}

TEST(State, ANextValueOutOfRangeWrapsWithAWarning) {
  auto c = compile(R"(
    (declare-inputs (x bool))
    (declare-action-vector (y int))
    (declare-state (n (uint 2) :init 3) (m (int 3) :init -4))
    (defnext n (+ n 2))
    (defnext m (- m 1))
    (top-goal (do y n))
  )");
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EXPECT_EQ(c->diags.warningCount(), 2);
  EXPECT_NE(c->diags.render().find("does not fit state 'n' of type (uint 2): it is stored modulo 2^2"),
            std::string::npos);
  EvalResult r = Evaluator(*c->program).run({0, 3, -4});
  EXPECT_EQ(r.next, (std::vector<i128>{1, 3}));  // 5 mod 4, and -5 into (int 3)
  // (min 3 (+ n 1)) stays in range: no warning.
  auto d = compile(R"(
    (declare-inputs (x bool)) (declare-action-vector (y int))
    (declare-state (n (uint 2))) (defnext n (min 3 (+ n 1))) (top-goal (do y n))
  )");
  EXPECT_EQ(d->diags.warningCount(), 0) << d->diags.render();
}

TEST(State, StepsFromReset) {
  auto c = ok(kLatch);
  // Row k shows A_k = choice(I_k, S_k) and S_k; S_{k+1} = next(I_k, S_k, A_k).
  Trace t = steps(*c->program, {{0, 0}, {1, 0}, {0, 0}, {0, 0}, {0, 1}, {0, 0}});
  std::vector<std::vector<i128>> want = {{0, 3}, {0, 0}, {1, 0}, {1, 1}, {1, 2}, {0, 3}};
  EXPECT_EQ(t.states, want);
  EXPECT_EQ(toString(t.results[0].fields[0]), "12");  // (bitnot n) of the (uint 4) state 3
  EXPECT_EQ(toString(t.results[2].fields[0]), "0");   // on: out = n
  EXPECT_EQ(toString(t.results[2].fields[1]), "1");
}

// ---- the reduction: factoring, merger units, -O ---------------------------

// Three alternatives per side over state reads: the `and` is a product (3 + 3
// pairs, not 9), a merged field is read by a defnext, and the tree, its flat
// list and the steps agree.
const char* kFactored = R"(
  (declare-inputs (a (uint 3)) (b (uint 3)))
  (declare-action-vector (l int) (r int) (v int))
  (declare-state (m (uint 3) :init 2) (acc (int 8)))
  (defmergeability v (x y) !1)
  (defmerge v (x y) (+ x y))
  (defnext m (if (< acc 0) (bitnot m) (min 7 (+ m 1))))
  (defnext acc (max -100 (min 100 (- acc v))))
  (defgoalr (ach left) (or (if (< a m) (and (do l 1) (do v 1)))
                           (if (= a m) (and (do l 2) (do v 2)))
                           (if (> a m) (and (do l 3) (do v 3)))))
  (defgoalr (ach right) (or (if (< b m) (and (do r 1) (do v 10)))
                            (if (= b m) (and (do r 2) (do v 20)))
                            (if (> b m) (and (do r 3) (do v 30)))))
  (top-goal (and (ach left) (ach right)))
)";

TEST(State, FactoringAndMergerUnitsOverStateReads) {
  auto c = ok(kFactored);
  const Program& p = *c->program;
  ASSERT_TRUE(p.factored());
  ASSERT_EQ(p.products.size(), 1u);
  EXPECT_EQ(p.pairs.size(), 6u);
  ASSERT_EQ(p.products[0].merges.size(), 1u);
  Program flat;
  std::string why;
  ASSERT_TRUE(flattenProgram(p, 1000, &flat, &why)) << why;
  EXPECT_EQ(flat.pairs.size(), 9u);
  EXPECT_EQ(flat.next, p.next);
  auto nf = compile(kFactored, CompileOptions{{256, 1000000, false}, false});
  ASSERT_TRUE(nf->ok());
  EXPECT_FALSE(nf->program->factored());
  // The tree, its flat list and the --no-factor program: the same steps.
  std::mt19937_64 rng(5);
  std::vector<std::vector<i128>> rows;
  for (int i = 0; i < 200; ++i) rows.push_back({static_cast<i128>(rng() % 8), static_cast<i128>(rng() % 8)});
  Trace t = steps(p, rows), u = steps(flat, rows), w = steps(*nf->program, rows);
  for (size_t k = 0; k < rows.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(t.states[k], u.states[k]);
    EXPECT_EQ(t.states[k], w.states[k]);
    EXPECT_EQ(t.results[k].fields, w.results[k].fields);
    EXPECT_EQ(t.results[k].pair, u.results[k].pair);
  }
  // The merged v is what the defnext reads: 1 + 10 where a, b < m.
  EvalResult r = Evaluator(p).run({0, 0, 2, 0});
  EXPECT_EQ(toString(r.fields[2]), "11");
  EXPECT_EQ(r.next, (std::vector<i128>{3, -11}));
}

// -O takes the states as free inputs: a pair dead only over the reachable
// states stays; the optimised program has the same steps.
TEST(State, OptimizeTreatsStatesAsFreeInputs) {
  auto c = ok(R"(
    (declare-inputs (bump bool))
    (declare-action-vector (speed int))
    (declare-state (mode (uint 2)))
    (defnext mode (if bump 1 0))
    (top-goal (prio (if (= mode 3) (do speed 7))
                    (if (= mode 3) (do speed 8))
                    (do speed 1)))
  )");
  const Program& p = *c->program;
  OptimizeReport rep;
  Program q = optimizeProgram(p, {}, &rep);
  EXPECT_EQ(rep.droppedPairs, (std::vector<size_t>{1}));  // shadowed over any state
  EXPECT_EQ(q.pairs.size(), 2u);                          // (= mode 3): unreachable, kept
  EXPECT_EQ(q.next, p.next);
  EXPECT_EQ(checkEquivalent(p, q, {}).equal, Verdict::Holds);
  Trace a = steps(p, {{1}, {0}, {1}, {1}}), b = steps(q, {{1}, {0}, {1}, {1}});
  EXPECT_EQ(a.states, b.states);
  for (size_t k = 0; k < a.results.size(); ++k) EXPECT_EQ(a.results[k].fields, b.results[k].fields);
  // check: over the reachable states pair [0] is never chosen; over any state it is.
  CheckResult r = checkProgram(p, {});
  EXPECT_EQ(r.pairs[0].status, PairStatus::Unreached);
  EXPECT_EQ(r.reach.unreachedAt[0], 0);
  EXPECT_EQ(r.pairs[1].status, PairStatus::Shadowed);
  EXPECT_EQ(r.pairs[2].status, PairStatus::Live);
  CheckOptions any;
  any.anyState = true;
  EXPECT_EQ(checkProgram(p, any).pairs[0].status, PairStatus::Live);
}

// The equivalence of -O compares the next states too: a changed defnext is found.
TEST(State, EquivalenceComparesTheNextStates) {
  auto c = ok(kLatch);
  Program bad = *c->program;
  bad.next[1] = bad.dag.constInt(0);
  EquivResult eq = checkEquivalent(*c->program, bad, {});
  ASSERT_EQ(eq.equal, Verdict::Fails);
  EXPECT_NE(Evaluator(*c->program).run(eq.counterexample).next, Evaluator(bad).run(eq.counterexample).next);
}

// ---- check over the reachable states --------------------------------------

const char* kReachOnly = R"(
  (declare-inputs (bump bool) (clear bool))
  (declare-action-vector (speed int))
  (declare-state (mode (uint 2)))
  (defnext mode (if bump 2 (if (and clear (> mode 0)) (max 0 (- mode 1)) mode)))
  (top-goal (or (if (= mode 0) (do speed 100))
                (if (= mode 1) (do speed 50))
                (if (= mode 2) (do speed -50))))
)";

TEST(StateCheck, ProvenOverTheReachableStatesOnly) {
  auto c = ok(kReachOnly);
  const Program& p = *c->program;
  CheckResult r = checkProgram(p, {});
  EXPECT_TRUE(r.reach.done);
  EXPECT_EQ(r.complete, Verdict::Holds);
  EXPECT_EQ(r.reach.provedAt, 0);
  EXPECT_EQ(r.reach.anyState, Verdict::Fails);  // mode = 3, which no sequence reaches
  EXPECT_TRUE(r.internalErrors.empty());
  EXPECT_EQ(r.deadCount(), 0u);
  for (int w : r.reach.witnessSteps) EXPECT_GT(w, 0);
  CheckOptions any;
  any.anyState = true;
  CheckResult a = checkProgram(p, any);
  EXPECT_FALSE(a.reach.done);
  ASSERT_EQ(a.complete, Verdict::Fails);
  EXPECT_EQ(toString(a.counterexample.back()), "3");
  EXPECT_TRUE(Evaluator(p).run(a.counterexample).error);
  const std::string text = formatCheck(p, c->sources, r);
  EXPECT_NE(text.find("complete over the reachable states"), std::string::npos);
  EXPECT_NE(text.find("over any state (--any-state): incomplete"), std::string::npos);
}

TEST(StateCheck, RefutedWithTheSequenceFromReset) {
  auto c = ok(R"(
    (declare-inputs (bump bool))
    (declare-action-vector (speed int))
    (declare-state (n (uint 2)))
    (defnext n (if bump (min 3 (+ n 1)) n))
    (top-goal (if (< n 3) (do speed 10)))
  )");
  const Program& p = *c->program;
  CheckResult r = checkProgram(p, {});
  ASSERT_EQ(r.complete, Verdict::Fails);
  EXPECT_TRUE(r.internalErrors.empty());
  // The shortest: three bumps, then any input at n = 3.
  ASSERT_EQ(r.reach.inputs.size(), 4u);
  EXPECT_EQ(r.reach.states, (std::vector<std::vector<i128>>{{0}, {1}, {2}, {3}}));
  // Replayed independently here: error=1 at the last step only.
  Trace t = steps(p, r.reach.inputs);
  for (size_t k = 0; k < 4; ++k) EXPECT_EQ(t.results[k].error, k == 3) << k;
  EXPECT_EQ(t.states, r.reach.states);
}

TEST(StateCheck, UnknownAtTheDepthWithTheAnswerOverAnyStateBeside) {
  // 250 is unreachable, but 49 unreachable states lead to it: the induction
  // closes at k = 49 and not before.
  const char* deep = R"(
    (declare-inputs (tick bool))
    (declare-action-vector (out (uint 8)))
    (declare-state (n (uint 8)))
    (defnext n (if tick (if (= n 200) 0 (min 255 (+ n 1))) n))
    (top-goal (if (/= n 250) (do out n)))
  )";
  auto c = ok(deep);
  CheckOptions o;
  o.depth = 5;
  CheckResult r = checkProgram(*c->program, o);
  EXPECT_EQ(r.complete, Verdict::Unknown);
  EXPECT_FALSE(r.reach.outOfTime);
  EXPECT_EQ(r.reach.anyState, Verdict::Fails);
  EXPECT_NE(formatCheck(*c->program, c->sources, r).find("did not close up to k=5 (--depth 5)"), std::string::npos);
  o.depth = 60;
  r = checkProgram(*c->program, o);
  EXPECT_EQ(r.complete, Verdict::Holds);
  EXPECT_EQ(r.reach.provedAt, 49);
}

TEST(StateCheck, APairNoReachableStepChooses) {
  auto c = ok(kLatch);
  CheckResult r = checkProgram(*c->program, {});
  EXPECT_EQ(r.complete, Verdict::Holds);
  EXPECT_EQ(r.deadCount(), 0u);
  // A pair reachable only after n counts up from 0 to 9: witnessed at the 11th step.
  auto d = ok(R"(
    (declare-inputs (go bool))
    (declare-action-vector (y int))
    (declare-state (n (uint 4)))
    (defnext n (if go (min 15 (+ n 1)) 0))
    (top-goal (prio (if (= n 9) (do y 9)) (do y 0)))
  )");
  r = checkProgram(*d->program, {});
  EXPECT_EQ(r.pairs[0].status, PairStatus::Live);
  EXPECT_EQ(r.reach.witnessSteps[0], 10);
  CheckOptions o;
  o.depth = 4;  // too shallow to reach it, and (= n 9) is no invariant: not called dead
  r = checkProgram(*d->program, o);
  EXPECT_EQ(r.pairs[0].status, PairStatus::Unknown);
  EXPECT_EQ(r.deadCount(), 0u);
}

// Random programs with state (gapps-gen --kind state): what check says over
// the reachable states holds on random step sequences from reset: complete,
// then no step errs; a pair no reachable step chooses is never chosen; a step
// that errs means check did not prove completeness. Its models replay (no
// internal error).
TEST(StateCheck, RandomProgramsAgreeWithStepSequences) {
#if defined(__SANITIZE_ADDRESS__) || !defined(NDEBUG)
  constexpr int kPrograms = 12;
#else
  constexpr int kPrograms = 40;
#endif
  std::mt19937_64 rng(77);
  int proven = 0, refuted = 0, unreached = 0, steps = 0;
  for (int i = 0; i < kPrograms; ++i) {
    const uint64_t seed = 500 + static_cast<uint64_t>(i);
    auto c = compile(gen::generate({seed, 1 + i % 4, gen::Kind::State}));
    ASSERT_TRUE(c->ok()) << seed << "\n" << c->diags.render();
    const Program& p = *c->program;
    SCOPED_TRACE("gapps-gen --kind state --seed " + std::to_string(seed) + " --size " + std::to_string(1 + i % 4));
    CheckOptions o;
    o.depth = 8;
    o.timeoutMs = 5000;
    CheckResult r = checkProgram(p, o);
    EXPECT_TRUE(r.internalErrors.empty()) << r.internalErrors[0];
    proven += r.complete == Verdict::Holds;
    refuted += r.complete == Verdict::Fails;
    for (const PairCheck& pc : r.pairs) unreached += pc.status == PairStatus::Unreached;
    Evaluator ev(p);
    for (int seq = 0; seq < 20; ++seq) {
      std::vector<i128> state = ev.initialState();
      std::vector<i128> in = gapps::testing::randomInputs(p, rng);
      in.resize(p.inputs().size());
      for (int k = 0; k < 40; ++k, ++steps) {
        if (rng() % 3 == 0) {
          in = gapps::testing::randomInputs(p, rng);
          in.resize(p.inputs().size());
        }
        EvalResult er;
        ev.step(in, state, er);
        if (er.error) {
          ASSERT_NE(r.complete, Verdict::Holds) << "check proved it complete, but step " << k << " errs";
        }
        for (uint32_t j : er.chosen) {
          ASSERT_NE(r.pairs[j].status, PairStatus::Unreached) << "pair " << j << " chosen at step " << k;
          ASSERT_NE(r.pairs[j].status, PairStatus::Unsat) << j;
        }
      }
    }
  }
  EXPECT_GT(proven, 0);
  EXPECT_GT(refuted, 0);
  std::cout << "[state check] " << kPrograms << " programs: " << proven << " proven, " << refuted << " refuted, "
            << unreached << " pairs no reachable step chooses; " << steps << " steps simulated\n";
}

// A program without state is decided as it always was: no reach analysis.
TEST(StateCheck, AProgramWithoutStateAsBefore) {
  auto c = ok("(declare-inputs (x bool)) (declare-action-vector (y int)) (top-goal (if x (do y 1)))");
  CheckResult r = checkProgram(*c->program, {});
  EXPECT_FALSE(r.reach.done);
  EXPECT_EQ(r.complete, Verdict::Fails);
  EXPECT_EQ(formatCheck(*c->program, c->sources, r).find("reachable"), std::string::npos);
}

// The circuit side is not built yet: lowering a program with state is one located error.
TEST(State, TheBackendRefusesAProgramWithState) {
  CompiledProgram cp;
  cp.compilation = compile(kLatch);
  ASSERT_TRUE(cp.ok());
  EmitResult e = lowerCircuit(cp, SelectorKind::Log, "test");
  ASSERT_EQ(e.errors.size(), 1u);
  EXPECT_NE(e.errors[0].message.find("programs with state need the state-register backend"), std::string::npos);
  EXPECT_TRUE(e.verilog.empty());
}

}  // namespace
