// The generated first-true-pair selector of the core (LANGUAGE.md, "The
// circuit"): `linear`, a priority chain of 2:1 muxes, or `log`, a tree of
// first-valid nodes of depth ceil(log2(N + 1)). The same structures as
// hdl/gapps_sel_*.v, generated with one named wire per node (selector.cpp says
// how the tree differs from hdl/).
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
};

class SelectorWriter {
public:
  explicit SelectorWriter(SelectorSpec spec) : spec_(std::move(spec)) {}
  // The selector's wires, ending in <prefix>any (some pair is true) and
  // <prefix>out (the chosen data). Cost: O(N) wires, N*W + N - 1 cells.
  std::string text() const;

private:
  std::string treeNode(size_t a, size_t b, size_t n, const std::string& vec) const;
  std::string nodeV(size_t a, size_t b) const;
  std::string nodeD(size_t a, size_t b, size_t n) const;
  std::string sel(const std::string& rest) const { return spec_.prefix + rest; }
  std::string partText(bool chain, const std::string& vec) const;

  SelectorSpec spec_;
  std::string lastData_;  // partText: the data of the leaf in the defaults' place
};

}  // namespace gapps::vlog
