// Unit tests of the Verilog backend (compiler/verilog.h, verilog_names.h):
//   - names: legalization, keywords renamed, generated names giving way to the
//     user's, collisions, and that every suggested rename really compiles;
//   - output: byte-identical for the same input; the port lists of both modules
//     match the manifest;
//   - meaning: Icarus Verilog runs the emitted circuit (registered top and core)
//     on input vectors and compares every output with the reference evaluator,
//     for every rules/*.gapps, programs written to hit each operation's corner
//     cases (mixed signedness, 64-bit operands, shifts, wraps, string encodings),
//     and random programs from tests/gen, both selectors. A planted wrong
//     expectation must make the harness fail, so a silent harness cannot pass.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "ir/eval.h"
#include "gen.h"
#include "test_util.h"
#include "verilog/verilog.h"
#include "verilog/verilog_names.h"

namespace fs = std::filesystem;
using namespace gapps;

namespace {

EmitResult emit(const Compilation& c, SelectorKind sel = SelectorKind::Log) {
  EmitOptions o;
  o.selector = sel;
  o.toolVersion = "test";
  return emitVerilog(*c.program, c.sources, o);
}

std::string errorsOf(const Compilation& c, const EmitResult& r) {
  DiagEngine d(c.sources);
  for (const auto& e : r.errors) d.report(e);
  return d.render();
}

const char* kSmall = R"(
(declare-inputs (x (int 8)) (y (uint 4)) (p bool))
(declare-action-vector (a int) (s string))
(top-goal (prio (if p (do a (+ x y))) (do s "hi")))
)";

// ---- names -------------------------------------------------------------------

TEST(VerilogNames, Legalization) {
  EXPECT_EQ(legalizeIdentifier("left-wheel"), "left_wheel");
  EXPECT_EQ(legalizeIdentifier("ready?"), "ready_p");
  EXPECT_EQ(legalizeIdentifier("a+b"), "a_plus_b");
  EXPECT_EQ(legalizeIdentifier("x->y"), "x__gt_y");
  EXPECT_EQ(legalizeIdentifier("go!"), "go_bang");
  EXPECT_EQ(legalizeIdentifier("a.b/c"), "a_b_slash_c");
  EXPECT_EQ(legalizeIdentifier("plain_name9"), "plain_name9");
}

TEST(VerilogNames, Keywords) {
  EXPECT_STREQ(keywordStandard("wire"), "Verilog-2005");
  EXPECT_STREQ(keywordStandard("logic"), "SystemVerilog");
  EXPECT_STREQ(keywordStandard("dist"), "SystemVerilog");
  EXPECT_EQ(keywordStandard("wheel"), nullptr);
}

// LANGUAGE.md, "The circuit": a keyword gets a trailing `_`, and the compiler's
// own wires give way to the user's names, never the other way round.
const char* kHostile = R"(
(declare-inputs (dist (int 8)) (reg (uint 4)) (t0 bool) (t1 (int 4)) (p0-top-cond bool) (sel_any bool)
                (clk bool) (core_x bool) (unused_bits bool))
(declare-action-vector (output int) (error bool) (cond (int 4)) (wire string))
(defgoalr (ach (go ?v)) (if (and t0 p0-top-cond) (do output ?v)))
(top-goal (prio (if sel_any (and (do output (+ dist reg)) (do cond t1) (do wire "w")))
                (if clk (and (do error true) (do output (- dist 1))))
                (if (or core_x unused_bits) (ach (go 5)))
                (do wire "idle")))
)";

TEST(VerilogNames, UserNamesAreNeverRefused) {
  auto c = compileText("hostile.gapps", kHostile, {});
  ASSERT_TRUE(c->ok()) << c->diags.render();
  std::vector<Diagnostic> errs;
  VerilogNames n = assignVerilogNames(*c->program, c->sources, &errs);
  ASSERT_TRUE(errs.empty()) << errs[0].message;
  EXPECT_EQ(n.inputs, (std::vector<std::string>{"dist_", "reg_", "t0", "t1", "p0_top_cond", "sel_any", "clk_",
                                                "core_x", "unused_bits"}));
  EXPECT_EQ(n.fields, (std::vector<std::string>{"output_", "error_", "cond", "wire_"}));
  // The generated names moved out of the way: each class by one more '_'.
  EXPECT_EQ(n.expr, "t_");
  EXPECT_EQ(n.pair, "p_");
  EXPECT_EQ(n.cond, "cond_");
  EXPECT_EQ(n.sel, "sel__");
  EXPECT_EQ(n.coreInst, "core_");
  EXPECT_EQ(n.unused, "unused_bits_");
  EXPECT_EQ(n.condWire(0).rfind("p_0_", 0), 0u) << n.condWire(0);
  // One note per renamed source name, at its declaration.
  std::set<std::string> noted;
  for (const Diagnostic& d : n.renamed) {
    EXPECT_EQ(d.severity, Severity::Note);
    noted.insert(d.message.substr(0, d.message.find(" is port")));
  }
  EXPECT_EQ(noted, (std::set<std::string>{"input 'dist'", "input 'reg'", "input 'clk'", "field 'output'",
                                          "field 'error'", "field 'wire'"}));

  EmitResult r = emit(*c);
  ASSERT_TRUE(r.ok()) << errorsOf(*c, r);
  EXPECT_EQ(r.notes.size(), 6u);
  EXPECT_TRUE(std::regex_search(r.verilog, std::regex(R"(input  wire signed \[7:0\] +dist_, +// dist: \(int 8\))")))
      << r.verilog;
  EXPECT_NE(r.verilog.find("wire sel__any"), std::string::npos);
  EXPECT_NE(r.verilog.find(" core_ ("), std::string::npos);
  EXPECT_EQ(r.verilog.find("wire t0 "), std::string::npos);
  // The manifest maps every source name to its port.
  nlohmann::json m = nlohmann::json::parse(r.manifest);
  std::map<std::string, std::string> port;
  for (const auto& p : m["ports"])
    if (p.contains("source_name")) port[p["source_name"]] = p["name"];
  EXPECT_EQ(port["dist"], "dist_");
  EXPECT_EQ(port["error"], "error_");
  EXPECT_EQ(port["p0-top-cond"], "p0_top_cond");
  EXPECT_EQ(m["pairs"][0]["cond_wire"], n.condWire(0));
}

