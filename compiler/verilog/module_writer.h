// The Verilog text of a reduced program: the file header, the combinational
// core (ports, expression wires, a wire per pair and field, the selector, the
// outputs) and the registered top. Expression texts come from ExprLowering,
// the selector from SelectorWriter, every name from VerilogNames.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "support/source.h"
#include "verilog/arrival.h"
#include "verilog/lowering.h"
#include "verilog/verilog.h"

namespace gapps::vlog {

// Per pair, the fields its block's selector carries (a wire p<k>_<goal>_<field>
// exists for them): every field in a flat program and at the top of the tree;
// in a product's part, the fields some pair of that part may set.
std::vector<std::vector<char>> carriedFields(const Program& p);

class ModuleWriter {
public:
  ModuleWriter(const Program& p, const SourceManager& sm, const EmitOptions& o, const VerilogNames& names,
               ExprLowering& low)
      : p_(p), dag_(p.dag), sm_(sm), opts_(o), names_(names), low_(low), carried_(carriedFields(p)) {}

  std::string coreModule(EmitResult* r);
  std::string topModule();
  std::string header() const;

private:
  const std::vector<FieldDecl>& fields() const { return p_.fields(); }
  bool isStrField(size_t f) const { return fields()[f].type.kind == VType::Str; }
  std::string portList(bool top, bool registered);
  std::string stringTablesComment() const;
  std::string defaultLit(size_t f) const;
  int dataWidth() const;
  std::string condWire(size_t k) const;
  std::string actionWire(size_t k, size_t f) const;
  std::string pairData(size_t k) const;
  std::string selector() const;
  // A factored program (Program::factored): a selector per block of the tree,
  // the parts of a product side by side, their chosen actions merged per field
  // (product.cpp of the reduction says when that is exact). Ends in the same
  // <sel>any and <sel>out as selector().
  std::string treeSelectors();
  // The wires of block b under `prefix`: the selectors of the products in it
  // (their parts first), then its own, ending in <prefix>any and <prefix>out,
  // whose data is the fields of `out` in order and then a set bit for each
  // field of `need`. exactW[f] > 0: field f is carried at that width as its
  // exact value (for a merger unit above), not stored modulo the field.
  std::string blockSelector(const Block& b, const std::string& prefix, const std::vector<size_t>& out,
                            const std::vector<size_t>& need, const std::vector<int>& exactW);

  const Program& p_;
  const ExprDag& dag_;
  const SourceManager& sm_;
  const EmitOptions& opts_;
  const VerilogNames& names_;
  ExprLowering& low_;
  std::vector<std::vector<char>> carried_;  // carriedFields(p_)
  // The estimated arrivals that shape a factored program's log selectors
  // (treeSelectors makes it; a flat program's selector keeps the balanced tree:
  // selector.cpp, "The shape by arrival", says why).
  std::optional<ArrivalModel> arrivals_;
};

}  // namespace gapps::vlog
