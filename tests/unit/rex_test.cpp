// Unit tests of Rex expressions: exact integer semantics, widths, typing,
// defrex dispatch, and the evaluator's choice of pair.
#include "test_util.h"

using namespace gapps::testing;
using gapps::Evaluator;
using gapps::i128;
using gapps::NodeId;
using gapps::VType;

namespace {

const char* kDecl = R"(
(declare-inputs (s8 (int 8)) (u8 (uint 8)) (u64 (uint 64)) (i64 (int 64)) (p bool))
(declare-action-vector (a (int 8)) (w (int 32)) (flag bool) (say string :default "idle"))
)";
std::string prog(const std::string& rest) { return std::string(kDecl) + rest; }

// The type of the value of field f in the first pair.
gapps::ValueType actionType(const gapps::Compilation& c, size_t f) {
  return c.program->dag.node(c.program->pairs.at(0).action.at(f)).type;
}

TEST(Ranges, EveryIntermediateIsSizedExactly) {
  auto c = compile(prog("(top-goal (do w (- s8 u8)))"));
  ASSERT_TRUE(c->ok()) << c->diags.render();
  auto t = actionType(*c, 1);
  EXPECT_EQ(gapps::toString(t.lo), "-383");  // -128 - 255
  EXPECT_EQ(gapps::toString(t.hi), "127");
  EXPECT_EQ(t.width, 10);
  EXPECT_TRUE(t.isSigned);
  c = compile(prog("(top-goal (do w (* s8 s8)))"));
  t = actionType(*c, 1);
  EXPECT_EQ(gapps::toString(t.lo), "-16256");  // -128 * 127
  EXPECT_EQ(gapps::toString(t.hi), "16384");   // -128 * -128
  c = compile(prog("(top-goal (do w (abs s8)))"));
  EXPECT_EQ(gapps::toString(actionType(*c, 1).hi), "128");
  EXPECT_FALSE(actionType(*c, 1).isSigned);
  c = compile(prog("(top-goal (do w (bitand s8 u8)))"));  // smallest type holding both: (int 9)
  EXPECT_EQ(actionType(*c, 1).width, 9);
  EXPECT_TRUE(actionType(*c, 1).isSigned);
}

TEST(Ranges, MoreThan64BitsIsAnError) {
  std::string e = reduceErr(prog("(top-goal (do w (+ u64 1)))"));
  EXPECT_NE(e.find("test.gapps:4:17: error: in '(+ u64 1)': the value's range [1, 18446744073709551616] needs 65 bits"),
            std::string::npos)
      << e;
  e = reduceErr(prog("(top-goal (do w (* i64 u8)))"));
  EXPECT_NE(e.find("more than 64"), std::string::npos) << e;
  // but 64 bits exactly are fine, signed or unsigned
  auto c = compile(prog("(top-goal (if (< i64 u64) (do w 1)))"));
  EXPECT_TRUE(c->ok()) << c->diags.render();
}

TEST(Store, WrapsWithAWarning) {
  auto c = compile(prog("(top-goal (do a (+ u8 1)))"));
  ASSERT_TRUE(c->ok());
  EXPECT_NE(c->diags.render().find("warning: the value '(+ u8 1)' in [1, 256] does not fit field 'a' of type (int 8)"),
            std::string::npos)
      << c->diags.render();
  Evaluator ev(*c->program);
  EXPECT_EQ(ev.run({0, 127, 0, 0, 0}).fields[0], -128);  // 128 stored in (int 8)
  EXPECT_EQ(ev.run({0, 255, 0, 0, 0}).fields[0], 0);     // 256 wraps to 0
  EXPECT_EQ(ev.run({0, 5, 0, 0, 0}).fields[0], 6);
}

TEST(Compare, SignedAndUnsignedCompareAsIntegers) {
  auto c = compile(prog("(top-goal (if (< s8 u8) (do flag true) (do flag false)))"));
  ASSERT_TRUE(c->ok()) << c->diags.render();
  Evaluator ev(*c->program);
  // -1 < 255 as integers (Verilog's own rules would compare 255 < 255)
  EXPECT_EQ(ev.run({-1, 255, 0, 0, 0}).fields[2], 1);
  EXPECT_EQ(ev.run({5, 3, 0, 0, 0}).fields[2], 0);
  // The range decides a comparison at compile time when it can.
  EXPECT_EQ(reduceOk(prog("(top-goal (if (< s8 200) (do a 1) (do a 2)))")), Strings{"true -> 1 _ _ _"});
}