TEST(VerilogNames, AProgramWithoutSuchNamesKeepsTheUsualNames) {
  auto c = compileText("robot.gapps", kSmall, {});
  ASSERT_TRUE(c->ok()) << c->diags.render();
  std::vector<Diagnostic> errs;
  VerilogNames n = assignVerilogNames(*c->program, c->sources, &errs);
  ASSERT_TRUE(errs.empty());
  EXPECT_EQ(n.expr, "t");
  EXPECT_EQ(n.pair, "p");
  EXPECT_EQ(n.cond, "cond");
  EXPECT_EQ(n.sel, "sel_");
  EXPECT_EQ(n.coreInst, "core");
  EXPECT_EQ(n.unused, "unused_bits");
  EXPECT_TRUE(n.renamed.empty());
  EXPECT_EQ(n.condWire(1), "p1_top_cond");
}

// `tmpl` is a program with `@` at every use of the offending name `bad`:
// emission must fail with `expect` in the message at `line`; the suggested
// rename put in place of `@` must then compile and emit.
void expectNameError(const std::string& tmpl, const std::string& bad, const std::string& expect, int line) {
  auto fill = [&](const std::string& name) { return std::regex_replace(tmpl, std::regex("@"), name); };
  auto c = gapps::testing::compile(fill(bad));
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EmitResult r = emit(*c);
  ASSERT_FALSE(r.ok()) << "expected a name error for '" << bad << "'";
  std::string msg = errorsOf(*c, r);
  EXPECT_NE(msg.find(expect), std::string::npos) << msg;
  EXPECT_NE(msg.find(fmt::format("test.gapps:{}:", line)), std::string::npos) << msg;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(msg, m, std::regex("e\\.g\\. '([^']+)'"))) << msg;
  auto c2 = gapps::testing::compile(fill(m[1].str()));
  ASSERT_TRUE(c2->ok()) << c2->diags.render();
  EmitResult r2 = emit(*c2);
  EXPECT_TRUE(r2.ok()) << "the suggestion '" << m[1].str() << "' does not work:\n" << errorsOf(*c2, r2);
}

TEST(VerilogNames, OnlyCollisionsAreErrorsWithWorkingSuggestions) {
  // Two source names, one Verilog name: the error is at the second, with a note at the first.
  expectNameError("(declare-inputs (a-b bool)\n (@ bool))\n(declare-action-vector (f int))\n"
                  "(top-goal (if (and a-b @) (do f 1)))",
                  "a_b", "input 'a_b' has the Verilog name 'a_b', already taken by 'a-b'", 2);
  // A keyword's rename can meet a name of the user's.
  expectNameError("(declare-inputs (reg bool)\n (@ bool))\n(declare-action-vector (f int))\n"
                  "(top-goal (if (and reg @) (do f 1)))",
                  "reg_", "input 'reg_' has the Verilog name 'reg_', already taken by 'reg'", 2);
  // An input and a field of the same name are fine in Gapps, not in one Verilog module.
  expectNameError("(declare-inputs (speed (int 8)))\n(declare-action-vector\n (@ int))\n(top-goal (do @ speed))",
                  "speed", "field 'speed' has the Verilog name 'speed', already taken by 'speed'", 3);
}

