// Unit tests of goal evaluation (LANGUAGE.md, "Evaluation: goals to programs"):
// one small program per rule, with its reduced program checked by hand.
#include "test_util.h"

using namespace gapps::testing;
using gapps::CompileOptions;

namespace {

const char* kDecl = R"(
(declare-inputs (x (int 8)) (y (uint 4)) (p bool) (q bool))
(declare-action-vector (a int) (b (uint 4)) (s string))
)";

std::string prog(const std::string& rest) { return std::string(kDecl) + rest; }

TEST(Do, OnePairWithOneFieldSet) {
  EXPECT_EQ(reduceOk(prog("(top-goal (do a x))")), Strings{"true -> x _ _"});
  EXPECT_EQ(reduceOk(prog("(top-goal (do 1 7))")), Strings{"true -> _ 7 _"});  // field by position
}

TEST(Or, UnionLeftFirst) {
  EXPECT_EQ(reduceOk(prog("(top-goal (or (do a 1) (do b 2) (do s \"hi\")))")),
            (Strings{"true -> 1 _ _", "true -> _ 2 _", "true -> _ _ \"hi\""}));
}

TEST(And, CrossProductLeftOuter) {
  EXPECT_EQ(reduceOk(prog("(top-goal (and (or (if p (do a 1)) (if q (do a 2))) (or (do b 3) (do b 4))))")),
            (Strings{"p -> 1 3 _", "p -> 1 4 _", "q -> 2 3 _", "q -> 2 4 _"}));
}

TEST(And, MergeabilityDecidedAtCompileTime) {
  // Distinct constants: never mergeable, the pair is dropped.
  EXPECT_EQ(reduceOk(prog("(top-goal (or (and (do a 1) (do a 2)) (do b 1)))")), Strings{"true -> _ 1 _"});
  // Identical expressions: mergeable, no test.
  EXPECT_EQ(reduceOk(prog("(top-goal (and (do a (+ x 1)) (do a (+ x 1))))")), Strings{"true -> (+ x 1) _ _"});
  // Otherwise a run-time equality test; merge takes the left value.
  EXPECT_EQ(reduceOk(prog("(top-goal (and (do a x) (do a 3)))")), Strings{"(= x 3) -> x _ _"});
  // Strings too.
  EXPECT_EQ(reduceOk(prog("(top-goal (or (and (do s \"a\") (do s \"b\")) (and (do s \"a\") (do s \"a\"))))")),
            Strings{"true -> _ _ \"a\""});
}

TEST(And, UnmergeableEverywhereIsEmptyGoal) {
  // The emptied `and` is an empty goal of its own, saying why, and so is the
  // goal whose rule it is the body of.
  auto c = compile(prog("(defgoalr (ach g) (and (do a 1) (do a 2))) (top-goal (or (ach g) (do b 1)))"));
  ASSERT_TRUE(c->ok()) << c->diags.render();
  ASSERT_EQ(c->program->emptyGoals.size(), 2u);
  EXPECT_EQ(c->program->emptyGoals[0].goal, "(and (do a 1) (do a 2))");
  EXPECT_EQ(c->program->emptyGoals[0].why, "every combination of its goals is unmergeable on the field 'a' (1 and 2)");
  EXPECT_EQ(c->program->emptyGoals[1].goal, "(ach g)");
  EXPECT_FALSE(c->program->emptyGoals[1].noRule);
  EXPECT_EQ(c->program->emptyGoals[1].why, "");
}

TEST(And, UserMergeFunctions) {
  const char* m = "(defmergeability a (v1 v2) (< (abs (- v1 v2)) 10)) (defmerge a (v1 v2) (+ v1 v2))";
  EXPECT_EQ(reduceOk(prog(std::string(m) + "(top-goal (and (do a x) (do a 5)))")),
            Strings{"(< (abs (- x 5)) 10) -> (+ x 5) _ _"});
  // !1 as the mergeability: always mergeable; the other field keeps the default rules.
  EXPECT_EQ(reduceOk(prog("(defmergeability a (v1 v2) !1) (defmerge a (v1 v2) (max v1 v2))"
                          "(top-goal (and (and (do a x) (do b 1)) (and (do a 2) (do b 1))))")),
            Strings{"true -> (max x 2) 1 _"});
  // A mergeability that is false at compile time drops the pair.
  EXPECT_EQ(reduceOk(prog("(defmergeability b (v1 v2) (= v1 v2)) (top-goal (or (and (do b 1) (do b 2)) (do a 0)))")),
            Strings{"true -> 0 _ _"});
}

