// Rex lowering: ground Rex terms to nodes of the expression DAG.
//
// Resolves defrex calls at compile time (the first head, in source order, that
// unifies with the call), type-checks every operator (bool and int do not mix,
// but for the literals 0 and 1 where a bool is expected; strings compare only
// with = and /=), and builds the exact-width nodes (expr.h). Results are cached
// per term, by pointer and then by value, so a subexpression is lowered once.
//
// Two modes (LANGUAGE.md, "State"): the goals' (every expression of the
// pairs), where an action field's name is an error, and, after
// beginNextState(), the defnexts', where it reads the field as stored this
// step (an Op::Field leaf; a string field only compared with = or /= to a
// string, lowered to a test of its table index). The caches are cleared
// between the two: a defrex body reads a field in one and not the other.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include <absl/container/flat_hash_map.h>
#include <absl/container/flat_hash_set.h>

#include "ir/expr.h"
#include "ir/module.h"
#include "ir/names.h"
#include "ir/ops.h"

namespace gapps {

class RexLowering {
public:
  RexLowering(const Module& mod, ExprDag& dag, TermArena& terms, DiagEngine& diags);

  // Lowers a ground term; kNoNode after an error (already reported).
  NodeId lower(const Term* t);
  // Lowers where a bool is expected: the literals 0 and 1 are accepted as false/true.
  NodeId lowerBool(const Term* t);
  // A symbol term standing for node n, for a merger unit's body over nodes
  // that are not terms (Op::Chosen leaves and the fold's accumulator). Its
  // name cannot be written in a source (it has a space). O(1).
  const Term* symbolFor(NodeId n);
  // Some call lowered so far was expanded by the head d (for the warning of
  // a head no call reaches: wherever Rex is lowered, goals, merges or any
  // other form, it counts). O(1).
  bool used(const RexDef& d) const { return used_.count(&d) > 0; }
  // From here on, lowerings are of defnext bodies: fields are readable,
  // string fields through `tables` (Program::stringTables, built by then).
  void beginNextState(const std::vector<std::vector<std::string>>* tables);

private:
  NodeId lowerUncached(const Term* t);
  NodeId call(const Term* t);
  // A field's name read as a value: its Op::Field leaf in a defnext, else the
  // error that fields are outputs.
  NodeId fieldRead(const Term* t, size_t f);
  // (= F "s") or (/= F "s") of a string field F in a defnext, as a test of
  // F's table index; nullopt if neither operand names a string field.
  std::optional<NodeId> stringFieldCompare(const Term* t, Op op);
  int stringFieldOf(const Term* t) const;
  // The width k of a (uint N) input or state named by the operand of a bitnot, else 0.
  int uintWidthOf(const Term* t) const;
  NodeId make(const Term* at, Op op, std::vector<NodeId> args, int k = 0);
  std::string typeName(NodeId n) const;
  bool expectKind(const Term* at, NodeId n, VType kind, const char* what, const std::string* op = nullptr);

  const Module& mod_;
  ExprDag& dag_;
  TermArena& terms_;
  DiagEngine& diags_;
  std::vector<NodeId> inputNodes_;
  std::vector<NodeId> stateNodes_;
  bool nextMode_ = false;
  const std::vector<std::vector<std::string>>* tables_ = nullptr;
  absl::flat_hash_map<const std::string*, NodeId> bound_;  // symbolFor's names
  absl::flat_hash_map<const Term*, NodeId> byPtr_;
  absl::flat_hash_map<const Term*, NodeId, TermHash, TermEq> byValue_;
  // The defrex expansions in progress, outermost first. Their notes are made
  // only for a message: formatting every call's text as it was expanded would
  // cost O(size of the call) per expansion.
  struct Call {
    const Term* call;
    const RexDef* def;
  };
  std::vector<Call> calls_;
  absl::flat_hash_set<const RexDef*> used_;
  std::vector<std::pair<Loc, std::string>> chainNotes(size_t last = SIZE_MAX) const;
  // The built-in operators (ir/ops.h), by their interned names (the head symbol's address).
  absl::flat_hash_map<const std::string*, const RexOpInfo*> ops_;
  // The defrex names, for the lookup of a name that is not a value (ir/names.h).
  std::set<std::string> functions_;
  RexNameScope names_;
  const std::string* trueName_ = nullptr;
  const std::string* falseName_ = nullptr;
  int nesting_ = 0;  // lower() calls in progress
  bool nestingReported_ = false;
};

constexpr int kMaxRexDepth = 256;
// Rex operators nested in one expression after defrex expansion (each call
// adds its body's depth): past this, an error instead of a C++ stack overflow.
// It also bounds the depth of the DAG every later phase walks.
constexpr int kMaxRexNesting = 10000;

}  // namespace gapps
