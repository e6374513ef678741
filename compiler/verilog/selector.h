// The generated first-true-pair selector of the core (LANGUAGE.md, "The
// circuit"): `linear`, a priority chain of 2:1 muxes, or `log`, a tree of
// first-valid nodes of depth ceil(log2(N + 1)), or, where the pairs' estimated
// arrival times (verilog/arrival.h) say it is shallower, a tree shaped by them.
// The same structures as hdl/gapps_sel_*.v, generated with one named wire per
// node (selector.cpp says how the trees differ from hdl/).
#pragma once

#include <string>
#include <vector>

#include "verilog/verilog.h"

namespace gapps::vlog {

struct SelectorSpec {
  SelectorKind kind = SelectorKind::Log;
  int width = 0;                   // W: the bits of a pair's data (all fields)
  std::string dflt;                // the defaults as a W-bit expression
  std::vector<std::string> conds;  // pair k's condition wire, in priority order
  std::vector<std::string> data;   // pair k's data (its field wires concatenated)
  std::string prefix;              // of the selector's own wires (VerilogNames::sel)
  // The output matters only where some pair is true (a part of a product: the
  // product applies only where every part does): the last pair takes the
  // defaults' place, one mux fewer, and a level fewer where N is a power of two.
  bool dontCareDefault = false;
  // The estimated arrival, in gate levels, of pair k's condition and of its
  // data (ArrivalModel); empty: not known, every pair alike. `log` shapes its
  // tree by them where that is estimated to be shallower than the balanced tree.
  std::vector<int> condArrival, dataArrival;
};

// The estimated arrival of a selector's <prefix>any and <prefix>out, in the
// levels of condArrival/dataArrival, for the shape SelectorWriter emits for a
// spec of this kind, dontCareDefault and arrivals (N = cond.size()). What a
// product's parts give the selector above them. O(N log N).
struct SelectorTiming {
  int any = 0, out = 0;
};
SelectorTiming selectorTiming(SelectorKind kind, bool dontCareDefault, const std::vector<int>& cond,
                              const std::vector<int>& data);

// The shape of a selector: the chain, or a tree of first-valid nodes over
// leaves 0..L-1, the last leaf the one that is always valid (the defaults, or a
// part's last pair). A node covers the leaves a..b; l and r are its children
// (-1 at a leaf). Children come before their parents, the root last.
struct SelectorShape {
  struct Node {
    size_t a = 0, b = 0;
    int l = -1, r = -1;
  };
  bool chain = true;
  bool byArrival = false;  // the tree shaped by the arrivals, not the balanced one
  std::vector<Node> nodes;
  SelectorTiming estimate, balanced;  // this shape's, and the balanced shape's (or the chain's)
};
// The shape SelectorWriter emits for N pairs: `linear` the chain; `log` the
// chain for N <= 3, else the balanced tree, unless cond and data (N arrivals
// each, or both empty) give a tree by arrival a smaller estimate (selector.cpp).
// `part`: a product part's selector (dontCareDefault, N >= 1).
SelectorShape selectorShape(SelectorKind kind, bool part, size_t n, const std::vector<int>& cond,
                            const std::vector<int>& data);

// The tree by arrival over leaves of arrivals t (L >= 1): the greedy
// alphabetic minimax merge (selector.cpp). Its root is last. O(L log L).
std::vector<SelectorShape::Node> arrivalTree(const std::vector<int>& t);

class SelectorWriter {
public:
  explicit SelectorWriter(SelectorSpec spec);
  // The selector's wires, ending in <prefix>any (some pair is true) and
  // <prefix>out (the chosen data). Cost: O(N) wires, N*W + N - 1 cells.
  std::string text() const;

private:
  std::string treeText(const std::string& vec) const;
  std::string nodeV(size_t a, size_t b) const;
  std::string nodeD(size_t a, size_t b) const;
  std::string sel(const std::string& rest) const { return spec_.prefix + rest; }
  std::string partText(const std::string& vec) const;
  std::string shapeComment() const;

  SelectorSpec spec_;
  SelectorShape shape_;
  size_t end_ = 0;  // the always-valid leaf: N (the defaults), or N - 1 in a part
};

}  // namespace gapps::vlog
