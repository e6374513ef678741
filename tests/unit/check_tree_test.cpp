// Unit tests of `gapps check`, -O and checkEquivalent on factored programs
// (ir/program.h: products of independent parts), analysed on the tree.
//
// Small programs whose `and` of two goals on different fields the reducer keeps
// as a product; every model the solver gives is replayed through the evaluator
// (EvalResult::chosen), and each factored program is compared with its flat
// one (ReduceOptions::factor false) by checkEquivalent, by check's verdicts and
// on random vectors.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>

#include "analysis/check.h"
#include "analysis/optimize.h"
#include "ir/eval.h"
#include "ir/flatten.h"
#include "test_util.h"

using namespace gapps;
using gapps::testing::expectChosenLive;
using gapps::testing::expectSameChoices;
using gapps::testing::randomInputs;
using gapps::testing::randomValue;

namespace {

const char* kHead = R"(
(module fac)
(declare-inputs (x bool) (y bool) (z bool) (n (uint 4)))
(declare-action-vector (a (uint 3)) (b (uint 3)) (c (uint 3)))
)";

// Complete: every part has an unconditional last pair.
const char* kComplete = R"(
(top-goal (and (if x (do a 1) (do a 2))
               (if y (do b 1) (if z (do b 2) (do b 3)))))
)";

// Incomplete: the first part has no pair where x is false and n >= 3.
const char* kIncomplete = R"(
(top-goal (and (if x (do a 1) (if (< n 3) (do a 2)))
               (if y (do b 1) (if z (do b 2) (do b 3)))))
)";

// Dead pairs in a part and after the product: (> n 10) cannot hold where the
// product applies (n < 8), (< n 4) is shadowed by (< n 6) in its part, and
// the pair (< n 8) -> a 5 by the product, whose parts always apply.
const char* kDead = R"(
(top-goal
  (or (if (< n 8)
        (and (or (if (> n 10) (do a 1))
                 (if (< n 6) (do a 2))
                 (if (< n 4) (do a 3))
                 (do a 4))
             (if y (do b 1) (if z (do b 2) (do b 3)))))
      (if (< n 8) (do a 5))
      (do a 6)))
)";

// A prio in a part (its guard (not x) implied by the order) and a product in a
// prio level, for -O.
const char* kPrio = R"(
(top-goal
  (prio (if (and x y z) (do a 7))
        (and (prio (if x (do a 1)) (if (< n 5) (do a 2)) (do a 3))
             (or (if y (do b 1)) (if (and (not y) z) (do b 2)) (do b 3)))))
)";

// A product in a part of a product, under an `if`, beside a pair.
const char* kNested = R"(
(top-goal (and (if x (do a 1) (if y (do a 2) (do a 3)))
               (or (if z (and (if x (do b 1) (do b 2))
                              (if y (do c 1) (if (< n 4) (do c 2) (do c 3)))))
                   (if (< n 9) (and (do b 4) (do c 4))))))
)";

std::unique_ptr<Compilation> build(const char* body, bool factor = true) {
  CompileOptions o;
  o.reduce.factor = factor;
  auto c = gapps::testing::compile(std::string(kHead) + body, o);
  EXPECT_TRUE(c->ok()) << c->diags.render();
  return c;
}

bool chooses(const EvalResult& er, size_t k) {
  return std::find(er.chosen.begin(), er.chosen.end(), static_cast<uint32_t>(k)) != er.chosen.end();
}

// The index of the pair whose condition prints as `cond` and whose field a is `a`.
size_t findPair(const Program& p, const std::string& cond, const std::string& a) {
  auto names = p.inputNames();
  for (size_t k = 0; k < p.pairs.size(); ++k)
    if (p.dag.print(p.pairs[k].cond, names) == cond && p.pairs[k].action[0] != kNoNode &&
        p.dag.print(p.pairs[k].action[0], names) == a)
      return k;
  ADD_FAILURE() << "no pair " << cond << " -> a=" << a;
  return 0;
}

// The verdicts of check on p, against the evaluator on random vectors.
void expectVerdictsHold(const Program& p, const CheckResult& r, std::mt19937_64& rng) {
  EXPECT_TRUE(r.internalErrors.empty()) << (r.internalErrors.empty() ? "" : r.internalErrors[0]);
  EXPECT_EQ(r.unknowns, 0);
  Evaluator ev(p);
  for (size_t k = 0; k < r.pairs.size(); ++k)
    if (r.pairs[k].status == PairStatus::Live) {
      EXPECT_TRUE(chooses(ev.run(r.pairs[k].witness), k)) << k;
    }
  expectChosenLive(p, r, ev, rng, 2000);
}