TEST(VerilogNames, ModuleName) {
  auto c = gapps::testing::compile("(module\n  reg)\n(declare-action-vector (a int))\n(top-goal (do a 1))");
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EmitResult r = emit(*c);
  ASSERT_TRUE(r.ok()) << errorsOf(*c, r);
  EXPECT_EQ(r.moduleName, "reg_");
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_EQ(r.notes[0].loc.line, 2);
  EXPECT_NE(r.notes[0].message.find("module 'reg' is module 'reg_'"), std::string::npos) << r.notes[0].message;
  EXPECT_NE(r.verilog.find("module reg__core ("), std::string::npos);
  auto c2 = gapps::testing::compile("(module robot-1)\n(declare-action-vector (a int))\n(top-goal (do a 1))");
  EmitResult r2 = emit(*c2);
  ASSERT_TRUE(r2.ok());
  EXPECT_EQ(r2.moduleName, "robot_1");
  EXPECT_NE(r2.verilog.find("module robot_1_core ("), std::string::npos);
}

// ---- output ------------------------------------------------------------------

TEST(VerilogEmit, ByteIdentical) {
  for (SelectorKind sel : {SelectorKind::Linear, SelectorKind::Log}) {
    auto c1 = compileFile(std::string(GAPPS_SOURCE_DIR) + "/rules/diff_drive.gapps", {});
    auto c2 = compileFile(std::string(GAPPS_SOURCE_DIR) + "/rules/diff_drive.gapps", {});
    ASSERT_TRUE(c1->ok() && c2->ok());
    EmitResult a = emit(*c1, sel), b = emit(*c2, sel), a2 = emit(*c1, sel);
    ASSERT_TRUE(a.ok());
    EXPECT_EQ(a.verilog, b.verilog);
    EXPECT_EQ(a.manifest, b.manifest);
    EXPECT_EQ(a.verilog, a2.verilog);
  }
}

TEST(VerilogEmit, HeaderAndPairComments) {
  auto c = compileText("robot.gapps", kSmall, {});
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EmitResult r = emit(*c);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.verilog.rfind("// robot.v: generated by gapps test from robot.gapps", 0), 0u) << r.verilog;
  EXPECT_NE(r.verilog.find("// pair 0: top-goal at robot.gapps:4:"), std::string::npos) << r.verilog;
  EXPECT_NE(r.verilog.find("wire p1_top_cond = 1'b1;"), std::string::npos) << r.verilog;
  EXPECT_NE(r.verilog.find("wire [0:0] p1_top_s = 1'd1;  // \"hi\""), std::string::npos) << r.verilog;
  EXPECT_EQ(r.verilog.find("parallel_case"), std::string::npos);
}

TEST(VerilogNames, PairGoalStems) {
  EXPECT_EQ(pairGoalStem("top"), "top");
  EXPECT_EQ(pairGoalStem("ach_at"), "ach_at");
  EXPECT_EQ(pairGoalStem("maint_not-crashed"), "maint_not_crashed");
  EXPECT_EQ(pairGoalStem("ach_do-say-command"), "ach_do_say_command");
  EXPECT_EQ(pairGoalStem("ach_ready?"), "ach_ready_p");
  EXPECT_EQ(pairGoalStem("7"), "g7");  // never a leading digit
  // At most 40 characters, no trailing '_'.
  std::string longName = pairGoalStem("ach_a-very-long-goal-name-that-goes-on-and-on-and-on");
  EXPECT_LE(longName.size(), 40u);
  EXPECT_EQ(longName.rfind("ach_a_very_long_goal_name", 0), 0u) << longName;
  EXPECT_NE(longName.back(), '_');
}

// The reduction gives each pair the head of its goal: kind and functor (Rex
// arguments and the functor's arguments left out), a conjunctive head's
// conjuncts joined by _and_, `top` for the top goal.
TEST(VerilogNames, PairHeadsFromTheReduction) {
  const char* src = R"(
(declare-inputs (x (int 8)) (near bool))
(declare-action-vector (v (int 8)))
(defgoalr (maint not-crashed) (do v 1))
(defgoalr (ach (facing ?o) d) (if near (do v d)))
(defgoalr (and (ach (have hammer)) (ach (have saw))) (do v 4))
(top-goal (prio (maint not-crashed) (ach (facing (office-of stan)) 10)
                (and (ach (have hammer)) (ach (have saw))) (do v 3)))
)";
  auto c = compileText("heads.gapps", src, {});
  ASSERT_TRUE(c->ok()) << c->diags.render();
  std::vector<std::string> heads;
  for (const Pair& p : c->program->pairs) heads.push_back(p.origin.head);
  EXPECT_EQ(heads, (std::vector<std::string>{"maint_not-crashed", "ach_facing", "ach_have_and_ach_have", "top"}));
  std::vector<Diagnostic> errs;
  VerilogNames names = assignVerilogNames(*c->program, c->sources, &errs);
  ASSERT_TRUE(errs.empty());
  EXPECT_EQ(names.pairs,
            (std::vector<std::string>{"p0_maint_not_crashed", "p1_ach_facing", "p2_ach_have_and_ach_have", "p3_top"}));
}

