// The generated selector: see selector.h. Three differences from hdl/: `log`
// with at most 3 pairs is the chain, the generated tree takes the defaults as
// its last leaf, splitting each node at the largest power of two below its leaf
// count from the right (hdl/gapps_sel_log.v is the balanced tree over the pairs,
// then a mux with the defaults): one level shallower where N + 1 is a power of
// two, and no more iCE40 LUTs than the chain at any N measured; and where the
// pairs' estimated arrival times (SelectorSpec::condArrival/dataArrival, from
// verilog/arrival.h) differ, the tree may be shaped by them.
//
// The shape by arrival. A selector is a priority tree: its leaves stay in
// order, but any binary tree over them computes the same first true pair (the
// first-valid operator is associative). What differs is how many mux levels a
// leaf's data crosses, and a pair whose data is a deep expression (or a
// product, whose data comes out of its parts' selectors) arrives late: the
// balanced tree gives every leaf about log2 N levels, where the late leaves
// could have fewer and the early ones more. The tree by arrival is the greedy
// alphabetic minimax merge: with t(leaf) = max(its condition's, its data's
// arrival), repeatedly join the adjacent pair of subtrees whose max(t) is
// smallest (the rightmost on a tie) into one node of t = max + 1. For this
// cost the greedy finds the optimum on every case the unit test tries against
// an exhaustive search; the emitted tree is then timed exactly as it is wired
// (a node's data waits for its left child's valid, the select of its mux) and
// used only where that estimate of max(any, out) is smaller than the balanced
// tree's (and, for N <= 3, than the chain's too), so a program whose pairs
// arrive alike keeps the balanced tree, and no selector is estimated deeper
// than before. Either way the tree has N muxes and N - 1 ORs: the shape costs
// no cells. Cost: O(N log N) to shape.
//
// Where it applies: the selectors of a factored program, every block of its
// tree (module_writer.cpp gives their specs arrivals); a flat program's
// selector gets none and keeps the balanced tree. Measured (yosys 0.23,
// `synth -flatten` cells / `ltp -noff` depth; synth_ice40 SB_LUT4 / LUT depth):
// diff_drive's factored core went from 1405 / 63 (550 / 18) to 1389 / 61
// (538 / 17), its flat core being 1465 / 62 (579 / 17); of the programs of
// `gapps-gen --kind factor --size 4 --seed 1..40`, the 9 with a shaped
// selector got 1 to 8 cells smaller, 8 of them 1 to 3 levels shallower and one
// as deep as before. Shaping flat selectors as well was measured and not kept:
// it made command_follower 315 / 25 -> 292 / 23 and diff_drive's flat core
// 1410 / 60, but hammer_saw 378 -> 380 cells and 167 / 9 -> 183 / 10 on iCE40
// (its pairs arrive nearly alike: the estimate's one level was not there, and
// the irregular tree packed worse), and it would leave diff_drive's factored
// core a level deeper than its flat one: a product's late data crosses two
// selectors, its part's and its parent's, at least 3 muxes where a flat
// program's late pair can have 2.
#include "verilog/selector.h"

#include <fmt/format.h>

#include <algorithm>
#include <queue>
#include <tuple>