TEST(CheckTree, TheProgramsAreFactored) {
  for (const char* body : {kComplete, kIncomplete, kDead, kPrio, kNested}) {
    auto c = build(body);
    EXPECT_TRUE(c->program->factored()) << body;
    EXPECT_FALSE(build(body, false)->program->factored());
  }
}

TEST(CheckTree, NestedProductIsCheckedOnTheTree) {
  auto c = build(kNested);
  const Program& p = *c->program;
  ASSERT_EQ(p.products.size(), 2u);
  ASSERT_EQ(p.top.items.size(), 1u);
  EXPECT_EQ(p.products[0].parts[1].items[0].kind, Item::ProductItem);
  CheckResult r = checkProgram(p, {});
  // Where z is false and n >= 9 the second part of the outer product has no pair.
  ASSERT_EQ(r.complete, Verdict::Fails);
  EXPECT_EQ(r.counterexample[2], 0);
  EXPECT_GE(r.counterexample[3], 9);
  EXPECT_EQ(r.deadCount(), 0u);
  std::mt19937_64 rng(5);
  expectVerdictsHold(p, r, rng);
  // The inner product's pairs are in product [*1].
  for (const Item& it : p.products[1].parts[0].items) EXPECT_EQ(r.pairs[it.index].product, 1);
}

TEST(CheckTree, FactoredCompleteProgram) {
  auto c = build(kComplete);
  const Program& p = *c->program;
  ASSERT_EQ(p.pairs.size(), 5u);
  CheckResult r = checkProgram(p, {});
  EXPECT_EQ(r.complete, Verdict::Holds);
  EXPECT_EQ(r.deadCount(), 0u);
  EXPECT_FALSE(r.anyFinding());
  // One query per pair and one for completeness, on 5 pairs, not 6 flat ones.
  EXPECT_EQ(r.queries, 6);
  for (const PairCheck& pc : r.pairs) EXPECT_EQ(pc.product, 0);
  std::mt19937_64 rng(1);
  expectVerdictsHold(p, r, rng);
  std::string text = formatCheck(p, c->sources, r);
  EXPECT_NE(text.find("5 pairs in 1 product (6 flat pairs) over 4 inputs"), std::string::npos) << text;
}

TEST(CheckTree, FactoredIncompleteProgramHasAReplayedCounterexample) {
  auto c = build(kIncomplete);
  const Program& p = *c->program;
  CheckResult r = checkProgram(p, {});
  ASSERT_EQ(r.complete, Verdict::Fails);
  ASSERT_EQ(r.counterexample.size(), 4u);
  EXPECT_EQ(r.counterexample[0], 0);  // x false
  EXPECT_GE(r.counterexample[3], 3);  // n >= 3
  EvalResult er = Evaluator(p).run(r.counterexample);
  EXPECT_TRUE(er.error);
  EXPECT_TRUE(er.chosen.empty());
  EXPECT_EQ(r.deadCount(), 0u);
  std::mt19937_64 rng(2);
  expectVerdictsHold(p, r, rng);
  // The flat program has the same verdict.
  auto f = build(kIncomplete, false);
  EXPECT_EQ(checkProgram(*f->program, {}).complete, Verdict::Fails);
}

TEST(CheckTree, DeadPairsInAPartAndShadowedByAProduct) {
  auto c = build(kDead);
  const Program& p = *c->program;
  CheckResult r = checkProgram(p, {});
  EXPECT_EQ(r.complete, Verdict::Holds);
  const size_t unsatPair = findPair(p, "(< 10 n)", "1"), inPart = findPair(p, "(< n 4)", "3"),
               earlier = findPair(p, "(< n 6)", "2"), afterProduct = findPair(p, "(< n 8)", "5");
  EXPECT_EQ(r.pairs[unsatPair].status, PairStatus::Unsat);
  EXPECT_EQ(r.pairs[unsatPair].product, 0);
  EXPECT_EQ(r.pairs[inPart].status, PairStatus::Shadowed);
  EXPECT_EQ(r.pairs[inPart].shadowers, std::vector<size_t>{earlier});
  EXPECT_EQ(r.pairs[afterProduct].status, PairStatus::Shadowed);
  EXPECT_TRUE(r.pairs[afterProduct].shadowers.empty());
  EXPECT_EQ(r.pairs[afterProduct].shadowerProducts, std::vector<size_t>{0});
  EXPECT_EQ(r.pairs[afterProduct].product, -1);
  EXPECT_EQ(r.deadCount(), 3u);
  std::mt19937_64 rng(3);
  expectVerdictsHold(p, r, rng);
  std::string text = formatCheck(p, c->sources, r);
  EXPECT_NE(text.find(fmt::format("pair [{}] can never be chosen: its condition is unsatisfiable where product [*0] "
                                  "can apply",
                                  unsatPair)),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(fmt::format("pair [{}] can never be chosen: wherever its condition holds in product [*0], that "
                                  "of earlier pair [{}] holds too",
                                  inPart, earlier)),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(fmt::format("pair [{}] can never be chosen: wherever its condition holds, that of earlier "
                                  "product [*0] holds too",
                                  afterProduct)),
            std::string::npos)
      << text;
  // Each dead pair made false changes nothing.
  for (size_t k : {unsatPair, inPart, afterProduct}) {
    Program without = p;
    without.pairs[k].cond = without.dag.constBool(false);
    EXPECT_EQ(checkEquivalent(p, without, {}).equal, Verdict::Holds) << k;
  }
}