// Each pair's wires are named after the goal its rule reduced, and the comment
// above them gives the goal and both source locations.
TEST(VerilogEmit, PairWiresNameTheirGoal) {
  const char* src = R"(
(declare-inputs (x (int 8)) (near bool))
(declare-action-vector (v (int 8)))
(defgoalr (ach (at ?p)) (if near (do v 0) (do v x)))
(defgoalr (maint safe) (do v 1))
(top-goal (prio (maint safe) (ach (at door1))))
)";
  auto c = compileText("at.gapps", src, {});
  ASSERT_TRUE(c->ok()) << c->diags.render();
  ASSERT_EQ(c->program->pairs.size(), 3u);
  EmitResult r = emit(*c);
  ASSERT_TRUE(r.ok());
  EXPECT_NE(r.verilog.find("    // pair 0: (maint safe) at at.gapps:5:24, rule at at.gapps:5:1\n"
                           "    wire p0_maint_safe_cond = "),
            std::string::npos)
      << r.verilog;
  EXPECT_NE(r.verilog.find("    // pair 1: (ach (at door1)) at at.gapps:4:34, rule at at.gapps:4:1\n"
                           "    wire p1_ach_at_cond = "),
            std::string::npos)
      << r.verilog;
  EXPECT_NE(r.verilog.find("wire signed [7:0] p2_ach_at_v = "), std::string::npos) << r.verilog;
  auto m = nlohmann::json::parse(r.manifest);
  EXPECT_EQ(m["pairs"][1]["cond_wire"], "p1_ach_at_cond");
  EXPECT_EQ(m["pairs"][2]["action_wires"][0], "p2_ach_at_v");
}

// The ports of `module NAME (` ... `);` as (direction, width, signed, name).
std::vector<std::tuple<std::string, int, bool, std::string>> portsOf(const std::string& v, const std::string& mod) {
  std::vector<std::tuple<std::string, int, bool, std::string>> out;
  size_t b = v.find("module " + mod + " (\n");
  if (b == std::string::npos) return out;
  size_t e = v.find(");\n", b);
  std::istringstream in(v.substr(b, e - b));
  std::string line;
  std::regex re(R"(^\s*(input|output)\s+(wire|reg)\s+(signed\s+)?(\[(\d+):0\]\s+)?(\w+),?\s*(//.*)?$)");
  std::smatch m;
  while (std::getline(in, line))
    if (std::regex_match(line, m, re))
      out.emplace_back(m[1].str(), m[5].matched ? std::stoi(m[5].str()) + 1 : 1, m[3].matched, m[6].str());
  return out;
}

TEST(VerilogEmit, PortListsMatchTheManifest) {
  for (const auto& entry : fs::directory_iterator(std::string(GAPPS_SOURCE_DIR) + "/rules")) {
    if (entry.path().extension() != ".gapps") continue;
    auto c = compileFile(entry.path().string(), {});
    ASSERT_TRUE(c->ok()) << c->diags.render();
    if (c->program->hasState()) continue;  // not lowered to Verilog until the state-register backend
    EmitResult r = emit(*c);
    ASSERT_TRUE(r.ok()) << entry.path();
    auto j = nlohmann::json::parse(r.manifest);
    EXPECT_EQ(j["module"], r.moduleName);
    auto top = portsOf(r.verilog, r.moduleName);
    auto core = portsOf(r.verilog, r.moduleName + "_core");
    const auto& ports = j["ports"];
    ASSERT_EQ(top.size(), ports.size()) << entry.path();
    ASSERT_EQ(core.size() + 2, ports.size()) << entry.path();
    for (size_t i = 0; i < ports.size(); ++i) {
      auto [dir, width, sgn, name] = top[i];
      EXPECT_EQ(ports[i]["name"], name);
      EXPECT_EQ(ports[i]["direction"], dir);
      EXPECT_EQ(ports[i]["width"], width) << name;
      EXPECT_EQ(ports[i]["signed"], sgn) << name;
      if (i >= 2) {
        EXPECT_EQ(core[i - 2], top[i]);
      }
    }
    // And the manifest against the program itself.
    const Program& p = *c->program;
    ASSERT_EQ(ports.size(), p.inputs().size() + p.fields().size() + 3);
    for (size_t f = 0; f < p.fields().size(); ++f) {
      const auto& fp = ports[2 + p.inputs().size() + f];
      EXPECT_EQ(fp["source_name"], p.fields()[f].name);
      EXPECT_EQ(fp["width"], fieldPortWidth(p, f));
    }
    EXPECT_EQ(j["pairs"].size(), p.pairs.size());
  }
}

// n pairs (if c<i> (do f d<i>)), the first true one winning: the selector alone.
std::string selectorProgram(int n) {
  std::string s = "(module sel)\n(declare-inputs";
  for (int i = 0; i < n; ++i) s += fmt::format(" (c{} bool) (d{} (uint 8))", i, i);
  s += ")\n(declare-action-vector (f (uint 8)))\n(top-goal (or";
  for (int i = 0; i < n; ++i) s += fmt::format(" (if c{} (do f d{}))", i, i);
  return s + "))\n";
}

