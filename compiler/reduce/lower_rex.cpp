// Rex lowering: see lower_rex.h.
//
//   (f a1 .. an)   a defrex call: heads of f tried in source order; the first whose
//                  arguments unify with a1..an gives its body, instantiated with the
//                  bindings (Rex parameters bound to the argument expressions), and
//                  lowered in turn; expansion depth is limited to kMaxRexDepth
//   (+ a b c)      -> (+ (+ a b) c), and likewise for * min max bit ops
//   (> a b)        -> (< b a);  (>= a b) -> (<= b a);  (!= a b) -> (/= a b)
// The operators, their arities and how their operands are typed: ir/ops.h.
// Cost: O(size of the term) per distinct term, thanks to the caches.
#include "reduce/lower_rex.h"

#include <fmt/format.h>

#include <algorithm>

namespace gapps {

RexLowering::RexLowering(const Module& mod, ExprDag& dag, TermArena& terms, DiagEngine& diags)
    : mod_(mod), dag_(dag), terms_(terms), diags_(diags) {
  for (const InputDecl& in : mod_.inputs) inputNodes_.push_back(dag_.addInput(in.type.valueType()));
  for (const StateDecl& st : mod_.states) stateNodes_.push_back(dag_.addState(st.type.valueType()));
  for (const RexOpInfo& r : rexOps()) ops_.emplace(terms_.intern(r.name), &r);
  for (const auto& [name, defs] : mod_.rexdefs) functions_.insert(name);
  names_.functions = &functions_;
  trueName_ = terms_.intern("true");
  falseName_ = terms_.intern("false");
}

std::string RexLowering::typeName(NodeId n) const {
  const ValueType& t = dag_.node(n).type;
  switch (t.kind) {
    case VType::Bool: return "bool";
    case VType::Str: return "string";
    case VType::Int: return fmt::format("int in [{}, {}]", toString(t.lo), toString(t.hi));
  }
  return "?";
}

std::vector<std::pair<Loc, std::string>> RexLowering::chainNotes(size_t last) const {
  std::vector<std::pair<Loc, std::string>> notes;
  for (size_t i = calls_.size() - std::min(last, calls_.size()); i < calls_.size(); ++i)
    notes.push_back({calls_[i].call->loc, fmt::format("in the expansion of '{}' by the function '{}' defined here",
                                                      toString(calls_[i].call), calls_[i].def->headText)});
  return notes;
}

bool RexLowering::expectKind(const Term* at, NodeId n, VType kind, const char* what, const std::string* op) {
  if (n == kNoNode) return false;
  if (dag_.node(n).type.kind == kind) return true;
  const char* want = kind == VType::Bool ? "bool" : kind == VType::Int ? "an integer" : "a string";
  // `what` names the operator by a {} only now, for a message: formatting it for
  // every operand that type-checks would cost a format per operand lowered.
  std::string w = op ? fmt::format(fmt::runtime(what), *op) : std::string(what);
  diags_.error(at->loc, fmt::format("{} must be {}, but '{}' is {}", w, want, toString(at), typeName(n)),
               chainNotes());
  return false;
}

NodeId RexLowering::make(const Term* at, Op op, std::vector<NodeId> args, int k) {
  for (NodeId a : args)
    if (a == kNoNode) return kNoNode;
  std::string err;
  NodeId n = dag_.make(op, std::move(args), &err, k);
  if (n == kNoNode) diags_.error(at->loc, fmt::format("in '{}': {}", toString(at), err), chainNotes());
  return n;
}

NodeId RexLowering::lower(const Term* t) {
  auto p = byPtr_.find(t);
  if (p != byPtr_.end()) return p->second;
  NodeId n;
  auto v = byValue_.find(t);
  if (v != byValue_.end()) {
    n = v->second;
  } else {
    if (nesting_ >= kMaxRexNesting) {
      if (!nestingReported_)
        diags_.error(t->loc, fmt::format("a Rex expression nested deeper than {} levels (after defrex expansion)",
                                         kMaxRexNesting),
                     chainNotes(3));
      nestingReported_ = true;
      return kNoNode;
    }
    ++nesting_;
    n = lowerUncached(t);
    --nesting_;
    // Errors inside a defrex body depend on the call chain only for the notes; the
    // value is the same, so the result is cached either way.
    byValue_.emplace(t, n);
  }
  byPtr_.emplace(t, n);
  return n;
}

const Term* RexLowering::symbolFor(NodeId n) {
  const Term* t = terms_.sym(fmt::format("node {}", n), Loc{});
  bound_.emplace(t->name, n);
  return t;
}

NodeId RexLowering::lowerBool(const Term* t) {
  if (t->kind == TermKind::Int && (t->ival == 0 || t->ival == 1)) return dag_.constBool(t->ival == 1);
  NodeId n = lower(t);
  if (!expectKind(t, n, VType::Bool, "a condition")) return kNoNode;
  return n;
}

NodeId RexLowering::lowerUncached(const Term* t) {
  switch (t->kind) {
    case TermKind::Int: return dag_.constInt(t->ival);
    case TermKind::Str: return dag_.constStr(*t->name);
    case TermKind::Var:
      diags_.error(t->loc, fmt::format("compile-time variable '{}' is still unbound where its value is needed",
                                       t->name ? *t->name : "?"),
                   chainNotes());
      return kNoNode;
    case TermKind::Sym: {
      const std::string& n = *t->name;
      if (t->name == trueName_) return dag_.constBool(true);
      if (t->name == falseName_) return dag_.constBool(false);
      int i = mod_.inputIndex(n);
      if (i >= 0) return inputNodes_[static_cast<size_t>(i)];
      if (int s = mod_.stateIndex(n); s >= 0) return stateNodes_[static_cast<size_t>(s)];
      if (auto b = bound_.find(t->name); b != bound_.end()) return b->second;
      // A name a call passed into a defrex body: the front end's lookup and
      // wording (ir/names.h), here after expansion; a field only in a defnext's.
      RexNameLookup l = lookupRexName(mod_, n, names_);
      if (l.kind == RexNameKind::Constant) return lower(mod_.consts.at(n).value);
      if (l.kind == RexNameKind::Field && l.ok()) return fieldRead(t, static_cast<size_t>(mod_.fieldIndex(n)));
      // (Inputs, states and literals are lowered above, and no parameter is in scope after expansion.)
      std::vector<std::pair<Loc, std::string>> notes = chainNotes();
      notes.insert(notes.end(), l.notes.begin(), l.notes.end());
      diags_.error(t->loc, l.ok() ? fmt::format("'{}' is not a Rex value here", n) : l.error, notes);
      return kNoNode;
    }
    case TermKind::List: break;
  }
  const std::string& op = t->head();
  // By the address of the interned head symbol: O(1), where a chain of string
  // compares costs O(operators) per term.
  const RexOpInfo* info = nullptr;  // nullptr: a defrex call
  if (!t->kids.empty() && t->kids[0]->kind == TermKind::Sym)
    if (auto it = ops_.find(t->kids[0]->name); it != ops_.end()) info = it->second;
  if (!info) return call(t);
  const TermList& k = t->kids;
  size_t argc = k.size() - 1;
  auto ints = [&](size_t from) {
    std::vector<NodeId> v;
    v.reserve(k.size() - from);
    for (size_t i = from; i < k.size(); ++i) {
      NodeId n = lower(k[i]);
      v.push_back(expectKind(k[i], n, VType::Int, "an operand of '{}'", &op) ? n : kNoNode);
    }
    return v;
  };
  auto bools = [&](size_t from) {
    std::vector<NodeId> v;
    v.reserve(k.size() - from);
    for (size_t i = from; i < k.size(); ++i) {
      NodeId n = lowerBool(k[i]);
      v.push_back(n);
    }
    return v;
  };
  auto fold = [&](Op o, std::vector<NodeId> v) {
    NodeId acc = v[0];
    for (size_t i = 1; i < v.size(); ++i) acc = make(t, o, {acc, v[i]});
    return acc;
  };
  auto coerce = [&](NodeId& x, const Term* xt, NodeId other) {  // a bool against the literal 0 or 1
    if (dag_.node(other).type.kind == VType::Bool && xt->kind == TermKind::Int && (xt->ival == 0 || xt->ival == 1))
      x = dag_.constBool(xt->ival == 1);
  };
  switch (info->form) {
    case RexForm::IntFold: return fold(info->op, ints(1));  // one operand: itself
    case RexForm::Minus: {
      auto v = ints(1);
      return argc == 1 ? make(t, Op::Neg, v) : make(t, info->op, v);
    }
    case RexForm::IntOp: return make(t, info->op, ints(1));
    case RexForm::BitNot: {
      // LANGUAGE.md: the exact -a-1, except of an input declared (uint N), named
      // directly or through a Rex parameter (substituted by now, so the operand
      // term is the input's symbol), where it is 2^N-1-a: the operand's syntax
      // decides, not its node, so (bitnot (+ x 0)) stays -x-1.
      auto v = ints(1);
      return make(t, info->op, v, uintWidthOf(k[1]));
    }
    case RexForm::Shift: {
      NodeId a = lower(k[1]);
      if (!expectKind(k[1], a, VType::Int, "the operand of '{}'", &op)) return kNoNode;
      if (k[2]->kind != TermKind::Int || k[2]->ival < 0 || k[2]->ival > 64) {
        diags_.error(k[2]->loc, fmt::format("the shift of '{}' must be a constant from 0 to 64, found '{}'", op,
                                            toString(k[2])),
                     chainNotes());
        return kNoNode;
      }
      return make(t, info->op, {a}, static_cast<int>(k[2]->ival));
    }
    case RexForm::Compare: {
      if (nextMode_ && !info->ordered)
        if (std::optional<NodeId> r = stringFieldCompare(t, info->op)) return *r;
      const bool ordered = info->ordered;
      NodeId a = lower(k[1]), b = lower(k[2]);
      if (a == kNoNode || b == kNoNode) return kNoNode;
      coerce(a, k[1], b);
      coerce(b, k[2], a);
      VType ka = dag_.node(a).type.kind, kb = dag_.node(b).type.kind;
      if (ka != kb) {
        diags_.error(t->loc, fmt::format("'{}' compares {} with {}", op, typeName(a), typeName(b)), chainNotes());
        return kNoNode;
      }
      if (ordered && ka != VType::Int) {
        diags_.error(t->loc, fmt::format("'{}' orders integers only; its operands here are {}", op, typeName(a)),
                     chainNotes());
        return kNoNode;
      }
      return info->swapped ? make(t, info->op, {b, a}) : make(t, info->op, {a, b});
    }
    case RexForm::BoolNary: {
      auto v = bools(1);
      for (NodeId n : v)
        if (n == kNoNode) return kNoNode;
      return info->op == Op::And ? dag_.mkAnd(std::move(v)) : dag_.mkOr(std::move(v));
    }
    case RexForm::BoolOp: return make(t, info->op, bools(1));
    case RexForm::If: {
      NodeId c = lowerBool(k[1]);
      NodeId a = lower(k[2]), b = lower(k[3]);
      if (c == kNoNode || a == kNoNode || b == kNoNode) return kNoNode;
      coerce(a, k[2], b);
      coerce(b, k[3], a);
      if (dag_.node(a).type.kind != dag_.node(b).type.kind) {
        diags_.error(t->loc, fmt::format("the branches of 'if' differ in type: {} and {}", typeName(a), typeName(b)),
                     chainNotes());
        return kNoNode;
      }
      return make(t, info->op, {c, a, b});
    }
  }
  return call(t);
}

NodeId RexLowering::call(const Term* t) {
  const std::string& name = t->head();
  auto it = mod_.rexdefs.find(name);
  if (it == mod_.rexdefs.end()) {
    diags_.error(t->loc, unknownFunctionMessage(name, names_), chainNotes());
    return kNoNode;
  }
  if (static_cast<int>(calls_.size()) >= kMaxRexDepth) {
    diags_.error(t->loc, fmt::format("defrex expansion deeper than {} calls (a function that calls itself without end?)",
                                     kMaxRexDepth),
                 chainNotes(3));
    return kNoNode;
  }
  const size_t argc = t->kids.size() - 1;
  for (const RexDef& d : it->second) {
    if (d.args.size() != argc) continue;
    int base = terms_.freshVars(d.nvars);
    Env env = nullptr;
    bool ok = true;
    for (size_t i = 0; i < argc && ok; ++i) {
      auto e = terms_.unify(terms_.instantiate(d.args[i], base), t->kids[i + 1], env);
      ok = e.has_value();
      if (ok) env = *e;
    }
    if (!ok) continue;
    if (nextMode_ && d.fieldConstClash.valid()) {
      std::vector<std::pair<Loc, std::string>> notes = chainNotes();
      notes.push_back({t->loc, fmt::format("in the expansion of '{}' in a defnext", toString(t))});
      diags_.error(d.fieldConstClash,
                   fmt::format("'{}' is both an action field and a constant: a 'defnext' reads fields by name, so "
                               "rename one of them",
                               d.fieldConstName),
                   notes);
      return kNoNode;
    }
    const Term* body = terms_.resolve(terms_.instantiate(d.body, base), env);
    if (terms_.overflowed()) {  // see term.h: the expansion is not lowered
      if (terms_.takeOverflowReport())
        diags_.error(t->loc, fmt::format("the expansion of '{}' grows past {} levels of nesting or {} nodes", name,
                                         kMaxTermDepth, kMaxTermSize),
                     chainNotes());
      return kNoNode;
    }
    used_.insert(&d);
    calls_.push_back({t, &d});
    NodeId n = lower(body);
    calls_.pop_back();
    return n;
  }
  std::vector<std::pair<Loc, std::string>> notes = chainNotes();
  for (const RexDef& d : it->second) notes.push_back({d.loc, fmt::format("candidate: {}", d.headText)});
  diags_.error(t->loc, fmt::format("no definition of '{}' matches the call '{}'", name, toString(t)), notes);
  return kNoNode;
}

void RexLowering::beginNextState(const std::vector<std::vector<std::string>>* tables) {
  nextMode_ = true;
  names_.fields = RexNameScope::Fields::Yes;
  tables_ = tables;
  byPtr_.clear();
  byValue_.clear();
}

int RexLowering::uintWidthOf(const Term* t) const {
  if (t->kind != TermKind::Sym) return 0;
  const TypeSpec* ts = nullptr;
  if (int i = mod_.inputIndex(*t->name); i >= 0)
    ts = &mod_.inputs[static_cast<size_t>(i)].type;
  else if (int s = mod_.stateIndex(*t->name); s >= 0)
    ts = &mod_.states[static_cast<size_t>(s)].type;
  return ts && ts->kind == VType::Int && !ts->isSigned ? ts->width : 0;
}

// A field read in a defnext (the lookup refused it anywhere else, ir/names.h).
NodeId RexLowering::fieldRead(const Term* t, size_t f) {
  const FieldDecl& fd = mod_.fields[f];
  if (fd.type.kind == VType::Str) {
    diags_.error(t->loc,
                 fmt::format("'{}' is a string field: a 'defnext' reads one only as (= {} \"text\") or (/= {} "
                             "\"text\")",
                             fd.name, fd.name, fd.name),
                 chainNotes());
    return kNoNode;
  }
  return dag_.addField(f, fd.type.valueType());
}

int RexLowering::stringFieldOf(const Term* t) const {
  if (t->kind != TermKind::Sym || mod_.inputIndex(*t->name) >= 0 || mod_.stateIndex(*t->name) >= 0 ||
      bound_.count(t->name))
    return -1;
  const int f = mod_.fieldIndex(*t->name);
  return f >= 0 && mod_.fields[static_cast<size_t>(f)].type.kind == VType::Str ? f : -1;
}

std::optional<NodeId> RexLowering::stringFieldCompare(const Term* t, Op op) {
  const Term* a = t->kids[1];
  const Term* b = t->kids[2];
  int f = stringFieldOf(a);
  if (f < 0) {
    f = stringFieldOf(b);
    std::swap(a, b);
  }
  if (f < 0) return std::nullopt;
  const std::string& name = mod_.fields[static_cast<size_t>(f)].name;
  const NodeId other = stringFieldOf(b) >= 0 ? kNoNode : lower(b);
  if (other != kNoNode && (dag_.node(other).op != Op::Const || dag_.node(other).type.kind != VType::Str)) {
    diags_.error(t->loc,
                 fmt::format("in '{}': a 'defnext' compares the string field '{}' only with a string literal, "
                             "not with '{}'",
                             toString(t), name, toString(b)),
                 chainNotes());
    return kNoNode;
  }
  if (other == kNoNode) {
    if (stringFieldOf(b) >= 0)
      diags_.error(t->loc,
                   fmt::format("in '{}': a 'defnext' compares a string field only with a string literal", toString(t)),
                   chainNotes());
    return kNoNode;
  }
  // The field's stored value is its index in its table (Op::Field); a string
  // the field never takes is no index, so the test is decided.
  const std::vector<std::string>& table = (*tables_)[static_cast<size_t>(f)];
  const std::string& s = dag_.stringOf(dag_.node(other).value);
  const auto at = std::find(table.begin(), table.end(), s);
  if (at == table.end()) return dag_.constBool(op == Op::Ne);
  const NodeId leaf =
      dag_.addField(static_cast<size_t>(f), ValueType::range(0, static_cast<i128>(table.size()) - 1));
  return make(t, op, {leaf, dag_.constInt(at - table.begin())});
}

}  // namespace gapps
