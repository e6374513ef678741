// Unit tests of the co-simulation support (sim/): corner and random vectors,
// raw port bits, content hashes, the generated model sources and the test
// bench's golden vectors. The Verilator and Icarus runs themselves are the
// scripts in tests/cosim/.
#include <set>
#include <sstream>

#include "sim/glue.h"
#include "sim/hash.h"
#include "sim/testbench.h"
#include "sim/vectors.h"
#include "verilog/verilog.h"
#include "test_util.h"

using namespace gapps::testing;
using gapps::i128;
using gapps::InputDecl;
using gapps::VType;
using namespace gapps::sim;

namespace {

InputDecl input(const std::string& name, VType kind, int width = 1, bool isSigned = false) {
  InputDecl d;
  d.name = name;
  d.type.kind = kind;
  d.type.width = width;
  d.type.isSigned = isSigned;
  return d;
}

std::vector<long long> asLL(const std::vector<i128>& v) { return std::vector<long long>(v.begin(), v.end()); }

TEST(Corners, MinMaxZeroAndOnesInRangeWithoutDuplicates) {
  EXPECT_EQ(asLL(cornerValues(input("b", VType::Bool))), (std::vector<long long>{0, 1}));
  EXPECT_EQ(asLL(cornerValues(input("s", VType::Int, 8, true))), (std::vector<long long>{-128, 127, 0, 1, -1}));
  EXPECT_EQ(asLL(cornerValues(input("u", VType::Int, 4, false))), (std::vector<long long>{0, 15, 1}));
  EXPECT_EQ(asLL(cornerValues(input("u1", VType::Int, 1, false))), (std::vector<long long>{0, 1}));
  EXPECT_EQ(asLL(cornerValues(input("s1", VType::Int, 1, true))), (std::vector<long long>{-1, 0}));
  auto big = cornerValues(input("s64", VType::Int, 64, true));
  EXPECT_EQ(gapps::toString(big[0]), "-9223372036854775808");
  EXPECT_EQ(gapps::toString(big[1]), "9223372036854775807");
}

TEST(Vectors, FewCornersAreDrivenInEveryCombination) {
  std::vector<InputDecl> in = {input("a", VType::Bool), input("b", VType::Int, 4, true), input("c", VType::Int, 3)};
  VectorSource src(in, 7, 1000);  // 2 * 5 * 3 = 30 combinations, budget 250
  EXPECT_TRUE(src.allCombinations());
  EXPECT_EQ(src.cornerCount(), 30u);
  std::set<std::vector<long long>> seen;
  std::vector<i128> v;
  for (int k = 0; k < 30; ++k) {
    src.next(v);
    seen.insert(asLL(v));
  }
  EXPECT_EQ(seen.size(), 30u);
  EXPECT_TRUE(seen.count({1, -8, 7}));
  EXPECT_TRUE(seen.count({0, -1, 1}));
}

TEST(Vectors, ManyCornersAreSweptOneInputAtATime) {
  std::vector<InputDecl> in;
  for (int i = 0; i < 12; ++i) in.push_back(input("x" + std::to_string(i), VType::Int, 16, true));
  VectorSource src(in, 1, 400);  // 5^12 combinations, budget 100
  EXPECT_FALSE(src.allCombinations());
  EXPECT_EQ(src.cornerCount(), 100u);
  std::vector<i128> v;
  src.next(v);
  EXPECT_EQ(asLL(v), std::vector<long long>(12, 0));
  // Then input 0 alone through its non-zero corners.
  src.next(v);
  EXPECT_EQ(v[0], -32768);
  for (int i = 1; i < 12; ++i) EXPECT_EQ(v[i], 0);
}

TEST(Vectors, RandomVectorsStayInRangeAndFollowTheSeed) {
  std::vector<InputDecl> in = {input("s", VType::Int, 5, true), input("u", VType::Int, 64, false),
                               input("b", VType::Bool), input("i", VType::Int, 64, true)};
  VectorSource a(in, 3, 100000), b(in, 3, 100000), c(in, 4, 100000);
  std::vector<i128> va, vb, vc;
  bool differs = false;
  std::set<long long> smallValues;
  for (int k = 0; k < 5000; ++k) {
    a.next(va);
    b.next(vb);
    c.next(vc);
    ASSERT_EQ(asLL(va), asLL(vb));
    differs |= asLL(va) != asLL(vc);
    EXPECT_GE(va[0], -16);
    EXPECT_LE(va[0], 15);
    EXPECT_GE(va[1], 0);
    EXPECT_LE(va[1], (static_cast<i128>(1) << 64) - 1);
    EXPECT_TRUE(va[2] == 0 || va[2] == 1);
    EXPECT_GE(va[3], -(static_cast<i128>(1) << 63));
    EXPECT_LT(va[3], static_cast<i128>(1) << 63);
    smallValues.insert(static_cast<long long>(va[0]));
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(smallValues.size(), 32u);  // every value of a 5-bit input appears
  // side() does not disturb the main sequence.
  VectorSource d(in, 3, 100000);
  std::vector<i128> vd, vs;
  VectorSource e(in, 3, 100000);
  std::vector<i128> ve;
  for (int k = 0; k < 100; ++k) {
    d.next(vd);
    d.side(vs);
    e.next(ve);
    ASSERT_EQ(asLL(vd), asLL(ve));
  }
}

TEST(RawBits, RoundTripThroughPortBits) {
  EXPECT_EQ(rawBits(-1, 4), 15u);
  EXPECT_EQ(rawBits(-128, 8), 128u);
  EXPECT_EQ(fromRaw(15, 4, true), -1);
  EXPECT_EQ(fromRaw(15, 4, false), 15);
  EXPECT_EQ(fromRaw(0xff0f, 4, true), -1);  // bits above the width are ignored
  EXPECT_EQ(fromRaw(~uint64_t{0}, 64, true), -1);
  EXPECT_EQ(gapps::toString(fromRaw(~uint64_t{0}, 64, false)), "18446744073709551615");
  for (long long v : {-32768LL, -1LL, 0LL, 1LL, 32767LL}) EXPECT_EQ(fromRaw(rawBits(v, 16), 16, true), v);
}

TEST(ContentHash, StableAndLengthPrefixed) {
  EXPECT_EQ(hashText("gapps"), hashText("gapps"));
  EXPECT_NE(hashText("gapps"), hashText("gappt"));
  EXPECT_EQ(hashText("").size(), 32u);
  EXPECT_NE(ContentHash().add("ab").add("c").hex(), ContentHash().add("a").add("bc").hex());
}

const char* kProg = R"(
(module sim-test)
(declare-inputs (go bool) (speed (int 8)) (delete (uint 3)))
(declare-action-vector (out-v (int 8)) (ok bool) (say string :default "idle"))
(top-goal (prio (if go (and (do out-v speed) (do say "go"))) (if (< 2 delete) (do ok 1))))
)";

TEST(ModelSources, WrapperConnectsEveryPortByName) {
  auto c = compile(kProg);
  ASSERT_TRUE(c->ok()) << c->diags.render();
  std::vector<gapps::Diagnostic> errs;
  gapps::VerilogNames names = gapps::assignVerilogNames(*c->program, c->sources, &errs);
  ASSERT_TRUE(errs.empty());
  GlueOptions o;
  o.selector = "log";
  o.verilogHash = "h";
  ModelSources s = generateModelSources(*c->program, names, o);
  EXPECT_EQ(s.wrapperModule, "gapps_cosim_top");
  // `delete` is a C++ word that Verilator would rename: the wrapper's in2 is not.
  EXPECT_NE(s.wrapper.find(".delete(in2)"), std::string::npos) << s.wrapper;
  EXPECT_NE(s.wrapper.find("input  wire [7:0] in1"), std::string::npos);
  EXPECT_NE(s.wrapper.find(".out_v(out0)"), std::string::npos);
  EXPECT_NE(s.wrapper.find(".error(err)"), std::string::npos);
  EXPECT_NE(s.config.find("-module \"sim_test_core\" -var \"p*_cond\""), std::string::npos);
  EXPECT_NE(s.glue.find("dut_.in1 = static_cast<CData>(raw[1]);"), std::string::npos);
  EXPECT_NE(s.glue.find("{\"speed\", 8, true}"), std::string::npos);
  EXPECT_NE(s.glue.find(", kFields, " + std::to_string(c->program->pairs.size()) + ", kCondWires};"),
            std::string::npos)
      << s.glue;
  // The harness finds the pair condition wires by their names, p<k>_<goal>_cond.
  EXPECT_NE(s.glue.find("const char* const kCondWires[] = {\n    \"p0_top_cond\",\n    \"p1_top_cond\",\n"),
            std::string::npos)
      << s.glue;
}

TEST(Testbench, GoldenRowsAreTheEvaluatorsResults) {
  auto c = compile(kProg);
  ASSERT_TRUE(c->ok()) << c->diags.render();
  std::vector<gapps::Diagnostic> errs;
  gapps::VerilogNames names = gapps::assignVerilogNames(*c->program, c->sources, &errs);
  TestbenchOptions o;
  o.vectors = 600;
  o.resetEvery = 250;
  Testbench tb = generateTestbench(*c->program, names, o);
  EXPECT_EQ(tb.rows, 600u + 2 + 2);  // two resets at the start, one after 250 and 500 vectors
  std::istringstream in(tb.hex);
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(in, line))
    if (!line.empty() && line.rfind("//", 0) != 0) rows.push_back(line);
  ASSERT_EQ(rows.size(), tb.rows);
  // Row layout, most significant first: rst, go, speed, delete | out-v, ok, say, error, pair + 1.
  const gapps::Program& p = *c->program;
  std::vector<int> widths = {1, 1, 8, 3};
  for (size_t f = 0; f < 3; ++f) widths.push_back(gapps::fieldPortWidth(p, f));
  int pw = 1;
  while ((p.pairs.size() >> pw) != 0) ++pw;
  widths.push_back(1);
  widths.push_back(pw);
  int total = 0;
  for (int w : widths) total += w;
  auto fieldsOf = [&](const std::string& hex) {
    std::string bits;
    for (char h : hex) {
      int d = std::stoi(std::string(1, h), nullptr, 16);
      for (int b = 3; b >= 0; --b) bits += ((d >> b) & 1) ? '1' : '0';
    }
    bits = bits.substr(bits.size() - static_cast<size_t>(total));
    std::vector<uint64_t> out;
    size_t at = 0;
    for (int w : widths) {
      out.push_back(std::stoull(bits.substr(at, static_cast<size_t>(w)), nullptr, 2));
      at += static_cast<size_t>(w);
    }
    return out;
  };
  EXPECT_EQ(rows[0].size(), static_cast<size_t>((total + 3) / 4));
  EXPECT_EQ(fieldsOf(rows[0])[0], 1u);  // the reset rows
  EXPECT_EQ(fieldsOf(rows[1])[0], 1u);
  EXPECT_EQ(fieldsOf(rows[2])[0], 0u);
  EXPECT_EQ(fieldsOf(rows[2 + 250])[0], 1u);
  // Every vector row against the evaluator.
  gapps::Evaluator ev(p);
  size_t vectors = 0, errors = 0;
  for (const std::string& r : rows) {
    std::vector<uint64_t> v = fieldsOf(r);
    if (v[0]) {
      EXPECT_EQ(v[4], 0u);  // the defaults
      EXPECT_EQ(v[7], 0u);  // error 0 in reset
      continue;
    }
    ++vectors;
    std::vector<i128> x = {static_cast<i128>(v[1]), fromRaw(v[2], 8, true), static_cast<i128>(v[3])};
    gapps::EvalResult e = ev.run(x);
    EXPECT_EQ(fromRaw(v[4], 8, true), e.fields[0]) << r;
    EXPECT_EQ(static_cast<i128>(v[5]), e.fields[1]) << r;
    EXPECT_EQ(static_cast<i128>(v[6]), e.fields[2]) << r;
    EXPECT_EQ(v[7] != 0, e.error) << r;
    EXPECT_EQ(static_cast<int>(v[8]), e.pair + 1) << r;
    errors += e.error;
  }
  EXPECT_EQ(vectors, 600u);
  EXPECT_GT(errors, 0u);  // go false and delete <= 2: no pair applies
  EXPECT_NE(tb.tb.find("dut.core.p0_top_cond"), std::string::npos);
  EXPECT_NE(tb.tb.find("`ifndef GAPPS_TB_NO_PROBE"), std::string::npos);
}

}  // namespace
