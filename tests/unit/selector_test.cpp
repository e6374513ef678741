// Unit tests of the generated selector's shape (verilog/selector.h) and of the
// arrival estimates that shape it (verilog/arrival.h):
//   - the tree by arrival is an alphabetic tree over the leaves in order, and
//     its greedy merge is optimal for its cost (against an exhaustive search);
//   - the emitted text, run by a small interpreter of its wires, takes the first
//     true pair (a part: the last pair where no earlier one holds) for every
//     condition vector, whatever the shape: chain, balanced tree or by arrival;
//   - the shape by arrival is used only where it is estimated shallower, so
//     pairs that arrive alike keep the balanced tree;
//   - the depth model's table, and the policy: a factored program's selectors
//     are shaped, a flat program's are not.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include "test_util.h"
#include "verilog/arrival.h"
#include "verilog/selector.h"
#include "verilog/verilog.h"

namespace gapps {
namespace {

using vlog::SelectorShape;
using vlog::SelectorSpec;
using vlog::SelectorWriter;

// The cost the greedy minimises: a leaf's arrival, a node's max + 1.
int treeCost(const std::vector<SelectorShape::Node>& nodes, const std::vector<int>& t) {
  std::vector<int> c(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i)
    c[i] = nodes[i].l < 0 ? t[nodes[i].a] : std::max(c[nodes[i].l], c[nodes[i].r]) + 1;
  return c.back();
}

// The best cost over every alphabetic tree of leaves a..b (exhaustive, memoized).
int bestCost(const std::vector<int>& t) {
  const size_t n = t.size();
  std::vector<std::vector<int>> best(n, std::vector<int>(n, 0));
  for (size_t i = 0; i < n; ++i) best[i][i] = t[i];
  for (size_t len = 2; len <= n; ++len)
    for (size_t a = 0; a + len <= n; ++a) {
      const size_t b = a + len - 1;
      int m = INT32_MAX;
      for (size_t k = a; k < b; ++k) m = std::min(m, std::max(best[a][k], best[k + 1][b]) + 1);
      best[a][b] = m;
    }
  return best[0][n - 1];
}

// Arrivals of one of four kinds: all alike, one late leaf, random small, random wide.
std::vector<int> randomArrivals(size_t n, std::mt19937_64& rng) {
  std::vector<int> t(n, 5);
  switch (rng() % 4) {
    case 0: break;
    case 1: t[rng() % n] = 5 + static_cast<int>(rng() % 40); break;
    case 2:
      for (int& x : t) x = static_cast<int>(rng() % 4);
      break;
    default:
      for (int& x : t) x = static_cast<int>(rng() % 60);
  }
  return t;
}

TEST(SelectorShape, TheTreeByArrivalIsAnOptimalAlphabeticTree) {
  std::mt19937_64 rng(14);
  for (int it = 0; it < 3000; ++it) {
    const size_t n = 1 + rng() % 12;
    std::vector<int> t = randomArrivals(n, rng);
    std::vector<SelectorShape::Node> nodes = vlog::arrivalTree(t);
    ASSERT_EQ(nodes.size(), 2 * n - 1);
    // Leaves in order, each node the concatenation of its children, the root last.
    for (size_t i = 0; i < nodes.size(); ++i) {
      const auto& x = nodes[i];
      if (i < n) {
        ASSERT_EQ(x.l, -1);
        ASSERT_EQ(x.a, i);
        ASSERT_EQ(x.b, i);
        continue;
      }
      ASSERT_TRUE(x.l >= 0 && static_cast<size_t>(x.l) < i && x.r >= 0 && static_cast<size_t>(x.r) < i);
      ASSERT_EQ(x.a, nodes[x.l].a);
      ASSERT_EQ(nodes[x.l].b + 1, nodes[x.r].a);
      ASSERT_EQ(x.b, nodes[x.r].b);
    }
    ASSERT_EQ(nodes.back().a, 0u);
    ASSERT_EQ(nodes.back().b, n - 1);
    ASSERT_EQ(treeCost(nodes, t), bestCost(t)) << "n = " << n;
  }
}

// ---- the emitted text, interpreted -----------------------------------------------

// Runs the wires of a selector's text: `localparam/wire [..] NAME = EXPR;` with
// EXPR one of `A`, `A ? B : C`, `A | B`, `|{A, B, ..}`, parsed once. Values: a
// pair's data is its index, the defaults -1, a condition 0 or 1.
class Interp {
public:
  explicit Interp(const std::string& text) {
    std::string code;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      if (line.find("//") == std::string::npos) code += line + " ";
    static const std::regex stmt(R"(^\s*(?:wire|localparam)\s*(?:\[\d+:0\]\s*)?(\w+)\s*=\s*(.*?)\s*$)");
    static const std::regex mux(R"(^(\w+)\s*\?\s*(\w+)\s*:\s*(\w+)$)");
    static const std::regex orTwo(R"(^(\w+)\s*\|\s*(\w+)$)");
    static const std::regex orAll(R"(^\|\{(.*)\}$)");
    std::istringstream st(code);
    for (std::string s; std::getline(st, s, ';');) {
      if (s.find_first_not_of(' ') == std::string::npos) continue;
      std::smatch m, e;
      if (!std::regex_match(s, m, stmt)) {
        ADD_FAILURE() << "not a wire: " << s;
        return;
      }
      Wire w{m[1], Copy, {}};
      const std::string x = m[2];
      if (std::regex_match(x, e, mux)) {
        w = {m[1], Mux, {e[1], e[2], e[3]}};
      } else if (std::regex_match(x, e, orTwo)) {
        w = {m[1], Or, {e[1], e[2]}};
      } else if (std::regex_match(x, e, orAll)) {
        std::string list = e[1];
        std::replace(list.begin(), list.end(), ',', ' ');
        std::istringstream ls(list);
        w.op = Or;
        for (std::string a; ls >> a;) w.args.push_back(a);
      } else {
        w.args = {x};
      }
      wires_.push_back(w);
    }
  }
  // The value of every wire, given the leaves' values.
  std::map<std::string, long> run(std::map<std::string, long> env) const {
    auto at = [&](const std::string& name) {
      auto it = env.find(name);
      EXPECT_NE(it, env.end()) << "undefined: " << name;
      return it == env.end() ? 0L : it->second;
    };
    for (const Wire& w : wires_) {
      long v = 0;
      if (w.op == Mux) v = at(w.args[0]) ? at(w.args[1]) : at(w.args[2]);
      else if (w.op == Or)
        for (const std::string& a : w.args) v |= at(a);
      else v = at(w.args[0]);
      env[w.name] = v;
    }
    return env;
  }

private:
  enum Op { Copy, Mux, Or };
  struct Wire {
    std::string name;
    Op op;
    std::vector<std::string> args;
  };
  std::vector<Wire> wires_;
};

SelectorSpec specOf(SelectorKind kind, size_t n, bool part, const std::vector<int>& ca,
                    const std::vector<int>& da) {
  SelectorSpec s;
  s.kind = kind;
  s.width = 8;
  s.dflt = "D";
  s.prefix = "sel_";
  s.dontCareDefault = part;
  for (size_t k = 0; k < n; ++k) {
    s.conds.push_back(fmt::format("c{}", k));
    s.data.push_back(fmt::format("d{}", k));
  }
  s.condArrival = ca;
  s.dataArrival = da;
  return s;
}

TEST(SelectorShape, EveryShapeTakesTheFirstTruePair) {
  std::mt19937_64 rng(2024);
  int shaped = 0, balanced = 0;
  for (int it = 0; it < 400; ++it) {
    const size_t n = 1 + rng() % 9;
    const bool part = rng() % 2;
    const auto kind = rng() % 5 == 0 ? SelectorKind::Linear : SelectorKind::Log;
    std::vector<int> ca = randomArrivals(n, rng), da = randomArrivals(n, rng);
    SelectorSpec spec = specOf(kind, n, part, ca, da);
    vlog::SelectorShape shape = vlog::selectorShape(kind, part, n, ca, da);
    shaped += shape.byArrival;
    balanced += !shape.chain && !shape.byArrival;
    const std::string text = SelectorWriter(spec).text();
    EXPECT_EQ(shape.byArrival, text.find("Shaped by arrival") != std::string::npos) << text;
    const Interp wires(text);
    for (uint32_t bits = 0; bits < (1u << n); ++bits) {
      std::map<std::string, long> env{{"D", -1}};
      long first = -1;
      for (size_t k = 0; k < n; ++k) {
        const long c = (bits >> k) & 1;
        env[fmt::format("c{}", k)] = c;
        env[fmt::format("d{}", k)] = static_cast<long>(k);
        if (c && first < 0) first = static_cast<long>(k);
      }
      std::map<std::string, long> v = wires.run(env);
      if (::testing::Test::HasFailure()) return;
      EXPECT_EQ(v["sel_any"], bits != 0 ? 1 : 0) << text;
      if (part) {
        // Read only where some pair holds: the first, or the last in the defaults' place.
        if (bits != 0) {
          EXPECT_EQ(v["sel_out"], first < static_cast<long>(n) - 1 ? first : static_cast<long>(n) - 1)
              << "bits " << bits << "\n" << text;
        }
      } else {
        EXPECT_EQ(v["sel_out"], first) << "bits " << bits << "\n" << text;
      }
      if (::testing::Test::HasFailure()) return;
    }
  }
  // The random arrivals reached every shape.
  EXPECT_GT(shaped, 20);
  EXPECT_GT(balanced, 20);
}

TEST(SelectorShape, ShapedOnlyWhereEstimatedShallower) {
  std::mt19937_64 rng(7);
  for (int it = 0; it < 2000; ++it) {
    const size_t n = 1 + rng() % 40;
    const bool part = rng() % 2;
    std::vector<int> ca = randomArrivals(n, rng), da = randomArrivals(n, rng);
    vlog::SelectorShape s = vlog::selectorShape(SelectorKind::Log, part, n, ca, da);
    const int est = std::max(s.estimate.any, s.estimate.out), was = std::max(s.balanced.any, s.balanced.out);
    EXPECT_LE(est, was);
    if (s.byArrival) {
      EXPECT_LT(est, was);
    }
    // From 4 pairs on the alternative is the balanced tree: shaped exactly where shallower.
    if (n >= 4) {
      EXPECT_EQ(s.byArrival, est < was);
    }
    // `linear` is the chain whatever the arrivals.
    EXPECT_TRUE(vlog::selectorShape(SelectorKind::Linear, part, n, ca, da).chain);
  }
  // Alike arrivals: the balanced tree (and the chain up to 3 pairs), as without them.
  for (size_t n = 1; n <= 64; ++n)
    for (bool part : {false, true}) {
      vlog::SelectorShape s = vlog::selectorShape(SelectorKind::Log, part, n, std::vector<int>(n, 9),
                                                  std::vector<int>(n, 9));
      EXPECT_FALSE(s.byArrival) << n;
      EXPECT_EQ(s.chain, n <= 3) << n;
    }
}

// Six pairs, the last one's data 40 levels late: the balanced tree over the 7
// leaves puts it 3 muxes from the output; by arrival, 2 (its mux with the
// defaults, then the root), the early pairs one level deeper instead.
TEST(SelectorShape, ALateLeafGetsAShallowerPlace) {
  std::vector<int> ca(6, 2), da(6, 0);
  da[5] = 40;
  vlog::SelectorShape s = vlog::selectorShape(SelectorKind::Log, false, 6, ca, da);
  EXPECT_TRUE(s.byArrival);
  EXPECT_EQ(s.balanced.out, 43);
  EXPECT_EQ(s.estimate.out, 42);
  std::string text = SelectorWriter(specOf(SelectorKind::Log, 6, false, ca, da)).text();
  EXPECT_NE(text.find("wire [7:0] sel_5_dflt_d = c5 ? d5 : sel_dflt;"), std::string::npos) << text;
  EXPECT_NE(text.find("wire [7:0] sel_0_dflt_d = sel_0_4_v ? sel_0_4_d : sel_5_dflt_d;"), std::string::npos)
      << text;
}

// ---- the depth model and where it applies ------------------------------------------

TEST(Arrival, TheModelsTable) {
  auto c = testing::compile(R"(
(declare-inputs (a (int 16)) (b (int 16)) (p bool) (q bool) (r bool))
(declare-action-vector (x int) (y int) (z bool) (w int))
(top-goal (and (do x (+ a b)) (and (do y (min a b)) (and (do z (and p q r (< (+ a b) 7))) (do w (shl (abs a) 2))))))
)",
                           [] {
                             CompileOptions o;
                             o.reduce.factor = false;
                             return o;
                           }());
  ASSERT_TRUE(c->ok()) << c->diags.render();
  const Program& p = *c->program;
  ASSERT_EQ(p.pairs.size(), 1u);
  vlog::ArrivalModel m(p, SelectorKind::Log);
  const Pair& pr = p.pairs[0];
  EXPECT_EQ(m.node(pr.action[0]), 7);       // + of 17 bits: lg 5, + 2
  EXPECT_EQ(m.node(pr.action[1]), 7);       // min of 16 bits: lg 4, + 3
  EXPECT_EQ(m.node(pr.action[2]), 7 + 7 + 2);  // < of (+ a b) and 7, 17 bits: lg 5 + 2, after the +; then and of 4
  EXPECT_EQ(m.node(pr.action[3]), 6);       // abs, [0, 32768] in 16 bits: lg 4, + 2; shl is wiring
  EXPECT_EQ(m.node(kNoNode), 0);
}

// The policy (selector.cpp, "The shape by arrival"): a factored program's
// selectors are shaped by arrival; a flat program's keep the balanced tree.
// diff_drive's product (the wheels' part ends in a deep pair) comes last in
// its top selector: by arrival it is 2 muxes from the output, not 3.
TEST(Arrival, AFactoredProgramsSelectorsAreShapedAFlatOnesAreNot) {
  const std::string path = std::string(GAPPS_SOURCE_DIR) + "/rules/diff_drive.gapps";
  for (bool factor : {true, false}) {
    CompileOptions o;
    o.reduce.factor = factor;
    auto c = compileFile(path, o);
    ASSERT_TRUE(c->ok()) << c->diags.render();
    ASSERT_EQ(c->program->factored(), factor);
    EmitOptions e;
    e.selector = SelectorKind::Log;
    e.toolVersion = "test";
    EmitResult r = emitVerilog(*c->program, c->sources, e);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.verilog.find("Shaped by arrival") != std::string::npos, factor) << r.verilog;
    if (factor) {
      EXPECT_NE(r.verilog.find("wire [34:0] sel_0_dflt_d = sel_0_4_v ? sel_0_4_d : sel_5_dflt_d;"), std::string::npos)
          << r.verilog;
    }
  }
}

}  // namespace
}  // namespace gapps