TEST(Ops, ExactSemanticsThroughTheEvaluator) {
  struct Case {
    const char* expr;
    i128 s8, u8;
    i128 want;
  };
  const Case cases[] = {
      {"(shr s8 2)", -7, 0, -2},   // arithmetic: floor(-7/4)
      {"(shr u8 2)", 0, 7, 1},
      {"(shl s8 3)", -3, 0, -24},
      {"(bitnot s8)", 5, 0, -6},   // -a-1 for a signed a
      {"(bitnot u8)", 0, 5, 250},  // 2^8-1-a for a (uint 8) input
      {"(bitnot 4)", 0, 0, -5},    // a literal: the exact -a-1, not within its own 3 bits
      {"(bitnot 0)", 0, 0, -1},
      {"(bitand u8 (bitnot 4))", 0, 15, 11},  // clears bit 2 only
      {"(bitand u8 (bitnot 4))", 0, 255, 251},
      {"(bitnot (+ u8 1))", 0, 7, -9},        // an intermediate: -x-2
      {"(bitnot (+ u8 0))", 0, 7, -8},        // still an expression, though it simplifies to u8
      {"(bitnot (- u8 300))", 0, 0, 299},     // a negative operand: a non-negative result
      {"(bitnot (bitnot u8))", 0, 9, -247},   // the outer one's operand is an expression
      {"(bitand s8 u8)", -1, 200, 200},
      {"(bitor s8 u8)", -128, 1, -127},
      {"(bitxor s8 u8)", -1, 255, -256},
      {"(min s8 u8)", -5, 9, -5},
      {"(max s8 u8)", -5, 9, 9},
      {"(abs s8)", -128, 0, 128},
      {"(- s8)", -128, 0, 128},
      {"(if p s8 u8)", 3, 4, 4},
      {"(+ s8 u8 1000)", 1, 2, 1003},
  };
  for (const Case& k : cases) {
    auto c = compile(prog(std::string("(top-goal (do w ") + k.expr + "))"));
    ASSERT_TRUE(c->ok()) << k.expr << "\n" << c->diags.render();
    Evaluator ev(*c->program);
    EXPECT_EQ(gapps::toString(ev.run({k.s8, k.u8, 0, 0, 0}).fields[1]), gapps::toString(k.want)) << k.expr;
  }
}

TEST(Ops, BitnotOfAUintInputThroughARexParameter) {
  // LANGUAGE.md: "directly or through a Rex parameter": the parameter stands for
  // the input, so the complement is within its 8 bits; an expression passed for
  // the same parameter gets the exact -a-1.
  const char* defs = "(defrex (inv v) (bitnot v))\n";
  auto c = compile(prog(std::string(defs) + "(top-goal (and (do w (inv u8)) (do a (bitand (inv (+ s8 0)) 7))))"));
  ASSERT_TRUE(c->ok()) << c->diags.render();
  Evaluator ev(*c->program);
  auto r = ev.run({-3, 5, 0, 0, 0});
  EXPECT_EQ(gapps::toString(r.fields[1]), "250");
  EXPECT_EQ(gapps::toString(r.fields[0]), "2");  // -(-3)-1 = 2, and 2 & 7
  r = ev.run({12, 0, 0, 0, 0});
  EXPECT_EQ(gapps::toString(r.fields[1]), "255");
  EXPECT_EQ(gapps::toString(r.fields[0]), "3");  // -13 = ...10011, & 7 = 3
}

TEST(Types, BoolAndIntDoNotMix) {
  std::string e = reduceErr(prog("(top-goal (if (+ p 1) (do a 1)))"));
  EXPECT_NE(e.find("test.gapps:4:18: error: an operand of '+' must be an integer, but 'p' is bool"), std::string::npos)
      << e;
  e = reduceErr(prog("(top-goal (do flag s8))"));
  EXPECT_NE(e.find("field 'flag' of type bool takes bool, but 's8' is an integer"), std::string::npos) << e;
  e = reduceErr(prog("(top-goal (if (< \"x\" \"y\") (do a 1)))"));
  EXPECT_NE(e.find("'<' orders integers only"), std::string::npos) << e;
  e = reduceErr(prog("(top-goal (do say 3))"));
  EXPECT_NE(e.find("field 'say' of type string takes a string"), std::string::npos) << e;
  // The literals 0 and 1 stand for false and true where a bool is expected.
  EXPECT_EQ(reduceOk(prog("(top-goal (and (do flag 1) (if (and p !1) (do a 1))))")), Strings{"p -> 1 _ true _"});
  EXPECT_EQ(reduceOk(prog("(top-goal (if (= p 0) (do a 1)))")), Strings{"(= p false) -> 1 _ _ _"});
}