// `log` is the chain up to 3 pairs (as shallow as the tree there, fewer iCE40
// LUTs) and the tree from 4 on, where the tree is a level shallower.
TEST(VerilogEmit, LogSelectorIsTheChainUpToThreePairs) {
  for (int n = 1; n <= 5; ++n) {
    auto c = compileText("sel.gapps", selectorProgram(n), {});
    ASSERT_TRUE(c->ok()) << c->diags.render();
    ASSERT_EQ(c->program->pairs.size(), static_cast<size_t>(n));
    EmitResult r = emit(*c, SelectorKind::Log);
    ASSERT_TRUE(r.ok());
    const bool chain = r.verilog.find("wire [7:0] sel_chain_0 = p0_top_cond ? p0_top_f : ") != std::string::npos;
    const bool tree = r.verilog.find("wire [7:0] sel_0_dflt_d = ") != std::string::npos;
    EXPECT_EQ(chain, n <= 3) << "n = " << n << ":\n" << r.verilog;
    EXPECT_EQ(tree, n >= 4) << "n = " << n << ":\n" << r.verilog;
  }
}

// The tree's shape: the defaults are its last leaf, and each node gives its right
// subtree the largest power of two below its leaf count (7 pairs: 4 + 4 leaves,
// three mux levels); sel_any is the OR of every pair along the same tree.
TEST(VerilogEmit, LogSelectorTreeShape) {
  auto c = compileText("sel.gapps", selectorProgram(7), {});
  ASSERT_TRUE(c->ok()) << c->diags.render();
  EmitResult r = emit(*c, SelectorKind::Log);
  ASSERT_TRUE(r.ok());
  for (const char* line : {"wire sel_0_3_v = sel_0_1_v | sel_2_3_v;\n",
                           "wire [7:0] sel_6_dflt_d = p6_top_cond ? p6_top_f : sel_dflt;\n",
                           "wire sel_4_6_v = sel_4_5_v | p6_top_cond;\n",
                           "wire [7:0] sel_4_dflt_d = sel_4_5_v ? sel_4_5_d : sel_6_dflt_d;\n",
                           "wire [7:0] sel_0_dflt_d = sel_0_3_v ? sel_0_3_d : sel_4_dflt_d;\n",
                           "wire sel_any = sel_0_6_v;\n", "wire [7:0] sel_out = sel_0_dflt_d;\n"})
    EXPECT_NE(r.verilog.find(line), std::string::npos) << line << "\n" << r.verilog;
}

// ---- meaning: co-simulation with Icarus Verilog against the evaluator ----------

std::string bitsOf(i128 v, int w) {
  std::string s(static_cast<size_t>(w), '0');
  i128 u = wrapTo(v, w, false);
  for (int i = 0; i < w; ++i)
    if ((u >> i) & 1) s[static_cast<size_t>(w - 1 - i)] = '1';
  return std::to_string(w) + "'b" + s;
}

// Input vectors: the corners of each input's range, the program's constants and
// their neighbours (where comparisons flip), and uniform values.
std::vector<std::vector<i128>> vectorsFor(const Program& p, size_t count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<i128> consts;
  for (size_t i = 0; i < p.dag.size(); ++i) {
    const Node& n = p.dag.node(static_cast<NodeId>(i));
    if (n.op == Op::Const && n.type.kind == VType::Int) consts.push_back(n.value);
  }
  std::vector<std::vector<i128>> special(p.inputs().size());
  std::vector<ValueType> types;
  for (size_t i = 0; i < p.inputs().size(); ++i) {
    ValueType t = p.inputs()[i].type.valueType();
    types.push_back(t);
    std::set<i128> s = {t.lo, t.hi, 0, 1, -1, t.lo + 1, t.hi - 1};
    for (i128 c : consts)
      for (i128 d : {c - 1, c, c + 1, -c}) s.insert(d);
    for (i128 v : s)
      if (v >= t.lo && v <= t.hi) special[i].push_back(v);
  }
  auto uniform = [&](const ValueType& t) {
    unsigned __int128 span = static_cast<unsigned __int128>(t.hi - t.lo) + 1;
    unsigned __int128 r = (static_cast<unsigned __int128>(rng()) << 64) | rng();
    return t.lo + static_cast<i128>(r % span);
  };
  auto draw = [&] {
    std::vector<i128> v;
    for (size_t i = 0; i < types.size(); ++i) {
      bool pickSpecial = !special[i].empty() && rng() % 2;
      v.push_back(pickSpecial ? special[i][rng() % special[i].size()] : uniform(types[i]));
    }
    return v;
  };
  std::vector<std::vector<i128>> out;
  for (size_t k = 0; k < count; ++k) out.push_back(draw());
  // Directed vectors: for each pair no vector selects yet, the first of a bounded
  // number of candidates that selects it (some pairs need rare combinations,
  // such as two inputs one apart). The first `count` vectors stay as they were.
  Evaluator ev(p);
  std::set<int> chosen;
  for (const auto& v : out) chosen.insert(ev.run(v).pair);
  std::map<int, std::vector<i128>> found;
  for (int tries = 0; tries < 20000 && chosen.size() + found.size() < p.pairs.size() + 1; ++tries) {
    std::vector<i128> v = draw();
    int k = ev.run(v).pair;
    if (!chosen.count(k) && !found.count(k)) found.emplace(k, std::move(v));
  }
  for (auto& [k, v] : found) out.push_back(std::move(v));
  return out;
}

