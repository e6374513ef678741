// Unit tests of `gapps check` and `-O` (compiler/smt.h, check.h, optimize.h).
//
// The SMT encoding is tested against ExprDag::apply node by node on random
// expressions; every analysis is tested on a program whose answer is known
// (tests/check/*.gapps) and on the examples (rules/*.gapps), with every model
// the solver gives (counterexample, witness, distinguishing vector) replayed
// through the reference evaluator, and the solver's unsat answers cross-checked
// by random vectors.
#include <gtest/gtest.h>

#include <unistd.h>
#include <chrono>
#include <filesystem>
#include <random>

#include "analysis/check.h"
#include "pipeline/compile.h"
#include "eda/equiv.h"
#include "ir/eval.h"
#include "ir/flatten.h"
#include "test_util.h"
#include "gen.h"
#include "analysis/optimize.h"
#include "support/output.h"
#include "analysis/smt.h"
#include "verilog/verilog.h"

using namespace gapps;
using gapps::testing::expectChosenLive;
using gapps::testing::expectSameChoices;
using gapps::testing::randomInputs;
using gapps::testing::randomValue;

namespace {

const std::string kSrc = GAPPS_SOURCE_DIR;

std::unique_ptr<Compilation> load(const std::string& rel) {
  auto c = compileFile(kSrc + "/" + rel, {});
  EXPECT_TRUE(c->ok()) << c->diags.render();
  return c;
}

// The example programs and the check test programs, relative to the source dir.
std::vector<std::string> allPrograms() {
  std::vector<std::string> v;
  for (const char* dir : {"rules", "tests/check"})
    for (const auto& e : std::filesystem::directory_iterator(kSrc + "/" + dir))
      if (e.path().extension() == ".gapps" && e.path().stem() != "hard")
        v.push_back(std::string(dir) + "/" + e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

// The exact value of a numeral of `w` bits read as two's complement (or a Bool).
i128 numeralValue(const z3::expr& e, int w) {
  if (e.is_bool()) return e.is_true() ? 1 : 0;
  std::string s;
  EXPECT_TRUE(e.is_numeral(s)) << e.to_string();
  return wrapTo(*parseDecimal(s), w, true);
}

// ---------------------------------------------------------------------------
// The encoding: every node of random expressions, on random and extreme inputs,
// has the value ExprDag::apply gives it.

TEST(SmtEncoding, MatchesExactSemanticsOnRandomExpressions) {
  Module m;
  auto declare = [&](const char* name, VType k, int w, bool s) {
    InputDecl d;
    d.name = name;
    d.type.kind = k;
    d.type.width = w;
    d.type.isSigned = s;
    m.inputs.push_back(d);
  };
  declare("a", VType::Int, 8, true);
  declare("b", VType::Int, 8, false);
  declare("c", VType::Int, 1, false);
  declare("d", VType::Int, 1, true);
  declare("e", VType::Int, 32, true);
  declare("f", VType::Int, 64, false);
  declare("g", VType::Int, 64, true);
  declare("p", VType::Bool, 1, false);
  declare("q", VType::Bool, 1, false);

  ExprDag dag;
  std::vector<NodeId> ints, bools;
  for (const InputDecl& in : m.inputs) {
    NodeId n = dag.addInput(in.type.valueType());
    (in.type.kind == VType::Bool ? bools : ints).push_back(n);
  }
  for (i128 c : {0, 1, -1, 3, 255, -128, 1000}) ints.push_back(dag.constInt(c));
  std::mt19937_64 rng(12345);
  auto pick = [&](const std::vector<NodeId>& v) { return v[rng() % v.size()]; };
  const Op intOps[] = {Op::Add, Op::Sub, Op::Neg,    Op::Mul,   Op::Abs,    Op::Min,    Op::Max,
                       Op::Shl, Op::Shr, Op::BitAnd, Op::BitOr, Op::BitXor, Op::BitNot, Op::Mux};
  const Op boolOps[] = {Op::Eq, Op::Ne, Op::Lt, Op::Le, Op::And, Op::Or, Op::Not, Op::Xor, Op::Mux};
  std::map<Op, int> made;
  for (int it = 0; it < 1500 && dag.size() < 600; ++it) {
    std::string err;
    NodeId n;
    size_t before = dag.size();
    if (rng() % 3) {
      Op op = intOps[rng() % std::size(intOps)];
      int k = static_cast<int>(rng() % 70);
      switch (op) {
        case Op::BitNot: {
          // Both forms: the exact -a-1 (k = 0), and the complement within the
          // operand's own width where it is unsigned (as of a (uint N) input).
          NodeId a = pick(ints);
          const ValueType& at = dag.node(a).type;
          n = dag.make(op, {a}, &err, (rng() % 2 && at.lo >= 0) ? at.width : 0);
          break;
        }
        case Op::Neg:
        case Op::Abs:
        case Op::Shl:
        case Op::Shr: n = dag.make(op, {pick(ints)}, &err, k); break;
        case Op::Mux: n = dag.make(op, {pick(bools), pick(ints), pick(ints)}, &err); break;
        default: n = dag.make(op, {pick(ints), pick(ints)}, &err);
      }
      if (n != kNoNode && dag.size() > before) {
        ints.push_back(n);
        ++made[op];
      }
    } else {
      Op op = boolOps[rng() % std::size(boolOps)];
      bool onBools = rng() % 4 == 0;
      switch (op) {
        case Op::Eq:
        case Op::Ne:
        case Op::Lt:
        case Op::Le:
          n = onBools ? dag.make(op, {pick(bools), pick(bools)}, &err) : dag.make(op, {pick(ints), pick(ints)}, &err);
          break;
        case Op::Not: n = dag.make(op, {pick(bools)}, &err); break;
        case Op::Mux: n = dag.make(op, {pick(bools), pick(bools), pick(bools)}, &err); break;
        default: n = dag.make(op, {pick(bools), pick(bools)}, &err);
      }
      if (n != kNoNode && dag.size() > before) {
        bools.push_back(n);
        ++made[op];
      }
    }
  }
  // Every operation was exercised.
  for (Op op : intOps) EXPECT_GT(made[op], 3) << opName(op);
  for (Op op : boolOps) EXPECT_GT(made[op], 3) << opName(op);

  z3::context ctx;
  std::vector<z3::expr> vars = makeInputVars(ctx, m);
  SmtEncoder enc(ctx, dag, vars);
  std::vector<z3::expr> terms;
  for (size_t i = 0; i < dag.size(); ++i) terms.push_back(enc.value(static_cast<NodeId>(i)));

  std::vector<i128> val(dag.size());
  for (int vec = 0; vec < 30; ++vec) {
    z3::expr_vector from(ctx), to(ctx);
    for (size_t i = 0; i < m.inputs.size(); ++i) {
      ValueType t = m.inputs[i].type.valueType();
      val[i] = randomValue(t, rng);
      from.push_back(vars[i]);
      to.push_back(t.kind == VType::Bool
                       ? ctx.bool_val(val[i] != 0)
                       : ctx.bv_val(toString(wrapTo(val[i], t.width, false)).c_str(), static_cast<unsigned>(t.width)));
    }
    for (size_t i = 0; i < dag.size(); ++i) {
      const Node& n = dag.node(static_cast<NodeId>(i));
      if (n.op == Op::Const) val[i] = n.value;
      if (n.op == Op::Const || n.op == Op::Input) continue;
      std::vector<i128> a;
      for (NodeId x : n.args) a.push_back(val[static_cast<size_t>(x)]);
      val[i] = ExprDag::apply(n.op, a, n.value, n.type);
    }
    for (size_t i = 0; i < dag.size(); ++i) {
      const Node& n = dag.node(static_cast<NodeId>(i));
      z3::expr got = terms[i].substitute(from, to).simplify();
      ASSERT_EQ(toString(numeralValue(got, n.type.kind == VType::Int ? reprWidth(n.type) : 1)), toString(val[i]))
          << "node " << i << " " << opName(n.op) << " range [" << toString(n.type.lo) << ", " << toString(n.type.hi)
          << "]";
    }
  }
}

// Each dead pair, checked independently of the incremental queries that found
// it: removing it changes no output for any input (the equivalence query), at
// most `limit` of them.
void expectDeadPairsRemovable(const Program& p, const CheckResult& r, size_t limit) {
  for (size_t k = 0; k < r.pairs.size() && limit > 0; ++k) {
    PairStatus st = r.pairs[k].status;
    if (st != PairStatus::Unsat && st != PairStatus::Shadowed && st != PairStatus::Dead) continue;
    --limit;
    // A flat program without the pair; in a factored one, whose items index
    // the pairs, the pair made false (never chosen: the same as absent).
    Program without = p;
    if (p.factored())
      without.pairs[k].cond = without.dag.constBool(false);
    else
      without.pairs.erase(without.pairs.begin() + static_cast<long>(k));
    EXPECT_EQ(checkEquivalent(p, without, {}).equal, Verdict::Holds) << "pair " << k;
  }
}

// The evaluator chose pair k (for a factored program, as one of its parts' pairs).
bool chooses(const EvalResult& er, size_t k) {
  return std::find(er.chosen.begin(), er.chosen.end(), static_cast<uint32_t>(k)) != er.chosen.end();
}

// ---------------------------------------------------------------------------
// Programs with known answers.

TEST(Check, KnownGapHasAReplayedCounterexample) {
  auto c = load("tests/check/gap.gapps");
  const Program& p = *c->program;
  CheckResult r = checkProgram(p, {});
  ASSERT_EQ(r.complete, Verdict::Fails);
  ASSERT_EQ(r.counterexample.size(), 2u);
  i128 reading = r.counterexample[0] + r.counterexample[1];
  EXPECT_GE(reading, 18);  // the gap is exactly 18 <= temp + offset <= 24
  EXPECT_LE(reading, 24);
  Evaluator ev(p);
  EvalResult er = ev.run(r.counterexample);
  EXPECT_TRUE(er.error);
  EXPECT_EQ(er.pair, -1);
  EXPECT_EQ(r.deadCount(), 0u);
  EXPECT_TRUE(r.internalErrors.empty());
  EXPECT_TRUE(r.anyFinding());
  std::string text = formatCheck(p, c->sources, r);
  EXPECT_NE(text.find("gap.gapps:19:1: warning: incomplete"), std::string::npos) << text;
}

TEST(Check, DeadPairsAndEmptyGoalsAreFoundWithTheirOrigins) {
  auto c = load("tests/check/dead.gapps");
  const Program& p = *c->program;
  CheckResult r = checkProgram(p, {});
  ASSERT_EQ(r.pairs.size(), 5u);
  EXPECT_EQ(r.pairs[0].status, PairStatus::Live);
  EXPECT_EQ(r.pairs[1].status, PairStatus::Shadowed);
  EXPECT_EQ(r.pairs[1].shadowers, std::vector<size_t>{0});
  EXPECT_EQ(r.pairs[2].status, PairStatus::Unsat);
  EXPECT_EQ(r.pairs[3].status, PairStatus::Live);
  EXPECT_EQ(r.pairs[4].status, PairStatus::Shadowed);
  EXPECT_EQ(r.pairs[4].shadowers, (std::vector<size_t>{0, 3}));
  EXPECT_EQ(r.deadCount(), 3u);
  EXPECT_EQ(r.complete, Verdict::Holds);
  // Witnesses of live pairs choose them in the evaluator.
  Evaluator ev(p);
  for (size_t k : {0, 3}) EXPECT_EQ(ev.run(r.pairs[k].witness).pair, static_cast<int>(k));
  // In source order: the `and` of the rule for conflicted, which no
  // combination survives, then the two goals.
  ASSERT_EQ(r.emptyGoals.size(), 3u);
  EXPECT_EQ(r.emptyGoals[0].goal, "(and (do valve 1) (do valve 2))");
  EXPECT_FALSE(r.emptyGoals[0].noRule);
  EXPECT_EQ(r.emptyGoals[0].loc.line, 23);
  EXPECT_EQ(r.emptyGoals[1].goal, "(ach (lights-off))");
  EXPECT_TRUE(r.emptyGoals[1].noRule);
  EXPECT_EQ(r.emptyGoals[1].loc.line, 30);
  EXPECT_EQ(r.emptyGoals[2].goal, "(ach conflicted)");
  EXPECT_FALSE(r.emptyGoals[2].noRule);
  EXPECT_EQ(r.emptyGoals[2].loc.line, 31);
  std::string text = formatCheck(p, c->sources, r);
  EXPECT_NE(text.find("dead.gapps:27:23: warning: pair [1] can never be chosen"), std::string::npos) << text;
  EXPECT_NE(text.find("dead.gapps:28:63: warning: pair [2] can never be chosen: its condition is unsatisfiable"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("dead.gapps:30:7: warning: the goal '(ach (lights-off))' reduced to nothing: no rule"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("dead.gapps:23:3: warning: the goal '(and (do valve 1) (do valve 2))' reduced to nothing: "
                      "every combination of its goals is unmergeable on the field 'valve' (1 and 2)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("3 empty goals"), std::string::npos) << text;
}

TEST(Check, FullCoverageIsClean) {
  auto c = load("tests/check/full.gapps");
  const Program& p = *c->program;
  CheckResult r = checkProgram(p, {});
  EXPECT_EQ(r.complete, Verdict::Holds);
  EXPECT_FALSE(r.anyFinding());
  Evaluator ev(p);
  for (size_t k = 0; k < r.pairs.size(); ++k) {
    ASSERT_EQ(r.pairs[k].status, PairStatus::Live) << k;
    EXPECT_EQ(ev.run(r.pairs[k].witness).pair, static_cast<int>(k));
  }
}

// On every program: each solver verdict agrees with the evaluator on random
// vectors (a dead pair is never chosen, a complete program never errs), and
// every model replays.
TEST(Check, VerdictsAgreeWithTheEvaluatorOnEveryProgram) {
  std::mt19937_64 rng(7);
  for (const std::string& f : allPrograms()) {
    SCOPED_TRACE(f);
    auto c = load(f);
    const Program& p = *c->program;
    CheckResult r = checkProgram(p, gapps::testing::anyStateOptions(p));
    EXPECT_TRUE(r.internalErrors.empty());
    EXPECT_EQ(r.unknowns, 0);
    expectDeadPairsRemovable(p, r, 100);
    Evaluator ev(p);
    for (size_t k = 0; k < r.pairs.size(); ++k)
      if (r.pairs[k].status == PairStatus::Live) {
        EXPECT_TRUE(chooses(ev.run(r.pairs[k].witness), k)) << k;
      }
    if (r.complete == Verdict::Fails) {
      EXPECT_TRUE(ev.run(r.counterexample).error);
    }
    expectChosenLive(p, r, ev, rng, 3000);
  }
}

TEST(Check, ExamplesHaveTheExpectedDeadPairs) {
  std::map<std::string, size_t> dead = {{"rules/block_pushing.gapps", 13},
                                        {"rules/in_room.gapps", 1},
                                        {"rules/diff_drive.gapps", 0},
                                        {"rules/navigation.gapps", 0}};
  for (const auto& [f, n] : dead) {
    auto c = load(f);
    CheckResult r = checkProgram(*c->program, {});
    EXPECT_EQ(r.deadCount(), n) << f;
    EXPECT_EQ(r.complete, Verdict::Holds) << f;
  }
}

// A query the budget cuts short is "unknown", and the check still finishes.
TEST(Check, TimeBudgetGivesUnknownNotAHang) {
  auto c = load("tests/check/hard.gapps");
  CheckOptions o;
  o.timeoutMs = 200;
  auto t0 = std::chrono::steady_clock::now();
  CheckResult r = checkProgram(*c->program, o);
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 20.0);
  EXPECT_EQ(r.pairs[0].status, PairStatus::Unknown);
  EXPECT_EQ(r.pairs[1].status, PairStatus::Live);
  EXPECT_GE(r.unknowns, 1);
  EXPECT_TRUE(r.anyFinding());
  // -O keeps what it could not decide.
  OptimizeReport rep;
  Program q = optimizeProgram(*c->program, o, &rep);
  // (< 1 a) and (< 1 b) follow from the product quickly (a factor 0 or 1 cannot
  // make it, b and a being below 2^32); the product test itself is kept.
  ASSERT_EQ(q.pairs.size(), 2u);
  EXPECT_NE(q.dag.print(q.pairs[0].cond, q.inputNames()).find("(= (* a b) 9153552214547054437)"), std::string::npos);
  EXPECT_GE(rep.unknowns, 1);
}

// ---------------------------------------------------------------------------
// -O

// For every program: the optimised program is formally equivalent (Z3, on the
// stored outputs and error) and agrees with the original on random vectors
// through the evaluator; it has no dead pair left.
TEST(Optimize, EquivalentOnEveryProgram) {
  std::mt19937_64 rng(99);
  for (const std::string& f : allPrograms()) {
    SCOPED_TRACE(f);
    auto c = load(f);
    const Program& p = *c->program;
    OptimizeReport rep;
    Program q = optimizeProgram(p, {}, &rep);
    EXPECT_EQ(rep.unknowns, 0);
    EXPECT_EQ(q.pairs.size() + rep.droppedPairs.size(), p.pairs.size());
    EXPECT_LE(rep.condNodesAfter, rep.condNodesBefore);
    EquivResult eq = checkEquivalent(p, q, {});
    EXPECT_EQ(eq.equal, Verdict::Holds);
    const CheckOptions any = gapps::testing::anyStateOptions(p);
    CheckResult rq = checkProgram(q, any);
    EXPECT_EQ(rq.deadCount(), 0u);
    EXPECT_EQ(rq.complete, checkProgram(p, any).complete);
    Evaluator ea(p), eb(q);
    for (int i = 0; i < 3000; ++i) {
      std::vector<i128> in = randomInputs(p, rng);
      EvalResult ra = ea.run(in), rb = eb.run(in);
      ASSERT_EQ(ra.error, rb.error);
      ASSERT_EQ(ra.fields, rb.fields);
      ASSERT_EQ(ra.chosen.size(), rb.chosen.size());
      for (size_t j = 0; j < ra.chosen.size(); ++j) ASSERT_EQ(rep.newIndex[ra.chosen[j]], static_cast<int>(rb.chosen[j]));
    }
    std::cout << "[ -O       ] " << f << ": " << rep.droppedPairs.size() << " of " << p.pairs.size() << " pairs and "
              << rep.droppedConjuncts.size() << " conjuncts dropped, condition operators " << rep.condNodesBefore
              << " -> " << rep.condNodesAfter << "\n";
  }
}

TEST(Optimize, DropsTheDeadPairsAndThePrioGuards) {
  auto c = load("rules/velocity_merge.gapps");
  OptimizeReport rep;
  Program q = optimizeProgram(*c->program, {}, &rep);
  // Five distance buckets as a chain of ifs: each level's guard is implied by
  // the earlier pairs' failure, so each condition keeps only its upper bound.
  auto names = q.inputNames();
  std::vector<std::string> conds;
  for (const Pair& pr : q.pairs) conds.push_back(q.dag.print(pr.cond, names));
  EXPECT_EQ(conds, (std::vector<std::string>{
                       "(< (+ (abs obst-dx) (abs obst-dy)) 16)", "(< (+ (abs obst-dx) (abs obst-dy)) 32)",
                       "(< (+ (abs obst-dx) (abs obst-dy)) 64)", "(< (+ (abs obst-dx) (abs obst-dy)) 128)", "true"}));
  EXPECT_EQ(rep.droppedConjuncts.size(), 10u);

  auto d = load("tests/check/dead.gapps");
  Program qd = optimizeProgram(*d->program, {}, &rep);
  EXPECT_EQ(rep.droppedPairs, (std::vector<size_t>{1, 2, 4}));
  EXPECT_EQ(qd.pairs.size(), 2u);
}

// The equivalence check can fail: a conjunct dropped that is not implied gives
// a distinguishing vector on which the evaluators disagree.
TEST(Optimize, EquivalenceCheckFindsAWrongDrop) {
  auto c = load("rules/diff_drive.gapps");
  const Program& p = *c->program;
  Program bad = p;
  // Pair [3] turns away from an obstacle in front: drop its (< range-front 30).
  const Node& n = bad.dag.node(bad.pairs[3].cond);
  ASSERT_EQ(n.op, Op::And);
  std::vector<NodeId> rest(n.args.begin() + 1, n.args.end());
  bad.pairs[3].cond = bad.dag.mkAnd(rest);
  EquivResult eq = checkEquivalent(p, bad, {});
  ASSERT_EQ(eq.equal, Verdict::Fails);
  Evaluator ea(p), eb(bad);
  EvalResult ra = ea.run(eq.counterexample), rb = eb.run(eq.counterexample);
  EXPECT_TRUE(ra.fields != rb.fields || ra.error != rb.error) << formatInputs(p, eq.counterexample);
}

// The circuits: the Verilog of the optimised and of the original program, both
// with the log selector, proved the same combinational function by yosys
// (equiv.h: a miter and a SAT proof over every input).
TEST(Optimize, CircuitsProvedEquivalentByYosys) {
  if (std::system("yosys -V >/dev/null 2>&1") != 0) GTEST_SKIP() << "yosys is not installed";
  std::string dir =
      (std::filesystem::temp_directory_path() / ("gapps-check-test-" + std::to_string(getpid()))).string();
  for (const std::string& f : allPrograms()) {
    if (f.rfind("rules/", 0) != 0) continue;
    SCOPED_TRACE(f);
    auto c = load(f);
    if (c->program->hasState()) continue;  // not lowered to Verilog until the state-register backend
    Program q = optimizeProgram(*c->program, {});
    EmitOptions eo;
    EmitResult a = emitVerilog(*c->program, c->sources, eo), b = emitVerilog(q, c->sources, eo);
    ASSERT_TRUE(a.ok() && b.ok());
    std::string work = dir + "/" + a.moduleName;
    ASSERT_EQ(writeFilesAtomically({{work + "/orig.v", a.verilog}, {work + "/opt.v", b.verilog}}), "");
    equiv::Check r = equiv::prove({"original", work + "/orig.v"}, {"optimised", work + "/opt.v"}, a.moduleName,
                                  equiv::Kind::Core, work);
    EXPECT_TRUE(r.proved) << r.error << "\n"
                          << equiv::formatCounterexample(r, {"original", "orig.v"}, {"optimised", "opt.v"});
    if (f == "rules/in_room.gapps") {
      // The proof can fail: pair [0] made unconditional is a different circuit.
      Program bad = *c->program;
      bad.pairs[0].cond = bad.dag.trueNode();
      EmitResult e = emitVerilog(bad, c->sources, eo);
      ASSERT_EQ(writeFilesAtomically({{work + "/bad.v", e.verilog}}), "");
      equiv::Check rb =
          equiv::prove({"original", work + "/orig.v"}, {"bad", work + "/bad.v"}, a.moduleName, equiv::Kind::Core, work);
      EXPECT_TRUE(rb.refuted) << rb.error;
    }
  }
  std::filesystem::remove_all(dir);
}

// Random programs (tests/gen): every verdict of check agrees with the
// evaluator on random vectors, and -O is equivalent, formally and on vectors.
TEST(CheckAndOptimize, RandomProgramsAgreeWithTheEvaluator) {
  std::mt19937_64 rng(2024);
  int compiled = 0, dead = 0, incomplete = 0, dropped = 0, factored = 0;
  for (uint64_t seed = 1; seed <= 100; ++seed) {
    gen::Options go;
    go.seed = seed;
    go.size = 1 + static_cast<int>(seed % 4);
    std::string text = gen::generate(go);
    auto c = compileText("random.gapps", text, {});
    if (!c->ok()) continue;
    ++compiled;
    SCOPED_TRACE("seed " + std::to_string(seed) + "\n" + text);
    const Program& p = *c->program;
    CheckResult r = checkProgram(p, {});
    ASSERT_TRUE(r.internalErrors.empty()) << r.internalErrors[0];
    ASSERT_EQ(r.unknowns, 0);
    dead += static_cast<int>(r.deadCount());
    expectDeadPairsRemovable(p, r, 3);
    // A factored program is the same function as its flat list, with the same
    // completeness verdict (check works on the tree, never on the list).
    Program flat;
    std::string why;
    if (p.factored() && flattenProgram(p, 2000, &flat, &why)) {
      ++factored;
      ASSERT_EQ(checkEquivalent(p, flat, {}).equal, Verdict::Holds);
      ASSERT_EQ(checkProgram(flat, {}).complete, r.complete);
    }
    incomplete += r.complete == Verdict::Fails;
    Evaluator ev(p);
    if (r.complete == Verdict::Fails) {
      ASSERT_TRUE(ev.run(r.counterexample).error);
    }
    OptimizeReport rep;
    Program q = optimizeProgram(p, {}, &rep);
    dropped += static_cast<int>(rep.droppedPairs.size() + rep.droppedConjuncts.size());
    ASSERT_EQ(checkEquivalent(p, q, {}).equal, Verdict::Holds);
    Evaluator eq(q);
    for (int i = 0; i < 300; ++i) {
      std::vector<i128> in = randomInputs(p, rng);
      EvalResult ra = ev.run(in), rb = eq.run(in);
      if (r.complete == Verdict::Holds) {
        ASSERT_FALSE(ra.error);
      }
      for (uint32_t k : ra.chosen) ASSERT_EQ(r.pairs[k].status, PairStatus::Live) << k;
      ASSERT_EQ(ra.error, rb.error);
      ASSERT_EQ(ra.fields, rb.fields);
    }
  }
  // The sample is not vacuous: programs compile, and some have gaps, dead
  // pairs and something for -O to remove.
  EXPECT_GT(compiled, 70);
  EXPECT_GT(incomplete, 0);
  EXPECT_GT(dead, 0);
  EXPECT_GT(dropped, 0);
  std::cout << "[ random   ] " << compiled << " programs (" << factored << " factored): " << incomplete
            << " incomplete, " << dead << " dead pairs, " << dropped << " pairs and conjuncts dropped by -O\n";
}

}  // namespace