TEST(Defrex, CompileTimeDispatchFirstMatchInSourceOrder) {
  const char* defs = R"(
    (defrex (bearing door1) 90)
    (defrex (bearing (office-of stan)) -45)
    (defrex (bearing ?other) 0)
    (defrex (facing ?p err) (< (abs (- s8 (bearing ?p))) err))
    (defgoalr (ach (face ?p)) (if (facing ?p 10) (do a 1)))
  )";
  EXPECT_EQ(reduceOk(prog(std::string(defs) + "(top-goal (ach (face door1)))")),
            Strings{"(< (abs (- s8 90)) 10) -> 1 _ _ _"});
  EXPECT_EQ(reduceOk(prog(std::string(defs) + "(top-goal (ach (face (office-of stan))))")),
            Strings{"(< (abs (- s8 -45)) 10) -> 1 _ _ _"});
  EXPECT_EQ(reduceOk(prog(std::string(defs) + "(top-goal (ach (face kitchen)))")),
            Strings{"(< (abs s8) 10) -> 1 _ _ _"});
}

TEST(Defrex, NoMatchNamesTheCallAndTheCandidates) {
  std::string e = reduceErr(prog("(defrex (have hammer) p) (defrex (have saw) p) (top-goal (if (have wrench) (do a 1)))"));
  EXPECT_NE(e.find("error: no definition of 'have' matches the call '(have wrench)'"), std::string::npos) << e;
  EXPECT_NE(e.find("note: candidate: (have hammer)"), std::string::npos) << e;
  EXPECT_NE(e.find("note: candidate: (have saw)"), std::string::npos) << e;
}

TEST(Defrex, ParametersAreTheMentionedSymbols) {
  // `k` is mentioned, so it is a Rex parameter; `mode` is not, so it must match.
  EXPECT_EQ(reduceOk(prog("(defrex (scale mode k) (* k 2)) (top-goal (do w (scale mode u8)))")),
            Strings{"true -> _ (* u8 2) _ _"});
  reduceErr(prog("(defrex (scale mode k) (* k 2)) (top-goal (do w (scale other u8)))"));
}

TEST(Constants, DefconstAndBangLiterals) {
  EXPECT_EQ(reduceOk(prog("(defconst *eps* 5) (top-goal (if (< u8 !*eps*) (do a !10)))")),
            Strings{"(< u8 5) -> 10 _ _ _"});
}

TEST(Evaluator, FirstTruePairDefaultsAndError) {
  auto c = compile(prog("(top-goal (prio (if p (do a 1)) (if (< s8 0) (do say \"neg\"))))"));
  ASSERT_TRUE(c->ok()) << c->diags.render();
  Evaluator ev(*c->program);
  auto r = ev.run({-3, 0, 0, 0, 1});
  EXPECT_EQ(r.pair, 0);
  EXPECT_EQ(r.fields[0], 1);
  EXPECT_EQ(ev.format(3, r.fields[3]), "\"idle\"");  // ⊥ takes the default
  r = ev.run({-3, 0, 0, 0, 0});
  EXPECT_EQ(r.pair, 1);
  EXPECT_EQ(ev.format(3, r.fields[3]), "\"neg\"");
  EXPECT_FALSE(r.error);
  r = ev.run({3, 0, 0, 0, 0});
  EXPECT_EQ(r.pair, -1);
  EXPECT_TRUE(r.error);
  EXPECT_EQ(r.fields[0], 0);
}

TEST(Strings, TableIsDefaultThenFirstAppearance) {
  auto c = compile(prog("(top-goal (or (if p (do say \"b\")) (do say (if (< s8 0) \"a\" \"b\")) (do say \"idle\")))"));
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EXPECT_EQ(c->program->stringTables[3], (Strings{"idle", "b", "a"}));
}

}  // namespace