namespace gapps::vlog {

namespace {

// `wire <decl><name> = sel ? a : b;`, the operands on lines of their own when the
// line would be long (the concatenated field wires of a pair).
std::string muxWire(const std::string& decl, const std::string& name, const std::string& sel,
                    const std::string& a, const std::string& b) {
  std::string one = fmt::format("    wire {}{} = {} ? {} : {};\n", decl, name, sel, a, b);
  if (one.size() <= 101) return one;
  return fmt::format("    wire {}{} = {}\n        ? {}\n        : {};\n", decl, name, sel, a, b);
}

int ceilLog2(size_t m) {
  int k = 0;
  while ((static_cast<size_t>(1) << k) < m) ++k;
  return k;
}

using Node = SelectorShape::Node;
constexpr int kNone = -1;  // no valid: the always-valid leaf (arrivals are >= 0)

// The balanced tree over leaves a..b: a node gives its right subtree the largest
// power of two below its leaf count; children first, in the order the text
// emits them (left subtree, right subtree, node). Returns the node's index.
int balancedTree(size_t a, size_t b, std::vector<Node>& out) {
  Node n{a, b, -1, -1};
  if (a < b) {
    const size_t m = b - a + 1;
    size_t right = 1;
    while (right * 2 < m) right *= 2;  // the largest power of two below m
    n.l = balancedTree(a, b - right, out);
    n.r = balancedTree(b - right + 1, b, out);
  }
  out.push_back(n);
  return static_cast<int>(out.size() - 1);
}

}  // namespace

// The greedy alphabetic minimax merge over leaves with arrivals t (see the top
// of the file): a linked list of the current subtrees and a heap of adjacent
// pairs, stale entries skipped. O(L log L).
std::vector<Node> arrivalTree(const std::vector<int>& t) {
  const size_t L = t.size();
  std::vector<Node> nodes;
  std::vector<int> at, prev, next;
  std::vector<char> alive;
  for (size_t i = 0; i < L; ++i) {
    nodes.push_back({i, i, -1, -1});
    at.push_back(t[i]);
    prev.push_back(static_cast<int>(i) - 1);
    next.push_back(i + 1 < L ? static_cast<int>(i) + 1 : -1);
    alive.push_back(1);
  }
  // (key, -first leaf, left, right): the smallest key first, then the rightmost.
  using Entry = std::tuple<int, long long, int, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  auto push = [&](int l, int r) {
    if (l >= 0 && r >= 0) heap.emplace(std::max(at[l], at[r]), -static_cast<long long>(nodes[l].a), l, r);
  };
  for (size_t i = 0; i + 1 < L; ++i) push(static_cast<int>(i), static_cast<int>(i) + 1);
  while (!heap.empty()) {
    auto [key, negA, l, r] = heap.top();
    heap.pop();
    if (!alive[l] || !alive[r] || next[l] != r) continue;
    const int z = static_cast<int>(nodes.size());
    nodes.push_back({nodes[l].a, nodes[r].b, l, r});
    at.push_back(key + 1);
    alive[l] = alive[r] = 0;
    alive.push_back(1);
    prev.push_back(prev[l]);
    next.push_back(next[r]);
    if (prev[l] >= 0) next[prev[l]] = z;
    if (next[r] >= 0) prev[next[r]] = z;
    push(prev[z], z);
    push(z, next[z]);
  }
  return nodes;
}

namespace {

// The arrivals of a tree as the text wires it: leaf k < end has valid cond[k]
// and data data[k]; the end leaf is always valid, its data endData. A node's
// data is its mux, whose select is its left child's valid; its valid is the OR
// of its children's (none where its right child is the end alone). A part's
// any ORs its last pair's condition after the tree.
SelectorTiming treeTiming(const std::vector<Node>& nodes, bool part, const std::vector<int>& cond,
                          const std::vector<int>& data) {
  const size_t n = cond.size(), end = part ? n - 1 : n;
  const int endData = part ? data[n - 1] : 0;
  std::vector<int> v(nodes.size()), d(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) {
    const Node& x = nodes[i];
    if (x.l < 0) {
      v[i] = x.a == end ? kNone : cond[x.a];
      d[i] = x.a == end ? endData : data[x.a];
      continue;
    }
    d[i] = std::max({v[x.l], d[x.l], d[x.r]}) + 1;
    v[i] = v[x.r] == kNone ? v[x.l] : std::max(v[x.l], v[x.r]) + 1;
  }
  SelectorTiming s;
  s.out = d.back();
  s.any = part ? std::max(v.back(), cond[n - 1]) + 1 : v.back();
  return s;
}

// The chain's: sel_chain_k = cond_k ? data_k : sel_chain_(k+1), the last one
// against the defaults (or, in a part, the last pair's data itself); any is
// one reduction OR of the conditions, ceil(log2 N) levels.
SelectorTiming chainTiming(bool part, const std::vector<int>& cond, const std::vector<int>& data) {
  const size_t n = cond.size();
  SelectorTiming s;
  if (n == 0) return s;
  int c = part ? data[n - 1] : std::max(cond[n - 1], data[n - 1]) + 1;
  for (size_t k = n - 1; k-- > 0;) c = std::max({cond[k], data[k], c}) + 1;
  s.out = c;
  s.any = *std::max_element(cond.begin(), cond.end()) + ceilLog2(n);
  return s;
}

int worst(const SelectorTiming& s) { return std::max(s.any, s.out); }

}  // namespace

SelectorShape selectorShape(SelectorKind kind, bool part, size_t n, const std::vector<int>& cond,
                            const std::vector<int>& data) {
  SelectorShape s;
  // `log` with N <= 3 pairs is the chain (text() says why).
  s.chain = kind == SelectorKind::Linear || n <= 3;
  const size_t leaves = part ? n : n + 1;
  if (!s.chain) balancedTree(0, leaves - 1, s.nodes);
  const bool known = n > 0 && cond.size() == n && data.size() == n;
  if (!known) return s;
  s.balanced = s.estimate = s.chain ? chainTiming(part, cond, data) : treeTiming(s.nodes, part, cond, data);
  if (kind != SelectorKind::Log || leaves < 3) return s;  // two leaves: one node, the chain
  std::vector<int> t;
  for (size_t k = 0; k < leaves; ++k)
    t.push_back(k == n ? 0 : part && k + 1 == n ? data[k] : std::max(cond[k], data[k]));
  std::vector<Node> shaped = arrivalTree(t);
  SelectorTiming e = treeTiming(shaped, part, cond, data);
  // The chain of N <= 3 pairs gives up a level to the balanced tree on purpose
  // (fewer iCE40 LUTs): a tree by arrival replaces it only where it also beats
  // the balanced tree, that is where the arrivals, not N, make the difference.
  int reference = worst(s.balanced);
  if (s.chain) {
    std::vector<Node> b;
    balancedTree(0, leaves - 1, b);
    reference = std::min(reference, worst(treeTiming(b, part, cond, data)));
  }
  if (worst(e) >= reference) return s;
  s.chain = false;
  s.byArrival = true;
  s.nodes = std::move(shaped);
  s.estimate = e;
  return s;
}

SelectorTiming selectorTiming(SelectorKind kind, bool dontCareDefault, const std::vector<int>& cond,
                              const std::vector<int>& data) {
  return selectorShape(kind, dontCareDefault && !cond.empty(), cond.size(), cond, data).estimate;
}

SelectorWriter::SelectorWriter(SelectorSpec spec) : spec_(std::move(spec)) {
  const size_t n = spec_.conds.size();
  const bool part = spec_.dontCareDefault && n >= 1;
  shape_ = selectorShape(spec_.kind, part, n, spec_.condArrival, spec_.dataArrival);
  end_ = part ? n - 1 : n;
}


std::string SelectorWriter::text() const {
  const size_t n = spec_.conds.size();
  const int w = spec_.width;
  std::string s;
  const std::string& dflt = spec_.dflt;
  std::string vec = fmt::format("[{}:0] ", w - 1);
  const long long cells = static_cast<long long>(n) * w + (n ? static_cast<long long>(n) - 1 : 0);  // both shapes
  // `log` with N <= 3 pairs emits the chain: there the chain is within the bound
  // (N <= ceil(log2(2N)) levels) with as many generic cells; at N <= 2 the tree
  // below is the chain, and at N = 3 the tree's one select OR costs an iCE40 LUT
  // (3 pairs of 16 bits, synth_ice40 of yosys 0.23: 34 SB_LUT4 against 33), for
  // a level (2 against 3). From 4 pairs on the tree is shallower and takes no
  // more LUTs than the chain (bench/results/selector.md). Cost: none in cells.
  // (selectorShape decides it, and a tree by arrival where that is shallower.)
  const bool chain = shape_.chain;
  if (spec_.dontCareDefault && n >= 1) return partText(vec);
  if (chain) {
    if (spec_.kind == SelectorKind::Linear)
      s += "    // ---- selector `linear`, generated: a priority chain of 2:1 muxes from the last pair\n";
    else
      s += fmt::format(
          "    // ---- selector `log`, generated for N = {} <= 3 pairs as the chain (as shallow as the\n"
          "    // tree there, N <= ceil(log2(2N)), in fewer iCE40 LUTs): 2:1 muxes from the last pair\n",
          n);
    s += fmt::format(
        "    // to the first, sel_chain_i = cond_i ? data_i : sel_chain_(i+1), the last falling\n"
        "    // back on the defaults. Data is the concatenation of a pair's field wires ({} bits).\n"
        "    // Depth: N = {} mux levels (never rebalanced by synthesis); size: N muxes of W bits\n"
        "    // plus an OR tree of N-1 gates for sel_any, N*W + N - 1 = {} cells.\n",
        w, n, cells);
    s += fmt::format("    localparam {}{} = {};\n", vec, sel("dflt"), dflt);
    if (n == 0) {
      s += fmt::format("    wire {} = 1'b0;  // no pairs: error always\n", sel("any"));
      s += fmt::format("    wire {}{} = {};\n", vec, sel("out"), sel("dflt"));
      return s;
    }
    for (size_t i = n; i-- > 0;)
      s += muxWire(vec, sel(fmt::format("chain_{}", i)), spec_.conds[i], spec_.data[i],
                   i + 1 == n ? sel("dflt") : sel(fmt::format("chain_{}", i + 1)));
    s += fmt::format("    wire {} = |{{", sel("any"));
    for (size_t i = 0; i < n; ++i) s += (i == 0 ? "" : i % 4 == 0 ? ",\n        " : ", ") + spec_.conds[i];
    s += "};\n";
    s += fmt::format("    wire {}{} = {};\n", vec, sel("out"), sel("chain_0"));
    return s;
  }
  // log: a tree of first-valid nodes (v, d) = (v1 | v2, v1 ? d1 : d2) over N + 1
  // leaves, the pairs and then the defaults as a leaf that is always valid
  // (v = 1, d = sel_dflt). A node over m leaves gives the largest power of two
  // below m to its right subtree and the rest, m - 2^floor(log2(m-1)), to its
  // left, so the subtrees are complete from the right and the defaults sit at
  // the bottom of the right spine. The operator is associative, so the tree
  // equals the priority chain. A node whose range holds the defaults is always
  // valid: its v is the constant 1 (no gate) and its mux is the last one, so
  // the defaults need no extra level (a tree over the pairs alone and then a
  // mux with the defaults is one level deeper where N + 1 is a power of two, and
  // its first-valid ORs pack into fewer iCE40 LUTs this way: 90 SB_LUT4 against
  // 99 at N = 7, 49 against 50 at N = 4; bench/results/selector.md).
  // Depth: ceil(log2(N + 1)) <= ceil(log2(2N)) levels of 2:1 muxes for the data
  // and of ORs for sel_any.
  // Size: N muxes of W bits and N - 1 ORs, N*W + N - 1 cells, as the chain.
  // The tree by arrival (selectorShape) is wired the same way, node by node.
  if (shape_.byArrival) {
    s += fmt::format(
        "    // ---- selector `log`, generated: a tree of first-valid nodes over the N = {} pairs and\n"
        "    // the defaults, (v, d) = (v1 | v2, v1 ? d1 : d2), the left (earlier) pair winning; the\n"
        "    // operator is associative, so the tree equals the priority chain. sel_<a>_<b>_v/_d\n"
        "    // covers pairs a..b, sel_<a>_dflt_d pairs a.. and the defaults (always valid: no v).\n",
        n);
    s += shapeComment();
    s += fmt::format("    // Size: N muxes of W = {} bits and N - 1 ORs, N*W + N - 1 = {} cells, as the chain.\n", w,
                     cells);
  } else {
    const int depth = ceilLog2(n + 1), bound = ceilLog2(2 * n);
    s += fmt::format(
        "    // ---- selector `log`, generated: a tree of first-valid nodes over the N = {} pairs and\n"
        "    // the defaults, (v, d) = (v1 | v2, v1 ? d1 : d2), the left (earlier) pair winning; the\n"
        "    // operator is associative, so the tree equals the priority chain. sel_<a>_<b>_v/_d\n"
        "    // covers pairs a..b, sel_<a>_dflt_d pairs a.. and the defaults (always valid: no v).\n"
        "    // Each node gives its right subtree the largest power of two below its leaf count.\n"
        "    // Depth: ceil(log2(N + 1)) = {} mux levels (bound ceil(log2(2N)) = {}); size: N muxes\n"
        "    // of W = {} bits and N - 1 ORs, N*W + N - 1 = {} cells, as many as the chain.\n",
        n, depth, bound, w, cells);
  }
  s += fmt::format("    localparam {}{} = {};\n", vec, sel("dflt"), dflt);
  s += treeText(vec);
  s += fmt::format("    wire {} = {};\n", sel("any"), nodeV(0, n - 1));
  s += fmt::format("    wire {}{} = {};\n", vec, sel("out"), sel("0_dflt_d"));
  return s;
}

// The comment of a tree by arrival: how it was shaped and the estimates.
std::string SelectorWriter::shapeComment() const {
  return fmt::format(
      "    // Shaped by arrival (selector.cpp): the greedy alphabetic minimax merge of the leaves by\n"
      "    // their estimated arrival (verilog/arrival.h), late leaves nearer the root; estimated\n"
      "    // arrival of out / any: {} / {} levels, against {} / {} for the {}.\n",
      shape_.estimate.out, shape_.estimate.any, shape_.balanced.out, shape_.balanced.any,
      spec_.kind == SelectorKind::Log && spec_.conds.size() <= 3 ? "chain" : "balanced tree");
}

// A part's selector (spec_.dontCareDefault): as text() with the last pair in
// the defaults' place, its condition never tested; sel_any the OR of all the
// conditions. Chain: N - 1 muxes; tree: over N leaves, ceil(log2 N) levels
// (or shaped by arrival).
std::string SelectorWriter::partText(const std::string& vec) const {
  const size_t n = spec_.conds.size();
  const bool chain = shape_.chain;
  std::string s;
  s += fmt::format(
      "    // ---- a product part's selector, {}: its output matters only where one of its {} pairs\n"
      "    // is true, so the last pair stands where the defaults would (never tested).\n",
      chain              ? "a priority chain"
      : shape_.byArrival ? "a tree of first-valid nodes shaped by arrival (over the pairs only)"
                         : "a tree of first-valid nodes (as the program's, over the pairs only)",
      n);
  if (shape_.byArrival) s += shapeComment();
  if (chain) {
    for (size_t i = n; i-- > 0;) {
      if (i + 1 == n) {
        s += fmt::format("    wire {}{} = {};\n", vec, sel(fmt::format("chain_{}", i)), spec_.data[i]);
        continue;
      }
      s += muxWire(vec, sel(fmt::format("chain_{}", i)), spec_.conds[i], spec_.data[i],
                   sel(fmt::format("chain_{}", i + 1)));
    }
    s += fmt::format("    wire {}{} = {};\n", vec, sel("out"), sel("chain_0"));
  } else {
    // The tree over leaves 0..n-1 with leaf n-1 as the always-valid end.
    s += treeText(vec);
    s += fmt::format("    wire {}{} = {};\n", vec, sel("out"), nodeD(0, end_));
    // The tree's spine ORs the pairs before the last: one OR more for it.
    s += fmt::format("    wire {} = {} | {};\n", sel("any"), nodeV(0, end_ - 1), spec_.conds[n - 1]);
    return s;
  }
  s += fmt::format("    wire {} = |{{", sel("any"));
  for (size_t i = 0; i < n; ++i) s += (i == 0 ? "" : i % 4 == 0 ? ",\n        " : ", ") + spec_.conds[i];
  s += "};\n";
  return s;
}

// The wires of the tree, node by node in shape_'s order (children first). The
// caller names the root with nodeV/nodeD. A node holding the end leaf has no
// select of its own to make (it is valid), but the OR of its pairs,
// sel_<a>_<end-1>_v, builds sel_any along the spine in the tree's own shape,
// where one OR of the spine's subtrees written left to right would be a chain
// abc does not rebalance. O(N).
std::string SelectorWriter::treeText(const std::string& vec) const {
  std::string s;
  for (const SelectorShape::Node& x : shape_.nodes) {
    if (x.l < 0) continue;
    const size_t a = x.a, b = x.b, lb = shape_.nodes[x.l].b, ra = shape_.nodes[x.r].a;
    const std::string lv = nodeV(a, lb);
    const size_t hi = std::min(b, end_ - 1);  // the last pair covered
    if (ra <= hi) s += fmt::format("    wire {}{}_{}_v = {} | {};\n", spec_.prefix, a, hi, lv, nodeV(ra, hi));
    s += muxWire(vec, nodeD(a, b), lv, nodeD(a, lb), nodeD(ra, b));
  }
  return s;
}
std::string SelectorWriter::nodeV(size_t a, size_t b) const {
  return a == b ? spec_.conds[a] : fmt::format("{}{}_{}_v", spec_.prefix, a, b);
}
std::string SelectorWriter::nodeD(size_t a, size_t b) const {
  if (a == b) return a == end_ ? (end_ == spec_.conds.size() ? sel("dflt") : spec_.data[end_]) : spec_.data[a];
  return b == end_ ? fmt::format("{}{}_dflt_d", spec_.prefix, a) : fmt::format("{}{}_{}_d", spec_.prefix, a, b);
}

}  // namespace gapps::vlog