std::string runCommand(const std::string& cmd, int* status) {
  std::string outFile =
      fs::temp_directory_path().string() + "/gapps_verilog_cmd_" + std::to_string(getpid()) + ".out";
  *status = std::system(("(" + cmd + ") >" + outFile + " 2>&1").c_str());
  std::ifstream in(outFile);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(outFile);
  return ss.str();
}

struct SimOutcome {
  bool ran = false;   // the simulation ran to its end
  int checks = 0;     // vectors compared
  std::string log;    // iverilog and vvp output
};

// Writes a test bench driving the registered top and the core with `vectors`,
// comparing with the evaluator's results (`corrupt`: flip one expected bit of
// vector `corrupt`, to prove that a mismatch is caught), and runs it.
SimOutcome simulate(const Program& p, const EmitResult& r, const std::vector<std::vector<i128>>& vectors,
                    const std::string& dir, int corrupt = -1) {
  SimOutcome o;
  const std::string m = r.moduleName;
  VerilogNames names;
  {
    std::vector<Diagnostic> errs;
    SourceManager sm;
    names = assignVerilogNames(p, sm, &errs);
  }
  std::string tb = "module gapps_tb;\n  reg clk;\n  reg rst;\n  integer fails;\n";
  auto decl = [](int w, bool sgn) {
    return std::string(sgn ? "signed " : "") + (w > 1 || sgn ? fmt::format("[{}:0] ", w - 1) : "");
  };
  std::vector<int> inW;
  for (size_t i = 0; i < p.inputs().size(); ++i) {
    ValueType t = p.inputs()[i].type.valueType();
    bool isBool = p.inputs()[i].type.kind == VType::Bool;
    inW.push_back(t.width);
    tb += fmt::format("  reg {}{};\n", isBool ? "" : decl(t.width, t.isSigned), names.inputs[i]);
  }
  int total = 1;
  for (size_t f = 0; f < p.fields().size(); ++f) {
    int w = fieldPortWidth(p, f);
    total += w;
    tb += fmt::format("  wire [{}:0] q_{}, c_{};\n", w - 1, names.fields[f], names.fields[f]);
  }
  tb += "  wire q_error, c_error;\n";
  std::string conns, qconns, cconns;
  for (const std::string& in : names.inputs) conns += fmt::format(".{}({}), ", in, in);
  std::string qcat = "{", ccat = "{";
  for (const std::string& f : names.fields) {
    qconns += fmt::format(".{}(q_{}), ", f, f);
    cconns += fmt::format(".{}(c_{}), ", f, f);
    qcat += "q_" + f + ", ";
    ccat += "c_" + f + ", ";
  }
  qcat += "q_error}";
  ccat += "c_error}";
  tb += fmt::format("  {} dut(.clk(clk), .rst(rst), {}{}.error(q_error));\n", m, conns, qconns);
  tb += fmt::format("  {}_core core({}{}.error(c_error));\n", m, conns, cconns);
  tb += "  initial begin\n    fails = 0; clk = 0; rst = 1;\n";
  for (size_t i = 0; i < names.inputs.size(); ++i) tb += fmt::format("    {} = {};\n", names.inputs[i], bitsOf(0, inW[i]));
  // Reset: the defaults and error = 0.
  std::string dflt;
  for (size_t f = 0; f < p.fields().size(); ++f) {
    const FieldDecl& fd = p.fields()[f];
    dflt += bitsOf(fd.type.kind == VType::Str ? 0 : fd.dflt, fieldPortWidth(p, f)).substr(std::to_string(fieldPortWidth(p, f)).size() + 2);
  }
  tb += fmt::format("    #1 clk = 1; #1 clk = 0;\n    if ({} !== {}'b{}0) begin fails = fails + 1; "
                    "$display(\"FAIL reset: %b\", {}); end\n    rst = 0;\n",
                    qcat, total, dflt, qcat);
  Evaluator ev(p);
  std::string prevExpect;
  for (size_t k = 0; k < vectors.size(); ++k) {
    EvalResult er = ev.run(vectors[k]);
    std::string expect;
    for (size_t f = 0; f < p.fields().size(); ++f) {
      int w = fieldPortWidth(p, f);
      expect += bitsOf(er.fields[f], w).substr(std::to_string(w).size() + 2);
    }
    expect += er.error ? "1" : "0";
    if (static_cast<int>(k) == corrupt) expect[0] = expect[0] == '0' ? '1' : '0';
    for (size_t i = 0; i < names.inputs.size(); ++i)
      tb += fmt::format("    {} = {};\n", names.inputs[i], bitsOf(vectors[k][i], inW[i]));
    tb += fmt::format("    #1 if ({} !== {}'b{}) begin fails = fails + 1; $display(\"FAIL core vector {}: %b\", {}); end\n",
                      ccat, total, expect, k, ccat);
    // Until the edge the registers hold the previous result: one clock of latency.
    if (!prevExpect.empty())
      tb += fmt::format("    if ({} !== {}'b{}) begin fails = fails + 1; $display(\"FAIL latency {}\"); end\n", qcat,
                        total, prevExpect, k);
    tb += fmt::format("    clk = 1; #1 clk = 0;\n    if ({} !== {}'b{}) begin fails = fails + 1; "
                      "$display(\"FAIL registered vector {}: %b\", {}); end\n",
                      qcat, total, expect, k, qcat);
    prevExpect = expect;
  }
  tb += fmt::format("    if (fails == 0) $display(\"PASS {}\"); else $display(\"FAILED %0d\", fails);\n    $finish;\n",
                    vectors.size());
  tb += "  end\nendmodule\n";
  fs::create_directories(dir);
  std::ofstream(dir + "/dut.v") << r.verilog;
  std::ofstream(dir + "/tb.v") << tb;
  int st = 0;
  o.log = runCommand(fmt::format("iverilog -g2005 -s gapps_tb -o {0}/sim.vvp {0}/tb.v {0}/dut.v && vvp -n {0}/sim.vvp", dir), &st);
  std::smatch mt;
  if (st == 0 && std::regex_search(o.log, mt, std::regex("PASS (\\d+)"))) {
    o.ran = true;
    o.checks = std::stoi(mt[1].str());
  } else if (o.log.find("FAILED") != std::string::npos) {
    o.ran = true;
  }
  return o;
}