TEST(If, ConjoinCondition) {
  EXPECT_EQ(reduceOk(prog("(top-goal (if (< x 0) (do a 1) (do a 2)))")),
            (Strings{"(< x 0) -> 1 _ _", "(<= 0 x) -> 2 _ _"}));
  EXPECT_EQ(reduceOk(prog("(top-goal (if p (or (do a 1) (do b 2))))")), (Strings{"p -> 1 _ _", "p -> _ 2 _"}));
  // A constant condition decides the branch at compile time.
  EXPECT_EQ(reduceOk(prog("(defconst *on* true) (top-goal (if *on* (do a 1) (do a 2)))")), Strings{"true -> 1 _ _"});
}

TEST(Not, DeMorganAndDuality) {
  const char* rules = R"(
    (defgoalr (maint (not hot)) (do a 1))
    (defgoalr (maint (not wet)) (do b 2))
    (defgoalr (ach (not cold)) (do a 3))
    (defgoalr (maint cold) (do a 4))
  )";
  // (not (and (ach hot) (ach wet))) = (or (maint (not hot)) (maint (not wet)))
  EXPECT_EQ(reduceOk(prog(std::string(rules) + "(top-goal (not (and (ach hot) (ach wet))))")),
            (Strings{"true -> 1 _ _", "true -> _ 2 _"}));
  // (not (maint cold)) = (ach (not cold))
  EXPECT_EQ(reduceOk(prog(std::string(rules) + "(top-goal (not (maint cold)))")), Strings{"true -> 3 _ _"});
  // Double negation cancels, in goals and in patterns: (not (ach (not cold))) = (maint cold)
  EXPECT_EQ(reduceOk(prog(std::string(rules) + "(top-goal (not (ach (not cold))))")), Strings{"true -> 4 _ _"});
  EXPECT_EQ(reduceOk(prog(std::string(rules) + "(top-goal (not (not (maint cold))))")), Strings{"true -> 4 _ _"});
  EXPECT_EQ(reduceOk(prog(std::string(rules) + "(top-goal (maint (not (not cold))))")), Strings{"true -> 4 _ _"});
  // (not (if c A B)) = (if c (not A) (not B))
  EXPECT_EQ(reduceOk(prog(std::string(rules) + "(top-goal (not (if p (ach hot) (ach wet))))")),
            (Strings{"p -> 1 _ _", "(not p) -> _ 2 _"}));
  // (not (or A B)) = (and (not A) (not B)): a cross product
  EXPECT_EQ(reduceOk(prog(std::string(rules) + "(top-goal (not (or (ach hot) (ach wet))))")),
            Strings{"true -> 1 2 _"});
  // (not (do ..)) is the empty program.
  EXPECT_EQ(reduceOk(prog("(top-goal (or (not (do a 1)) (do b 1)))")), Strings{"true -> _ 1 _"});
}

TEST(Not, OverPrioIsAnError) {
  std::string e = reduceErr(prog("(top-goal (not (prio (do a 1) (do a 2))))"));
  EXPECT_NE(e.find("'not' cannot be applied to 'prio'"), std::string::npos) << e;
}