// The factored program and its flat one: proved equal; a mutation in a part
// (one action changed, one condition conjunct dropped) is caught, with a
// vector on which the evaluators differ.
TEST(CheckTree, FactoredEqualsFlatAndMutationsAreCaught) {
  for (const char* body : {kComplete, kIncomplete, kDead, kPrio, kNested}) {
    SCOPED_TRACE(body);
    auto c = build(body), f = build(body, false);
    const Program& p = *c->program;
    EXPECT_EQ(checkEquivalent(p, *f->program, {}).equal, Verdict::Holds);
    EXPECT_EQ(checkEquivalent(*f->program, p, {}).equal, Verdict::Holds);
    Program flat;
    std::string why;
    ASSERT_TRUE(flattenProgram(p, 1000, &flat, &why)) << why;
    EXPECT_EQ(checkEquivalent(p, flat, {}).equal, Verdict::Holds);
  }
  auto c = build(kComplete), f = build(kComplete, false);
  const Program& p = *c->program;
  const Program& flat = *f->program;
  std::vector<Program> bad(2, p);
  // y -> b 1 becomes y -> b 4.
  size_t k = 0;
  for (; k < p.pairs.size(); ++k)
    if (p.dag.print(p.pairs[k].cond, p.inputNames()) == "y") break;
  ASSERT_LT(k, p.pairs.size());
  bad[0].pairs[k].action[1] = bad[0].dag.constInt(4);
  // The pair after it, (and (not y) z) -> b 2, loses its z (its (not y) is
  // implied by the order: dropping that one is -O's job, not a mutation).
  const Node n = bad[1].dag.node(bad[1].pairs[k + 1].cond);
  ASSERT_EQ(n.op, Op::And);
  std::vector<NodeId> rest;
  for (NodeId x : n.args)
    if (bad[1].dag.node(x).op == Op::Not) rest.push_back(x);
  ASSERT_EQ(rest.size(), 1u);
  bad[1].pairs[k + 1].cond = rest[0];
  for (const Program& b : bad) {
    EquivResult eq = checkEquivalent(flat, b, {});
    ASSERT_EQ(eq.equal, Verdict::Fails);
    EvalResult ra = Evaluator(flat).run(eq.counterexample), rb = Evaluator(b).run(eq.counterexample);
    EXPECT_TRUE(ra.fields != rb.fields || ra.error != rb.error) << formatInputs(p, eq.counterexample);
  }
}

// -O of a factored program: the evaluator's outputs and chosen pairs (through
// newIndex) are those of the unoptimised program on random vectors, it is
// proved equivalent to it and to the flat program, and has no dead pair left.
TEST(OptimizeTree, FactoredProgramsKeepTheirOutputs) {
  std::mt19937_64 rng(4);
  for (const char* body : {kComplete, kIncomplete, kDead, kPrio, kNested}) {
    SCOPED_TRACE(body);
    auto c = build(body), f = build(body, false);
    const Program& p = *c->program;
    OptimizeReport rep;
    Program q = optimizeProgram(p, {}, &rep);
    EXPECT_EQ(rep.unknowns, 0);
    EXPECT_EQ(q.pairs.size() + rep.droppedPairs.size(), p.pairs.size());
    EXPECT_LE(rep.condNodesAfter, rep.condNodesBefore);
    EXPECT_EQ(checkEquivalent(p, q, {}).equal, Verdict::Holds);
    EXPECT_EQ(checkEquivalent(*f->program, q, {}).equal, Verdict::Holds);
    // What -O keeps is live iff it was (its context leaves out the other
    // parts' domains, check's does not: a kept pair may still be dead).
    CheckResult r = checkProgram(p, {}), rq = checkProgram(q, {});
    EXPECT_EQ(rq.deadCount() + rep.droppedPairs.size(), r.deadCount());
    EXPECT_EQ(rq.complete, r.complete);
    expectSameChoices(p, q, rep.newIndex, rng, 3000);
  }
}