bool haveIcarus() {
  int st = 0;
  runCommand("command -v iverilog && command -v vvp", &st);
  return st == 0;
}

std::string scratchDir(const std::string& name) {
  return (fs::temp_directory_path() / fmt::format("gapps_verilog_test_{}", getpid()) / name).string();
}

// Emits `c` with both selectors and checks each against the evaluator.
void coSimulate(const Compilation& c, const std::string& label, size_t count = 150) {
  ASSERT_TRUE(c.ok()) << label << ":\n" << c.diags.render();
  auto vectors = vectorsFor(*c.program, count, 12345);
  for (SelectorKind sel : {SelectorKind::Linear, SelectorKind::Log}) {
    EmitResult r = emit(c, sel);
    ASSERT_TRUE(r.ok()) << label << ":\n" << errorsOf(c, r);
    std::string dir = scratchDir(label + "." + selectorName(sel));
    SimOutcome o = simulate(*c.program, r, vectors, dir);
    const int expected = static_cast<int>(vectors.size());
    EXPECT_TRUE(o.ran && o.checks == expected)
        << label << " --selector " << selectorName(sel) << " (files in " << dir << "):\n"
        << o.log.substr(0, 3000);
    if (o.ran && o.checks == expected) fs::remove_all(dir);
  }
}

class VerilogSim : public ::testing::Test {
protected:
  void SetUp() override {
    ASSERT_TRUE(haveIcarus()) << "iverilog/vvp not found: run scripts/install-deps.sh";
  }
};

TEST_F(VerilogSim, HarnessCatchesAMismatch) {
  auto c = compileText("robot.gapps", kSmall, {});
  ASSERT_TRUE(c->ok());
  auto vectors = vectorsFor(*c->program, 20, 1);
  EmitResult r = emit(*c);
  std::string dir = scratchDir("harness");
  SimOutcome good = simulate(*c->program, r, vectors, dir);
  EXPECT_TRUE(good.ran && good.checks == static_cast<int>(vectors.size())) << good.log;
  SimOutcome bad = simulate(*c->program, r, vectors, dir, 7);
  EXPECT_TRUE(bad.ran) << bad.log;
  EXPECT_EQ(bad.checks, 0);
  EXPECT_NE(bad.log.find("FAIL core vector 7"), std::string::npos) << bad.log;
  EXPECT_NE(bad.log.find("FAIL registered vector 7"), std::string::npos) << bad.log;
  fs::remove_all(dir);
}

// Both shapes of `log`, 3 pairs (the chain) and 4 (the tree), against the evaluator.
TEST_F(VerilogSim, LogSelectorOnBothSidesOfThreePairs) {
  for (int n : {3, 4}) {
    auto c = compileText("sel.gapps", selectorProgram(n), {});
    coSimulate(*c, fmt::format("sel{}", n), 120);
  }
}

