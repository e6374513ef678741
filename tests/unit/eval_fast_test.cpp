// Unit tests of the reference evaluator's compiled steps (compiler/ir/eval.h):
// every operation the inline switch computes, and the ExprDag::apply fallback,
// against ExprDag::apply itself on corner and random operands of several
// widths and signedness; and whole programs (the examples, random and
// many-pair generated ones) against a plain interpreter that applies
// ExprDag::apply to every node and picks the first true pair, through run()
// (pair by pair), run() into a reused result, and runAll().
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "pipeline/compile.h"
#include "ir/eval.h"
#include "ir/flatten.h"
#include "ir/ops.h"
#include "gen.h"

using namespace gapps;

namespace {

const std::string kSrc = GAPPS_SOURCE_DIR;

// Corner values of a type (min, max, 0, ±1, min + 1, max - 1 where in range)
// and `random` uniform ones.
std::vector<i128> valuesOf(const ValueType& t, std::mt19937_64& rng, int random) {
  std::vector<i128> v;
  for (i128 x : {t.lo, t.hi, i128{0}, i128{1}, i128{-1}, t.lo + 1, t.hi - 1})
    if (x >= t.lo && x <= t.hi) v.push_back(x);
  unsigned __int128 span = static_cast<unsigned __int128>(t.hi - t.lo) + 1;
  for (int i = 0; i < random; ++i) {
    unsigned __int128 r = (static_cast<unsigned __int128>(rng()) << 64) | rng();
    v.push_back(t.lo + static_cast<i128>(r % span));
  }
  return v;
}

std::string str(const std::vector<i128>& a) {
  std::string s;
  for (i128 x : a) s += " " + toString(x);
  return s;
}

// applyStep (the evaluator's step) equals ExprDag::apply on `a`.
void expectSame(Op op, const std::vector<i128>& a, i128 k, const ValueType& rt) {
  i128 want = ExprDag::apply(op, a, k, rt);
  i128 got = Evaluator::applyStep(op, a, k, rt);
  ASSERT_EQ(toString(got), toString(want)) << opName(op) << " k=" << toString(k) << " on" << str(a);
}

struct IntType {
  int width;
  bool isSigned;
};
const IntType kTypes[] = {{1, false}, {1, true}, {2, false}, {3, true}, {8, false}, {8, true},
                          {16, true}, {31, false}, {32, true}, {63, false}, {63, true}, {64, false}, {64, true}};

TEST(EvalFast, IntegerOperationsAgreeWithApply) {
  std::mt19937_64 rng(7);
  const ValueType b = ValueType::boolean();
  for (const IntType& x : kTypes)
    for (const IntType& y : kTypes) {
      ValueType tx = ValueType::declared(x.width, x.isSigned), ty = ValueType::declared(y.width, y.isSigned);
      std::vector<i128> xs = valuesOf(tx, rng, 6), ys = valuesOf(ty, rng, 6);
      // Any result type will do: apply ignores it for these operations.
      ValueType rt = ValueType::declared(64, true);
      for (i128 u : xs)
        for (i128 v : ys) {
          const std::vector<i128> a = {u, v};
          for (Op op : {Op::Add, Op::Sub, Op::Min, Op::Max, Op::BitAnd, Op::BitOr, Op::BitXor})
            expectSame(op, a, 0, rt);
          for (Op op : {Op::Eq, Op::Ne, Op::Lt, Op::Le}) expectSame(op, a, 0, b);
          // The DAG refuses products of more than 64 bits; exact in i128 up to 126.
          if (x.width + y.width <= 126) expectSame(Op::Mul, a, 0, rt);
          expectSame(Op::Mux, {1, u, v}, 0, rt);
          expectSame(Op::Mux, {0, u, v}, 0, rt);
          if (HasFatalFailure()) return;  // the first failure only
        }
      for (i128 u : xs) {
        for (Op op : {Op::Neg, Op::Abs, Op::BitNot}) expectSame(op, {u}, 0, rt);
        if (!tx.isSigned) expectSame(Op::BitNot, {u}, tx.width, rt);  // of a (uint N) input
        for (int k : {0, 1, 2, 7, 31, 63, 64, 100, 127})
          expectSame(Op::Shr, {u}, k, rt);
        for (int k : {0, 1, 5, 32, 64})
          if (x.width + k <= 126) expectSame(Op::Shl, {u}, k, rt);
      }
    }
}

TEST(EvalFast, BooleanOperationsAgreeWithApply) {
  const ValueType b = ValueType::boolean();
  // Every combination of up to 6 operands, for the n-ary and / or (2 operands
  // have their own step).
  for (size_t n = 0; n <= 6; ++n)
    for (uint32_t bits = 0; bits < (1u << n); ++bits) {
      std::vector<i128> a;
      for (size_t j = 0; j < n; ++j) a.push_back((bits >> j) & 1);
      expectSame(Op::And, a, 0, b);
      expectSame(Op::Or, a, 0, b);
      if (n == 1) expectSame(Op::Not, a, 0, b);
      if (n == 2) expectSame(Op::Xor, a, 0, b);
      if (n == 3) expectSame(Op::Mux, a, 0, b);
    }
}

// The operator table (ir/ops.h) that apply evaluates by: opInfo finds each
// Op's own row, every Rex operator is found by its name, and the DAG operator
// it lowers to takes the operand count its form makes.
TEST(EvalFast, OperatorTableRowsAgree) {
  for (int i = 0; i <= static_cast<int>(Op::Mux); ++i) {
    const Op op = static_cast<Op>(i);
    EXPECT_EQ(static_cast<int>(opInfo(op).op), i) << opName(op);
  }
  for (const RexOpInfo& r : rexOps()) {
    ASSERT_EQ(findRexOp(r.name), &r) << r.name;
    const int arity = opInfo(r.op).arity;
    switch (r.form) {
      case RexForm::IntFold: EXPECT_EQ(arity, 2) << r.name; break;
      case RexForm::Minus: EXPECT_EQ(r.op, Op::Sub) << r.name; break;
      case RexForm::Shift:
        EXPECT_EQ(arity, 1) << r.name;
        EXPECT_EQ(r.minArgs, 2) << r.name;
        break;
      case RexForm::BoolNary: EXPECT_EQ(arity, -1) << r.name; break;
      default:
        EXPECT_EQ(arity, r.minArgs) << r.name;
        EXPECT_EQ(r.maxArgs, r.minArgs) << r.name;
    }
  }
  EXPECT_EQ(findRexOp("no-such-operator"), nullptr);
}

TEST(EvalFast, InputReadsItsIndex) {
  // apply has no value for an input (0); the step reads inputs[k].
  const std::vector<i128> in = {5, -9, 1};
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(toString(Evaluator::applyStep(Op::Input, in, k, ValueType::declared(8, true))),
              toString(in[static_cast<size_t>(k)]));
}

// The plain interpreter: ExprDag::apply on every node of the DAG, in id
// order, then the first true pair (eval.h's definition of the result).
EvalResult reference(const Program& p, const std::vector<i128>& in, std::vector<i128>& vals) {
  const ExprDag& dag = p.dag;
  vals.assign(dag.size(), 0);
  std::vector<i128> ops;
  for (size_t i = 0; i < dag.size(); ++i) {
    const Node& n = dag.node(static_cast<NodeId>(i));
    if (n.op == Op::Const) {
      vals[i] = n.value;
      continue;
    }
    if (n.op == Op::Input || n.op == Op::State) {  // the vector: the inputs, then the states
      vals[i] = in[static_cast<size_t>(n.op == Op::State ? dag.inputCount() + n.value : n.value)];
      continue;
    }
    ops.clear();
    for (NodeId a : n.args) ops.push_back(vals[static_cast<size_t>(a)]);
    vals[i] = ExprDag::apply(n.op, ops, n.value, n.type);
  }
  EvalResult r;
  const auto& fields = p.fields();
  for (const FieldDecl& f : fields) r.fields.push_back(f.type.kind == VType::Str ? 0 : f.dflt);
  for (size_t k = 0; k < p.pairs.size(); ++k) {
    const Pair& pr = p.pairs[k];
    if (!vals[static_cast<size_t>(pr.cond)]) continue;
    r.pair = static_cast<int>(k);
    for (size_t f = 0; f < fields.size(); ++f) {
      NodeId a = pr.action[f];
      if (a == kNoNode) continue;
      i128 v = vals[static_cast<size_t>(a)];
      const TypeSpec& t = fields[f].type;
      if (t.kind == VType::Int) v = wrapTo(v, t.width, t.isSigned);
      else if (t.kind == VType::Str) v = p.stringIndex(f, dag.stringOf(v));
      r.fields[f] = v;
    }
    return r;
  }
  r.error = true;
  return r;
}

void expectSameResult(const EvalResult& got, const EvalResult& want, const char* how) {
  ASSERT_EQ(got.pair, want.pair) << how;
  ASSERT_EQ(got.error, want.error) << how;
  ASSERT_EQ(got.fields.size(), want.fields.size()) << how;
  for (size_t f = 0; f < want.fields.size(); ++f)
    ASSERT_EQ(toString(got.fields[f]), toString(want.fields[f])) << how << ", field " << f;
}

// Random vectors (corners of each input one time in three) through all three
// entry points; and after runAll, value() of every node a pair needs.
void checkProgram(const Program& p, std::mt19937_64& rng, int vectors) {
  Evaluator ev(p);
  // A factored program against the plain interpreter of its flat list (whose
  // DAG extends p's: the node ids agree), the list whose index ev reports.
  Program listed;
  const Program* ref = &p;
  if (p.factored()) {
    std::string why;
    ASSERT_TRUE(flattenProgram(p, 1u << 20, &listed, &why)) << why;
    ref = &listed;
  }
  EvalResult reused;
  std::vector<i128> vals;
  for (int i = 0; i < vectors; ++i) {
    std::vector<i128> in;
    std::vector<ValueType> types;  // the inputs, then the states (any state)
    for (const InputDecl& d : p.inputs()) types.push_back(d.type.valueType());
    for (const StateDecl& d : p.states()) types.push_back(d.type.valueType());
    for (const ValueType& t : types) {
      std::vector<i128> c = valuesOf(t, rng, 1);
      in.push_back(rng() % 3 == 0 ? c[rng() % (c.size() - 1)] : c.back());
    }
    EvalResult want = reference(*ref, in, vals);
    expectSameResult(ev.run(in), want, "run");
    ev.run(in, reused);
    expectSameResult(reused, want, "run into a reused result");
    expectSameResult(ev.runAll(in), want, "runAll");
    for (const Pair& pr : p.pairs) {
      ASSERT_EQ(toString(ev.value(pr.cond)), toString(vals[static_cast<size_t>(pr.cond)]));
      for (NodeId a : pr.action)
        if (a != kNoNode) {
          ASSERT_EQ(toString(ev.value(a)), toString(vals[static_cast<size_t>(a)]));
        }
    }
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(EvalFast, ExamplesAgreeWithThePlainInterpreter) {
  std::mt19937_64 rng(11);
  int n = 0;
  for (const char* dir : {"rules", "tests/check"})
    for (const auto& e : std::filesystem::directory_iterator(kSrc + "/" + dir)) {
      if (e.path().extension() != ".gapps" || e.path().stem() == "hard") continue;
      auto c = compileFile(e.path().string(), {});
      if (!c->ok()) continue;
      SCOPED_TRACE(e.path().string());
      checkProgram(*c->program, rng, 300);
      if (HasFatalFailure()) return;
      ++n;
    }
  EXPECT_GT(n, 5);
}

TEST(EvalFast, GeneratedProgramsAgreeWithThePlainInterpreter) {
  std::mt19937_64 rng(13);
  int n = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    gen::Options go;
    go.seed = seed;
    go.size = 1 + static_cast<int>(seed % 5);
    auto c = compileText("random.gapps", gen::generate(go), {});
    if (!c->ok()) continue;
    SCOPED_TRACE("random seed " + std::to_string(seed));
    checkProgram(*c->program, rng, 200);
    if (HasFatalFailure()) return;
    ++n;
  }
  EXPECT_GT(n, 30);
  // Many pairs sharing conditions: the pair-by-pair segments at scale.
  for (gen::Kind kind : {gen::Kind::BenchRules, gen::Kind::BenchDeep, gen::Kind::BenchWide}) {
    gen::Options go;
    go.seed = 3;
    go.size = 150;
    go.kind = kind;
    auto c = compileText("bench.gapps", gen::generate(go), {});
    ASSERT_TRUE(c->ok()) << c->diags.render();
    SCOPED_TRACE("bench kind " + std::to_string(static_cast<int>(kind)));
    checkProgram(*c->program, rng, 300);
    if (HasFatalFailure()) return;
  }
}

}  // namespace