TEST(OptimizeTree, DropsDeadPartPairsAndImpliedGuards) {
  auto c = build(kDead);
  const Program& p = *c->program;
  OptimizeReport rep;
  Program q = optimizeProgram(p, {}, &rep);
  std::vector<size_t> dead = {findPair(p, "(< 10 n)", "1"), findPair(p, "(< n 4)", "3"),
                              findPair(p, "(< n 8)", "5")};
  std::sort(dead.begin(), dead.end());
  EXPECT_EQ(rep.droppedPairs, dead);
  ASSERT_EQ(q.products.size(), 1u);
  ASSERT_EQ(q.top.items.size(), 2u);
  EXPECT_EQ(q.products[0].parts[0].items.size(), 2u);
  // In the second part (not y) follows from y -> b 1 failing; the last pair's
  // whole condition from the two before.
  auto names = q.inputNames();
  std::vector<std::string> part2;
  for (const Item& it : q.products[0].parts[1].items) part2.push_back(q.dag.print(q.pairs[it.index].cond, names));
  EXPECT_EQ(part2, (std::vector<std::string>{"y", "z", "true"}));
  // Pairs are numbered depth first along the new tree.
  uint32_t next = 0;
  auto walk = [&](auto& self, const Block& b) -> void {
    for (const Item& it : b.items) {
      if (it.kind == Item::PairItem) {
        EXPECT_EQ(it.index, next++);
      } else {
        for (const Block& part : q.products[it.index].parts) self(self, part);
      }
    }
  };
  walk(walk, q.top);
  EXPECT_EQ(next, q.pairs.size());
  std::string text = formatOptimizeReport(p, rep);
  EXPECT_NE(text.find("-O: 3 of 9 pairs dropped, 0 of 1 products dropped"), std::string::npos) << text;
}

// A product whose part loses every pair never applies: it is dropped, and the
// program left is flat.
TEST(OptimizeTree, AProductWithAnEmptyPartIsDropped) {
  auto c = build(R"(
(top-goal
  (or (do a 6)
      (and (if x (do a 1) (do a 2))
           (if y (do b 1) (if z (do b 2) (do b 3))))))
)");
  const Program& p = *c->program;
  ASSERT_TRUE(p.factored());
  OptimizeReport rep;
  Program q = optimizeProgram(p, {}, &rep);
  EXPECT_EQ(rep.droppedProducts, std::vector<size_t>{0});
  EXPECT_EQ(q.pairs.size(), 1u);
  EXPECT_FALSE(q.factored());
  EXPECT_TRUE(q.top.items.empty());
  EXPECT_EQ(checkEquivalent(p, q, {}).equal, Verdict::Holds);
  EXPECT_NE(formatOptimizeReport(p, rep).find("-O: product [*0] dropped"), std::string::npos);
}

// ---------------------------------------------------------------------------
// Random factored programs: goals over disjoint sets of the fields a, b, c,
// joined by `and` (so independent), inside if/or/prio, nested to depth 3.

// Each sub-goal is made before the text that holds it, so the program of a
// seed does not depend on the compiler's order of argument evaluation.
struct RandomGoals {
  std::mt19937_64& rng;
  std::string cond() {
    switch (rng() % 7) {
      case 0: return "x";
      case 1: return "(not y)";
      case 2: return "z";
      case 3: return fmt::format("(< n {})", rng() % 16);
      case 4: return fmt::format("(> m {})", rng() % 16);
      case 5: return "(= n m)";
      default: {
        const std::string l = cond(), r = cond();
        return "(and " + l + " " + r + ")";
      }
    }
  }
  std::string goals(const std::string& fields, int depth, int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += " " + goal(fields, depth);
    return s;
  }
  // A goal setting only `fields`; at depth 0 a `do` of each.
  std::string goal(const std::string& fields, int depth) {
    // Half the goals over two fields or more are an independent `and`.
    const uint64_t pick = depth <= 0 ? 0 : fields.size() >= 2 && rng() % 2 ? 5 : 1 + rng() % 4;
    if (pick == 5) {  // the fields split
      const size_t cut = 1 + rng() % (fields.size() - 1);
      const std::string l = goal(fields.substr(0, cut), depth - 1), r = goal(fields.substr(cut), depth - 1);
      return "(and " + l + " " + r + ")";
    }
    switch (pick) {
      case 1: {
        const std::string c = cond();
        return "(if " + c + goals(fields, depth - 1, 2) + ")";
      }
      case 2: {
        const std::string c = cond();
        return "(if " + c + goals(fields, depth - 1, 1) + ")";
      }
      case 3: return "(or" + goals(fields, depth - 1, 3) + ")";
      case 4: return "(prio" + goals(fields, depth - 1, 2) + ")";
      default: {
        std::string g;
        for (char f : fields) g += fmt::format(" (do {} {})", f, 1 + rng() % 7);
        return fields.size() == 1 ? g.substr(1) : "(and" + g + ")";
      }
    }
  }
};

