// Expression lowering for the Verilog backend: which DAG nodes need a wire
// (demand analysis), the text of each wire's expression at exact widths, the
// operand texts the pair wires use, and the sink of bits no output reads.
// verilog.cpp's header comment gives the rules; module_writer.cpp uses this.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ir/program.h"
#include "verilog/verilog_names.h"

namespace gapps::vlog {

class ExprLowering {
public:
  // Runs the demand analysis: one backward sweep over the DAG. O(nodes + pairs x fields).
  ExprLowering(const Program& p, const VerilogNames& names);

  // The core's expression wires, one per needed node, ids ascending.
  std::string expressionWires();
  // A bool, or a string in the program-wide ids, used whole.
  std::string ref(NodeId x);
  // The wire of a node, as an assignment's target (a merger unit's Op::Chosen leaf).
  std::string wireOf(NodeId x) const { return wireName(x); }
  // A string node as field f's table index.
  std::string fieldRef(NodeId x, size_t f);
  // Bits hi..lo (hi >= lo >= 0) of x's value in infinite two's complement.
  std::string bits(NodeId x, int hi, int lo);
  // The sink wire of every bit nothing reads; call after every other text is made.
  std::string unusedSink();

  // Strings compared inside conditions use the program-wide ids (so the core's
  // comment lists them).
  bool usedGlobalIds() const { return usedGlobalIds_; }
  // An invariant the backend relies on failed ("" when none did).
  void fail(std::string why) { internal_ = std::move(why); }
  const std::string& internalError() const { return internal_; }

private:
  const std::vector<FieldDecl>& fields() const { return p_.fields(); }
  bool isStrField(size_t f) const { return fields()[f].type.kind == VType::Str; }
  void demand();
  std::string wireName(NodeId x) const;
  void mark(NodeId x, int hi, int lo);
  int wireWidth(NodeId x) const;
  std::string compare(Op op, NodeId a, NodeId b);
  std::string tree(const std::vector<NodeId>& args, size_t lo, size_t hi, const char* sym, bool top);
  std::string expr(NodeId x);
  std::string describe(NodeId x) const;

  const Program& p_;
  const ExprDag& dag_;
  const VerilogNames& names_;
  std::vector<char> wire_;              // node has wire t<N> (strings: program-wide ids)
  std::vector<std::vector<char>> enc_;  // per node: fields needing t<N>_<field>
  std::vector<uint64_t> used_;          // per wire: the bits something reads
  int globalWidth_ = 1;
  bool usedGlobalIds_ = false;
  std::string internal_;
};

}  // namespace gapps::vlog
