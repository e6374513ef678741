// The reference evaluator: the reduced program run on one input vector.
//
// This is the meaning every circuit is checked against (co-simulation links it):
// the output is the action of the first pair whose condition is true, ⊥ fields
// and the no-pair case taking the field defaults, values stored modulo 2^width
// into their field's type; `error` is true when no condition is true.
//
// A program with state (LANGUAGE.md, "State") is run a step at a time: the
// vector a run takes is the inputs followed by the states' current values
// (the leaves of the DAG, Program::inputNames()), and the result holds, after
// the action, each state's next value, next(I, S, A) with A the action as
// stored, wrapped into the state's type. step() runs a stream of steps.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ir/program.h"

namespace gapps {

struct EvalResult {
  std::vector<i128> fields;  // int: the stored value; bool: 0/1; string: index in the field's table
  // The chosen pair of the flat program (for a factored one, its index in
  // the flat list `gapps reduce --flat` prints), -1 if none; -2 if a
  // factored program's flat index does not fit 63 bits (then `chosen` says).
  int64_t pair = -1;
  // The chosen pairs of the program's tree (Program::pairs indices): the one
  // chosen pair of a flat program, or one per part along a product; empty if none.
  std::vector<uint32_t> chosen;
  bool error = false;
  // A program with state: each state's value in the next step (its defnext,
  // stored into its type); empty for a program without state.
  std::vector<i128> next;
};

class Evaluator {
public:
  explicit Evaluator(const Program& p);
  // inputs[i]: the value of input i (bools 0/1), within its declared type,
  // then for a program with state the states' current values, in
  // declaration order. Computes only what the result needs: the conditions
  // of pairs 0..k, k the first true one, and pair k's action (see Step), then
  // the states' next values.
  EvalResult run(const std::vector<i128>& inputs);
  // The same into r, reusing r's storage: no allocation once r.fields has the
  // field count (the co-simulation loop calls this once per vector).
  void run(const std::vector<i128>& inputs, EvalResult& r);
  // The same result, with every node the pairs need computed: after it,
  // value() holds for each of them (diagnostics: the action of every pair).
  EvalResult runAll(const std::vector<i128>& inputs);
  // The value of a node after the last run (for diagnostics and `check`): any
  // node the pairs need after runAll(); after run(), the nodes it computed
  // (the others keep older values). 0 for a node no pair needs.
  i128 value(NodeId n) const { return vals_[slotOf_[static_cast<size_t>(n)]]; }
  // A field value as text: decimal, true/false, or a quoted string.
  std::string format(size_t field, i128 v) const;
  // A state's value as text: decimal or true/false.
  std::string formatState(size_t s, i128 v) const;
  // The states at reset: each its :init.
  std::vector<i128> initialState() const;
  // One step of a stream: the inputs (without the states) and `state`, the
  // states' current values, which become their next ones. O(run()).
  void step(const std::vector<i128>& inputs, std::vector<i128>& state, EvalResult& r);

  // The evaluator's value of one node, by the same compiled step and the same
  // code as run(): for the test that checks it against ExprDag::apply.
  static i128 applyStep(Op op, const std::vector<i128>& operands, i128 k, const ValueType& type);

private:
  // One node the pairs need, other than a constant (constants are stored once,
  // by the constructor), compiled to what run() needs: the operation, the
  // value slot it writes and its operands' slots. Slots number the needed
  // nodes densely (0 is a constant 0), so the values a vector touches are
  // contiguous, not spread over the whole DAG. The common operations are
  // computed inline in one switch (exec) with exactly ExprDag::apply's
  // expressions; the rest (Kind::Apply: BitNot, whose value depends on its
  // k, and shifts of an amount outside [0, 127]) call ExprDag::apply. A step
  // is one switch case over dense slots, where an apply call per node builds
  // an operand vector and dispatches again (the measured speed-ups are in
  // bench/results/history.md and cosim.md).
  // Memory: 20 bytes a step, 4 bytes per DAG node (slotOf_), 16 per slot.
  enum class Kind : uint8_t {
    Input, Add, Sub, Neg, Mul, Abs, Min, Max, Shl, Shr, BitAnd, BitOr, BitXor,
    Eq, Ne, Lt, Le, And2, Or2, AndN, OrN, Not, Xor, Mux, Apply,
  };
  struct Step {
    Kind kind;
    uint32_t dst;
    // Operand slots; Input: a is the input's index; Shl/Shr: b is the shift;
    // AndN/OrN: a, b are the first operand in argSlots_ and the count;
    // Apply: a indexes slow_.
    uint32_t a, b, c;
  };
  // What ExprDag::apply needs of a node computed through it.
  struct Slow {
    Op op;
    uint32_t first, count;  // operand slots: argSlots_[first .. first + count)
    i128 k;
    ValueType type;
  };
  // What a field's value becomes when an action stores it.
  struct FieldOut {
    VType kind;
    int width;
    bool isSigned;
    i128 dflt;                  // Str: 0, the default's index
    std::vector<int> strIndex;  // Str: the index in the field's table of each DAG string id (-1: none)
  };