// Every verdict of check on the tree against the evaluator and against the
// flat program; -O keeps every output and chosen pair, and removes exactly
// dead pairs (a pair is live in the result iff it was).
TEST(CheckTree, RandomFactoredProgramsAgreeWithTheFlatProgram) {
  std::mt19937_64 rng(14);
  RandomGoals gen{rng};
  int factored = 0, products = 0, nested = 0, dead = 0, incomplete = 0, dropped = 0;
  for (int t = 0; t < 80; ++t) {
    const std::string text = fmt::format(
        "(module rnd)\n(declare-inputs (x bool) (y bool) (z bool) (n (uint 4)) (m (uint 4)))\n"
        "(declare-action-vector (a (uint 3)) (b (uint 3)) (c (uint 3)))\n(top-goal {})\n",
        gen.goal(t % 2 ? "abc" : "abbc", 4));
    SCOPED_TRACE(text);
    CompileOptions fo;
    fo.reduce.factor = false;
    auto c = gapps::testing::compile(text), f = gapps::testing::compile(text, fo);
    ASSERT_TRUE(c->ok() && f->ok()) << c->diags.render();
    const Program& p = *c->program;
    if (!p.factored()) continue;
    ++factored;
    products += static_cast<int>(p.products.size());
    for (const Product& pd : p.products)
      for (const Block& part : pd.parts)
        for (const Item& it : part.items) nested += it.kind == Item::ProductItem;
    CheckResult r = checkProgram(p, {});
    expectVerdictsHold(p, r, rng);
    dead += static_cast<int>(r.deadCount());
    incomplete += r.complete == Verdict::Fails;
    if (r.complete == Verdict::Fails) {
      ASSERT_TRUE(Evaluator(p).run(r.counterexample).error);
    }
    ASSERT_EQ(checkProgram(*f->program, {}).complete, r.complete);
    ASSERT_EQ(checkEquivalent(p, *f->program, {}).equal, Verdict::Holds);
    for (size_t k = 0, n = 0; k < r.pairs.size() && n < 3; ++k)
      if (r.pairs[k].status != PairStatus::Live) {
        ++n;
        Program without = p;
        without.pairs[k].cond = without.dag.constBool(false);
        ASSERT_EQ(checkEquivalent(p, without, {}).equal, Verdict::Holds) << "pair " << k;
      }
    OptimizeReport rep;
    Program q = optimizeProgram(p, {}, &rep);
    ASSERT_EQ(rep.unknowns, 0);
    dropped += static_cast<int>(rep.droppedPairs.size() + rep.droppedConjuncts.size());
    ASSERT_EQ(checkEquivalent(p, q, {}).equal, Verdict::Holds);
    ASSERT_EQ(checkEquivalent(*f->program, q, {}).equal, Verdict::Holds);
    // -O drops pairs dead in a context without the sibling parts' domains,
    // check finds those dead with them: what -O keeps may still be dead.
    CheckResult rq = checkProgram(q, {});
    ASSERT_EQ(rq.deadCount() + rep.droppedPairs.size(), r.deadCount());
    for (size_t k = 0; k < p.pairs.size(); ++k)
      if (rep.newIndex[k] >= 0) {
        ASSERT_EQ(rq.pairs[static_cast<size_t>(rep.newIndex[k])].status == PairStatus::Live,
                  r.pairs[k].status == PairStatus::Live)
            << k;
      }
    expectSameChoices(p, q, rep.newIndex, rng, 500);
  }
  // Not vacuous: factored programs, nested products, gaps, dead pairs.
  EXPECT_GT(factored, 20);
  EXPECT_GT(nested, 0);
  EXPECT_GT(incomplete, 0);
  EXPECT_GT(dead, 0);
  EXPECT_GT(dropped, 0);
  std::cout << "[ tree     ] " << factored << " factored programs, " << products << " products (" << nested
            << " in a part): " << incomplete << " incomplete, " << dead << " dead pairs, " << dropped
            << " pairs and conjuncts dropped by -O\n";
}

}  // namespace
