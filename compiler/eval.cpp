// The reference evaluator: see eval.h. O(nodes the pairs use) per vector.
#include "eval.h"

#include <fmt/format.h>

namespace gapps {

Evaluator::Evaluator(const Program& p) : p_(p), values_(p.dag.size(), 0) {
  std::vector<char> need(p.dag.size(), 0);
  for (const Pair& pr : p.pairs) {
    need[static_cast<size_t>(pr.cond)] = 1;
    for (NodeId a : pr.action)
      if (a != kNoNode) need[static_cast<size_t>(a)] = 1;
  }
  // Operands have smaller ids, so one backward sweep marks everything needed.
  for (size_t i = p.dag.size(); i-- > 0;)
    if (need[i])
      for (NodeId a : p.dag.node(static_cast<NodeId>(i)).args) need[static_cast<size_t>(a)] = 1;
  size_t widest = 0;
  for (size_t i = 0; i < p.dag.size(); ++i) {
    if (!need[i]) continue;
    const Node& n = p.dag.node(static_cast<NodeId>(i));
    if (n.op == Op::Const) {  // the same every vector
      values_[i] = n.value;
      continue;
    }
    Step s{static_cast<NodeId>(i), n.op, static_cast<uint32_t>(args_.size()), static_cast<uint32_t>(n.args.size()),
           n.value, n.type, {}};
    for (NodeId a : n.args) {
      args_.push_back(a);
      s.argTypes.push_back(p.dag.node(a).type);
    }
    widest = std::max(widest, n.args.size());
    steps_.push_back(std::move(s));
  }
  operands_.reserve(widest);
}

EvalResult Evaluator::run(const std::vector<i128>& inputs) {
  const ExprDag& dag = p_.dag;
  for (const Step& s : steps_) {
    i128& v = values_[static_cast<size_t>(s.id)];
    const NodeId* a = args_.data() + s.firstArg;
    switch (s.op) {
      case Op::Input: v = inputs[static_cast<size_t>(s.k)]; break;
      case Op::Mux:
        v = values_[static_cast<size_t>(a[0])] ? values_[static_cast<size_t>(a[1])]
                                               : values_[static_cast<size_t>(a[2])];
        break;
      default:
        // No allocation: operands_ has the capacity of the widest node.
        operands_.resize(s.argCount);
        for (uint32_t j = 0; j < s.argCount; ++j) operands_[j] = values_[static_cast<size_t>(a[j])];
        v = ExprDag::apply(s.op, operands_, s.k, s.type, s.argTypes);
    }
  }
  EvalResult r;
  const auto& fields = p_.fields();
  r.fields.resize(fields.size());
  for (size_t f = 0; f < fields.size(); ++f) r.fields[f] = fields[f].type.kind == VType::Str ? 0 : fields[f].dflt;
  for (size_t k = 0; k < p_.pairs.size(); ++k) {
    const Pair& pr = p_.pairs[k];
    if (!values_[static_cast<size_t>(pr.cond)]) continue;
    r.pair = static_cast<int>(k);
    for (size_t f = 0; f < fields.size(); ++f) {
      NodeId a = pr.action[f];
      if (a == kNoNode) continue;
      i128 v = values_[static_cast<size_t>(a)];
      const TypeSpec& t = fields[f].type;
      if (t.kind == VType::Int)
        v = wrapTo(v, t.width, t.isSigned);
      else if (t.kind == VType::Str)
        v = p_.stringIndex(f, dag.stringOf(v));
      r.fields[f] = v;
    }
    return r;
  }
  r.error = true;
  return r;
}

std::string Evaluator::format(size_t field, i128 v) const {
  const FieldDecl& f = p_.fields()[field];
  switch (f.type.kind) {
    case VType::Bool: return v ? "true" : "false";
    case VType::Int: return toString(v);
    case VType::Str: {
      std::string s = "\"";
      for (char c : p_.stringTables[field][static_cast<size_t>(v)]) {
        if (c == '"' || c == '\\') s += '\\';
        s += c;
      }
      return s + "\"";
    }
  }
  return "?";
}

std::string parseInputValue(const InputDecl& in, const std::string& text, i128* out) {
  if (in.type.kind == VType::Bool) {
    if (text == "true" || text == "1") *out = 1;
    else if (text == "false" || text == "0") *out = 0;
    else return fmt::format("input '{}' is a bool: give true or false, not '{}'", in.name, text);
    return "";
  }
  std::optional<i128> v;
  if (text.size() > 2 && text[0] == '#' && (text[1] == 'x' || text[1] == 'b')) {
    int base = text[1] == 'x' ? 16 : 2;
    i128 acc = 0;
    bool ok = true;
    for (size_t i = 2; i < text.size() && ok; ++i) {
      char c = static_cast<char>(std::tolower(static_cast<unsigned char>(text[i])));
      int d = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : 99;
      ok = d < base && acc < pow2(100);
      acc = acc * base + d;
    }
    if (ok) v = acc;
  } else {
    v = parseDecimal(text);
  }
  if (!v) return fmt::format("input '{}': '{}' is not an integer", in.name, text);
  ValueType t = in.type.valueType();
  if (*v < t.lo || *v > t.hi)
    return fmt::format("input '{}' of type {}: {} is out of range [{}, {}]", in.name, in.type.str(), text,
                       toString(t.lo), toString(t.hi));
  *out = *v;
  return "";
}

}  // namespace gapps