  // Compiles a node with operand slots `args` into a Step writing `dst`.
  static Step compile(Op op, i128 k, const ValueType& type, const std::vector<uint32_t>& args, uint32_t dst,
                      std::vector<uint32_t>& argSlots, std::vector<Slow>& slow);
  // Runs steps [s, e) over the slot values V.
  static void exec(const Step* s, const Step* e, i128* V, const i128* inputs, const uint32_t* argSlots,
                   const Slow* slow, std::vector<i128>& scratch);
  void execAll(const std::vector<i128>& inputs, const std::vector<Step>& steps) {
    exec(steps.data(), steps.data() + steps.size(), vals_.data(), inputs.data(), argSlots_.data(), slow_.data(),
         operands_);
  }
  // The result once the conditions of pairs 0..k are computed (and the
  // action of pair `chosen`, if not -1).
  void store(int chosen, EvalResult& r) const;
  // The action of run(): the chosen pair and the fields as stored.
  void runAction(const std::vector<i128>& inputs, EvalResult& r);
  // r.next from the action in r: the Op::Field leaves take r.fields, then
  // the cones of Program::next are computed whole (a cone may share nodes
  // with conditions the lazy choice skipped). O(those cones).
  void runNext(const std::vector<i128>& inputs, EvalResult& r);
  // A field's value v as an action stores it: wrapped into its type, or a
  // string's index in the field's table.
  i128 stored(size_t f, i128 v) const;
  // A factored program (Program::factored): every needed node computed, then
  // the first true item of `b`, a product's parts chosen each on its own.
  // Appends the chosen pairs to r.chosen, returns false if none; *flat is the
  // chosen combination's index in b's flat list.
  bool chooseBlock(const Block& b, EvalResult& r, uint64_t* flat, bool* overflow, const std::vector<i128>& inputs);
  // all: every needed node (runAll); else only the cones of the conditions
  // tested and the chosen actions.
  void runTree(const std::vector<i128>& inputs, EvalResult& r, bool all);
  // The cones of a factored program: per pair its condition's and its
  // action's steps, per product its condition's, each complete (in all_'s
  // order), run on demand; a step already computed for this vector (its slot
  // stamped with epoch_) is skipped. O(the nodes the result needs) a vector,
  // as the pair-by-pair segments are for a flat program. Memory: one index per
  // cone step; past kLazyLimit x all_ steps (cones sharing most nodes) they are
  // dropped and all_ is computed instead.
  void buildCones(const std::vector<uint32_t>& stepOf);
  // Merger units (Product::Merge): per product the range of its pairs, and
  // per merge the steps of its merged value's cone, run once its leaves hold
  // the parts' chosen values (mergedValue).
  void buildMerges(const std::vector<uint32_t>& stepOf);
  i128 mergedValue(const Item& it, size_t f, const EvalResult& r, bool* set, const std::vector<i128>& inputs);
  const Item* chosenItem(const Block& b, const EvalResult& r) const;
  struct MergeSteps {
    uint32_t begin = 0, end = 0;  // into mergeSteps_
  };
  bool hasMerges_ = false;
  std::vector<std::pair<uint32_t, uint32_t>> productPairs_;
  std::vector<std::vector<MergeSteps>> productMerges_;  // per product, per merge
  std::vector<Step> mergeSteps_;
  void runCone(std::pair<uint32_t, uint32_t> c, const std::vector<i128>& inputs);
  bool coned_ = false;
  uint32_t epoch_ = 0;
  std::vector<uint32_t> computed_;  // per slot: the epoch it was computed in
  std::vector<uint32_t> coneSteps_;  // indices into all_
  std::vector<std::pair<uint32_t, uint32_t>> condCone_, actCone_, productCone_;  // ranges of coneSteps_
  std::vector<std::vector<uint64_t>> partFlat_;  // per product, per part: its flat pairs (saturating)

  const Program& p_;
  std::vector<uint32_t> productSlot_;  // per product: its condition's slot
  std::vector<uint32_t> slotOf_;  // per DAG node: its slot (0 for a node no pair needs)
  std::vector<i128> vals_;        // per slot: the value
  std::vector<Step> all_;         // every needed node, in topological order
  // Pair by pair: run() computes the steps of condition 0, tests it, then
  // those of condition 1 not already computed, ... and at the first true one,
  // k, the steps of pair k's action not in conditions 0..k. Nodes not needed
  // for the result are skipped: O(the conditions up to the first true one and
  // its action) rather than O(every needed node), as the first true pair comes
  // early on most vectors and most actions are never computed. The condition steps are
  // those of all_ once over; the action steps of different pairs may repeat
  // shared nodes, so when they would exceed kLazyLimit x all_ (a program whose
  // pairs share one large action), run() computes all_ instead (lazy_ false).
  static constexpr size_t kLazyLimit = 4;
  bool lazy_ = true;
  std::vector<Step> lazySteps_;
  std::vector<uint32_t> condEnd_;  // pair k's condition steps: lazySteps_[condEnd_[k-1] .. condEnd_[k])
  std::vector<uint32_t> actBegin_, actEnd_;  // pair k's action steps
  std::vector<uint32_t> condSlot_;           // pair k's condition value
  std::vector<uint32_t> actSlot_;            // pair k, field f: [k * fields + f], the action's slot, ~0u for ⊥
  std::vector<FieldOut> fieldOut_;
  // The next-state cones (runNext): their steps, the slots of the Op::Field
  // leaves with their fields, and of each state's next value.
  std::vector<Step> nextSteps_;
  std::vector<std::pair<uint32_t, uint32_t>> fieldLeaves_;  // (slot, field)
  std::vector<uint32_t> nextSlot_;
  size_t leaves_ = 0;  // inputs and states: the size of a run's vector
  std::vector<uint32_t> argSlots_;
  std::vector<Slow> slow_;
  std::vector<i128> operands_;  // scratch for ExprDag::apply
};

// Parses an input value given on the command line or in a CSV cell: a decimal
// or #x/#b integer for int inputs, true/false (or 1/0) for bools. Returns an
// error message, empty on success; checks the declared range.
std::string parseInputValue(const InputDecl& in, const std::string& text, i128* out);
// The same for a state's value (`gapps eval NAME=VALUE` of a state).
std::string parseStateValue(const StateDecl& s, const std::string& text, i128* out);

}  // namespace gapps
