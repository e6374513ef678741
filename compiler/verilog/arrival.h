// Estimated arrival times of a program's signals, in gate levels, for the shape
// of the log selector (selector.h): when a pair's condition and data are ready,
// and a product's valid and merged data, which come out of its parts' selectors.
// An estimate, not a timing analysis: arrival.cpp gives the model and its bias.
#pragma once

#include <unordered_map>
#include <vector>

#include "ir/program.h"
#include "verilog/selector.h"
#include "verilog/verilog.h"

namespace gapps::vlog {

class ArrivalModel {
public:
  // Levels of every DAG node, in one pass over the DAG. O(nodes + operands).
  ArrivalModel(const Program& p, SelectorKind kind);

  // The level of node x; kNoNode (a field left ⊥, the default constant) is 0.
  int node(NodeId x) const { return x == kNoNode ? 0 : level_[static_cast<size_t>(x)]; }
  // spec.condArrival/dataArrival for the items of block b of a factored program,
  // in order (a product: its valid and its merged data). A product's parts are
  // timed once each (memoized), so a tree is timed in O(pairs log pairs) over
  // all its blocks.
  void annotate(const Block& b, SelectorSpec& spec) const;

private:
  struct ItemTime {
    int cond = 0, data = 0;
  };
  ItemTime pair(size_t k) const;
  ItemTime product(size_t q) const;
  SelectorTiming part(const Block& b) const;

  const Program& p_;
  SelectorKind kind_;
  std::vector<int> level_;
  mutable std::unordered_map<const Block*, SelectorTiming> parts_;
};

}  // namespace gapps::vlog