TEST(Rules, UnionInSourceOrderWithRexParameters) {
  EXPECT_EQ(reduceOk(prog(R"(
    (defgoalr (ach (go ?d) speed) (if p (do a speed)))
    (defgoalr (ach (go left) speed) (do a (- speed)))
    (defgoalr (ach (go right) speed) (do b 1))
    (top-goal (ach (go left) (+ x 1)))
  )")),
            (Strings{"p -> (+ x 1) _ _", "true -> (- (+ x 1)) _ _"}));
}

TEST(Rules, ArgumentCountMustMatch) {
  auto c = compile(prog(R"(
    (defgoalr (ach g [u v]) (do a (+ u v)))
    (defgoalr (ach g u) (do a u))
    (top-goal (ach g [x 2]))
  )"));
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EXPECT_EQ(pairs(*c), Strings{"true -> (+ x 2) _ _"});
}

TEST(Rules, NoRuleIsAWarningOrStrictError) {
  auto c = compile(prog("(top-goal (or (ach missing) (do a 1)))"));
  ASSERT_TRUE(c->ok());
  EXPECT_EQ(c->diags.warningCount(), 1);
  EXPECT_NE(c->diags.render().find("test.gapps:4:15: warning: no rule matches the goal '(ach missing)'"),
            std::string::npos)
      << c->diags.render();
  CompileOptions strict;
  strict.strict = true;
  EXPECT_NE(reduceErr(prog("(top-goal (or (ach missing) (do a 1)))"), strict).find("error: no rule matches"),
            std::string::npos);
}

TEST(Rules, RenamedApartAtEachUse) {
  // The same rule used twice with different bindings of its ?v.
  EXPECT_EQ(reduceOk(prog(R"(
    (defgoalr (ach (set ?f ?v)) (do a ?v))
    (top-goal (or (ach (set a 1)) (ach (set a 2))))
  )")),
            (Strings{"true -> 1 _ _", "true -> 2 _ _"}));
}

TEST(Backtracking, AndCrossesEachBindingWithTheRightOperand) {
  // (pick ?x) binds ?x two ways; (use ?x) is reduced under each binding.
  EXPECT_EQ(reduceOk(prog(R"(
    (defgoalr (ach (pick 1)) (if p (do b 1)))
    (defgoalr (ach (pick 2)) (if q (do b 2)))
    (defgoalr (ach (use 1)) (do a 10))
    (defgoalr (ach (use 2)) (do a 20))
    (top-goal (and (ach (pick ?x)) (ach (use ?x))))
  )")),
            (Strings{"p -> 10 1 _", "q -> 20 2 _"}));
}

TEST(Backtracking, VariableBoundLaterInTheDerivation) {
  // ?v is used in a Rex expression before the right operand binds it.
  EXPECT_EQ(reduceOk(prog(R"(
    (defgoalr (ach (choose 5)) (do b 1))
    (defgoalr (ach (choose 7)) (do b 2))
    (top-goal (and (do a (+ x ?v)) (ach (choose ?v))))
  )")),
            (Strings{"true -> (+ x 5) 1 _", "true -> (+ x 7) 2 _"}));
}

TEST(Backtracking, BindingFlowsOutOfARuleHead) {
  // The head binds the caller's ?r through unification with a structure.
  EXPECT_EQ(reduceOk(prog(R"(
    (defgoalr (ach (where (room 3))) (do b 3))
    (top-goal (and (ach (where (room ?n))) (do a ?n)))
  )")),
            Strings{"true -> 3 3 _"});
}

TEST(Backtracking, UnboundVariableIsAnError) {
  std::string e = reduceErr(prog("(top-goal (do a ?never))"));
  EXPECT_NE(e.find("compile-time variable '?never' is never bound"), std::string::npos) << e;
}

TEST(ConjunctiveHeads, ReplaceTheCrossProductInEitherOrder) {
  const char* rules = R"(
    (defgoalr (ach (have hammer)) (do a 1))
    (defgoalr (ach (have saw)) (do b 2))
    (defgoalr (and (ach (have hammer)) (ach (have saw))) (if p (do a 7) (do a 8)))
  )";
  Strings want = {"p -> 7 _ _", "(not p) -> 8 _ _"};
  EXPECT_EQ(reduceOk(prog(std::string(rules) + "(top-goal (and (ach (have hammer)) (ach (have saw))))")), want);
  EXPECT_EQ(reduceOk(prog(std::string(rules) + "(top-goal (and (ach (have saw)) (ach (have hammer))))")), want);
  // Without a matching conjunctive rule: the cross product.
  EXPECT_EQ(reduceOk(prog(std::string(rules) + "(top-goal (and (ach (have saw)) (maint (have hammer))))")),
            Strings{});
}

TEST(ConjunctiveHeads, GenericRuleWithVariablesEachRuleOnce) {
  EXPECT_EQ(reduceOk(prog(R"(
    (defgoalr (ach (g 1)) (do a 1))
    (defgoalr (ach (g 2)) (do b 2))
    (defgoalr (and (ach (g ?u)) (ach (g ?w))) (do a (+ ?u (* 10 ?w))))
    (defgoalr (and (ach (g 2)) (ach (g ?z))) (do a ?z))
    (top-goal (and (ach (g 1)) (ach (g 2))))
  )")),
            // the first rule in the goal's order; the second only reversed
            (Strings{"true -> 21 _ _", "true -> 1 _ _"}));
}

TEST(Prio, GuardsDroppedWhereOrderImpliesThem) {
  EXPECT_EQ(reduceOk(prog("(top-goal (prio (if p (do a 1)) (if q (do a 2)) (do a 3)))")),
            (Strings{"p -> 1 _ _", "q -> 2 _ _", "true -> 3 _ _"}));
}

TEST(Prio, GuardsStayInsideAnd) {
  EXPECT_EQ(reduceOk(prog("(top-goal (and (prio (if p (do a 1)) (do a 2)) (if q (do b 3) (do b 4))))")),
            (Strings{"(and p q) -> 1 3 _", "(and p (not q)) -> 1 4 _", "(and (not p) q) -> 2 3 _",
                     "(and (not p) (not q)) -> 2 4 _"}));
}

TEST(Prio, PrioAndIsPrioOfPrefixConjunctions) {
  // (prio-and G1 G2 G3) = (prio (and G1 G2 G3) (and G1 G2) G1)
  EXPECT_EQ(reduceOk(prog("(top-goal (prio-and (if p (do a 1)) (if q (do b 2)) (if (< x 0) (do s \"z\"))))")),
            (Strings{"(and p q (< x 0)) -> 1 2 \"z\"", "(and p q) -> 1 2 _", "p -> 1 _ _"}));
}

TEST(Prio, NestedInAndWithRealGuardOverADomain) {
  // The guard of the second alternative is the negation of the first's domain.
  EXPECT_EQ(reduceOk(prog("(top-goal (and (do b 1) (prio (or (if p (do a 1)) (if q (do a 2))) (do a 3))))")),
            (Strings{"p -> 1 1 _", "q -> 2 1 _", "(not (or p q)) -> 3 1 _"}));
}

TEST(Limits, DepthLimitPrintsTheChain) {
  CompileOptions o;
  o.reduce.maxDepth = 5;
  std::string e = reduceErr(prog("(defgoalr (ach (n ?k)) (ach (n (s ?k)))) (top-goal (ach (n 0)))"), o);
  EXPECT_NE(e.find("reduction deeper than 5 nested rule applications"), std::string::npos) << e;
  EXPECT_NE(e.find("note: while reducing '(ach (n (s (s (s (s 0))))))'"), std::string::npos) << e;
  EXPECT_NE(e.find("note: while reducing '(ach (n 0))'"), std::string::npos) << e;
}

TEST(Limits, CycleUpToRenaming) {
  std::string e = reduceErr(prog(R"(
    (defgoalr (ach (ping ?x)) (ach (pong ?x)))
    (defgoalr (ach (pong ?y)) (ach (ping ?y)))
    (top-goal (ach (ping ?z)))
  )"));
  EXPECT_NE(e.find("the goal '(ach (ping ?z))' recurs in its own reduction"), std::string::npos) << e;
  EXPECT_NE(e.find("while reducing '(ach (pong ?z))'"), std::string::npos) << e;
}

TEST(Limits, PairLimitNamesTheGoal) {
  const std::string text = prog(R"(
    (defgoalr (ach ten) (or (do a 0) (do a 1) (do a 2) (do a 3) (do a 4) (do a 5) (do a 6) (do a 7) (do a 8) (do a 9)))
    (defgoalr (ach tenb) (or (do b 0) (do b 1) (do b 2) (do b 3) (do b 4) (do b 5) (do b 6) (do b 7) (do b 8) (do b 9)))
    (defgoalr (ach tens) (or (do s "0") (do s "1") (do s "2") (do s "3") (do s "4") (do s "5") (do s "6")))
    (top-goal (and (and (ach ten) (ach tenb)) (ach tens)))
  )");
  CompileOptions o;
  o.reduce.maxPairs = 100;
  o.reduce.factor = false;  // the flat program: 700 pairs
  std::string e = reduceErr(text, o);
  EXPECT_NE(e.find("grows past 100 pairs (--max-pairs)"), std::string::npos) << e;
  EXPECT_NE(e.find("(and (and (ach ten) (ach tenb)) (ach tens))"), std::string::npos) << e;
  // Factored (the sides set different fields): 27 pairs in one product, within the limit.
  o.reduce.factor = true;
  auto c = gapps::testing::compile(text, o);
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EXPECT_EQ(c->program->pairs.size(), 27u);
  EXPECT_EQ(c->program->products.size(), 1u);
}

TEST(Simplify, FalseConditionsDropPairs) {
  EXPECT_EQ(reduceOk(prog("(top-goal (or (if (and p (not p)) (do a 1)) (if (< y 0) (do a 2)) (do a 3)))")),
            Strings{"true -> 3 _ _"});
  // x ∧ ¬x across an if nest
  EXPECT_EQ(reduceOk(prog("(top-goal (if p (or (if (not p) (do a 1)) (do a 2))))")), Strings{"p -> 2 _ _"});
}

// Results larger than the reduction keeps in vectors (kEager, 32 pairs) are
// shared sequences, extended in O(1) by `if`, `or` and goals and materialized
// where the pairs themselves are needed: each way must give the pairs an eager
// reduction gives. (lv n) for n < 80 is (if (< x n-40) (do a n) (ach (lv n+1))).
std::string chain() {
  std::string s;
  for (int n = 0; n < 80; ++n)
    s += "(defgoalr (ach (lv " + std::to_string(n) + ")) (if (< x " + std::to_string(n - 40) + ") (do a " +
         std::to_string(n) + ") (ach (lv " + std::to_string(n + 1) + "))))\n";
  return s + "(defgoalr (ach (lv 80)) (do a 99))\n";
}
// The pairs of (ach (lv from)) under the condition `outer` (empty: none), `b` set to b.
Strings chainPairs(int from, const std::string& outer, const std::string& b) {
  Strings v;
  for (int k = from; k <= 80; ++k) {
    std::vector<std::string> c;
    if (!outer.empty()) c.push_back(outer);
    for (int j = from; j < k; ++j) c.push_back("(<= " + std::to_string(j - 40) + " x)");
    if (k < 80) c.push_back("(< x " + std::to_string(k - 40) + ")");
    std::string cond = c.size() == 1 ? c[0] : "(and";
    if (c.size() > 1) {
      for (const std::string& x : c) cond += " " + x;
      cond += ")";
    }
    v.push_back(cond + " -> " + std::to_string(k < 80 ? k : 99) + " " + b + " _");
  }
  return v;
}
Strings cat(Strings a, const Strings& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(Sequences, LongChainsConjoinEveryEnclosingCondition) {
  // (lv 30) again, memoized (51 pairs), under a condition of its own.
  EXPECT_EQ(reduceOk(prog(chain() + "(top-goal (or (ach (lv 0)) (if p (ach (lv 30)))))")),
            cat(chainPairs(0, "", "_"), chainPairs(30, "p", "_")));
}

TEST(Sequences, MaterializedWherePairsAreNeeded) {
  // A cross product, a prio, and a goal reduced under bindings (closed before
  // it is memoized) all take the pairs one by one.
  EXPECT_EQ(reduceOk(prog(chain() + "(top-goal (and (ach (lv 0)) (do b 1)))")), chainPairs(0, "", "1"));
  EXPECT_EQ(reduceOk(prog(chain() + "(top-goal (prio (ach (lv 0)) (do a 5)))")),
            cat(chainPairs(0, "", "_"), Strings{"true -> 5 _ _"}));
  EXPECT_EQ(reduceOk(prog(chain() + "(defgoalr (ach (pick 2)) (do b 2))"
                                    "(top-goal (and (ach (pick ?v)) (or (ach (lv 0)) (if p (ach (lv 30))))))")),
            cat(chainPairs(0, "", "2"), chainPairs(30, "p", "2")));
}

// A pair's condition is one flat conjunction of every enclosing condition and
// its own, simplified as one `and`, whether or not the goals above it were
// memoized and used before (docs/language.md): here 65 conjuncts, past the
// 64 to which the DAG flattens nested ands.
TEST(Sequences, AConditionIsOneConjunctionHoweverItsGoalsWereMemoized) {
  std::string big = "(defgoalr (ach big) (or";
  for (int k = 1; k <= 33; ++k) big += " (do a " + std::to_string(k) + ")";
  std::string deep = "(defgoalr (ach deep) ";
  for (int k = 1; k <= 64; ++k) deep += "(if (> x " + std::to_string(k) + ") ";
  deep += "(ach big)" + std::string(64, ')') + ")\n";
  std::string under = "(and";
  for (int k = 1; k <= 64; ++k) under += " (< " + std::to_string(k) + " x)";
  auto pairsUnder = [](const std::string& cond) {
    Strings v;
    for (int k = 1; k <= 33; ++k) v.push_back(cond + ")" + " -> " + std::to_string(k) + " _ _");
    return v;
  };
  const std::string rules = big + "))\n" + deep;
  EXPECT_EQ(reduceOk(prog(rules + "(top-goal (or (ach deep) (if q (ach deep))))")),
            cat(pairsUnder(under), pairsUnder("(and q" + under.substr(4))));
  // The second use contradicts (< 5 x): all its pairs are dropped.
  EXPECT_EQ(reduceOk(prog(rules + "(top-goal (or (ach deep) (if (<= x 5) (ach deep))))")), pairsUnder(under));
}

TEST(Memo, RepeatedSubgoalGivesTheSamePairs) {
  auto v = reduceOk(prog(R"(
    (defgoalr (ach sub) (if p (do a 1) (do a 2)))
    (top-goal (or (ach sub) (ach sub)))
  )"));
  EXPECT_EQ(v, (Strings{"p -> 1 _ _", "(not p) -> 2 _ _", "p -> 1 _ _", "(not p) -> 2 _ _"}));
}

}  // namespace
