// The generated selector: see selector.h. Two differences from hdl/: `log`
// with at most 3 pairs is the chain, and the generated tree takes the defaults as
// its last leaf, splitting each node at the largest power of two below its leaf
// count from the right (hdl/gapps_sel_log.v is the balanced tree over the pairs,
// then a mux with the defaults): one level shallower where N + 1 is a power of
// two, and no more iCE40 LUTs than the chain at any N measured.
#include "verilog/selector.h"

#include <fmt/format.h>

#include <algorithm>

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

}  // namespace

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
  const bool chain = spec_.kind == SelectorKind::Linear || n <= 3;
  if (spec_.dontCareDefault && n >= 1) return partText(chain, vec);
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
  auto ceilLog2 = [](size_t m) {
    int k = 0;
    while ((static_cast<size_t>(1) << k) < m) ++k;
    return k;
  };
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
  s += fmt::format("    localparam {}{} = {};\n", vec, sel("dflt"), dflt);
  s += treeNode(0, n, n, vec);  // here n >= 4: no pairs is the chain's case
  s += fmt::format("    wire {} = {};\n", sel("any"), nodeV(0, n - 1));
  s += fmt::format("    wire {}{} = {};\n", vec, sel("out"), sel("0_dflt_d"));
  return s;
}

// A part's selector (spec_.dontCareDefault): as text() with the last pair in
// the defaults' place, its condition never tested; sel_any the OR of all the
// conditions. Chain: N - 1 muxes; tree: over N leaves, ceil(log2 N) levels.
std::string SelectorWriter::partText(bool chain, const std::string& vec) const {
  const size_t n = spec_.conds.size();
  std::string s;
  s += fmt::format(
      "    // ---- a product part's selector, {}: its output matters only where one of its {} pairs\n"
      "    // is true, so the last pair stands where the defaults would (never tested).\n",
      chain ? "a priority chain" : "a tree of first-valid nodes (as the program's, over the pairs only)", n);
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
    // treeNode over leaves 0..n-1 with leaf n-1 as the always-valid end.
    SelectorSpec head = spec_;
    head.conds.pop_back();
    SelectorWriter w(head);
    w.lastData_ = spec_.data[n - 1];
    s += w.treeNode(0, n - 1, n - 1, vec);
    s += fmt::format("    wire {}{} = {};\n", vec, sel("out"), w.nodeD(0, n - 1, n - 1));
    // The tree's spine ORs the pairs before the last: one OR more for it.
    s += fmt::format("    wire {} = {} | {};\n", sel("any"), w.nodeV(0, n - 2), spec_.conds[n - 1]);
    return s;
  }
  s += fmt::format("    wire {} = |{{", sel("any"));
  for (size_t i = 0; i < n; ++i) s += (i == 0 ? "" : i % 4 == 0 ? ",\n        " : ", ") + spec_.conds[i];
  s += "};\n";
  return s;
}

// The wires of the log selector's subtree over leaves a..b (leaf n: the
// defaults), children first. The caller names the node with nodeV/nodeD. A
// node holding the defaults has no select of its own to make (it is valid),
// but the OR of its pairs, sel_<a>_<N-1>_v, builds sel_any along the spine in
// the tree's own shape: ceil(log2(N + 1)) levels, where one OR of the spine's
// subtrees written left to right is a chain abc does not rebalance. O(b - a).
std::string SelectorWriter::treeNode(size_t a, size_t b, size_t n, const std::string& vec) const {
  if (a == b) return "";
  const size_t m = b - a + 1;
  size_t right = 1;
  while (right * 2 < m) right *= 2;  // the largest power of two below m
  const size_t lb = b - right, ra = b - right + 1;
  std::string s = treeNode(a, lb, n, vec);
  s += treeNode(ra, b, n, vec);
  const std::string lv = nodeV(a, lb);
  const size_t hi = std::min(b, n - 1);  // the last pair covered
  if (ra <= hi) s += fmt::format("    wire {}{}_{}_v = {} | {};\n", spec_.prefix, a, hi, lv, nodeV(ra, hi));
  s += muxWire(vec, nodeD(a, b, n), lv, nodeD(a, lb, n), nodeD(ra, b, n));
  return s;
}
std::string SelectorWriter::nodeV(size_t a, size_t b) const {
  return a == b ? spec_.conds[a] : fmt::format("{}{}_{}_v", spec_.prefix, a, b);
}
std::string SelectorWriter::nodeD(size_t a, size_t b, size_t n) const {
  if (a == b) return a == n ? (lastData_.empty() ? sel("dflt") : lastData_) : spec_.data[a];
  return b == n ? fmt::format("{}{}_dflt_d", spec_.prefix, a) : fmt::format("{}{}_{}_d", spec_.prefix, a, b);
}

}  // namespace gapps::vlog