TEST_F(VerilogSim, Examples) {
  for (const auto& entry : fs::directory_iterator(std::string(GAPPS_SOURCE_DIR) + "/rules")) {
    if (entry.path().extension() != ".gapps") continue;
    auto c = compileFile(entry.path().string(), {});
    if (c->ok() && c->program->hasState()) continue;  // not lowered to Verilog until the state-register backend
    coSimulate(*c, entry.path().stem().string());
  }
}

// Every operation's corner cases, one field per expression so that each vector
// checks all of them at once.
TEST_F(VerilogSim, ExactArithmetic) {
  const char* text = R"(
(module ops)
(declare-inputs (a (int 8)) (b (uint 8)) (c (int 64)) (d (uint 64)) (e (int 32)) (g (uint 1)) (h (int 1))
                (p bool) (q bool))
(declare-action-vector
  (lt1 bool) (le1 bool) (eq1 bool) (lt2 bool) (eq2 bool) (lt3 bool) (le4 bool)
  (add (int 16)) (sub (int 16)) (mul (int 32)) (mul2 (int 16)) (neg (int 16)) (abs1 (uint 8)) (abs2 (uint 64))
  (mn (int 16)) (mx (int 16)) (shl1 (int 16)) (shr1 (int 8)) (shr2 (int 8)) (shr3 (uint 8)) (shr4 (int 64))
  (band (int 16)) (bor (int 16)) (bxor (int 16)) (bnot1 (uint 8)) (bnot2 (int 8)) (bnot3 (uint 64))
  (wrap1 (int 4)) (wrap2 (uint 3)) (wrap3 (uint 1)) (wide (int 64)) (uwide (uint 64)) (mux1 (int 16))
  (bx bool) (s string :default "none"))
(top-goal (and
  (do lt1 (< a b)) (do le1 (<= b a)) (do eq1 (= a b)) (do lt2 (< d c)) (do eq2 (= c d)) (do lt3 (< g h))
  (do le4 (>= (- b a) (abs a)))
  (do add (+ a b)) (do sub (- b a)) (do mul (* a e)) (do mul2 (* a b)) (do neg (- a)) (do abs1 (abs a))
  (do abs2 (abs c))
  (do mn (min a b)) (do mx (max a (- b 200))) (do shl1 (shl a 5)) (do shr1 (shr a 3)) (do shr2 (shr a 10))
  (do shr3 (shr b 2)) (do shr4 (shr c 63))
  (do band (bitand a b)) (do bor (bitor a e)) (do bxor (bitxor b g)) (do bnot1 (bitnot b)) (do bnot2 (bitnot a))
  (do bnot3 (bitnot d))
  (do wrap1 (+ a 7)) (do wrap2 (- a 100)) (do wrap3 (+ h h))
  (do wide (+ (shr c 1) e)) (do uwide (bitxor d (shr d 3))) (do mux1 (if p a b))
  (do bx (xor p (not q)))
  (do s (if p "yes" (if q "no" "maybe")))))
)";
  auto c = compileText("ops.gapps", text, {});
  coSimulate(*c, "ops", 300);
}

// String fields and strings compared in conditions; the no-pair case (error).
TEST_F(VerilogSim, StringsAndError) {
  const char* text = R"(
(module strs)
(declare-inputs (p bool) (q bool) (x (uint 3)))
(declare-action-vector (s string :default "idle") (t string) (n (uint 3) :default 5) (k bool :default true))
(top-goal (prio
  (if (= (if p "a" "b") (if q "a" "c")) (and (do s (if q "go" "stop")) (do n 1)))
  (if (< x 3) (and (do t "low") (do s "stop") (do k false)))
  (if (and p (/= (if q "a" "b") "b")) (do n x))
  (if (and (not p) (= x 6)) (do t (if q "low" "high")))))
)";
  auto c = compileText("strs.gapps", text, {});
  coSimulate(*c, "strs", 200);
}

// Merge functions and mergeability tests decided at run time.
TEST_F(VerilogSim, Merging) {
  const char* text = R"(
(module merging)
(declare-inputs (x (int 8)) (y (int 8)) (p bool))
(declare-action-vector (v (int 8)) (w (int 8)) (z (uint 4)))
(defmergeability v (v1 v2) (< (- v1 v2) 10))
(defmerge v (v1 v2) (max v1 v2))
(top-goal (and (or (do v x) (if p (do w y))) (or (do v y) (do w (- x)) (do z (+ x y)))))
)";
  auto c = compileText("merging.gapps", text, {});
  coSimulate(*c, "merging", 200);
}

TEST_F(VerilogSim, RandomPrograms) {
  int simulated = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    gen::Options o;
    o.seed = seed;
    o.size = 3 + static_cast<int>(seed % 3);
    std::string name = fmt::format("random{}", seed);
    auto c = compileText(name + ".gapps", gen::generate(o), {});
    if (!c->ok()) continue;  // a generated program may fail the reducer's limits; not this test's business
    coSimulate(*c, name, 100);
    ++simulated;
  }
  EXPECT_GE(simulated, 8) << "the generator's programs should compile";
}

}  // namespace
