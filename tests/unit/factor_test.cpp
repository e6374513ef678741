// Independent conjunctions (LANGUAGE.md, "Independent conjunctions"): the
// factored program means what the flat one does. Random programs of
// gapps-gen's `factor` and `bench-factor` kinds (every case: disjoint fields,
// equal constants, mergeability true, custom merges, clashing values, shared
// bindings, products in prio/or/not) are reduced both ways and evaluated on the
// corners and random vectors: the same outputs and error everywhere, and the
// factored evaluator's flat index is the one of the list ir/flatten.h makes.
#include <gtest/gtest.h>

#include <random>

#include "gen.h"
#include "ir/flatten.h"
#include "test_util.h"

namespace gapps {
namespace {

using testing::compile;

CompileOptions flatOptions() {
  CompileOptions o;
  o.reduce.factor = false;
  return o;
}

// Corners (each input at its extremes and 0) and then random vectors.
std::vector<std::vector<i128>> vectorsFor(const Program& p, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::vector<i128>> out;
  const auto& ins = p.inputs();
  std::vector<i128> mid(ins.size(), 0);
  out.push_back(mid);
  for (size_t i = 0; i < ins.size(); ++i) {
    ValueType t = ins[i].type.valueType();
    for (i128 v : {t.lo, t.hi}) {
      std::vector<i128> x = mid;
      x[i] = v;
      out.push_back(x);
    }
  }
  for (int k = 0; k < n; ++k) {
    std::vector<i128> x;
    for (const InputDecl& in : ins) {
      ValueType t = in.type.valueType();
      const uint64_t span = static_cast<uint64_t>(t.hi - t.lo) + 1;
      x.push_back(t.lo + static_cast<i128>(rng() % span));
    }
    out.push_back(x);
  }
  return out;
}

// The factored and the flat reduction of `text` agree on every vector.
// Returns the number of products, for the caller's coverage count.
size_t expectSameMeaning(const std::string& text, uint64_t seed) {
  auto fa = compile(text);
  auto fl = compile(text, flatOptions());
  EXPECT_TRUE(fa->ok()) << fa->diags.render() << text;
  EXPECT_TRUE(fl->ok()) << fl->diags.render() << text;
  if (!fa->ok() || !fl->ok()) return 0;
  const Program& a = *fa->program;
  const Program& b = *fl->program;
  EXPECT_FALSE(b.factored());
  Program listed;
  std::string why;
  const bool small = flattenProgram(a, 200000, &listed, &why);
  Evaluator ea(a), eb(b);
  std::optional<Evaluator> el;
  if (small) el.emplace(listed);
  for (const auto& v : vectorsFor(a, 400, seed)) {
    EvalResult ra = ea.run(v), rb = eb.run(v);
    EXPECT_EQ(ra.error, rb.error) << text;
    EXPECT_EQ(ra.fields, rb.fields) << text;
    EXPECT_EQ(ra.error, ra.chosen.empty());
    if (el) {
      EvalResult rl = el->run(v);
      EXPECT_EQ(rl.fields, ra.fields);
      EXPECT_EQ(rl.pair, ra.pair) << "the flat index of the factored evaluator";
    }
    if (::testing::Test::HasFailure()) return 0;
  }
  return a.products.size();
}

// Half of them in the sanitizers' run (Debug, ASan): every path of the mix
// is in the first 60 (products kept and expanded, merger units, regrouped
// chains), at a quarter of the cost there of the 120.
#if defined(__SANITIZE_ADDRESS__) || !defined(NDEBUG)
constexpr uint64_t kRandomFactorPrograms = 60;
#else
constexpr uint64_t kRandomFactorPrograms = 120;
#endif

TEST(Factor, RandomProgramsMeanWhatTheirFlatProgramMeans) {
  size_t factored = 0, programs = 0;
  for (uint64_t seed = 1; seed <= kRandomFactorPrograms; ++seed) {
    gen::Options o;
    o.kind = gen::Kind::Factor;
    o.seed = seed;
    o.size = 1 + static_cast<int>(seed % 4);
    const size_t n = expectSameMeaning(gen::generate(o), seed);
    if (::testing::Test::HasFailure()) return;
    factored += n > 0;
    ++programs;
  }
  // The generator's mix must exercise both paths: products kept and expanded.
  EXPECT_GT(factored, programs / 4);
  EXPECT_LT(factored, programs);
}

TEST(Factor, IndependentGoalsAreOneProductOfTheirAlternatives) {
  for (int m = 2; m <= 6; ++m) {
    const std::string text = gen::benchFactor(static_cast<uint64_t>(m), m);
    auto c = compile(text);
    ASSERT_TRUE(c->ok()) << c->diags.render();
    const Program& p = *c->program;
    ASSERT_EQ(p.products.size(), 1u);
    EXPECT_EQ(p.products[0].parts.size(), static_cast<size_t>(m));
    EXPECT_EQ(p.pairs.size(), static_cast<size_t>(4 * m));
    uint64_t flat = 1;
    for (int i = 0; i < m; ++i) flat *= 4;
    EXPECT_EQ(flatCount(p, p.top), flat);
    expectSameMeaning(text, static_cast<uint64_t>(m));
  }
}

TEST(Factor, ThirtyGoalsReduceWithinTheDefaultLimit) {
  // 4^30 = 2^60 flat pairs; --max-pairs counts the factored ones.
  auto c = compile(gen::benchFactor(30, 30));
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EXPECT_EQ(c->program->pairs.size(), 120u);
  EXPECT_EQ(flatCount(*c->program, c->program->top), uint64_t{1} << 60);
  Evaluator e(*c->program);
  EvalResult r = e.run(std::vector<i128>(30, 0));
  EXPECT_FALSE(r.error);
  EXPECT_EQ(r.chosen.size(), 30u);
  EXPECT_GE(r.pair, 0);
  EXPECT_LT(r.pair, int64_t{1} << 60);
  CompileOptions small;
  small.reduce.maxPairs = 1000;
  EXPECT_TRUE(compile(gen::benchFactor(30, 30), small)->ok());
  Program listed;
  std::string why;
  EXPECT_FALSE(flattenProgram(*c->program, 1000000, &listed, &why));
  EXPECT_NE(why.find("past --max-pairs"), std::string::npos) << why;
  // 4^33 = 2^66: the flat count saturates and the flat index does not fit.
  auto d = compile(gen::benchFactor(33, 33));
  ASSERT_TRUE(d->ok());
  EXPECT_EQ(flatCount(*d->program, d->program->top), UINT64_MAX);
  EvalResult rd = Evaluator(*d->program).run(std::vector<i128>(33, 100));
  EXPECT_EQ(rd.pair, -2);  // the tuple in `chosen` says
  EXPECT_EQ(rd.chosen.size(), 33u);
}

const char* kDecls =
    "(module t) (declare-inputs (x (int 8)) (y (int 8)) (b bool))\n"
    "(declare-action-vector (f (int 8)) (g (int 8)) (s string))\n";

TEST(Factor, CoupledConjunctionsStayFlat) {
  // Different constants on a shared field: an unmergeable combination is
  // dropped, so the true pairs are not the product of the sides'.
  auto c = compile(std::string(kDecls) +
                   "(top-goal (and (if (< x 0) (do f 1) (do f 2)) (if (< y 0) (and (do g 1) (do f 1)) (if b (do g 2) (do g 3)))))");
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EXPECT_FALSE(c->program->factored());
  // A shared binding: the second goal reads what the first bound.
  auto d = compile(std::string(kDecls) +
                   "(defgoalr (ach (n 1)) (if (< x 0) (do f 1) (do f 2)))\n(defgoalr (ach (n 2)) (if (< y 0) (do f 3) (do f 4)))\n"
                   "(defgoalr (ach (m 1)) (if b (do g 1) (if (< y 0) (do g 2) (do g 5))))\n"
                   "(defgoalr (ach (m 2)) (if b (do g 3) (if (< x 0) (do g 4) (do g 6))))\n"
                   "(top-goal (and (ach (n ?k)) (ach (m ?k))))");
  ASSERT_TRUE(d->ok()) << d->diags.render();
  EXPECT_FALSE(d->program->factored());
  // Independent: kept, with a string field set by one side only.
  auto e = compile(std::string(kDecls) +
                   "(top-goal (and (if (< x 0) (do f 1) (do f 2)) (if (< y 0) (do s \"a\") (if b (do s \"b\") (do g 3)))))");
  ASSERT_TRUE(e->ok()) << e->diags.render();
  EXPECT_TRUE(e->program->factored());
  expectSameMeaning(std::string(kDecls) +
                        "(top-goal (and (if (< x 0) (do f 1) (do f 2)) (if (< y 0) (do s \"a\") (if b (do s \"b\") (do g 3)))))",
                    7);
}

// (and A B C) with A and C coupled and B independent of both: grouped as the
// product [A x C, B] (product.cpp, evalChain), not expanded to |A| x |B| x |C|.
const char* kChainDecls =
    "(module t) (declare-inputs (x (int 8)) (y (int 8)) (z (int 8)) (b bool))\n"
    "(declare-action-vector (f (int 8)) (g (int 8)) (h (int 8)) (any (int 8)))\n"
    "(defmergeability any (a b) !1)\n"
    "(defgoalr (ach (a)) (if (< x 0) (do f 1) (if (< x 50) (do f 2) (do f 3))))\n"
    "(defgoalr (ach (b)) (if (< y 0) (do g 1) (if (< y 50) (do g 2) (do g 3))))\n"
    "(defgoalr (ach (c)) (if (< z 0) (do f 1) (if (< z 50) (and (do f 2) (do h 1)) (do h 3))))\n";

// The parts of the program's one product, each as its number of items.
std::vector<size_t> partSizes(const Program& p) {
  std::vector<size_t> out;
  if (p.products.size() != 1) return out;
  for (const Block& b : p.products[0].parts) out.push_back(b.items.size());
  return out;
}

// The pairs of the factored reduction of `text` and of its flat one, as text
// (their conditions and actions): the same list where the chain is kept in its
// written order.
void expectPairsAsFlat(const std::string& text) {
  auto fa = compile(text);
  auto fl = compile(text, flatOptions());
  ASSERT_TRUE(fa->ok() && fl->ok()) << fa->diags.render() << fl->diags.render();
  EXPECT_FALSE(fa->program->factored());
  EXPECT_EQ(testing::pairs(*fa), testing::pairs(*fl));
}

TEST(Factor, ChainGroupsCoupledConjunctsAndKeepsTheRestFactored) {
  // Coupled by a field with different values: A's f against C's f (an
  // unmergeable combination is dropped). A x C keeps 5 of its 9 pairs.
  const std::string byField = std::string(kChainDecls) + "(top-goal (and (ach (a)) (ach (b)) (ach (c))))";
  auto c = compile(byField);
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EXPECT_EQ(partSizes(*c->program), (std::vector<size_t>{5, 3}));
  expectSameMeaning(byField, 21);
  // Coupled by a variable: C reads the ?k that A binds (2 x 2 pairs for each ?k).
  const std::string byVar = std::string(kChainDecls) +
                            "(defgoalr (ach (n 1)) (if (< x 0) (do f 1) (do f 2)))\n"
                            "(defgoalr (ach (n 2)) (if (< x 10) (do f 3) (do f 4)))\n"
                            "(defgoalr (ach (m 1)) (if b (do h 1) (do h 5)))\n"
                            "(defgoalr (ach (m 2)) (if b (do h 3) (do h 6)))\n"
                            "(top-goal (and (ach (n ?k)) (ach (b)) (ach (m ?k))))";
  auto d = compile(byVar);
  ASSERT_TRUE(d->ok()) << d->diags.render();
  EXPECT_EQ(partSizes(*d->program), (std::vector<size_t>{8, 3}));
  expectSameMeaning(byVar, 22);
  // A fourth conjunct coupled with B alone (by g): [A x C, B x D], B x D the
  // 2 of its 9 pairs whose values of g agree.
  const std::string two = std::string(kChainDecls) +
                          "(top-goal (and (ach (a)) (ach (b)) (ach (c)) (if b (do g 1) (if (< y 9) (do g 2) (do g 4)))))";
  auto e = compile(two);
  ASSERT_TRUE(e->ok()) << e->diags.render();
  EXPECT_EQ(partSizes(*e->program), (std::vector<size_t>{5, 2}));
  expectSameMeaning(two, 23);
  // A conjunct that joins its variable's group and so couples with another:
  // (ach (mg ?k)) reads A's ?k and sets g as B does, so A, B and it are one
  // group, and E (between them, independent) the other part.
  const std::string closure = std::string(kChainDecls) +
                              "(defgoalr (ach (n 1)) (if (< x 0) (do f 1) (do f 2)))\n"
                              "(defgoalr (ach (n 2)) (if (< x 10) (do f 3) (do f 4)))\n"
                              "(defgoalr (ach (mg 1)) (if b (do g 1) (do g 2)))\n"
                              "(defgoalr (ach (mg 2)) (if b (do g 3) (do g 5)))\n"
                              "(top-goal (and (ach (n ?k)) (if (< z 0) (do h 1) (if (< z 50) (do h 2) (do h 3)))"
                              " (ach (b)) (ach (mg ?k))))";
  auto f = compile(closure);
  ASSERT_TRUE(f->ok()) << f->diags.render();
  EXPECT_EQ(partSizes(*f->program), (std::vector<size_t>{6, 3}));
  expectSameMeaning(closure, 28);
  // The flat list of a regrouped product is in its parts' order: the
  // evaluator's flat index is that list's (expectSameMeaning), not the
  // written order's, and the outputs are the same.
  Program listed;
  std::string why;
  ASSERT_TRUE(flattenProgram(*c->program, 1000, &listed, &why));
  EXPECT_EQ(listed.pairs.size(), 15u);
}

TEST(Factor, ChainKeepsItsWrittenOrderWhereAMoveWouldChangeAValue) {
  // B and C both set `any` (mergeability true: the first value wins): in the
  // order [A x C, B] C's 5 would stand before B's 4, so the chain stays as written.
  const std::string clash = std::string(kChainDecls) +
                            "(top-goal (and (ach (a)) (and (do any 4) (ach (b))) (and (do any 5) (ach (c)))))";
  expectPairsAsFlat(clash);
  expectSameMeaning(clash, 24);
  // One value on both: the move changes nothing, and the chain is grouped.
  const std::string same = std::string(kChainDecls) +
                           "(top-goal (and (ach (a)) (and (do any 4) (ach (b))) (and (do any 4) (ach (c)))))";
  auto c = compile(same);
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EXPECT_EQ(partSizes(*c->program), (std::vector<size_t>{5, 3}));
  expectSameMeaning(same, 25);
}

TEST(Factor, ChainWithAConjunctiveRuleIsReducedAsWritten) {
  // A rule for (and (ach (a)) (ach (b))) matches the chain's first `and`: its
  // body replaces it, and the chain is conjoined in written order as before
  // (grouping (ach (a)) with (ach (c)) would lose the rule's pairs).
  const std::string rule = "(defgoalr (and (ach (a)) (ach (b))) (and (ach (a)) (if b (do g 7) (ach (b)))))\n";
  const std::string matched = std::string(kChainDecls) + rule + "(top-goal (and (ach (a)) (ach (b)) (ach (c))))";
  expectPairsAsFlat(matched);
  expectSameMeaning(matched, 26);
  auto c = compile(matched);
  ASSERT_TRUE(c->ok());
  EXPECT_EQ(c->program->pairs.size(), 20u);  // (3 x 4) x 3 pairs, less the unmergeable ones
  // A conjunctive rule that matches no `and` of the chain: grouped.
  const std::string other = std::string(kChainDecls) +
                            "(defgoalr (and (ach (a)) (ach (q))) (do g 7))\n"
                            "(top-goal (and (ach (a)) (ach (b)) (ach (c))))";
  auto d = compile(other);
  ASSERT_TRUE(d->ok()) << d->diags.render();
  EXPECT_EQ(partSizes(*d->program), (std::vector<size_t>{5, 3}));
  expectSameMeaning(other, 27);
}

TEST(Factor, ReducePrintsTheTreeAndFlatPrintsTheList) {
  auto c = compile(std::string(kDecls) +
                   "(top-goal (and (if (< x 0) (do f 1) (do f 2)) (if (< y 0) (do g 1) (if b (do g 2) (do g 3)))))");
  ASSERT_TRUE(c->ok());
  const std::string tree = printProgram(*c->program, c->sources);
  EXPECT_NE(tree.find("product of 2 parts, 6 flat pairs"), std::string::npos) << tree;
  EXPECT_NE(tree.find("5 pairs in 1 product (6 flat pairs)"), std::string::npos) << tree;
  Program listed;
  std::string why;
  ASSERT_TRUE(flattenProgram(*c->program, 100, &listed, &why));
  EXPECT_EQ(listed.pairs.size(), 6u);
  EXPECT_NE(printProgram(listed, c->sources).find("6 pairs"), std::string::npos);
}

// Merger units (Product::Merge): a field with a `defmerge` and a mergeability
// that is the constant true, set by several parts, is merged over the parts'
// chosen values instead of expanding the product.
const char* kMergeDecls =
    "(module t) (declare-inputs (x (int 8)) (y (int 8)) (z (int 8)) (b bool))\n"
    "(declare-action-vector (v (int 8)) (g (int 8)) (s string) (w bool))\n"
    "(defmergeability v (a b) !1)\n(defmerge v (a b) (max -100 (min 100 (- a b))))\n"
    "(defmergeability w (a b) !1)\n(defmerge w (a b) (xor a b))\n";

// (if c1 (do F e1) (if c2 (do F e2) (do G k))): three alternatives, the last leaving F ⊥.
std::string alts(const std::string& in, const std::string& f) {
  return "(if (< " + in + " -10) (do " + f + " " + in + ") (if (< " + in + " 30) (do " + f + " (shr " + in +
         " 1)) (do g 4)))";
}

TEST(Factor, MergedFieldsAreMergerUnitsWithTheFlatMeaning) {
  // Two conjuncts: one product, one merger unit for v.
  const std::string two = std::string(kMergeDecls) + "(top-goal (and " + alts("x", "v") + " " + alts("y", "v") + "))";
  auto c = compile(two);
  ASSERT_TRUE(c->ok()) << c->diags.render();
  ASSERT_EQ(c->program->products.size(), 1u);
  ASSERT_EQ(c->program->products[0].merges.size(), 1u);
  EXPECT_EQ(c->program->products[0].merges[0].field, 0u);
  EXPECT_NE(printProgram(*c->program, c->sources).find("merge v = "), std::string::npos);
  expectSameMeaning(two, 3);
  // Three, written flat: one product of three parts, the merge folded left.
  const std::string three =
      std::string(kMergeDecls) + "(top-goal (and " + alts("x", "v") + " " + alts("y", "v") + " " + alts("z", "v") + "))";
  auto t = compile(three);
  ASSERT_TRUE(t->ok()) << t->diags.render();
  ASSERT_EQ(t->program->products.size(), 1u);
  EXPECT_EQ(t->program->products[0].parts.size(), 3u);
  expectSameMeaning(three, 4);
  // Nested to the right: a - (b - c), which is not (a - b) - c, so the right
  // side stays a product of its own inside the first.
  const std::string right = std::string(kMergeDecls) + "(top-goal (and " + alts("x", "v") + " (and " + alts("y", "v") +
                            " " + alts("z", "v") + ")))";
  auto r = compile(right);
  ASSERT_TRUE(r->ok()) << r->diags.render();
  EXPECT_EQ(r->program->products.size(), 2u);
  expectSameMeaning(right, 5);
  // A bool merge, and a field merged by value only (no mergeability: the
  // values must be one expression, then merged).
  expectSameMeaning(std::string(kMergeDecls) +
                        "(top-goal (and (if (< x 0) (do w b) (if (< x 50) (do w true) (do g 1))) "
                        "(if (< y 0) (do w (< y -5)) (if b (do w false) (do g 2)))))",
                    6);
  const std::string same = std::string(kMergeDecls) +
                           "(defmerge g (a b) (+ a b 1))\n(top-goal (and (if (< x 0) (do g 3) (if b (do g 3) (do v 1))) "
                           "(if (< y 0) (do g 3) (if (< z 0) (do v 2) (do s \"q\")))))";
  auto sm = compile(same);
  ASSERT_TRUE(sm->ok()) << sm->diags.render();
  EXPECT_TRUE(sm->program->factored());
  expectSameMeaning(same, 7);
}

TEST(Factor, AnAssociativeMergeOfAlwaysSetPartsIsABalancedTree) {
  // (+ a b) over four parts that always set v: ((p1 + p2) + (p3 + p4)), the
  // value of the left fold; with a part that may leave v unset, the fold.
  const std::string decls = "(module t) (declare-inputs (x (int 8)) (y (int 8)) (z (int 8)) (u (int 8)))\n"
                            "(declare-action-vector (v (int 12)) (g (int 8)))\n"
                            "(defmergeability v (a b) !1)\n(defmerge v (a b) (+ a b))\n";
  auto two = [](const std::string& in) {
    return "(if (< " + in + " 0) (do v " + in + ") (if (< " + in + " 50) (do v 7) (do v (shr " + in + " 1))))";
  };
  const std::string all = decls + "(top-goal (and " + two("x") + " " + two("y") + " " + two("z") + " " + two("u") + "))";
  auto c = compile(all);
  ASSERT_TRUE(c->ok()) << c->diags.render();
  ASSERT_EQ(c->program->products.size(), 1u);
  ASSERT_EQ(c->program->products[0].merges.size(), 1u);
  const Node& top = c->program->dag.node(c->program->products[0].merges[0].out);
  ASSERT_EQ(top.op, Op::Add);
  EXPECT_EQ(c->program->dag.node(top.args[0]).op, Op::Add);
  EXPECT_EQ(c->program->dag.node(top.args[1]).op, Op::Add);
  expectSameMeaning(all, 9);
  const std::string some = decls + "(top-goal (and " + two("x") + " " + two("y") +
                           " (if (< z 0) (do v z) (if (< z 9) (do g 1) (do v 2))) " + two("u") + "))";
  auto d = compile(some);
  ASSERT_TRUE(d->ok()) << d->diags.render();
  ASSERT_EQ(d->program->products.size(), 1u);
  // The fold: the last part's value added to what the first three give, a
  // choice by whether the third set it.
  const Node& last = d->program->dag.node(d->program->products[0].merges[0].out);
  ASSERT_EQ(last.op, Op::Add);
  EXPECT_EQ(d->program->dag.node(last.args[0]).op, Op::Mux);
  expectSameMeaning(some, 10);
}

TEST(Factor, AStringMergeCouplesTheSides) {
  const std::string text = std::string(kMergeDecls) +
                           "(defmergeability s (a b) !1)\n(defmerge s (a b) (if (= a \"x\") b a))\n"
                           "(top-goal (and (if (< x 0) (do s \"x\") (if b (do s \"y\") (do g 1))) "
                           "(if (< y 0) (do s \"z\") (if (< z 0) (do s \"x\") (do g 2)))))";
  auto c = compile(text);
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EXPECT_FALSE(c->program->factored());
  expectSameMeaning(text, 8);
}

}  // namespace
}  // namespace gapps
